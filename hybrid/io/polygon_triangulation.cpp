#include "hybrid/io/polygon_triangulation.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <string>
#include <tuple>

namespace thicket::hybrid {
namespace {

struct Point2 {
  double u, v;
};

// Twice the signed area of (a, b, c): > 0 when they turn counter-clockwise.
double turn(const Point2& a, const Point2& b, const Point2& c) {
  return (b.u - a.u) * (c.v - a.v) - (b.v - a.v) * (c.u - a.u);
}

// p in the closed triangle (a, b, c), which turns counter-clockwise.
bool inside(const Point2& p, const Point2& a, const Point2& b, const Point2& c) {
  return turn(a, b, p) >= 0 && turn(b, c, p) >= 0 && turn(c, a, p) >= 0;
}

double squared(const Point2& a, const Point2& b) {
  return (a.u - b.u) * (a.u - b.u) + (a.v - b.v) * (a.v - b.v);
}

}  // namespace

std::vector<std::array<uint32_t, 3>> triangulate_polygon(
    const std::vector<std::array<double, 3>>& corners) {
  const size_t n = corners.size();
  if (n < 3) throw std::invalid_argument("triangulate_polygon: fewer than 3 corners");
  if (n == 3) return {{0, 1, 2}};

  // Newell's normal; the polygon is projected along its largest axis, the other two taken in
  // cyclic order (y z, z x, x y) and mirrored when that axis points away, so that the polygon
  // turns counter-clockwise in the plane.
  double normal[3] = {0, 0, 0};
  for (size_t i = 0; i < n; ++i) {
    const auto& p = corners[i];
    const auto& q = corners[(i + 1) % n];
    normal[0] += (p[1] - q[1]) * (p[2] + q[2]);
    normal[1] += (p[2] - q[2]) * (p[0] + q[0]);
    normal[2] += (p[0] - q[0]) * (p[1] + q[1]);
  }
  const int axis =
      int(std::max_element(normal, normal + 3,
                           [](double a, double b) { return std::abs(a) < std::abs(b); }) -
          normal);
  const double mirror = normal[axis] < 0 ? -1.0 : 1.0;
  std::vector<Point2> p(n);
  for (size_t i = 0; i < n; ++i) {
    p[i] = {corners[i][(axis + 1) % 3], mirror * corners[i][(axis + 2) % 3]};
  }

  std::vector<uint32_t> prev(n), next(n), version(n, 0);
  std::vector<char> alive(n, 1), reflex(n, 0);
  for (size_t i = 0; i < n; ++i) {
    prev[i] = uint32_t((i + n - 1) % n);
    next[i] = uint32_t((i + 1) % n);
  }
  // Reflex corners (and, conservatively, straight ones): the only ones that can lie in an ear.
  // A corner's turn changes only when a neighbour is clipped; the list is compacted lazily.
  std::vector<uint32_t> reflex_list;
  auto classify = [&](uint32_t i) {
    const bool r = turn(p[prev[i]], p[i], p[next[i]]) <= 0;
    if (r && !reflex[i]) reflex_list.push_back(i);
    reflex[i] = r;
  };
  for (uint32_t i = 0; i < n; ++i) classify(i);

  uint64_t tests = 0;
  auto is_ear = [&](uint32_t b) {
    if (reflex[b]) return false;
    const uint32_t a = prev[b], c = next[b];
    size_t kept = 0;
    bool ear = true;
    for (size_t k = 0; k < reflex_list.size(); ++k) {
      const uint32_t r = reflex_list[k];
      if (!alive[r] || !reflex[r]) continue;  // dropped from the list
      reflex_list[kept++] = r;
      if (!ear || r == a || r == c) continue;
      ++tests;
      if (inside(p[r], p[a], p[b], p[c])) ear = false;
    }
    reflex_list.resize(kept);
    if (tests > kMaxTriangulationTests) {
      throw std::length_error("a polygon of " + std::to_string(n) + " corners, " +
                              std::to_string(reflex_list.size()) +
                              " of them reflex, needs more than 2^28 tests to triangulate: split "
                              "it into smaller polygons");
    }
    return ear;
  };

  // The ear of each corner keyed by its longest edge (squared), ties by corner number, so the
  // result does not depend on anything but the polygon. Entries of an older version are stale.
  using Entry = std::tuple<double, uint32_t, uint32_t>;  // key, corner, version
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> ears;
  auto push = [&](uint32_t b) {
    const uint32_t a = prev[b], c = next[b];
    const double key = std::max({squared(p[a], p[b]), squared(p[b], p[c]), squared(p[c], p[a])});
    ears.emplace(key, b, version[b]);
  };
  for (uint32_t i = 0; i < n; ++i) push(i);

  std::vector<std::array<uint32_t, 3>> out;
  out.reserve(n - 2);
  std::vector<uint32_t> blocked;  // popped while not an ear: a reflex corner was in the way
  size_t left = n;
  bool clipped_since_retry = true;
  while (left > 3) {
    if (ears.empty()) {
      // A corner blocked by a reflex corner that has since gone is an ear now, with the same
      // neighbours (so nothing pushed it again): every blocked corner is tried once more.
      if (!clipped_since_retry || blocked.empty()) break;
      for (uint32_t b : blocked) {
        if (alive[b]) push(b);
      }
      blocked.clear();
      clipped_since_retry = false;
      continue;
    }
    const auto [key, b, v] = ears.top();
    ears.pop();
    if (!alive[b] || v != version[b]) continue;
    if (!is_ear(b)) {
      blocked.push_back(b);
      continue;
    }
    const uint32_t a = prev[b], c = next[b];
    out.push_back({a, b, c});
    alive[b] = 0;
    next[a] = c;
    prev[c] = a;
    --left;
    clipped_since_retry = true;
    for (uint32_t j : {a, c}) {
      ++version[j];
      classify(j);
      push(j);
    }
  }
  // The last triangle, or a fan of what no ear could be clipped from.
  uint32_t first = 0;
  while (!alive[first]) ++first;
  for (uint32_t b = next[first]; next[b] != first; b = next[b]) out.push_back({first, b, next[b]});
  return out;
}

}  // namespace thicket::hybrid
