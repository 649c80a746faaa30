// The scene description: what a scene file says, parsed and checked, before anything is loaded.
// The JSON format is documented in hybrid/frame/scene_file.md.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "hybrid/assets/classify.h"
#include "hybrid/assets/curve_generators.h"
#include "hybrid/assets/generators.h"
#include "render/camera.h"
#include "render/lighting.h"
#include "render/renderer.h"

namespace thicket::hybrid {

struct SimplificationSettings {
  bool enabled = true;
  // Not read from scene files: a factor on every lambda and mesh budget, below 1 when a memory
  // budget (thicket render --max-memory) asks for less detail than the screen size does.
  double detail_scale = 1.0;
  // lambda_blur's h (section 3.1): half the elements kept at 1/h_blur element sizes of blur.
  // 0.2, not the 1/2 of Eq 2: measured on the hair suite (BENCHMARKS.md), h_blur = 1/2 kept 0.4 %
  // of a motion-blurred creature's hairs at twice the renderer's noise; 0.2 kept 5 % at the
  // noise, for the same frame time (fixed costs dominate there).
  double h_blur = 0.2;
  double h = 0.5;           // Eq 2: b at which half of the elements are kept, in (0, 1/2]
  // What Eq 2 and Eq 23 take in place of b (stochastic/footprint.h): b itself ("linear", the
  // paper's model, which keeps more elements per covered pixel as the object recedes) or the
  // elements' footprint on screen ("footprint": the kept elements per covered pixel constant at
  // h = 1/2). Linear by default: measured through the renderer (bench/fidelity-causes.md), the
  // footprint's fewer, larger leaves double the brightening that shadow and sky rays give a
  // simplified plant (+12.6 -> +26.9 % at b = 0.1) for a quarter of the memory.
  enum class LambdaModel { footprint, linear };
  LambdaModel lambda_model = LambdaModel::linear;
  double transition = 0.1;  // section 3.5: half-width of the fade band
  bool area = true;         // Eq 3
  bool depth = true;        // Eq 6
  // The asset's measured silhouette factor on Eq 6 (stochastic/coverage_table.h), one table per
  // colour group (groups that clump differently keep their shares: a crown's flowers no longer
  // gain on its leaves) and, for alpha-masked cards, rasterised through the masks. It keeps the
  // silhouette and the shadows cast through the aggregate from growing as lambda falls (the
  // escape weights alone leave the coverage +0.5 to +5 % at b <= 0.1 and the mean 4-6 % dark at
  // b = 0.02), and the escape weights, measured with the frame's settings, light its smaller
  // kept leaves as the whole (bench/fidelity-causes.md, "The silhouette factor by default").
  // On by default for aggregates of leaves and cards (with or without curves among them);
  // aggregates of curves alone take it with coverage_curves. Without the weights it lets more
  // light into the crown: a section that turns visibility_correction off (by name, or by asking
  // for the occluders) without naming this key gets it off.
  bool coverage = true;
  // coverage for aggregates of curves alone (hair, grass blades) as well: not measured through
  // the fidelity suite (its grass and fur grow in patches, which carry no factor), so off by
  // default.
  bool coverage_curves = false;
  bool contrast = true;     // Eq 23
  // A share 1 - sqrt(lambda) of the shadow and sky rays sees a second, disjoint set of the
  // aggregate's elements instead of the kept ones (stochastic/occluders.h), so that what the
  // camera sees is not lit too often through the kept elements' larger gaps. Built for
  // aggregates with triangle elements (leaves; with their curves, if any): aggregates of curves
  // alone (hair, grass blades) measured no better with it. Off by default: it removes most of
  // the brightening of leaves clumped in twigs of 64 (the demo plant: +9.7 -> +0.4 % at b = 0.1)
  // and some for twigs of 16, but darkens leaves in dense clumps of 256 (-0.6 -> -12.3 %) and
  // over-corrects where lambda is far below the screen size's (bench/fidelity-causes.md); and it
  // makes the simplified aggregate's scene 1.4-1.9x larger. Turn it on for assets measured to
  // gain (scripts/fidelity-causes, thicket bench fidelity --occluders on).
  bool occluders = false;
  // Secondary rays leaving a simplified aggregate's kept elements are weighted, when they
  // escape, by the asset's measured ratio of the whole aggregate's escape probability to the
  // kept elements' (hybrid/frame/escape_calibration.h, render/escape_weights.h), so the points
  // the camera sees are lit as the whole aggregate's are. Measured at import for aggregates held
  // in memory (leaves, cards and curves, in one prefix or in patches) and kept in the prepared
  // cache; an element file carries what thicket pack measured (default frame settings); a
  // patched plan takes the weights at its mean lambda. On by default: measured through the
  // fidelity suite it takes four shrubs of leaves and cards from +3 to +14 % bright to within
  // 1.5 % for b >= 0.05 (bench/fidelity-causes.md, "Equal samples per image"; darker by up to
  // 7 % at b = 0.02, where the silhouette grows: `coverage`, on with it, removes that).
  // Not with `occluders`, which corrects the same brightening another way: a scene that turns
  // occluders on without naming this key gets it off.
  bool visibility_correction = true;
  // visibility_correction for aggregates of curves alone (hair, grass blades) as well. Off by
  // default: measured through the fidelity suite (bench/fidelity-causes.md, "The escape weights
  // by default"), the weights take the furball from +12 % to within 1-3.5 % at b = 0.1 but turn
  // the grass field's +4.4 % into -3.5 to -7.2 %, and their probe, which traces a million rays
  // through the curves at every other lambda level, costs 20x the furball's import.
  bool visibility_correction_curves = false;
  // Aggregates grown in patches (grass, furball): each patch its own lambda from its own screen
  // size and blur (section 3.1); false plans the whole object at one lambda.
  bool patches = true;
  // With patches: lambda blended between neighbouring patches by where each element is
  // (stochastic/patches.h), so it changes smoothly across patch borders instead of in steps;
  // false gives each patch its lambda up to its border.
  bool patch_blend = true;
  // Mesh budget: faces per pixel of projected area. 0.5: the smallest budget at which a smooth
  // surface, smooth-shaded, renders within the renderer's noise at 200 to 25 pixels wide (rough
  // meshes need 2 or more; bench/meshlod.md, `thicket bench meshes`).
  double faces_per_pixel = 0.5;
  // 0 = lambda from Eq 1-2; otherwise this lambda, in (0, 1], for every aggregate that may be
  // simplified, whatever its size on screen (alpha still follows Eq 23 for it). For experiments
  // such as the paper's Figure 2 (thicket bench) and scripts/fidelity-causes; the scene file's
  // key is `lambda`.
  double lambda_override = 0;
  // Instances of one object share a simplified copy per lambda level: lambda rounded up to one
  // of this many levels per halving (8: at most 9 % more elements than asked). 0 gives every
  // instance its own copy at its own lambda (no sharing; smoothest animation).
  int instance_levels = 8;
  ClassificationSettings classification;
};

// How an object or instance moves over one frame (motion blur, and section 3.1's lambda_blur
// for the object and each of its patches): "motion": {"velocity": [x, y, z] (world units per
// frame), "spin": [x, y, z] (degrees per frame about x, then y, then z, through the object's or
// instance's position)}. Rendered as Embree's linear motion of the placement (render/instance.h):
// exact for velocity, approximate for spins of more than some degrees per shutter.
struct MotionDescription {
  std::array<float, 3> velocity{0, 0, 0};
  std::array<float, 3> spin{0, 0, 0};
  bool moves() const;
  // The placement at frame time 1 of geometry placed by `start` at frame time 0, turning about
  // `pivot` (world space): T(velocity) * T(pivot) * R(spin) * T(-pivot) * start.
  std::array<float, 12> end_transform(const std::array<float, 12>& start,
                                      const std::array<float, 3>& pivot) const;
};

// Where an object's geometry comes from: a file (resolved against the scene file's folder) or a
// generator; exactly one (std::monostate: none, which preparation refuses).
struct MeshSource {  // "mesh": a mesh file (.obj, .ply, .off, .stl, .gltf, .glb)
  std::string path;
};
struct ElementsSource {  // "elements": an element file (thicket pack), an aggregate read by prefix
  std::string path;
};
struct CurvesSource {  // "curves": a hair model (.hair, hybrid/io/hair_file.h), curves in patches
  std::string path;
};
using ObjectSource =
    std::variant<std::monostate, MeshSource, ElementsSource, CurvesSource, SagebrushSettings,
                 TerrainSettings, RockSettings, GrassSettings, FurballSettings>;

struct ObjectDescription {
  std::string name;
  ObjectSource source;  // "mesh", "elements", "curves" or "generator": {"type": ...}
  // The source if it is a T (MeshSource, SagebrushSettings, ...), else null.
  template <typename T>
  T* get() {
    return std::get_if<T>(&source);
  }
  template <typename T>
  const T* get() const {
    return std::get_if<T>(&source);
  }
  std::array<float, 3> color{0.5f, 0.5f, 0.5f};  // used when the mesh has no colours
  std::array<float, 3> position{0, 0, 0};
  float scale = 1.0f;
  bool simplify = true;      // per-object override of simplification.enabled
  // Smooth shading: the mesh's own vertex normals, or normals computed at import (split at
  // crease_angle, hybrid/assets/vertex_normals.h) when it has none, are interpolated by the
  // renderer. false: flat, every face shaded with its own normal, as in a render without normals.
  bool smooth = true;
  double crease_angle = 60.0;  // degrees in [0, 180]: edges sharper than this stay hard
  uint64_t order_seed = 1;   // seed of the aggregate's fixed priority order
  MotionDescription motion;  // turning about `position`
  // "simplification" inside an object: the scene's section with these keys replaced.
  std::optional<SimplificationSettings> simplification;
};

// "instances": [...]: another placement of an object. An object named by any instance is a
// prototype: it is rendered only through its instances, each the object (with its own position
// and scale) moved by the instance's transform. Each instance is planned by its own size on
// screen and blur; instances whose plans agree (the same lambda level, the same mesh level)
// share one copy of the simplified geometry, so a forest of one plant costs one plant per level.
struct InstanceDescription {
  std::string name;   // "instanceK" unless given
  size_t object = 0;  // index into SceneDescription::objects
  // Row-major 3x4 affine transform (render/instance.h's layout): world = M * p + t. From the
  // scene file's "transform" (12 numbers) or from "position", "rotation" (degrees about x, then
  // y, then z) and "scale" (a number or three), composed as translate * rotate * scale.
  std::array<float, 12> transform{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  MotionDescription motion;  // turning about the transform's translation
  // The transform at frame time 1 (motion.end_transform), when the instance moves.
  std::optional<std::array<float, 12>> transform_end() const;
};

// A camera key of an animated path: the camera at `frame` (frames between keys interpolate).
struct CameraKey {
  double frame = 0;
  std::array<float, 3> eye{0, 0, 5}, look_at{0, 0, 0};
  float fov = 40.f;
};

// Depth of field and motion blur (render/thin_lens_camera.h): "camera": {"lens_radius",
// "focus_distance", "shutter": [open, close], "velocity"}. All zero: a pinhole, no blur.
struct LensDescription {
  float lens_radius = 0.f;
  float focus_distance = 0.f;  // 0: the distance to look_at
  float shutter_open = 0.f, shutter_close = 0.f;
  std::array<float, 3> velocity{0, 0, 0};  // camera motion per frame
  bool blurs() const {
    return lens_radius > 0.f || (shutter_close > shutter_open &&
                                 (velocity[0] != 0 || velocity[1] != 0 || velocity[2] != 0));
  }
};

struct SceneDescription {
  std::string source;                  // the file it came from (for messages); may be "<demo>"
  render::PinholeCamera camera;        // the still camera, and frame 0's when there is no path
  std::vector<CameraKey> camera_path;  // "camera": {"path": [...]}: keys in increasing frame
  LensDescription lens;
  render::Lighting lighting;
  render::RenderSettings render;  // samples_per_axis from "spp" (a perfect square)
  SimplificationSettings simplification;
  std::vector<ObjectDescription> objects;
  std::vector<InstanceDescription> instances;
  // An open shutter and something that moves: the camera or an object (or instance).
  bool motion_blurs() const;
  bool is_prototype(size_t object) const {
    for (const InstanceDescription& i : instances) {
      if (i.object == object) return true;
    }
    return false;
  }
};

// translate * Rz * Ry * Rx * scale as a row-major 3x4 matrix (InstanceDescription::transform).
std::array<float, 12> compose_transform(const std::array<float, 3>& position,
                                        const std::array<float, 3>& rotation_degrees,
                                        const std::array<float, 3>& scale);

// The determinant of a transform's 3x3 part: its volume scale (0 for a singular transform).
double transform_determinant(const std::array<float, 12>& transform);

// The camera at a frame: the still camera without a path; on a path, eye, look_at and fov
// interpolated linearly between the keys around the frame (held constant beyond the ends).
render::PinholeCamera camera_at(const SceneDescription& scene, double frame);

// Throws InputError naming the file and the JSON path of the offending key: syntax errors with
// their line, unknown or misspelled keys (with a suggestion), wrong types, out-of-range values.
SceneDescription load_scene(const std::string& path);

}  // namespace thicket::hybrid
