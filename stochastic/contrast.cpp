#include "stochastic/contrast.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace thicket::stochastic {

double contrast_alpha(double lambda, double k1, double b, double k_max) {
  if (!(lambda > 0.0 && lambda <= 1.0)) {
    throw std::invalid_argument("contrast_alpha: lambda must be in (0, 1], got " +
                                std::to_string(lambda));
  }
  if (!(k1 > 0.0) || !(b > 0.0) || !(k_max >= 1.0)) {
    throw std::invalid_argument("contrast_alpha: need k1 > 0, b > 0, k_max >= 1 (got k1=" +
                                std::to_string(k1) + ", b=" + std::to_string(b) +
                                ", k_max=" + std::to_string(k_max) + ")");
  }
  if (b >= 1.0 && lambda >= 1.0) return 1.0;
  const double k_unsimplified = k1 / b;  // Eq 22's k_unsimplified
  // Eq 23 by cases, so that no ratio of two underflowed (k1/b -> 0) or overflowed (b -> 0)
  // terms is ever formed: both minima are k/b terms, or the simplified one is, or neither.
  if (k_unsimplified <= k_max) return std::sqrt(lambda);  // Eq 22: lambda k1/b <= k1/b <= k_max
  const double k_simplified = lambda * k_unsimplified;     // Eq 22's k_simplified
  if (k_simplified >= k_max) return 1.0;                   // both clipped at k_max
  return std::sqrt(k_simplified / k_max);                  // in (0, 1): k_simplified < k_max
}

std::vector<GroupColorStatistics> group_color_statistics(const std::vector<Color>& colors,
                                                         const std::vector<uint32_t>& groups,
                                                         size_t group_count) {
  if (colors.size() != groups.size()) {
    throw std::invalid_argument("group_color_statistics: " + std::to_string(colors.size()) +
                                " colours but " + std::to_string(groups.size()) + " group ids");
  }
  struct Accumulator {
    size_t n = 0;
    double mean[3] = {0, 0, 0};
    double m2[3] = {0, 0, 0};
  };
  std::vector<Accumulator> acc(group_count);
  for (size_t i = 0; i < colors.size(); ++i) {
    if (groups[i] >= group_count) {
      throw std::invalid_argument("group_color_statistics: element " + std::to_string(i) +
                                  " has group " + std::to_string(groups[i]) + " of " +
                                  std::to_string(group_count));
    }
    Accumulator& a = acc[groups[i]];
    ++a.n;
    for (int c = 0; c < 3; ++c) {
      const double delta = colors[i][c] - a.mean[c];
      a.mean[c] += delta / static_cast<double>(a.n);
      a.m2[c] += delta * (colors[i][c] - a.mean[c]);
    }
  }
  std::vector<GroupColorStatistics> out(group_count);
  for (size_t g = 0; g < group_count; ++g) {
    out[g].count = acc[g].n;
    for (int c = 0; c < 3; ++c) {
      out[g].mean[c] = static_cast<float>(acc[g].mean[c]);
      out[g].variance[c] =
          acc[g].n ? static_cast<float>(acc[g].m2[c] / static_cast<double>(acc[g].n)) : 0.f;
    }
  }
  return out;
}

}  // namespace thicket::stochastic
