// Measuring a blurred vertical edge: the render's coverage averaged down each column gives the
// edge's profile (the edge-spread function, box-filtered by the pixel); its differences between
// neighbouring columns are the line-spread function, and their variance measures the blur width.
//
// Why the variance: a uniform disk of diameter C spreads a straight edge with variance C^2/16
// (the line-spread function of a disk of radius R is proportional to sqrt(R^2 - x^2), variance
// R^2/4); a motion of length M spreads it as a box, variance M^2/12. The pixel's box filter, taken
// once for the pixel and once more by differencing neighbouring pixels, adds 2/12 (independent
// blurs add their variances). Sampling the smooth result at unit spacing changes the variance by
// far less than the tests' tolerances once the blur spans several pixels.
#pragma once

#include <cmath>
#include <vector>

#include "render/image.h"

namespace thicket::render::testing {

// Mean coverage of each column over all rows.
inline std::vector<double> column_coverage(const Image& image) {
  std::vector<double> profile(image.width, 0.0);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) profile[x] += image.alpha[y * image.width + x];
  }
  for (double& v : profile) v /= image.height;
  return profile;
}

struct EdgeSpread {
  double centre = 0;    // mean position of the line-spread function (pixels)
  double variance = 0;  // its variance, pixel filter included (pixels^2)
  double step = 0;      // total coverage change across the profile
};

inline EdgeSpread edge_spread(const std::vector<double>& profile) {
  EdgeSpread e;
  double sum = 0, first = 0, second = 0;
  for (size_t i = 0; i + 1 < profile.size(); ++i) {
    const double d = profile[i + 1] - profile[i];
    const double x = static_cast<double>(i) + 1.0;  // the boundary between pixels i and i+1
    sum += d;
    first += d * x;
    second += d * x * x;
  }
  e.step = sum;
  e.centre = first / sum;
  e.variance = second / sum - e.centre * e.centre;
  return e;
}

// The blur widths these variances imply, the pixel filter's 2/12 removed.
inline double disk_diameter(const EdgeSpread& e) { return 4.0 * std::sqrt(e.variance - 2.0 / 12); }
inline double box_length(const EdgeSpread& e) { return std::sqrt(12.0 * (e.variance - 2.0 / 12)); }

}  // namespace thicket::render::testing
