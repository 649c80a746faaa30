#include "hybrid/frame/scene_keys.h"

#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "hybrid/frame/scene.h"
#include "hybrid/frame/scene_json.h"

namespace thicket::hybrid {
namespace {

using nlohmann::json;
using T = KeyType;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

constexpr SceneKey key(const char* path, KeyType type, const char* unit, const char* meaning) {
  SceneKey k;
  k.path = path, k.type = type, k.unit = unit, k.meaning = meaning;
  return k;
}

// Messages shared by many keys (each is the reader's error text for the range beside it).
constexpr const char* kPositive = "must be positive";
constexpr const char* kNonNegative = "must be a non-negative integer";
constexpr double kHuge = 1e30;   // "positive" and ">= 0" stop here, far beyond any scene's scale
constexpr double kTiny = 1e-30;  // the smallest "positive" float accepted
constexpr double kCount = 4e8;   // elements a generator grows at most (4e8 fits in 32 bits)
// Coordinates, apertures and motions stop at a billion world units: far beyond any scene, and
// far enough inside float range that the renderer's products (a lens sample times 1e19 reached
// Embree as infinity and aborted it) stay finite.
constexpr double kWorld = 1e9;
constexpr const char* kWorldRange = "must be in [-1e9, 1e9] (world units)";

constexpr SceneKey seed(const char* path, const char* meaning) {
  return key(path, T::integer, "", meaning).in(0, kInfinity, kNonNegative);
}
constexpr SceneKey length(const char* path, const char* meaning) {
  return key(path, T::number, "world units", meaning).in(kTiny, kHuge, kPositive);
}

// The order is the reference's: sections before their keys.
const SceneKey kTable[] = {
    key("$schema", T::string, "URI or path",
        "the JSON Schema an editor checks the file with (data/scene.schema.json); ignored")
        .by_default("none"),
    key("camera", T::section, "", "the still camera, its lens and shutter, and an animated path"),
    key("camera.eye", T::vec3, "world units", "where the camera is")
        .in(-kWorld, kWorld, kWorldRange),
    key("camera.look_at", T::vec3, "world units", "the point at the image centre")
        .in(-kWorld, kWorld, kWorldRange),
    key("camera.up", T::vec3, "direction", "the direction that is up in the image"),
    key("camera.fov", T::number, "degrees", "vertical field of view")
        .in(0.01, 179, "must be in (0, 180) degrees"),
    key("camera.lens_radius", T::number, "world units",
        "thin-lens aperture radius, for depth of field; 0: a pinhole")
        .in(0, kWorld, "must be in [0, 1e9]"),
    key("camera.focus_distance", T::number, "world units",
        "distance to the plane in focus; 0: the distance to look_at")
        .in(0, kWorld, "must be in [0, 1e9]"),
    key("camera.shutter", T::shutter, "frame time",
        "[open, close], 0 <= open <= close <= 1: when the shutter is open (motion blur)")
        .in(0, 1, "must satisfy 0 <= open <= close <= 1"),
    key("camera.velocity", T::vec3, "world units per frame", "the camera's motion over a frame")
        .in(-kWorld, kWorld, kWorldRange),
    key("camera.path", T::list, "",
        "an animated camera: keys in increasing frame, interpolated linearly (thicket render "
        "--frames A:B)")
        .in(1, kInfinity, "must be a non-empty array of keys")
        .by_default("none: the still camera"),
    key("camera.path[].frame", T::number, "frames",
        "the key's frame, greater than the previous key's"),
    key("camera.path[].eye", T::vec3, "world units", "where the camera is at this key")
        .by_default("`camera.eye`")
        .in(-kWorld, kWorld, kWorldRange),
    key("camera.path[].look_at", T::vec3, "world units", "the image centre at this key")
        .by_default("`camera.look_at`")
        .in(-kWorld, kWorld, kWorldRange),
    key("camera.path[].fov", T::number, "degrees", "vertical field of view at this key")
        .in(0.01, 179, "must be in (0, 180) degrees")
        .by_default("`camera.fov`"),
    key("render", T::section, "", "image size, samples, seed, threads, shadows and sky rays"),
    key("render.width", T::integer, "pixels", "image width").in(1, 65536, "must be in [1, 65536]"),
    key("render.height", T::integer, "pixels", "image height")
        .in(1, 65536, "must be in [1, 65536]"),
    key("render.spp", T::integer, "samples per pixel",
        "a perfect square n * n: n x n stratified jittered samples per pixel (k_max of Eq 23)")
        .in(1, 65536, "must be a perfect square in [1, 65536] (1, 4, 9, 16, ...)"),
    seed("render.seed",
         "every random number is a hash of the seed, the pixel, the sample and the dimension"),
    key("render.threads", T::integer, "threads", "0: all cores; changes the speed, never the image")
        .in(0, 65536, "must be in [0, 65536] (0: all cores)"),
    key("render.shadows", T::boolean, "", "false: the sun is never occluded"),
    key("render.sky_samples", T::integer, "rays per camera sample",
        "cosine-weighted sky-visibility rays; 0: an unoccluded sky")
        .in(0, 1024, "must be in [0, 1024]"),
    key("render.bvh_quality", T::string, "",
        "Embree's BVH build: low (Morton, fastest to build), medium (binned SAH), high (spatial "
        "splits), or auto: low when the whole frame traces fewer than 2.8 rays per connected and 6.5 per "
        "loose triangle or quad, else medium (render/bvh_quality.h); another quality's image "
        "differs only where two surfaces tie for a ray")
        .one_of_values("auto|low|medium|high"),
    key("lights", T::section, "", "a sun and a uniform sky"),
    key("lights.sun", T::section, "", "a directional light"),
    key("lights.sun.direction", T::vec3, "direction", "towards the sun (normalised when rendered)"),
    key("lights.sun.irradiance", T::vec3, "linear RGB irradiance", "on a surface facing the sun"),
    key("lights.sky", T::section, "", "a uniform sky"),
    key("lights.sky.radiance", T::vec3, "linear RGB radiance",
        "the sky's, also the background seen by camera rays that miss"),
    key("simplification", T::section, "",
        "how detail is simplified (the paper's equations; bench/fidelity-causes.md for the "
        "measured effect of each switch)"),
    key("simplification.enabled", T::boolean, "", "false: every object at full detail"),
    key("simplification.h", T::number, "",
        "Eq 2: the screen size b at which half of an aggregate's elements are kept")
        .in(1e-12, 0.5, "must be in (0, 1/2] (the paper: h > 1/2 never)"),
    key("simplification.lambda_model", T::string, "",
        "what Eq 2 and Eq 23 take in place of b: b itself (linear, the paper's model) or the "
        "elements' footprint on screen (stochastic/footprint.h)")
        .one_of_values("footprint|linear"),
    key("simplification.transition", T::number, "fraction of lambda",
        "section 3.5: the fade band's half-width")
        .in(0, 0.5, "must be in [0, 0.5]"),
    key("simplification.area", T::boolean, "", "Eq 3's area correction"),
    key("simplification.depth", T::boolean, "", "Eq 6's depth correction"),
    key("simplification.coverage", T::boolean, "",
        "the asset's measured silhouette factor on Eq 6 (stochastic/coverage_table.h), for "
        "aggregates of leaves and cards; off where a section turns visibility_correction off "
        "without naming it"),
    key("simplification.coverage_curves", T::boolean, "",
        "coverage for aggregates of curves alone (hair, grass) too"),
    key("simplification.contrast", T::boolean, "", "Eq 23's contrast correction"),
    key("simplification.occluders", T::boolean, "",
        "a share 1 - sqrt(lambda) of shadow and sky rays sees a disjoint subset of each "
        "simplified aggregate with leaves (stochastic/occluders.h)"),
    key("simplification.visibility_correction", T::boolean, "",
        "shadow and sky rays that leave a simplified aggregate's kept elements and escape are "
        "weighted by the asset's measured escape ratio, whole over kept "
        "(hybrid/frame/escape_calibration.h); off where a section turns occluders on without "
        "naming it"),
    key("simplification.visibility_correction_curves", T::boolean, "",
        "visibility_correction for aggregates of curves alone (hair, grass) too: measured to "
        "help fur and over-darken grass, at 20x the import (bench/fidelity-causes.md)"),
    key("simplification.lambda", T::number, "fraction of the elements",
        "the fraction kept of every aggregate that may be simplified, for experiments; 0: from "
        "the screen size (Eq 1-2)")
        .in(0, 1, "must be in [0, 1] (0: from the screen size, Eq 1-2)"),
    key("simplification.patches", T::boolean, "",
        "objects grown in patches plan each patch at its own lambda (section 3.1); false: one "
        "lambda per object"),
    key("simplification.patch_blend", T::boolean, "",
        "with patches: lambda blended between neighbouring patches by where each element grows"),
    key("simplification.faces_per_pixel", T::number, "faces per pixel",
        "mesh budget per pixel of projected area (bench/meshlod.md; rough meshes need 2 or more)")
        .in(1e-9, 1e9, kPositive),
    key("simplification.h_blur", T::number, "",
        "lambda_blur's h: half the elements kept at 1/h_blur element sizes of motion or defocus "
        "blur")
        .in(1e-12, 0.5, "must be in (0, 1/2]"),
    key("simplification.instance_levels", T::integer, "levels per halving",
        "instances share simplified copies at these levels of lambda; an instance between two is "
        "drawn with both, each seen by a share of its camera paths, so that a change of level "
        "never pops (a static export takes the level above); 0: each instance its own copy")
        .in(0, 64, "must be in [0, 64]"),
    key("simplification.max_element_faces", T::integer, "faces",
        "classification: a component with at most this many faces may be an element")
        .in(0, kInfinity, kNonNegative),
    key("simplification.max_element_relative_size", T::number, "fraction of the object's diagonal",
        "classification: ... and whose bounding-box diagonal is at most this"),
    key("simplification.min_aggregate_elements", T::integer, "elements",
        "classification: fewer small components than this are element detail, not an aggregate")
        .in(0, kInfinity, kNonNegative),
    key("objects", T::list, "", "the scene's objects").in(1, kInfinity, "").must_be_given(),
    key("objects[].name", T::string, "", "the object's name in stats and for instances")
        .by_default("\"objectK\", K its index"),
    key("objects[].mesh", T::string, "file path",
        "a mesh file (.obj with .mtl materials, .ply, .off, .stl, or .gltf / .glb: every instance of its "
        "default scene), relative to the scene file")
        .exactly_one_of("mesh|elements|curves|generator")
        .by_default("none"),
    key("objects[].elements", T::string, "file path",
        "an element file (thicket pack), of which each frame reads the prefix it needs")
        .by_default("none"),
    key("objects[].curves", T::string, "file path", "a .hair hair model, curves in patches")
        .by_default("none"),
    key("objects[].generator", T::section, "", "procedural geometry: a type and its keys")
        .by_default("none"),
    key("objects[].generator.type", T::string, "", "which generator")
        .one_of_values("sagebrush|terrain|rock|grass|furball")
        .must_be_given(),
    seed("objects[].generator(sagebrush).seed", "the shrub's random seed"),
    key("objects[].generator(sagebrush).leaves", T::integer, "leaves", "leaves in the crown")
        .in(1, kCount, "must be in [1, 4e8]"),
    length("objects[].generator(sagebrush).height", "the shrub's height"),
    length("objects[].generator(sagebrush).width", "the crown's width"),
    length("objects[].generator(sagebrush).leaf_length", "a leaf's length"),
    length("objects[].generator(sagebrush).leaf_width", "a leaf's width"),
    key("objects[].generator(sagebrush).flower_fraction", T::number, "fraction of the twigs",
        "upper-crown twigs that end in flowers")
        .in(0, 1, "must be in [0, 1]"),
    key("objects[].generator(sagebrush).leaves_per_twig", T::integer, "leaves",
        "leaves clumped on one twig")
        .in(1, 1e6, kPositive),
    key("objects[].generator(sagebrush).cards", T::boolean, "",
        "true: each leaf a textured card (its bounding rectangle, a leaf-shaped alpha mask "
        "written into the cache folder), the same shrub as the modelled leaves"),
    seed("objects[].generator(terrain).seed", "the terrain's random seed"),
    length("objects[].generator(terrain).size", "the side of the square terrain"),
    key("objects[].generator(terrain).resolution", T::integer, "vertices per side",
        "the height field's grid (320: 203,522 triangles)")
        .in(2, 20000, "must be in [2, 20000]"),
    key("objects[].generator(terrain).height", T::number, "world units",
        "the hills' height (the noise's amplitude)"),
    key("objects[].generator(terrain).flat_radius", T::number, "world units",
        "the terrain is flattened to y = 0 within this distance of the origin"),
    seed("objects[].generator(rock).seed", "the rock's random seed"),
    length("objects[].generator(rock).radius", "the sphere the rock is displaced from"),
    key("objects[].generator(rock).segments", T::integer, "vertices", "vertices around the rock")
        .in(3, 20000, "must be in [3, 20000]"),
    key("objects[].generator(rock).rings", T::integer, "vertices", "vertex rings from pole to pole")
        .in(2, 20000, "must be in [2, 20000]"),
    key("objects[].generator(rock).roughness", T::number, "fraction of the radius",
        "the displacement's amplitude")
        .in(0, 1, "must be in [0, 1]"),
    key("objects[].generator(rock).color", T::vec3, "linear RGB reflectance", "the rock's colour"),
    seed("objects[].generator(grass).seed", "the field's random seed"),
    key("objects[].generator(grass).blades", T::integer, "blades", "blades in the field")
        .in(1, kCount, "must be in [1, 4e8]"),
    length("objects[].generator(grass).size", "the side of the square field"),
    length("objects[].generator(grass).height", "a blade's mean height (each varies by 40 %)"),
    length("objects[].generator(grass).width", "a blade's width at its base"),
    key("objects[].generator(grass).seed_head_fraction", T::number, "fraction of the blades",
        "blades that are straw-coloured seed heads")
        .in(0, 1, "must be in [0, 1]"),
    key("objects[].generator(grass).patches", T::integer, "patches per side",
        "the field's grid of patches, each planned at its own lambda")
        .in(1, 1024, "must be in [1, 1024]"),
    seed("objects[].generator(furball).seed", "the creature's random seed"),
    key("objects[].generator(furball).hairs", T::integer, "hairs", "hairs on the body")
        .in(1, kCount, "must be in [1, 4e8]"),
    length("objects[].generator(furball).radius",
           "the ellipsoid body's radius (radius x 0.8 radius x 1.4 radius)"),
    length("objects[].generator(furball).hair_length", "a hair's length"),
    length("objects[].generator(furball).hair_width", "a hair's width at its root"),
    key("objects[].generator(furball).rings", T::integer, "patches",
        "patch rows from the head to the tail")
        .in(1, 1024, "must be in [1, 1024]"),
    key("objects[].generator(furball).segments", T::integer, "patches",
        "patch columns around the body")
        .in(1, 1024, "must be in [1, 1024]"),
    key("objects[].color", T::vec3, "linear RGB reflectance", "used when the mesh has no colours"),
    key("objects[].position", T::vec3, "world units", "where the object's origin is placed")
        .in(-kWorld, kWorld, kWorldRange),
    key("objects[].scale", T::number, "factor", "uniform scale").in(kTiny, kHuge, kPositive),
    key("objects[].simplify", T::boolean, "", "false: this object at full detail"),
    key("objects[].smooth", T::boolean, "",
        "interpolated vertex normals (the file's, or computed at import); false: flat faces"),
    key("objects[].crease_angle", T::number, "degrees",
        "with smooth: edges sharper than this keep two normals (180 smooths every edge)")
        .in(0, 180, "must be in [0, 180] degrees"),
    seed("objects[].order_seed", "the seed of the aggregate's fixed priority order"),
    key("objects[].motion", T::section, "",
        "how the object moves over a frame, turning about its position (motion blur)"),
    key("objects[].motion.velocity", T::vec3, "world units per frame", "straight-line motion")
        .in(-kWorld, kWorld, kWorldRange),
    key("objects[].motion.spin", T::vec3, "degrees per frame", "turning about x, then y, then z"),
    key("objects[].simplification", T::section, "",
        "the simplification section's keys for this object alone; each absent key is the "
        "scene's")
        .keys_of("simplification")
        .by_default("none: the scene's section"),
    key("instances", T::list, "",
        "other placements of objects: an object named by an instance is a prototype, rendered "
        "only through its instances")
        .by_default("none"),
    key("instances[].name", T::string, "", "the instance's name in stats")
        .by_default("\"instanceK\", K its index"),
    key("instances[].object", T::string, "", "the name of the object it places").must_be_given(),
    key("instances[].position", T::vec3, "world units", "translation")
        .in(-kWorld, kWorld, kWorldRange),
    key("instances[].rotation", T::vec3, "degrees", "about x, then y, then z"),
    key("instances[].scale", T::scale, "factor", "a number, or one per axis"),
    key("instances[].transform", T::transform, "",
        "a row-major 3x4 matrix [m00 m01 m02 t0 m10 ...] (world = M p + t), in place of "
        "position, rotation and scale")
        .not_with("position|rotation|scale"),
    key("instances[].motion", T::section, "",
        "how the instance moves over a frame, turning about its translation (motion blur)"),
    key("instances[].motion.velocity", T::vec3, "world units per frame", "straight-line motion")
        .in(-kWorld, kWorld, kWorldRange),
    key("instances[].motion.spin", T::vec3, "degrees per frame", "turning about x, then y, then z"),
};

const std::map<std::string, size_t>& index_by_path() {
  static const std::map<std::string, size_t> index = [] {
    std::map<std::string, size_t> m;
    for (size_t i = 0; i < std::size(kTable); ++i) m.emplace(kTable[i].path, i);
    return m;
  }();
  return index;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  if (text.empty()) return parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, separator);) parts.push_back(part);
  return parts;
}

}  // namespace

std::vector<std::string> SceneKey::choice_list() const { return split(choices, '|'); }

const std::vector<SceneKey>& scene_keys() {
  static const std::vector<SceneKey> keys(std::begin(kTable), std::end(kTable));
  return keys;
}

const SceneKey& scene_key(const std::string& pattern) {
  const auto& index = index_by_path();
  const auto found = index.find(pattern);
  if (found == index.end()) {
    throw std::logic_error("scene key '" + pattern + "' is not in the key table (scene_keys.cpp)");
  }
  return kTable[found->second];
}

std::string choice_error(const SceneKey& key, const std::string& got) {
  const std::vector<std::string> choices = key.choice_list();
  std::string text = "must be ";
  for (size_t i = 0; i < choices.size(); ++i) {
    if (i > 0) text += i + 1 == choices.size() ? " or " : ", ";
    text += "\"" + choices[i] + "\"";
  }
  return text + " (got \"" + got + "\")";
}

}  // namespace thicket::hybrid
