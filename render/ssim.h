// SSIM, the structural similarity index of Wang, Bovik, Sheikh and Simoncelli, "Image Quality
// Assessment: From Error Visibility to Structural Similarity", IEEE TIP 13(4), 2004. OpenImageIO
// 2.4 has no SSIM (nor FLIP), so it is implemented here, following the paper's reference
// parameters: an 11 x 11 circular-symmetric Gaussian window with sigma 1.5 (normalised to sum 1),
// K1 = 0.01, K2 = 0.03 and dynamic range L = 1 (render/ images are linear, nominally in [0, 1];
// values above 1 are used as they are, not clamped).
#pragma once

#include <vector>

namespace thicket::render {

// Per-pixel SSIM (Eq 13 of the paper), with local statistics weighted by the Gaussian window
// centred on the pixel:
//   SSIM = (2 mu_a mu_b + C1)(2 sigma_ab + C2) / ((mu_a^2 + mu_b^2 + C1)(sigma_a^2 + sigma_b^2 +
//   C2))
// with C1 = (K1 L)^2, C2 = (K2 L)^2. a and b are width x height planes, row-major. Near the
// border the window is clipped to the image and renormalised, so every pixel gets a value.
// Throws std::invalid_argument if the sizes disagree.
std::vector<double> ssim_map(const std::vector<float>& a, const std::vector<float>& b, int width,
                             int height);

// Mean SSIM (Eq 17): the mean of ssim_map over the pixels whose whole 11 x 11 window lies inside
// the image (the reference implementation's 'valid' filtering); if the image is narrower or lower
// than 11 pixels, over every pixel (clipped windows). 1 for identical planes; in [-1, 1].
// An empty image gives 1 (nothing differs).
double mean_ssim(const std::vector<float>& a, const std::vector<float>& b, int width, int height);

}  // namespace thicket::render
