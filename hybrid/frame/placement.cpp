#include "hybrid/frame/placement.h"

namespace thicket::hybrid {

void ObjectPlacement::place_points(std::vector<float>& xyz) const {
  for (size_t i = 0; i + 2 < xyz.size(); i += 3) {
    for (int a = 0; a < 3; ++a) xyz[i + a] = position[a] + scale * xyz[i + a];
  }
}

void ObjectPlacement::place_curve_points(std::vector<float>& xyzr) const {
  for (size_t k = 0; k + 3 < xyzr.size(); k += 4) {
    for (int a = 0; a < 3; ++a) xyzr[k + a] = position[a] + scale * xyzr[k + a];
    xyzr[k + 3] *= scale;
  }
}

void ObjectPlacement::place_statistics(stochastic::AggregateStatistics& statistics) const {
  for (int a = 0; a < 3; ++a) {
    statistics.bounds_min[a] = position[a] + scale * statistics.bounds_min[a];
    statistics.bounds_max[a] = position[a] + scale * statistics.bounds_max[a];
  }
  statistics.element_size *= scale;
  statistics.element_length *= scale;
  statistics.mean_element_area *= double(scale) * scale;
}

}  // namespace thicket::hybrid
