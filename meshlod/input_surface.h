// internal: the input surface the collapse engine interpolates vertex attributes on, and which
// current face owns (lies over) each input face. Not part of the public API; used by
// collapse_engine.cpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "meshlod/attribute_transfer.h"
#include "meshlod/om_mesh.h"

namespace thicket::meshlod::detail {

// The attributes a vertex placed at x by collapsing v0 into v1 gets: v1's or v0's own when x is
// that vertex's position (bit-exact, like the positions), otherwise the input's, interpolated
// with barycentric weights at the point nearest to x of the input faces owned by the faces of the
// two rings around v0 and v1 (ownership is approximate at the edge of a fan: the second ring
// catches input faces a neighbour took). From the input surface, not the current one, so that
// errors do not accumulate over the collapses a vertex takes part in: measured on the seamed
// sphere of tests/meshlod/attributes_test.cpp, the worst texture coordinate error fell from
// 1.9x / 0.66x the Hausdorff error (interpolating on the current faces around the edge) to
// 0.18x / 0.04x at 50 % / 10 % of the faces, and the values equal the input's at the nearest
// input point to rounding. A seam is a boundary, so faces beyond it are not in these rings and own
// no input face of this side (input faces only move between faces of one fan): the interpolation
// never mixes two charts. Normals are renormalised; a zero result (opposite normals) takes that
// input face's own normal.
//
// Each input face is owned by the current face it lies under (at first itself), and moves to a
// neighbour when that face changes or goes. The engine's mesh, corners and current attributes are
// read through references: an InputSurface lives inside the engine, beside them.
class InputSurface {
 public:
  InputSurface(const OmMesh& om, const std::vector<uint32_t>& corners,
               const std::vector<float>& attributes)
      : om_(om), corners_(corners), attributes_(attributes) {}
  InputSurface(const InputSurface&) = delete;
  InputSurface& operator=(const InputSurface&) = delete;

  // Keeps the surface as it is now, before any collapse, with `layout`'s attributes. Without
  // attributes (stride 0) there is nothing to keep, and the calls below must not be made.
  void capture(const AttributeLayout& layout);

  // The attributes (layout.stride floats) of the vertex that collapsing v0 into v1 places at x.
  void attributes_at(VH v0, VH v1, const Vec3& x, float* out);

  // Before collapsing v0 into v1 (deleting fl and fr): takes the input faces the changing fan
  // owns, for reassign().
  void release_fan(VH v0, VH v1, FH fl, FH fr);

  // After the collapse into v1: gives the input faces taken by release_fan() to the faces now
  // around v1.
  void reassign(VH v1);

  // The mesh changed: the last attributes_at() no longer holds.
  void invalidate() { cached_.valid = false; }

 private:
  size_t stride() const { return size_t(layout_.stride); }
  Vec3 point(uint32_t v) const { return om_.point(VH(int(v))); }
  template <class F>
  void for_each_fan_face(VH v0, VH v1, F&& f) const;
  void interpolate_attributes(VH v0, VH v1, const Vec3& x, float* out);

  const OmMesh& om_;
  const std::vector<uint32_t>& corners_;
  const std::vector<float>& attributes_;  // the current ones, layout_.stride per vertex
  AttributeLayout layout_;
  std::vector<uint32_t> face_visit_;  // per current face: visit_stamp_ when visited by a search
  uint32_t visit_stamp_ = 0;
  // The input surface: points (centred), corners, attributes, and the input faces each current
  // face owns, as linked lists.
  std::vector<Vec3> input_points_, input_centroid_;
  std::vector<uint32_t> input_corners_;
  std::vector<float> input_attributes_;
  std::vector<double> input_radius_;  // of each input face's bounding sphere at its centroid
  std::vector<uint8_t> input_usable_;
  struct {
    bool valid = false;
    VH v0, v1;
    Vec3 x;
    float values[kMaxStride];
  } cached_;
  std::vector<uint32_t> owned_head_, owned_next_;  // per current face; per input face
  std::vector<Vec3> owned_centre_;  // per current face: a sphere around its input faces
  std::vector<double> owned_radius_;
  struct FanBound {
    uint32_t face;
    Vec3 p[3], centroid;
    double radius;
  };
  struct Gathered {
    uint32_t face, owner;  // an input face and the current face that owned it (or kNone)
  };
  std::vector<Gathered> gathered_;
  std::vector<FanBound> fan_faces_;
};

}  // namespace thicket::meshlod::detail
