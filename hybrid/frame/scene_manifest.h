// The scene manifest of `thicket simplify SCENE -o DIR`: DIR/scene.gltf, the whole simplified
// frame in one glTF file that Blender, three.js or f3d open as it is. Every simplified copy is
// one mesh (an object, or a copy that instances at one level share), every object and instance
// one node placing it, the scene's camera a glTF camera; each mesh's extras hold its plan.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>

#include "hybrid/frame/planner.h"
#include "hybrid/frame/simplify_object.h"
#include "hybrid/io/gltf_export.h"
#include "render/camera.h"

namespace thicket::hybrid {

// The plan in a mesh's or node's extras, as {"thicket": {...}}: the decision, and for the mesh
// part faces (kept, of, decimated), for the aggregate lambda, alpha and elements (kept, of).
nlohmann::json plan_extras(const ObjectPlan& plan);

class SceneManifest {
 public:
  explicit SceneManifest(const render::PinholeCamera& camera) { writer_.set_camera(camera); }

  // A simplified copy, once: returns its mesh (SIZE_MAX when it holds nothing glTF can: curves
  // only, or nothing kept).
  size_t add_copy(const std::string& name, const SimplifiedObject& copy,
                  const std::array<float, 3>& color) {
    std::vector<const SimplifiedPart*> parts;
    for (const SimplifiedPart& p : copy.parts) parts.push_back(&p);
    return writer_.add_mesh(name, parts, color, plan_extras(copy.plan));
  }
  // A node placing copy `mesh` (world = transform * p; identity for an object in world space).
  // The plan is the copy's, in its mesh's extras: a node is a name and a transform, so that a
  // thousand instances cost little beside the one copy they share.
  void add_node(const std::string& name, size_t mesh, const std::array<float, 12>& transform) {
    writer_.add_node(name, mesh, transform);
  }
  // Writes the file; returns the curve segments it could not hold (they are in the .hair files).
  size_t write(const std::string& path) const {
    writer_.write(path);
    return writer_.curve_segments();
  }

 private:
  GltfWriter writer_;
};

}  // namespace thicket::hybrid
