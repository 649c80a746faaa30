// Triangle geometry for the collapse engine (see triangle_geometry.h).
#include "meshlod/triangle_geometry.h"

#include "meshlod/collapse_engine.h"

namespace thicket::meshlod::detail {

double closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                           double w[3]) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab | ap, d2 = ac | ap;
  auto set = [&](double w0, double w1, double w2) {
    w[0] = w0, w[1] = w1, w[2] = w2;
    return (p - (w0 * a + w1 * b + w2 * c)).sqrnorm();
  };
  if (d1 <= 0 && d2 <= 0) return set(1, 0, 0);
  const Vec3 bp = p - b;
  const double d3 = ab | bp, d4 = ac | bp;
  if (d3 >= 0 && d4 <= d3) return set(0, 1, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double t = d1 / (d1 - d3);
    return set(1 - t, t, 0);
  }
  const Vec3 cp = p - c;
  const double d5 = ab | cp, d6 = ac | cp;
  if (d6 >= 0 && d5 <= d6) return set(0, 0, 1);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double t = d2 / (d2 - d6);
    return set(1 - t, 0, t);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return set(0, 1 - t, t);
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, t = vc * denom;
  return set(1 - v - t, v, t);
}

// Separating-axis test: true if the triangles a and b (3 points each) overlap, touching included.
// Axes: both normals, the nine edge-edge cross products and, for (nearly) coplanar pairs, the six
// in-plane edge normals; an axis of zero length separates nothing and is skipped.
bool triangles_overlap(const Vec3* a, const Vec3* b) {
  const Vec3 ea[3] = {a[1] - a[0], a[2] - a[1], a[0] - a[2]};
  const Vec3 eb[3] = {b[1] - b[0], b[2] - b[1], b[0] - b[2]};
  const Vec3 na = ea[0] % ea[1], nb = eb[0] % eb[1];
  auto separates = [&](const Vec3& axis) {
    if (axis.sqrnorm() == 0) return false;
    double amin = axis | a[0], amax = amin, bmin = axis | b[0], bmax = bmin;
    for (int k = 1; k < 3; ++k) {
      const double pa = axis | a[k], pb = axis | b[k];
      amin = std::min(amin, pa), amax = std::max(amax, pa);
      bmin = std::min(bmin, pb), bmax = std::max(bmax, pb);
    }
    return amax < bmin || bmax < amin;
  };
  if (separates(na) || separates(nb)) return false;
  for (const Vec3& u : ea)
    for (const Vec3& v : eb)
      if (separates(u % v)) return false;
  for (const Vec3& u : ea)
    if (separates(na % u)) return false;
  for (const Vec3& v : eb)
    if (separates(nb % v)) return false;
  return true;
}

bool triangles_overlap(const double* a, const double* b) {
  const Vec3 pa[3] = {Vec3(a[0], a[1], a[2]), Vec3(a[3], a[4], a[5]), Vec3(a[6], a[7], a[8])};
  const Vec3 pb[3] = {Vec3(b[0], b[1], b[2]), Vec3(b[3], b[4], b[5]), Vec3(b[6], b[7], b[8])};
  return triangles_overlap(pa, pb);
}

}  // namespace thicket::meshlod::detail
