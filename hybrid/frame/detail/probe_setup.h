// internal: what the occluder and escape calibrations share to probe an aggregate with
// render::probe_visibility: its triangles as a render mesh and a probe sphere around it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "render/triangle_mesh.h"
#include "render/visibility_probe.h"
#include "stochastic/statistics.h"

namespace thicket::hybrid::detail {

inline render::TriangleMesh probe_mesh(const std::vector<float>& positions,
                                       const std::vector<uint32_t>& indices) {
  render::TriangleMesh m;
  m.positions = positions;
  m.indices = indices;
  return m;
}

// The sphere around the aggregate's bounding box that the probe rays start outside.
inline render::VisibilityProbe probe_around(const stochastic::AggregateStatistics& st) {
  render::VisibilityProbe probe;
  float d2 = 0;
  for (int c = 0; c < 3; ++c) {
    probe.centre[c] = 0.5f * (st.bounds_min[c] + st.bounds_max[c]);
    d2 += std::pow(st.bounds_max[c] - st.bounds_min[c], 2.f);
  }
  probe.radius = std::max(0.5f * std::sqrt(d2), 1e-30f);
  return probe;
}

}  // namespace thicket::hybrid::detail
