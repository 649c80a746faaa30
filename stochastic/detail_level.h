// Detail level lambda: the fraction of an aggregate's elements that are rendered
// (Cook et al. 2007, section 3.1).
#pragma once

namespace thicket::stochastic {

// Eq 2: lambda_size = b ^ log_h(1/2) for b < 1, and 1 for b >= 1.
//   b = B / B0: the object's bounding-box size on screen B relative to the size B0 at which
//   simplification starts (where one element is about a pixel).
//   h in (0, 1/2]: the value of b at which half of the elements are kept.
// Computed as exp(ln(b) * ln(1/2) / ln(h)), which is exact for h = 1/2 (lambda = b) and stays
// finite and positive for b down to the smallest positive double. Throws std::invalid_argument
// for h outside (0, 1/2] or b that is negative or NaN.
double lambda_size(double b, double h);

// lambda_blur: the paper gives no exact formula ("the exact formula is not critical") and asks
// for one "similar to Equation 2, using blur amounts in place of b and h". Here the blur amount
// is the blur width in pixels (motion over the shutter, or the circle of confusion) divided by
// the element's size on screen; blur up to one element size changes nothing, and beyond it
// lambda_blur = lambda_size(1 / blur_relative, h_blur), so h_blur plays the role of h: half of
// the elements are kept when the blur is 1/h_blur element sizes wide.
double lambda_blur(double blur_relative, double h_blur);

// Eq 1: lambda = lambda_size * lambda_blur, clamped to [1/N, 1] so that at least one element
// of an object with N elements is kept (a visible object never disappears entirely). Throws
// std::invalid_argument for factors outside [0, 1] or a negative or NaN element count.
double combined_lambda(double lambda_size_value, double lambda_blur_value, double element_count);

}  // namespace thicket::stochastic
