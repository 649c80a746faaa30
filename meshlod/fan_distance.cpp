// The input surface under a fan (see fan_distance.h).
#include "meshlod/fan_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "meshlod/triangle_geometry.h"

namespace thicket::meshlod::detail {

namespace {
Vec3 to_float(const Vec3& p) { return Vec3(float(p[0]), float(p[1]), float(p[2])); }
Vec3 point(const float* p) { return Vec3(p[0], p[1], p[2]); }
}

InputDistance::InputDistance(const std::vector<Vec3>& points, const std::vector<uint32_t>& corners) {
  const size_t nv = points.size(), nf = corners.size() / 3;
  points_ = points;
  faces_.resize(nf);
  for (size_t f = 0; f < nf; ++f) {
    Face& t = faces_[f];
    const Vec3 a = to_float(points[corners[3 * f]]), b = to_float(points[corners[3 * f + 1]]),
               c = to_float(points[corners[3 * f + 2]]);
    const Vec3 centre = (a + b + c) / 3.0;
    for (int k = 0; k < 3; ++k)
      t.a[k] = float(a[k]), t.b[k] = float(b[k]), t.c[k] = float(c[k]), t.centre[k] = float(centre[k]);
    // Rounded up, so that the sphere holds the float triangle.
    t.radius = std::nextafter(float(std::sqrt(std::max({(a - centre).sqrnorm(), (b - centre).sqrnorm(),
                                                        (c - centre).sqrnorm()}))),
                              std::numeric_limits<float>::max());
    if (!(((b - a) % (c - a)).sqrnorm() > 0)) t.radius = -1;  // closest_on_triangle needs an area
  }
  face_begin_.assign(nv + 1, 0);
  for (const uint32_t v : corners) ++face_begin_[v + 1];
  for (size_t v = 0; v < nv; ++v) face_begin_[v + 1] += face_begin_[v];
  faces_of_.resize(corners.size());
  std::vector<uint32_t> fill(face_begin_.begin(), face_begin_.end() - 1);
  for (size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) faces_of_[fill[corners[3 * f + k]]++] = uint32_t(f);
  next_.assign(nv, kEnd);
  tail_.resize(nv);
  for (size_t v = 0; v < nv; ++v) tail_[v] = uint32_t(v);
  stamp_.assign(nf, 0);
}

void InputDistance::merge(uint32_t removed, uint32_t kept) {
  next_[tail_[kept]] = removed;
  tail_[kept] = tail_[removed];
}

void InputDistance::start() {
  ++current_;
  patch_.clear();
  hint_ = 0;
}

void InputDistance::add(uint32_t v) {
  for (uint32_t u = v; u != kEnd; u = next_[u])
    for (uint32_t i = face_begin_[u]; i < face_begin_[u + 1]; ++i) {
      const uint32_t g = faces_of_[i];
      if (stamp_[g] == current_) continue;
      stamp_[g] = current_;
      if (faces_[g].radius >= 0) patch_.push_back(g);
    }
}

double InputDistance::nearest(const Vec3& p, size_t begin, size_t end, double best,
                              double enough) {
  if (begin >= end) return best;
  double reach = std::sqrt(best);
  // The previous query's nearest face first (the samples of a fan lie close together), then
  // the others in order.
  const size_t first = hint_ >= begin && hint_ < end ? hint_ : begin;
  for (size_t j = 0; j < end - begin && best > enough; ++j) {
    const size_t i = j == 0 ? first : (j <= first - begin ? begin + j - 1 : begin + j);
    const Face& t = faces_[patch_[i]];
    const double bound = t.radius + reach;
    if ((p - point(t.centre)).sqrnorm() >= bound * bound) continue;  // farther than best
    double w[3];
    const double d2 = closest_on_triangle(p, point(t.a), point(t.b), point(t.c), w);
    if (d2 < best) best = d2, reach = std::sqrt(d2), hint_ = i;
  }
  return best;
}

}  // namespace thicket::meshlod::detail
