#include "stochastic/aggregate.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace thicket::stochastic {
namespace {
[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("aggregate: " + what);
}
}  // namespace

void validate(const Aggregate& a) {
  const size_t n = a.element_count();
  if (a.groups.size() != n) fail("group ids for " + std::to_string(a.groups.size()) +
                                 " elements, colours for " + std::to_string(n));
  if (a.vertex_offsets.size() != n + 1 || a.triangle_offsets.size() != n + 1) {
    fail("offset arrays must have element count + 1 entries");
  }
  if (a.positions.size() % 3 || a.indices.size() % 3) fail("array size not a multiple of 3");
  if (a.vertex_offsets.front() != 0 || a.triangle_offsets.front() != 0 ||
      a.vertex_offsets.back() != a.positions.size() / 3 ||
      a.triangle_offsets.back() != a.indices.size() / 3) {
    fail("offsets do not span the vertex and triangle arrays");
  }
  if (!a.scaling.empty() && a.scaling.size() != n) {
    fail("scaling kinds for " + std::to_string(a.scaling.size()) + " elements, colours for " +
         std::to_string(n));
  }
  for (ElementScaling s : a.scaling) {
    if (s != ElementScaling::area && s != ElementScaling::width) fail("unknown scaling kind");
  }
  for (float p : a.positions) {
    if (!std::isfinite(p)) fail("non-finite vertex coordinate");
  }
  for (size_t e = 0; e < n; ++e) {
    if (a.groups[e] >= a.group_count) {
      fail("element " + std::to_string(e) + " has group " + std::to_string(a.groups[e]) +
           " but there are " + std::to_string(a.group_count) + " groups");
    }
    const uint32_t v0 = a.vertex_offsets[e], v1 = a.vertex_offsets[e + 1];
    const uint32_t t0 = a.triangle_offsets[e], t1 = a.triangle_offsets[e + 1];
    if (v1 < v0 || t1 < t0) fail("offsets decrease at element " + std::to_string(e));
    for (size_t i = 3 * size_t{t0}; i < 3 * size_t{t1}; ++i) {
      if (a.indices[i] < v0 || a.indices[i] >= v1) {
        fail("triangle " + std::to_string(i / 3) + " of element " + std::to_string(e) +
             " uses vertex " + std::to_string(a.indices[i]) + " outside the element");
      }
    }
  }
}

Aggregate reorder(const Aggregate& in, const std::vector<uint32_t>& order) {
  const size_t n = in.element_count();
  if (order.size() != n) fail("order has " + std::to_string(order.size()) + " entries for " +
                              std::to_string(n) + " elements");
  std::vector<bool> seen(n, false);
  Aggregate out;
  out.group_count = in.group_count;
  out.positions.reserve(in.positions.size());
  out.indices.reserve(in.indices.size());
  out.vertex_offsets.reserve(n + 1);
  out.triangle_offsets.reserve(n + 1);
  out.colors.reserve(n);
  out.groups.reserve(n);
  if (!in.scaling.empty()) out.scaling.reserve(n);
  for (uint32_t e : order) {
    if (e >= n || seen[e]) fail("order is not a permutation");
    seen[e] = true;
    const uint32_t v0 = in.vertex_offsets[e], v1 = in.vertex_offsets[e + 1];
    const uint32_t base = static_cast<uint32_t>(out.positions.size() / 3);
    out.positions.insert(out.positions.end(), in.positions.begin() + 3 * size_t{v0},
                         in.positions.begin() + 3 * size_t{v1});
    for (size_t i = 3 * size_t{in.triangle_offsets[e]}; i < 3 * size_t{in.triangle_offsets[e + 1]};
         ++i) {
      out.indices.push_back(in.indices[i] - v0 + base);
    }
    out.vertex_offsets.push_back(static_cast<uint32_t>(out.positions.size() / 3));
    out.triangle_offsets.push_back(static_cast<uint32_t>(out.indices.size() / 3));
    out.colors.push_back(in.colors[e]);
    out.groups.push_back(in.groups[e]);
    if (!in.scaling.empty()) out.scaling.push_back(in.scaling[e]);
  }
  return out;
}

AggregateView view_of(const Aggregate& a) {
  AggregateView v;
  v.total_elements = a.element_count();
  v.available = a.element_count();
  v.group_count = a.group_count;
  v.positions = a.positions.data();
  v.indices = a.indices.data();
  v.vertex_offsets = a.vertex_offsets.data();
  v.triangle_offsets = a.triangle_offsets.data();
  v.colors = a.colors.data();
  v.groups = a.groups.data();
  v.scaling = a.scaling.empty() ? nullptr : a.scaling.data();
  return v;
}

}  // namespace thicket::stochastic
