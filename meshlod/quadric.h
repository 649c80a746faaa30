// internal: the error quadric of the collapse engine (collapse_engine.cpp):
//   M. Garland, P. Heckbert, "Surface Simplification Using Quadric Error Metrics", SIGGRAPH 1997,
//   section 4 (the quadric of a plane, sums of quadrics, the optimal position A v = -b).
// Not part of the public API.
#pragma once

#include <cmath>

#include "meshlod/om_mesh.h"

namespace thicket::meshlod::detail {

// A Garland-Heckbert quadric: Q(p) = p^T A p + 2 b.p + c, A symmetric.
struct Quadric {
  double a00 = 0, a01 = 0, a02 = 0, a11 = 0, a12 = 0, a22 = 0, b0 = 0, b1 = 0, b2 = 0, c = 0;

  // w * (squared distance to the plane n.p + d = 0), n of unit length.
  static Quadric plane(const Vec3& n, double d, double w) {
    Quadric q;
    q.a00 = w * n[0] * n[0];
    q.a01 = w * n[0] * n[1];
    q.a02 = w * n[0] * n[2];
    q.a11 = w * n[1] * n[1];
    q.a12 = w * n[1] * n[2];
    q.a22 = w * n[2] * n[2];
    q.b0 = w * d * n[0];
    q.b1 = w * d * n[1];
    q.b2 = w * d * n[2];
    q.c = w * d * d;
    return q;
  }
  Quadric& operator+=(const Quadric& o) {
    a00 += o.a00, a01 += o.a01, a02 += o.a02, a11 += o.a11, a12 += o.a12, a22 += o.a22;
    b0 += o.b0, b1 += o.b1, b2 += o.b2, c += o.c;
    return *this;
  }
  Vec3 a_times(const Vec3& v) const {
    return Vec3(a00 * v[0] + a01 * v[1] + a02 * v[2], a01 * v[0] + a11 * v[1] + a12 * v[2],
                a02 * v[0] + a12 * v[1] + a22 * v[2]);
  }
  double operator()(const Vec3& p) const {
    return (p | a_times(p)) + 2.0 * (b0 * p[0] + b1 * p[1] + b2 * p[2]) + c;
  }
  // The minimiser of Q, solving A x = -b by the adjugate. False when A is close to singular
  // (a flat or cylindrical neighbourhood, where the minimiser is a plane or a line and the solve
  // would pick an arbitrary, possibly far, point on it): det(A) <= kSingular * trace(A)^3.
  // det / trace^3 = l1 l2 l3 / (l1 + l2 + l3)^3 for eigenvalues l1 >= l2 >= l3 >= 0; a smooth
  // surface with normals spread by an angle t over the neighbourhood gives ~t^4, so 1e-12 still
  // solves spreads of ~1e-3 rad and falls back on exactly flat ones (rounding gives ~1e-16).
  bool minimiser(Vec3& x) const {
    constexpr double kSingular = 1e-12;
    const double c00 = a11 * a22 - a12 * a12, c01 = a02 * a12 - a01 * a22,
                 c02 = a01 * a12 - a02 * a11;
    const double det = a00 * c00 + a01 * c01 + a02 * c02;
    const double trace = a00 + a11 + a22;
    if (!(trace > 0) || !(det > kSingular * trace * trace * trace)) return false;
    const double c11 = a00 * a22 - a02 * a02, c12 = a01 * a02 - a00 * a12,
                 c22 = a00 * a11 - a01 * a01;
    x = Vec3(-(c00 * b0 + c01 * b1 + c02 * b2) / det, -(c01 * b0 + c11 * b1 + c12 * b2) / det,
             -(c02 * b0 + c12 * b1 + c22 * b2) / det);
    return std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]);
  }
};

}  // namespace thicket::meshlod::detail
