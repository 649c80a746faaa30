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
  double radius = 0;
  for (int a = 0; a < 3; ++a) radius += std::pow(0.5 * (double(bounds.hi[a]) - bounds.lo[a]), 2);
  radius = std::max(std::sqrt(radius), 1e-6);
  // The narrower of the two fields of view decides; 5 % margin.
  const double half_vertical = 0.5 * double(camera.vertical_fov_degrees) * M_PI / 180.0;
  const double aspect = double(camera.width) / std::max(camera.height, 1);
  const double half_horizontal = std::atan(std::tan(half_vertical) * aspect);
  const double distance =
      1.05 * radius / std::sin(std::min(half_vertical, half_horizontal));
  const double direction[3] = {0.35, 0.3, 1.0};
  const double length = std::sqrt(0.35 * 0.35 + 0.3 * 0.3 + 1.0);
  for (int a = 0; a < 3; ++a) {
    camera.look_at[a] = centre[a];
    camera.eye[a] = static_cast<float>(centre[a] + distance * direction[a] / length);
  }
  camera.up = {0.f, 1.f, 0.f};
  return camera;
}

}  // namespace thicket::hybrid
