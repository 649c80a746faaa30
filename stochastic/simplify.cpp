#include "stochastic/simplify.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "stochastic/area.h"
#include "stochastic/transition.h"

namespace thicket::stochastic {

SimplifiedAggregate simplify(const Aggregate& a, const AggregateStatistics& st,
                             const SimplifySettings& settings) {
  const TransitionBand band(settings.lambda, settings.transition);  // validates lambda
  if (st.groups.size() < a.group_count) {
    throw std::invalid_argument("simplify: statistics have " + std::to_string(st.groups.size()) +
                                " groups, the aggregate " + std::to_string(a.group_count));
  }
  const size_t n = a.element_count();
  SimplifiedAggregate out;
  out.elements_read = band.elements_read(n);
  const size_t read = out.elements_read;
  // One spare float: renderers that load vertices 16 bytes at a time (Embree) can then share
  // the buffer instead of copying it.
  out.positions.reserve(3 * size_t{a.vertex_offsets[read]} + 1);
  out.indices.reserve(3 * size_t{a.triangle_offsets[read]});
  out.face_colors.reserve(3 * size_t{a.triangle_offsets[read]});

  // The band's s(x) contains Eq 3's 1/lambda. Eq 6 replaces it by multiplying with
  // s_hat = lambda * s_Eq6 (Eq 7); without area correction the 1/lambda is divided out again,
  // leaving the band's fade alone.
  double factor = 1.0;
  if (!settings.area_correction) {
    factor = settings.lambda;
  } else if (settings.depth_correction) {
    factor = depth_correction(settings.lambda, st.r);
  }
  const double alpha = settings.contrast_correction ? settings.alpha : 1.0;

  for (size_t e = 0; e < read; ++e) {
    const double s = factor * band.scale_at(TransitionBand::position(e, n));
    if (!(s > 0.0)) continue;
    ++out.elements_rendered;
    const uint32_t v0 = a.vertex_offsets[e], v1 = a.vertex_offsets[e + 1];
    double centroid[3] = {0, 0, 0};
    for (uint32_t v = v0; v < v1; ++v) {
      for (int c = 0; c < 3; ++c) centroid[c] += a.positions[3 * size_t{v} + c];
    }
    const double count = std::max<double>(1.0, v1 - v0);
    for (double& c : centroid) c /= count;
    // Scaling both in-plane directions by sqrt(s) multiplies the area by s (section 3.3).
    const double linear = std::sqrt(s);
    const uint32_t base = static_cast<uint32_t>(out.positions.size() / 3);
    for (uint32_t v = v0; v < v1; ++v) {
      for (int c = 0; c < 3; ++c) {
        const double p = a.positions[3 * size_t{v} + c];
        out.positions.push_back(static_cast<float>(centroid[c] + linear * (p - centroid[c])));
      }
    }
    const Color color = correct_contrast(a.colors[e], st.groups[a.groups[e]].mean, alpha);
    for (size_t i = 3 * size_t{a.triangle_offsets[e]}; i < 3 * size_t{a.triangle_offsets[e + 1]};
         i += 3) {
      for (int k = 0; k < 3; ++k) out.indices.push_back(a.indices[i + k] - v0 + base);
      out.face_colors.insert(out.face_colors.end(), color.begin(), color.end());
    }
  }
  return out;
}

}  // namespace thicket::stochastic
