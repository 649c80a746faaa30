// Classifies a mesh soup and simplifies it for a camera at a given distance, using thicket as a
// library (find_package(thicket), target thicket::hybrid).
//   simplify_for_camera MESH DISTANCE
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "hybrid/thicket.h"

int main(int argc, char** argv) {
  using namespace thicket;
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s MESH DISTANCE\n", argv[0]);
    return 2;
  }
  try {
    // Import: load, weld, classify into element and aggregate detail, order the elements.
    hybrid::ObjectDescription description;
    description.name = "asset";
    description.source = hybrid::MeshSource{argv[1]};
    hybrid::PreparedObject object =
        hybrid::prepare_object(description, 0, hybrid::ClassificationSettings{});
    std::printf("element detail: %zu faces\naggregate: %zu elements in %zu groups\n",
                object.mesh.face_count(), object.aggregate.element_count(),
                object.statistics.groups.size());

    // A 640 x 480 camera with 16 samples per pixel, looking at the asset from DISTANCE.
    render::PinholeCamera camera;
    const double distance = std::atof(argv[2]);
    const auto& lo = object.has_aggregate() ? object.statistics.bounds_min : object.mesh_bounds.lo;
    const auto& hi = object.has_aggregate() ? object.statistics.bounds_max : object.mesh_bounds.hi;
    for (int a = 0; a < 3; ++a) camera.look_at[a] = 0.5f * (lo[a] + hi[a]);
    camera.eye = camera.look_at;
    camera.eye[2] += static_cast<float>(distance);

    const hybrid::SimplifiedObject simplified =
        hybrid::simplify_object(object, camera, hybrid::SimplificationSettings{}, 16);
    if (simplified.plan.aggregate) {
      const hybrid::AggregatePlan& a = *simplified.plan.aggregate;
      std::printf("aggregate: b %.3g, lambda %.3g, alpha %.3g, kept %zu of %zu (%s)\n", a.b,
                  a.lambda, a.alpha, a.elements_rendered, a.elements, a.decision.c_str());
    }
    if (simplified.plan.mesh) {
      const hybrid::MeshPlan& m = *simplified.plan.mesh;
      std::printf("mesh: %zu of %zu faces (%s)\n", m.faces_rendered, m.faces, m.decision.c_str());
    }
    size_t triangles = 0;
    for (const auto& part : simplified.parts) triangles += part.indices.size() / 3;
    std::printf("triangles to render: %zu\n", triangles);
    return 0;
  } catch (const hybrid::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
