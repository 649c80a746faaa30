// internal: a bounding-box hierarchy over the collapse engine's current faces, for the
// intersection test of DecimationSettings::prevent_local_intersections: which faces lie where a
// collapse's new faces go, wherever they are on the surface (another part of a knot, another
// component, the other wall of a thin part), not only those a few rings around the collapse.
// Not part of the public API.
//
// Kept up to date cheaply rather than exactly: a face whose box changes gets its new box, and its
// leaf's box and those above it grow to contain it (update()), so every node's box still contains
// its faces and a query misses nothing; a deleted face's box becomes empty (remove()). Nodes'
// boxes never shrink: the engine rebuilds the hierarchy when most of the faces it was built over
// are gone, which keeps them within a small factor of their faces'.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "meshlod/om_mesh.h"

namespace thicket::meshlod::detail {

struct Box {
  Vec3 lo, hi;
  void include(const Box& o) { lo.minimize(o.lo), hi.maximize(o.hi); }
  bool contains(const Box& o) const {
    return lo[0] <= o.lo[0] && lo[1] <= o.lo[1] && lo[2] <= o.lo[2] && o.hi[0] <= hi[0] &&
           o.hi[1] <= hi[1] && o.hi[2] <= hi[2];
  }
};

class FaceTree {
 public:
  // Builds the hierarchy over `faces` (ids below boxes.size()), boxes[f] being face f's box:
  // the faces in the Morton order of their boxes' centres, halved recursively, up to kLeafSize
  // faces a leaf.
  void build(const std::vector<uint32_t>& faces, const std::vector<Box>& boxes);
  bool empty() const { return nodes_.empty(); }
  size_t built_over() const { return built_over_; }

  // Face f (one it was built over) now has box b: its own box becomes b, and the boxes above it
  // grow to contain b.
  void update(uint32_t f, const Box& b) {
    const FBox fb = FBox::around(b);
    boxes_[slot_of_[f]] = fb;
    for (uint32_t n = leaf_of_[f]; n != kNoNode && !nodes_[n].box.contains(fb); n = nodes_[n].parent)
      nodes_[n].box.include(fb);
  }
  // Face f is gone: no query finds it again.
  void remove(uint32_t f) { boxes_[slot_of_[f]] = FBox::none(); }

  // Calls visit(face) for every face (of those built over, not removed) whose box overlaps one
  // of boxes[0 .. count) (count >= 1), until visit returns true; returns whether it did. (One
  // walk down the tree with their union, then each face's box against each of them: a fan's
  // union box holds many faces that meet none of its faces' boxes, and the test here, on the
  // tree's own copy of the face's box, spares the caller reading their corners.)
  template <class Visit>
  bool any_overlapping(const Box* boxes, size_t count, Visit&& visit) const {
    if (nodes_.empty() || count == 0) return false;
    query_.resize(count);
    Box all = boxes[0];
    for (size_t k = 0; k < count; ++k) query_[k] = FBox::around(boxes[k]), all.include(boxes[k]);
    const FBox q = FBox::around(all);
    stack_.clear();
    if (nodes_[0].box.overlaps(q)) stack_.push_back(0);
    while (!stack_.empty()) {
      const Node& n = nodes_[stack_.back()];
      stack_.pop_back();
      if (n.count > 0) {
        for (uint32_t i = n.first; i < n.first + n.count; ++i) {
          if (!boxes_[i].overlaps(q)) continue;
          bool near = false;
          for (size_t k = 0; k < count && !near; ++k) near = boxes_[i].overlaps(query_[k]);
          if (near && visit(faces_[i])) return true;
        }
        continue;
      }
      for (const uint32_t child : {n.first, n.first + 1})
        if (nodes_[child].box.overlaps(q)) stack_.push_back(child);
    }
    return false;
  }

 private:
  static constexpr uint32_t kNoNode = 0xffffffffu;
  static constexpr uint32_t kLeafSize = 16;
  // A box in floats, rounded outwards (half the memory of doubles, which the queries stream
  // through).
  struct FBox {
    float lo[3], hi[3];
    static FBox around(const Box& b);
    static FBox none();
    bool overlaps(const FBox& o) const {
      return !(hi[0] < o.lo[0] || o.hi[0] < lo[0] || hi[1] < o.lo[1] || o.hi[1] < lo[1] ||
               hi[2] < o.lo[2] || o.hi[2] < lo[2]);
    }
    bool contains(const FBox& o) const {
      return lo[0] <= o.lo[0] && lo[1] <= o.lo[1] && lo[2] <= o.lo[2] && o.hi[0] <= hi[0] &&
             o.hi[1] <= hi[1] && o.hi[2] <= hi[2];
    }
    void include(const FBox& o) {
      for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], o.lo[c]), hi[c] = std::max(hi[c], o.hi[c]);
    }
  };
  struct Node {
    FBox box;
    uint32_t parent = kNoNode;
    uint32_t first = 0;  // a leaf's first slot, or an inner node's left child (right: +1)
    uint32_t count = 0;  // faces of a leaf; 0 for an inner node
  };
  std::vector<Node> nodes_;
  std::vector<uint32_t> faces_;  // per slot (leaf by leaf): the face
  std::vector<FBox> boxes_;      // per slot: the face's box
  std::vector<uint32_t> leaf_of_, slot_of_;  // per face id (built over)
  size_t built_over_ = 0;
  mutable std::vector<uint32_t> stack_;
  mutable std::vector<FBox> query_;
};

}  // namespace thicket::meshlod::detail
