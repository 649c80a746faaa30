#include "hybrid/frame/framing_camera.h"

#include <algorithm>
#include <cmath>

namespace thicket::hybrid {

namespace {

Box object_bounds(const PreparedObject& o) {
  Box box = Box::empty();
  if (o.has_mesh()) box.extend(o.mesh_bounds);
  if (o.has_aggregate()) box.extend(o.aggregate_bounds());
  return box;
}

}  // namespace

Box rendered_bounds(const std::vector<PreparedObject>& objects, const SceneDescription& scene) {
  std::vector<bool> prototype(objects.size(), false);
  for (const InstanceDescription& i : scene.instances) {
    if (i.object < prototype.size()) prototype[i.object] = true;
  }
  Box box = Box::empty();
  for (size_t k = 0; k < objects.size(); ++k) {
    if (!prototype[k]) box.extend(object_bounds(objects[k]));
  }
  for (const InstanceDescription& i : scene.instances) {
    if (i.object < objects.size()) box.extend(object_bounds(objects[i.object]).transformed(i.transform));
  }
  return box;
}

render::PinholeCamera framing_camera(const Box& bounds, render::PinholeCamera camera) {
  if (!(bounds.lo[0] <= bounds.hi[0])) return camera;  // nothing to frame
  const std::array<float, 3> centre = bounds.centre();
  // A three-quarter view from the front, a little above and to the right.
  double w[3] = {0.35, 0.3, 1.0};  // from the centre towards the eye
  const double length = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  for (double& x : w) x /= length;
  // The camera's right and up axes (up: world y, made orthogonal to w).
  double right[3] = {w[2], 0.0, -w[0]};  // (0, 1, 0) x w
  const double rl = std::sqrt(right[0] * right[0] + right[2] * right[2]);
  for (double& x : right) x /= rl;
  const double up[3] = {w[1] * right[2] - w[2] * right[1], w[2] * right[0] - w[0] * right[2],
                        w[0] * right[1] - w[1] * right[0]};
  // The nearest distance at which every corner of the box projects inside the image, with 5 %
  // to spare: a corner at lateral offset x (y) and at `along` towards the eye needs the eye at
  // along + |x| / tan(horizontal half-angle) (and the same vertically).
  const double tan_v = 0.95 * std::tan(0.5 * double(camera.vertical_fov_degrees) * M_PI / 180.0);
  const double tan_h = tan_v * double(camera.width) / std::max(camera.height, 1);
  double distance = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const double c[3] = {double(corner & 1 ? bounds.hi[0] : bounds.lo[0]) - centre[0],
                         double(corner & 2 ? bounds.hi[1] : bounds.lo[1]) - centre[1],
                         double(corner & 4 ? bounds.hi[2] : bounds.lo[2]) - centre[2]};
    const double x = c[0] * right[0] + c[1] * right[1] + c[2] * right[2];
    const double y = c[0] * up[0] + c[1] * up[1] + c[2] * up[2];
    const double along = c[0] * w[0] + c[1] * w[1] + c[2] * w[2];
    distance = std::max(distance, along + std::max(std::abs(x) / tan_h, std::abs(y) / tan_v));
  }
  distance = std::max(distance, 1e-6);
  for (int a = 0; a < 3; ++a) {
    camera.look_at[a] = centre[a];
    camera.eye[a] = static_cast<float>(centre[a] + distance * w[a]);
  }
  camera.up = {0.f, 1.f, 0.f};
  return camera;
}

}  // namespace thicket::hybrid
