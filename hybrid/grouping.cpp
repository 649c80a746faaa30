#include "hybrid/grouping.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace thicket::hybrid {
namespace {

constexpr int kFeatures = 4;  // r, g, b, log(area)
using Feature = std::array<double, kFeatures>;

double distance2(const Feature& a, const Feature& b) {
  double d = 0;
  for (int k = 0; k < kFeatures; ++k) d += (a[k] - b[k]) * (a[k] - b[k]);
  return d;
}

double element_area(const stochastic::Aggregate& a, size_t e) {
  double area = 0;
  for (size_t t = a.triangle_offsets[e]; t < a.triangle_offsets[e + 1]; ++t) {
    const float* p[3];
    for (int k = 0; k < 3; ++k) p[k] = &a.positions[3 * size_t{a.indices[3 * t + k]}];
    const double u[3] = {double(p[1][0]) - p[0][0], double(p[1][1]) - p[0][1], double(p[1][2]) - p[0][2]};
    const double v[3] = {double(p[2][0]) - p[0][0], double(p[2][1]) - p[0][1], double(p[2][2]) - p[0][2]};
    const double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2], z = u[0] * v[1] - u[1] * v[0];
    area += 0.5 * std::sqrt(x * x + y * y + z * z);
  }
  return area;
}

// Tries to split `members` in two; returns false (leaving `members` whole) unless the data has
// two populations with a clear gap between them.
bool try_split(const std::vector<Feature>& x, const std::vector<uint32_t>& members,
               const GroupingSettings& s, std::vector<uint32_t>& first,
               std::vector<uint32_t>& second) {
  if (members.size() < 2 * s.min_group_elements) return false;
  Feature mean{};
  for (uint32_t i : members) {
    for (int k = 0; k < kFeatures; ++k) mean[k] += x[i][k];
  }
  for (double& m : mean) m /= static_cast<double>(members.size());
  // Farthest-point seeding: deterministic, and it starts from the extremes of the spread.
  auto farthest_from = [&](const Feature& from) {
    uint32_t best = members[0];
    double best_d = -1;
    for (uint32_t i : members) {
      const double d = distance2(x[i], from);
      if (d > best_d) best_d = d, best = i;
    }
    return best;
  };
  Feature c1 = x[farthest_from(mean)];
  Feature c2 = x[farthest_from(c1)];
  std::vector<uint8_t> side(members.size());
  for (int iteration = 0; iteration < 20; ++iteration) {  // Lloyd's iterations
    Feature s1{}, s2{};
    size_t n1 = 0, n2 = 0;
    bool changed = false;
    for (size_t m = 0; m < members.size(); ++m) {
      const Feature& f = x[members[m]];
      const uint8_t now = distance2(f, c2) < distance2(f, c1);
      changed |= now != side[m];
      side[m] = now;
      Feature& sum = now ? s2 : s1;
      (now ? n2 : n1)++;
      for (int k = 0; k < kFeatures; ++k) sum[k] += f[k];
    }
    if (n1 == 0 || n2 == 0) return false;
    for (int k = 0; k < kFeatures; ++k) c1[k] = s1[k] / n1, c2[k] = s2[k] / n2;
    if (!changed && iteration > 0) break;
  }
  // Density along the axis c1 -> c2: t = 0 at c1, 1 at c2. A histogram over [-0.5, 1.5] with
  // 40 bins puts c1 in bin 10 and c2 in bin 30.
  Feature axis;
  double length2 = 0;
  for (int k = 0; k < kFeatures; ++k) axis[k] = c2[k] - c1[k], length2 += axis[k] * axis[k];
  if (!(length2 > 1e-12)) return false;
  std::array<size_t, 40> histogram{};
  for (uint32_t i : members) {
    double t = 0;
    for (int k = 0; k < kFeatures; ++k) t += (x[i][k] - c1[k]) * axis[k];
    t /= length2;
    const int bin = static_cast<int>(std::floor((t + 0.5) * 20));
    if (bin >= 0 && bin < 40) ++histogram[bin];
  }
  const size_t peak1 = *std::max_element(histogram.begin() + 5, histogram.begin() + 16);
  const size_t peak2 = *std::max_element(histogram.begin() + 25, histogram.begin() + 36);
  const size_t valley = *std::min_element(histogram.begin() + 12, histogram.begin() + 29);
  if (static_cast<double>(valley) > s.max_valley_ratio * static_cast<double>(std::min(peak1, peak2))) {
    return false;
  }
  first.clear();
  second.clear();
  for (size_t m = 0; m < members.size(); ++m) (side[m] ? second : first).push_back(members[m]);
  return first.size() >= s.min_group_elements && second.size() >= s.min_group_elements;
}

}  // namespace

