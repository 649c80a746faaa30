#include "hybrid/assets/grouping.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace thicket::hybrid {
namespace {

// Chromaticity (r and g over r+g+b), log luminance and log area. Shading and per-element shade
// variation scale a colour, which moves only its luminance: chromaticity keeps green leaves and
// yellow flowers apart however their brightness varies.
constexpr int kFeatures = 4;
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

// 2-means on `members` from the given seeds (Lloyd's iterations). side[m] = 1 for the second.
void two_means(const std::vector<Feature>& x, const std::vector<uint32_t>& members, Feature c1,
               Feature c2, std::vector<uint8_t>& side, Feature& out1, Feature& out2) {
  side.assign(members.size(), 0);
  for (int iteration = 0; iteration < 20; ++iteration) {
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
    if (n1 == 0 || n2 == 0) break;
    for (int k = 0; k < kFeatures; ++k) c1[k] = s1[k] / n1, c2[k] = s2[k] / n2;
    if (!changed && iteration > 0) break;
  }
  out1 = c1, out2 = c2;
}

// How clearly the split c1 | c2 separates two populations: the density along the axis c1 -> c2
// at its lowest point between them, relative to the smaller of the two peaks (0 = a clean gap,
// 1 or more = no dip at all). t = 0 at c1 and 1 at c2; a histogram over [-0.5, 1.5] with 40 bins
// puts c1 in bin 10 and c2 in bin 30.
double valley_ratio(const std::vector<Feature>& x, const std::vector<uint32_t>& members,
                    const Feature& c1, const Feature& c2) {
  Feature axis;
  double length2 = 0;
  for (int k = 0; k < kFeatures; ++k) axis[k] = c2[k] - c1[k], length2 += axis[k] * axis[k];
  if (!(length2 > 1e-12)) return 1e30;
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
  const size_t peak = std::min(peak1, peak2);
  return peak == 0 ? 1e30 : static_cast<double>(valley) / static_cast<double>(peak);
}

// Tries to split `members` in two; returns false (leaving `members` whole) unless the data has
// two populations with a clear gap between them. 2-means can settle on a cut through one
// spread-out population while a second population sits elsewhere, so it is started from several
// seed pairs (the farthest points, and the extremes of each feature) and the split with the
// deepest valley is kept.
bool try_split(const std::vector<Feature>& x, const std::vector<uint32_t>& members,
               const GroupingSettings& s, std::vector<uint32_t>& first,
               std::vector<uint32_t>& second) {
  if (members.size() < 2 * s.min_group_elements) return false;
  Feature mean{};
  for (uint32_t i : members) {
    for (int k = 0; k < kFeatures; ++k) mean[k] += x[i][k];
  }
  for (double& m : mean) m /= static_cast<double>(members.size());
  auto farthest_from = [&](const Feature& from) {
    uint32_t best = members[0];
    double best_d = -1;
    for (uint32_t i : members) {
      const double d = distance2(x[i], from);
      if (d > best_d) best_d = d, best = i;
    }
    return best;
  };
  std::vector<std::pair<Feature, Feature>> seeds;
  const Feature far1 = x[farthest_from(mean)];
  seeds.push_back({far1, x[farthest_from(far1)]});
  for (int k = 0; k < kFeatures; ++k) {
    const auto [lo, hi] = std::minmax_element(members.begin(), members.end(),
                                              [&](uint32_t a, uint32_t b) { return x[a][k] < x[b][k]; });
    if (x[*hi][k] > x[*lo][k]) seeds.push_back({x[*lo], x[*hi]});
  }
  double best_ratio = 1e30;
  std::vector<uint8_t> side, best_side;
  for (const auto& [seed1, seed2] : seeds) {
    Feature c1, c2;
    two_means(x, members, seed1, seed2, side, c1, c2);
    const double ratio = valley_ratio(x, members, c1, c2);
    if (ratio < best_ratio) best_ratio = ratio, best_side = side;
  }
  if (best_ratio > s.max_valley_ratio) return false;
  first.clear();
  second.clear();
  for (size_t m = 0; m < members.size(); ++m) (best_side[m] ? second : first).push_back(members[m]);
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
    const auto& c = a.colors[e];
    const double sum = std::max(double(c[0]) + c[1] + c[2], 1e-6);
    const double luminance = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
    x[e] = {c[0] / sum, c[1] / sum, std::log(std::max(luminance, 1e-6)),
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
