#include "meshlod/face_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace thicket::meshlod::detail {

FaceTree::FBox FaceTree::FBox::around(const Box& b) {
  // Rounded outwards: one float step (2^-23 of the value, at least) past a rounding the wrong
  // way, without a call to nextafter.
  FBox f;
  for (int c = 0; c < 3; ++c) {
    f.lo[c] = static_cast<float>(b.lo[c]);
    if (double(f.lo[c]) > b.lo[c]) f.lo[c] -= std::max(std::fabs(f.lo[c]) * 1.2e-7f, 1e-30f);
    f.hi[c] = static_cast<float>(b.hi[c]);
    if (double(f.hi[c]) < b.hi[c]) f.hi[c] += std::max(std::fabs(f.hi[c]) * 1.2e-7f, 1e-30f);
  }
  return f;
}

FaceTree::FBox FaceTree::FBox::none() {
  FBox f;
  for (int c = 0; c < 3; ++c) f.lo[c] = HUGE_VALF, f.hi[c] = -HUGE_VALF;
  return f;
}

namespace {

// 10 bits of each coordinate, interleaved (a Morton code): sorted by it, faces near each other
// in space are mostly near each other in the order.
uint32_t spread(uint32_t x) {
  x &= 0x3ff;
  x = (x | (x << 16)) & 0x030000ff;
  x = (x | (x << 8)) & 0x0300f00f;
  x = (x | (x << 4)) & 0x030c30c3;
  x = (x | (x << 2)) & 0x09249249;
  return x;
}

}  // namespace

void FaceTree::build(const std::vector<uint32_t>& faces, const std::vector<Box>& boxes) {
  built_over_ = faces.size();
  leaf_of_.assign(boxes.size(), kNoNode);
  slot_of_.assign(boxes.size(), kNoNode);
  nodes_.clear();
  faces_.clear();
  boxes_.clear();
  if (faces.empty()) return;
  // The faces in the order of their boxes' centres along a Morton curve (ties by face id:
  // deterministic), then halved recursively: a balanced tree whose leaves are runs of the order.
  // (Median splits along the longest axis, nth_element at every level, took about 4 % of a
  // decimation to 10 % of bunny00.off's faces, perf; this, under 1 %.)
  Vec3 lo = boxes[faces[0]].lo + boxes[faces[0]].hi, hi = lo;
  for (const uint32_t f : faces) {
    const Vec3 c = boxes[f].lo + boxes[f].hi;
    lo.minimize(c), hi.maximize(c);
  }
  Vec3 scale;
  for (int c = 0; c < 3; ++c) scale[c] = hi[c] > lo[c] ? 1023.0 / (hi[c] - lo[c]) : 0.0;
  std::vector<uint64_t> order(faces.size());
  for (size_t i = 0; i < faces.size(); ++i) {
    const Vec3 c = boxes[faces[i]].lo + boxes[faces[i]].hi;
    uint32_t code = 0;
    for (int k = 0; k < 3; ++k) code |= spread(uint32_t((c[k] - lo[k]) * scale[k])) << k;
    order[i] = (uint64_t(code) << 32) | faces[i];
  }
  std::sort(order.begin(), order.end());
  faces_.resize(faces.size());
  boxes_.resize(faces.size());
  for (uint32_t i = 0; i < faces_.size(); ++i) {
    faces_[i] = uint32_t(order[i]);
    boxes_[i] = FBox::around(boxes[faces_[i]]);
    slot_of_[faces_[i]] = i;
  }
  nodes_.reserve(2 * (faces_.size() / (kLeafSize / 2) + 1));
  nodes_.emplace_back();
  struct Range {
    uint32_t node, begin, end;
  };
  std::vector<Range> pending{{0, 0, uint32_t(faces_.size())}};
  while (!pending.empty()) {
    const Range r = pending.back();
    pending.pop_back();
    if (r.end - r.begin <= kLeafSize) {
      Node& leaf = nodes_[r.node];
      leaf.first = r.begin;
      leaf.count = r.end - r.begin;
      leaf.box = boxes_[r.begin];
      for (uint32_t i = r.begin; i < r.end; ++i) {
        leaf.box.include(boxes_[i]);
        leaf_of_[faces_[i]] = r.node;
      }
      continue;
    }
    const uint32_t mid = r.begin + (r.end - r.begin) / 2;
    const uint32_t left = uint32_t(nodes_.size());
    nodes_.emplace_back();
    nodes_.emplace_back();
    nodes_[left].parent = nodes_[left + 1].parent = r.node;
    nodes_[r.node].first = left;
    nodes_[r.node].count = 0;
    pending.push_back({left + 1, mid, r.end});
    pending.push_back({left, r.begin, mid});
  }
  // Children come after their parents: their boxes are complete when the parent is reached.
  for (size_t n = nodes_.size(); n-- > 0;)
    if (nodes_[n].count == 0) {
      nodes_[n].box = nodes_[nodes_[n].first].box;
      nodes_[n].box.include(nodes_[nodes_[n].first + 1].box);
    }
}

}  // namespace thicket::meshlod::detail