void group_by_appearance(stochastic::Aggregate& a, const GroupingSettings& s,
                         std::vector<std::string>* names) {
  const size_t n = a.element_count();
  if (n == 0) return;
  // Features scaled to unit variance over the object, so colour and size weigh alike.
  std::vector<Feature> x(n);
  for (size_t e = 0; e < n; ++e) {
    x[e] = {a.colors[e][0], a.colors[e][1], a.colors[e][2],
            std::log(std::max(element_area(a, e), 1e-300))};
  }
  for (int k = 0; k < kFeatures; ++k) {
    double mean = 0, m2 = 0;
    for (const Feature& f : x) mean += f[k];
    mean /= static_cast<double>(n);
    for (const Feature& f : x) m2 += (f[k] - mean) * (f[k] - mean);
    const double sd = std::sqrt(m2 / static_cast<double>(n));
    // A feature that varies by less than 1e-4 of its magnitude carries only rounding noise
    // (element areas from float vertices, say): scaling it up would invent populations.
    const bool informative = sd > 1e-4 * std::max(std::abs(mean), 1e-6);
    for (Feature& f : x) f[k] = informative ? (f[k] - mean) / sd : 0.0;
  }
  // Start from the material groups; split the largest splittable group until none splits.
  std::vector<std::vector<uint32_t>> groups(std::max<size_t>(a.group_count, 1));
  std::vector<std::string> group_names(groups.size());
  for (size_t g = 0; g < groups.size(); ++g) {
    group_names[g] = names && g < names->size() ? (*names)[g] : "group " + std::to_string(g);
  }
  for (size_t e = 0; e < n; ++e) groups[a.groups[e]].push_back(static_cast<uint32_t>(e));
  std::vector<bool> final_group(groups.size(), false);
  std::vector<size_t> splits_of(groups.size(), 0);
  while (groups.size() < s.max_groups) {
    size_t candidate = groups.size();
    for (size_t g = 0; g < groups.size(); ++g) {
      if (!final_group[g] && (candidate == groups.size() || groups[g].size() > groups[candidate].size())) {
        candidate = g;
      }
    }
    if (candidate == groups.size()) break;
    std::vector<uint32_t> first, second;
    if (!try_split(x, groups[candidate], s, first, second)) {
      final_group[candidate] = true;
      continue;
    }
    groups[candidate] = std::move(first);
    groups.push_back(std::move(second));
    final_group.push_back(false);
    splits_of.push_back(0);
    group_names.push_back(group_names[candidate] + "/" + std::to_string(++splits_of[candidate] + 1));
  }
  // Renumber densely, dropping empty groups, in order of first appearance in the element order.
  std::vector<uint32_t> old_group_of(n);
  for (size_t g = 0; g < groups.size(); ++g) {
    for (uint32_t e : groups[g]) old_group_of[e] = static_cast<uint32_t>(g);
  }
  std::vector<uint32_t> dense(groups.size(), UINT32_MAX);
  std::vector<std::string> out_names;
  for (size_t e = 0; e < n; ++e) {
    uint32_t& d = dense[old_group_of[e]];
    if (d == UINT32_MAX) {
      d = static_cast<uint32_t>(out_names.size());
      out_names.push_back(group_names[old_group_of[e]]);
    }
    a.groups[e] = d;
  }
  a.group_count = out_names.size();
  if (names) *names = std::move(out_names);
}

}  // namespace thicket::hybrid
