// `thicket simplify SCENE.json -o DIR`: the scene path of simplify_command.cpp (see
// simplify_scene.h).
#include "hybrid/cli/simplify_scene.h"

#include <array>
#include <cmath>
#include <iostream>

#include "hybrid/frame/frame_plan.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/frame/scene.h"
#include "hybrid/frame/scene_manifest.h"
#include "hybrid/frame/simplify_object.h"
#include "hybrid/input_error.h"
#include "hybrid/io/output_names.h"
#include "render/instance.h"

namespace thicket::hybrid::cli {
namespace {

// An export holds the objects' geometry; the occluder set is for a renderer's shadow and sky
// rays (stochastic/occluders.h) and is not written, so it is not made either.
SimplificationSettings without_occluders(SimplificationSettings settings) {
  settings.occluders = false;
  return settings;
}


// Moves a part of an instance's copy to where the instance stands: another renderer gets each
// instance in world space, its curves' radii scaled by the transform's mean scale (as the
// planner sizes them).
void place_in_world(const render::Transform3x4& m, SimplifiedPart& p) {
  for (size_t v = 0; v + 2 < p.positions.size(); v += 3) {
    const std::array<float, 3> x = render::transform_point(m, &p.positions[v]);
    std::copy(x.begin(), x.end(), &p.positions[v]);
  }
  const auto radius_scale = static_cast<float>(std::cbrt(std::abs(transform_determinant(m))));
  for (size_t k = 0; k + 3 < p.curve_points.size(); k += 4) {
    const std::array<float, 3> x = render::transform_point(m, &p.curve_points[k]);
    std::copy(x.begin(), x.end(), &p.curve_points[k]);
    p.curve_points[k + 3] *= radius_scale;
  }
}

constexpr std::array<float, 12> kIdentity3x4{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};

}  // namespace

// A scene: every object simplified for the scene's camera, one PLY per object in a folder.
int simplify_scene(const SimplifyOptions& o, const std::string& cache) {
  if (o.faces >= 0 || o.lambda > 0 || o.error > 0 || o.transition >= 0) {
    throw InputError(o.input +
                     ": --faces, --error, --lambda and --transition apply to a mesh; a scene's "
                     "camera and its simplification.transition decide (a scene is written as "
                     "render draws it)");
  }
  make_output_folder(o.out, "-o");
  SceneDescription scene = load_scene(o.input);
  scene.camera = camera_at(scene, o.frame);
  PrepareOptions prepare;
  prepare.cache_folder = cache;
  std::vector<PreparedObject> objects = prepare_scene(scene, prepare);
  // The frame's own plan, as `thicket render` makes it (render_frame): every object with its
  // own settings, the thin lens, shadows, and instances sharing copies by level.
  // A static export has one copy per instance: the level above its lambda, never a blend.
  const FramePlan plan = plan_frame(objects, scene, !o.no_simplify, 0, LevelChange::kRoundedUp);
  OutputNames names;  // object and instance names, made safe file names
  SceneManifest manifest(scene.camera);  // DIR/scene.gltf: each copy once, instances as nodes
  auto write = [&](const std::string& name, const PreparedObject& object, SimplifiedObject& s,
                   const render::Transform3x4* transform) {
    if (s.parts.empty()) {
      std::cerr << name << ": " << (s.plan.decision.empty() ? "nothing to write" : s.plan.decision)
                << "\n";
      return;
    }
    std::vector<const SimplifiedPart*> pointers;
    for (SimplifiedPart& p : s.parts) {
      if (transform) place_in_world(*transform, p);
      pointers.push_back(&p);
    }
    const std::string stem = names.stem_for(name);
    if (stem != name) std::cerr << name << ": written as " << stem << ".ply\n";
    const std::string path = o.out + "/" + stem + ".ply";
    write_mesh(path, pointers, object.color);
    size_t segments = 0;
    for (const SimplifiedPart* p : pointers) segments += p->curve_indices.size();
    if (segments > 0) {
      // The kept curves beside the triangles: a PLY has no curves.
      const std::string hair = o.out + "/" + stem + ".hair";
      write_simplified(hair, s.parts, object.color, true, true);  // the triangles: in the PLY
      std::cerr << hair << ": " << segments << " curve segments\n";
    }
    std::cerr << path << ":";
    if (s.plan.mesh) std::cerr << " mesh " << s.plan.mesh->decision;
    if (s.plan.aggregate) {
      std::cerr << " aggregate " << s.plan.aggregate->decision << " (lambda "
                << s.plan.aggregate->lambda << ")";
    }
    std::cerr << "\n";
  };
  for (size_t i = 0; i < objects.size(); ++i) {
    PreparedObject& object = objects[i];
    if (plan.prototype[i]) {
      std::cerr << object.name << ": prototype, written through its instances\n";
      continue;
    }
    SimplifiedObject s = simplify_as_planned(object, plan.objects[i], without_occluders(plan.settings[i]));
    manifest.add_node(object.name, manifest.add_copy(object.name, s, object.color), kIdentity3x4);
    write(object.name, object, s, nullptr);
  }
  // Each instance written whole in world space, from the copy render traces it with (one per
  // group of instances that share a level).
  for (const InstanceGroup& group : plan.groups) {
    PreparedObject& object = objects[group.object];
    const SimplifiedObject copy =
        simplify_as_planned(object, group.plan, without_occluders(plan.settings[group.object]));
    const size_t mesh = manifest.add_copy(object.name, copy, object.color);
    for (size_t k : group.members) {
      manifest.add_node(plan.instances[k].name, mesh, scene.instances[k].transform);
      SimplifiedObject s = copy;
      s.plan.decision = plan.instances[k].decision;
      write(plan.instances[k].name, object, s, &scene.instances[k].transform);
    }
  }
  for (size_t k = 0; k < plan.instances.size(); ++k) {
    if (plan.instances[k].skipped) {
      std::cerr << plan.instances[k].name << ": " << plan.instances[k].decision << "\n";
    }
  }
  const std::string gltf = o.out + "/scene.gltf";
  if (const size_t segments = manifest.write(gltf)) {
    std::cerr << "note: " << segments << " curve segments are not in " << gltf
              << " (glTF has no curves): they are in the .hair files beside it\n";
  }
  std::cerr << gltf << ": every object once, every instance a node, the camera\n";
  return 0;
}


}  // namespace thicket::hybrid::cli
