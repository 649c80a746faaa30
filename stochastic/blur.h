// lambda_blur from the camera's blur (section 3.1): "when an object is motion blurred or out of
// focus, its elements are blurred into one another, and it can be simplified further". The
// renderer's camera reports how much an object is blurred; this turns it into lambda_blur, to
// be combined with lambda_size by Eq 1 (detail_level.h combined_lambda).
#pragma once

namespace thicket::stochastic {

// Blur of one object (or patch) in the current frame, all in pixels.
struct BlurAmounts {
  double motion = 0;      // screen-space distance the object moves during the shutter interval
  double defocus = 0;     // circle-of-confusion diameter at the object's depth
  double element = 1;     // one element's size on screen (statistics element_size, projected)
};

// The blur width relative to the element's size: sqrt(motion^2 + defocus^2) / element. The two
// blurs convolve, and the widths of convolved kernels add in quadrature (their variances add);
// the paper leaves the exact combination open ("the exact formula is not critical").
// Throws std::invalid_argument for negative or NaN amounts or element <= 0.
double relative_blur(const BlurAmounts& blur);

// lambda_blur(relative_blur(blur), h_blur) (detail_level.h): 1 while the blur is at most one
// element wide, then the form of Eq 2 with blur in place of 1/b and h_blur in place of h.
double lambda_blur(const BlurAmounts& blur, double h_blur);

// Thin-lens circle of confusion, in pixels, for a camera focused at focus_distance with the
// given focal length and aperture diameter (scene units), seeing a point at `depth`:
//   c = A * (f / (focus - f)) * |depth - focus| / depth, on the sensor, times pixels_per_unit.
// Throws std::invalid_argument unless 0 < f < focus, depth > 0, A >= 0, pixels_per_unit > 0.
double circle_of_confusion(double aperture_diameter, double focal_length, double focus_distance,
                           double depth, double pixels_per_sensor_unit);

}  // namespace thicket::stochastic
