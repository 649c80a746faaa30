// Attributes from the input surface for the collapse engine (see input_surface.h).
#include "meshlod/input_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "meshlod/collapse_engine.h"
#include "meshlod/triangle_geometry.h"

namespace thicket::meshlod::detail {

void InputSurface::capture(const AttributeLayout& layout) {
  layout_ = layout;
  const size_t nv = om_.n_vertices(), nf = om_.n_faces();
  face_visit_.assign(nf, 0);
  input_attributes_ = attributes_;
  input_corners_ = corners_;
  input_points_.resize(nv);
  for (size_t v = 0; v < nv; ++v) input_points_[v] = om_.point(VH(int(v)));
  input_centroid_.resize(nf);
  input_radius_.resize(nf);
  input_usable_.resize(nf);
  owned_head_.resize(nf);
  owned_next_.assign(nf, kNone);
  owned_centre_.resize(nf);
  owned_radius_.resize(nf);
  for (size_t f = 0; f < nf; ++f) {
    const uint32_t* t = &input_corners_[3 * f];
    const Vec3 &a = input_points_[t[0]], &b = input_points_[t[1]], &c = input_points_[t[2]];
    input_centroid_[f] = (a + b + c) / 3.0;
    input_radius_[f] =
        std::sqrt(std::max({(a - input_centroid_[f]).sqrnorm(), (b - input_centroid_[f]).sqrnorm(),
                            (c - input_centroid_[f]).sqrnorm()}));
    input_usable_[f] = ((b - a) % (c - a)).sqrnorm() > 0;  // barycentric weights exist
    owned_head_[f] = uint32_t(f);
    owned_centre_[f] = input_centroid_[f];
    owned_radius_[f] = input_radius_[f];
  }
}

void InputSurface::attributes_at(VH v0, VH v1, const Vec3& x, float* out) {
  // legal() asks first (for the texture-space test), then collapse() for the same collapse.
  if (cached_.valid && cached_.v0 == v0 && cached_.v1 == v1 && cached_.x == x) {
    std::copy(cached_.values, cached_.values + stride(), out);
    return;
  }
  interpolate_attributes(v0, v1, x, out);
  cached_.valid = true;
  cached_.v0 = v0, cached_.v1 = v1, cached_.x = x;
  std::copy(out, out + stride(), cached_.values);
}

// The faces around v0 and v1 before collapsing v0 into v1 (v1's, then v0's others), each once.
template <class F>
void InputSurface::for_each_fan_face(VH v0, VH v1, F&& f) const {
  for (const FH fh : om_.vf_range(v1)) f(fh);
  for (const FH fh : om_.vf_range(v0)) {
    const uint32_t* t = &corners_[3 * size_t(fh.idx())];
    if (t[0] != uint32_t(v1.idx()) && t[1] != uint32_t(v1.idx()) && t[2] != uint32_t(v1.idx()))
      f(fh);
  }
}

void InputSurface::release_fan(VH v0, VH v1, FH fl, FH fr) {
  gathered_.clear();
  for_each_fan_face(v0, v1, [&](FH fh) {
    uint32_t& head = owned_head_[size_t(fh.idx())];
    // The previous owner, unless the collapse deletes it.
    const uint32_t owner = fh == fl || fh == fr ? kNone : uint32_t(fh.idx());
    for (uint32_t f = head; f != kNone; f = owned_next_[f]) gathered_.push_back({f, owner});
    head = kNone;
  });
}

void InputSurface::interpolate_attributes(VH v0, VH v1, const Vec3& x, float* out) {
  const size_t a = stride();
  const uint32_t i0 = uint32_t(v0.idx()), i1 = uint32_t(v1.idx());
  if (x == om_.point(v1) || x == om_.point(v0)) {
    const float* src = &attributes_[a * (x == om_.point(v1) ? i1 : i0)];
    std::copy(src, src + a, out);
    return;
  }
  double best = std::numeric_limits<double>::infinity(), w[3] = {0, 0, 0}, wi[3];
  uint32_t nearest = kNone;
  ++visit_stamp_;
  auto search = [&](FH fh) {
    const size_t g = size_t(fh.idx());
    if (face_visit_[g] == visit_stamp_) return;
    face_visit_[g] = visit_stamp_;
    if (owned_head_[g] == kNone) return;
    // All the input faces this face owns lie in one sphere: skip them together when it is
    // farther than the best so far.
    const double outside = (x - owned_centre_[g]).norm() - owned_radius_[g];
    if (outside > 0 && outside * outside >= best) return;
    for (uint32_t f = owned_head_[size_t(fh.idx())]; f != kNone; f = owned_next_[f]) {
      if (!input_usable_[f]) continue;
      // The face's bounding sphere is farther than the best so far: so is the face.
      const double beyond = (x - input_centroid_[f]).norm() - input_radius_[f];
      if (beyond > 0 && beyond * beyond >= best) continue;
      const uint32_t* t = &input_corners_[3 * size_t(f)];
      const double d =
          closest_on_triangle(x, input_points_[t[0]], input_points_[t[1]], input_points_[t[2]], wi);
      if (d < best) {
        best = d;
        std::copy(wi, wi + 3, w);
        nearest = f;
      }
    }
  };
  for (const VH v : {v1, v0}) {
    for (const FH fh : om_.vf_range(v)) search(fh);
    for (const VH u : om_.vv_range(v))
      for (const FH fh : om_.vf_range(u)) search(fh);
  }
  const float* from[3];
  Vec3 face_normal(0.0);
  if (nearest != kNone) {
    const uint32_t* t = &input_corners_[3 * size_t(nearest)];
    for (int c = 0; c < 3; ++c) from[c] = &input_attributes_[a * t[c]];
    const Vec3 &q0 = input_points_[t[0]], &q1 = input_points_[t[1]], &q2 = input_points_[t[2]];
    face_normal = (q1 - q0) % (q2 - q0);
  } else {
    // Only zero-area input faces there: x's projection onto the edge, linearly.
    const Vec3 p0 = om_.point(v0), p1 = om_.point(v1), e = p0 - p1;
    const double t = e.sqrnorm() > 0 ? std::clamp(((x - p1) | e) / e.sqrnorm(), 0.0, 1.0) : 0.0;
    w[0] = 1 - t, w[1] = t, w[2] = 0;
    from[0] = &attributes_[a * i1], from[1] = from[2] = &attributes_[a * i0];
  }
  for (size_t k = 0; k < a; ++k) {
    double value = 0;
    for (int c = 0; c < 3; ++c) value += w[c] * from[c][k];
    out[k] = static_cast<float>(value);
  }
  if (layout_.normal >= 0) {
    float* n = out + layout_.normal;
    double length = std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
    Vec3 unit(n[0], n[1], n[2]);
    if (length > 0) {
      unit /= length;
    } else if (face_normal.sqrnorm() > 0) {
      unit = face_normal.normalized();
    }
    for (int c = 0; c < 3; ++c) n[c] = static_cast<float>(unit[c]);
  }
}

// After a collapse into v1: the input faces owned by the old fan (gathered_) go to the face
// around v1 nearest to their centroid (the previous owner first: it usually stays nearest, and
// then the bounding spheres rule out the other faces without a distance computation).
void InputSurface::reassign(VH v1) {
  fan_faces_.clear();
  for (const FH fh : om_.vf_range(v1)) {
    const uint32_t* t = &corners_[3 * size_t(fh.idx())];
    FanBound b;
    b.face = uint32_t(fh.idx());
    for (int k = 0; k < 3; ++k) b.p[k] = point(t[k]);
    b.centroid = (b.p[0] + b.p[1] + b.p[2]) / 3.0;
    b.radius = std::sqrt(std::max({(b.p[0] - b.centroid).sqrnorm(), (b.p[1] - b.centroid).sqrnorm(),
                                   (b.p[2] - b.centroid).sqrnorm()}));
    fan_faces_.push_back(b);
  }
  for (const auto [f, previous] : gathered_) {
    double best = std::numeric_limits<double>::infinity(), w[3];
    uint32_t owner = fan_faces_[0].face;
    const Vec3& c = input_centroid_[f];
    const FanBound* first = nullptr;
    for (const FanBound& g : fan_faces_)
      if (g.face == previous) first = &g;
    if (first) {
      best = closest_on_triangle(c, first->p[0], first->p[1], first->p[2], w);
      owner = first->face;
    }
    for (const FanBound& g : fan_faces_) {
      if (&g == first) continue;
      // Outside the sphere by more than the best distance: cannot be nearer.
      const double reach = g.radius + std::sqrt(best);
      if ((c - g.centroid).sqrnorm() > reach * reach) continue;
      const double d = closest_on_triangle(c, g.p[0], g.p[1], g.p[2], w);
      if (d < best) best = d, owner = g.face;
    }
    owned_next_[f] = owned_head_[owner];
    owned_head_[owner] = f;
  }
  // The bounding sphere of each fan face's input faces: centred at their centroids' mean.
  for (const FanBound& g : fan_faces_) {
    Vec3 centre(0.0);
    size_t count = 0;
    for (uint32_t f = owned_head_[g.face]; f != kNone; f = owned_next_[f])
      centre += input_centroid_[f], ++count;
    if (count == 0) continue;
    centre /= double(count);
    double radius = 0;
    for (uint32_t f = owned_head_[g.face]; f != kNone; f = owned_next_[f])
      radius = std::max(radius, (input_centroid_[f] - centre).norm() + input_radius_[f]);
    owned_centre_[g.face] = centre;
    owned_radius_[g.face] = radius;
  }
}

}  // namespace thicket::meshlod::detail
