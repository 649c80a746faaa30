// Area preservation (section 3.3): kept elements are enlarged so that the object keeps its
// visible area when only a fraction lambda of its elements is rendered.
#pragma once

namespace thicket::stochastic {

// Eq 3: s = 1 / lambda, the area scale when elements rarely overlap.
double area_scale_eq3(double lambda);

// Eq 6: s = (1 - (1 - r)^(1/lambda)) / r, the scale that keeps the expected visible coverage of
// Eq 4 equal to that of Eq 5 when elements overlap (r = a/V = D/N, a the mean element area, V
// the visible area, D the depth complexity). Evaluated as -expm1(log1p(-r) / lambda) / r, which
// is accurate for r down to 1e-300 (where it tends to Eq 3) and lambda down to 1/N; r = 1 gives
// 1/r = 1. Throws std::invalid_argument for lambda outside (0, 1] or r outside [0, 1].
double area_scale_eq6(double lambda, double r);

// s_hat = lambda * s_Eq6 (Eq 7), the correction factor relative to Eq 3, in (0, 1]. It multiplies
// the transition band's scale, which already contains the 1/lambda of Eq 3.
double depth_correction(double lambda, double r);

}  // namespace thicket::stochastic
