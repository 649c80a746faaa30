// internal: how far the faces a collapse makes lie from the input surface, for the collapse
// engine's distance hold (DecimationSettings::distance_hold, collapse_engine.cpp). Not part of
// the public API.
//
// The quadric cost of a collapse measures its kept vertex against the planes of the input faces
// merged into it, not its new faces against the input surface: a fan can cut across a curved
// region with every corner on the surface and its interior far from it. This measures that
// directly, at a few points of the new fan, against the input faces around the input vertices
// merged into the fan's corners (each current vertex keeps the list of input vertices collapsed
// into it).
#pragma once

#include <cstdint>
#include <vector>

#include "meshlod/om_mesh.h"

namespace thicket::meshlod::detail {

class InputDistance {
 public:
  // `points`: the input's vertices (the engine's centred coordinates); `corners`: its faces.
  InputDistance(const std::vector<Vec3>& points, const std::vector<uint32_t>& corners);

  // Vertex `removed` was collapsed into `kept`: kept now stands for both lists of input vertices.
  void merge(uint32_t removed, uint32_t kept);

  // The patch the next queries search: start() empties it, add() appends the input faces
  // (non-zero area, each once) around the input vertices merged into current vertex v.
  void start();
  void add(uint32_t v);
  size_t patch_size() const { return patch_.size(); }

  // Calls f(p) with the position of every input vertex merged into current vertex v.
  template <class F>
  void for_each_merged(uint32_t v, F&& f) const {
    for (uint32_t u = v; u != kEnd; u = next_[u]) f(points_[u]);
  }

  // The squared distance from p to the nearest of the patch's faces [begin, end), if below
  // `best` (else `best`); the search stops as soon as it is at or below `enough`.
  double nearest(const Vec3& p, size_t begin, size_t end, double best, double enough);

 private:
  // In float, 52 bytes a face: the queries are bound by memory (the input's faces, visited in
  // the order the merge lists give), and the distances they compare are far above float
  // rounding of the centred coordinates.
  struct Face {
    float a[3], b[3], c[3], centre[3];
    float radius;  // of a sphere about centre holding the triangle; < 0: zero area, skipped
  };
  static constexpr uint32_t kEnd = 0xffffffffu;
  std::vector<Face> faces_;
  std::vector<Vec3> points_;
  std::vector<uint32_t> face_begin_, faces_of_;  // each input vertex's faces
  std::vector<uint32_t> next_, tail_;            // merge lists: next_[u] after u, tail_[v] the last
  std::vector<uint32_t> stamp_;
  uint32_t current_ = 0;
  std::vector<uint32_t> patch_;
  size_t hint_ = 0;  // the face nearest the previous query, tried first
};

}  // namespace thicket::meshlod::detail
