#include "hybrid/frame/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <stdexcept>

#include "hybrid/frame/scene_json.h"
#include "hybrid/frame/scene_overrides.h"
#include "hybrid/frame/scene_keys.h"
#include "hybrid/input_error.h"
#include "hybrid/nearest_name.h"

namespace thicket::hybrid {
namespace {

using nlohmann::json;

// "objects[3].generator" -> "objects[].generator": a JSON path as the key table names it.
std::string pattern_of(const std::string& path) {
  std::string pattern;
  for (size_t i = 0; i < path.size(); ++i) {
    pattern += path[i];
    if (path[i] == '[') i = path.find(']', i) - 1;
  }
  return pattern;
}

// The key type (scene_keys.h) that a value of type T is read as.
template <typename T>
constexpr KeyType key_type_of() {
  if constexpr (std::is_same_v<T, bool>) return KeyType::boolean;
  if constexpr (std::is_same_v<T, std::string>) return KeyType::string;
  if constexpr (std::is_integral_v<T>) return KeyType::integer;
  return KeyType::number;
}

// Reads one JSON object, checking that every key it has is one it knows. Every key it is asked
// about is looked up in the key table (scene_keys.h), whose range it applies: asking about a key
// the table does not have throws std::logic_error, a programming error.
class Reader {
 public:
  // pattern: the object's path as the key table names it (pattern_of(path) unless given).
  Reader(const json& j, std::string source, std::string path, std::string pattern)
      : j_(j), source_(std::move(source)), path_(std::move(path)), pattern_(std::move(pattern)) {
    if (!j_.is_object()) fail("", "must be an object");
  }
  Reader(const json& j, const std::string& source, const std::string& path)
      : Reader(j, source, path, pattern_of(path)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    const std::string where = key.empty() ? path_ : at(key);
    throw InputError(source_ + ": " + (where.empty() ? "the top level" : where) + " " + what);
  }
  std::string at(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& source() const { return source_; }
  // The keys of a section whose keys depend on its type: "generator" -> "generator(rock)".
  void narrow(const std::string& variant) { pattern_ += "(" + variant + ")"; }
  const SceneKey& key_of(const std::string& key) const {
    return scene_key(pattern_.empty() ? key : pattern_ + "." + key);
  }
  bool has(const std::string& key) {
    key_of(key);
    known_.insert(key);
    return j_.contains(key);
  }
  const json& raw(const std::string& key) {
    has(key);
    return j_.at(key);
  }

  template <typename T>
  void get(const std::string& key, T& value) {
    const SceneKey& k = key_of(key);
    if (k.type != key_type_of<T>()) {
      throw std::logic_error("scene key '" + std::string(k.path) + "' is read as another type");
    }
    if (!has(key)) return;
    const json& v = j_.at(key);
    if constexpr (std::is_same_v<T, bool>) {
      if (!v.is_boolean()) fail(key, "must be true or false");
      value = v.get<bool>();
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (!v.is_string()) fail(key, "must be a string");
      value = v.get<std::string>();
      const std::vector<std::string> choices = k.choice_list();
      if (!choices.empty() && std::find(choices.begin(), choices.end(), value) == choices.end()) {
        fail(key, choice_error(k, value));
      }
    } else if constexpr (std::is_integral_v<T>) {
      if (!v.is_number_integer() || (std::is_unsigned_v<T> && v.get<long long>() < 0)) {
        fail(key, std::is_unsigned_v<T> ? "must be a non-negative integer" : "must be an integer");
      }
      // Within T before the conversion, which wraps ("spp": 4294967300 would read as 4): the
      // JSON value is compared exactly, as an unsigned or a signed 64-bit integer.
      const bool fits = v.is_number_unsigned()
                            ? v.get<uint64_t>() <= uint64_t(std::numeric_limits<T>::max())
                            : v.get<int64_t>() >= int64_t(std::numeric_limits<T>::min()) &&
                                  (std::is_unsigned_v<T> ||
                                   v.get<int64_t>() <= int64_t(std::numeric_limits<T>::max()));
      if (!fits) {
        // A key's own range, where it has one inside T, says what it takes.
        if (k.max <= double(std::numeric_limits<T>::max())) fail(key, k.range_error);
        fail(key, "is " + v.dump() + ", beyond the largest integer it takes (" +
                      std::to_string(std::numeric_limits<T>::max()) + ")");
      }
      value = v.get<T>();
      check_range(k, key, v.get<double>());
    } else {
      if (!v.is_number()) fail(key, "must be a number");
      value = v.get<T>();
      if (!std::isfinite(static_cast<double>(value))) fail(key, "must be finite");
      check_range(k, key, v.get<double>());
    }
  }
  void get(const std::string& key, std::array<float, 3>& value) {
    const SceneKey& k = key_of(key);
    if (k.type != KeyType::vec3 && k.type != KeyType::scale) {
      throw std::logic_error("scene key '" + std::string(k.path) + "' is not [x, y, z]");
    }
    if (!has(key)) return;
    const json& v = j_.at(key);
    if (!v.is_array() || v.size() != 3 ||
        !std::all_of(v.begin(), v.end(), [](const json& x) { return x.is_number(); })) {
      fail(key, "must be an array of three numbers");
    }
    for (int i = 0; i < 3; ++i) {
      value[i] = v[i].get<float>();
      if (!std::isfinite(value[i])) fail(key, "must hold finite numbers");
      check_range(k, key, v[i].get<double>());
    }
  }

  // Reports the first key that nothing asked for, with the nearest known key as a suggestion.
  void finish() const {
    for (const auto& item : j_.items()) {
      if (known_.count(item.key())) continue;
      const std::string best =
          nearest_name(item.key(), std::vector<std::string>(known_.begin(), known_.end()));
      throw InputError(source_ + ": unknown key '" + at(item.key()) + "'" +
                       (best.empty() ? "" : " (did you mean '" + best + "'?)"));
    }
  }

 private:
  // The JSON value is checked, not the converted one, so that 5e9 leaves fail rather than wrap.
  void check_range(const SceneKey& k, const std::string& key, double value) const {
    if (!(value >= k.min && value <= k.max)) fail(key, k.range_error);
  }

  const json& j_;
  std::string source_, path_, pattern_;
  std::set<std::string> known_;
};

SagebrushSettings read_sagebrush(Reader& g) {
  SagebrushSettings s;
  g.get("seed", s.seed);
  g.get("leaves", s.leaves);
  g.get("height", s.height);
  g.get("width", s.width);
  g.get("leaf_length", s.leaf_length);
  g.get("leaf_width", s.leaf_width);
  g.get("flower_fraction", s.flower_fraction);
  g.get("leaves_per_twig", s.leaves_per_twig);
  g.get("cards", s.cards);
  return s;
}

TerrainSettings read_terrain(Reader& g) {
  TerrainSettings t;
  g.get("seed", t.seed);
  g.get("size", t.size);
  g.get("resolution", t.resolution);
  g.get("height", t.height);
  g.get("flat_radius", t.flat_radius);
  return t;
}

RockSettings read_rock(Reader& g) {
  RockSettings r;
  g.get("seed", r.seed);
  g.get("radius", r.radius);
  g.get("segments", r.segments);
  g.get("rings", r.rings);
  g.get("roughness", r.roughness);
  g.get("color", r.color);
  return r;
}

GrassSettings read_grass(Reader& g) {
  GrassSettings x;
  g.get("seed", x.seed);
  g.get("blades", x.blades);
  g.get("size", x.size);
  g.get("height", x.height);
  g.get("width", x.width);
  g.get("seed_head_fraction", x.seed_head_fraction);
  g.get("patches", x.patches);
  return x;
}

FurballSettings read_furball(Reader& g) {
  FurballSettings x;
  g.get("seed", x.seed);
  g.get("hairs", x.hairs);
  g.get("radius", x.radius);
  g.get("hair_length", x.hair_length);
  g.get("hair_width", x.hair_width);
  g.get("rings", x.rings);
  g.get("segments", x.segments);
  return x;
}

// "generator": {"type", ...}: the type's keys, each range checked by the key table.
void read_generator(Reader& parent, ObjectDescription& object, const std::string& source) {
  Reader g(parent.raw("generator"), source, parent.at("generator"));
  std::string type;
  g.get("type", type);  // one of the table's choices, or absent
  if (type.empty()) g.fail("type", choice_error(g.key_of("type"), type));
  g.narrow(type);
  if (type == "sagebrush") object.source = read_sagebrush(g);
  if (type == "terrain") object.source = read_terrain(g);
  if (type == "rock") object.source = read_rock(g);
  if (type == "grass") object.source = read_grass(g);
  if (type == "furball") object.source = read_furball(g);
  if (std::holds_alternative<std::monostate>(object.source)) {
    throw std::logic_error("generator type '" + type + "' has no reader");
  }
  g.finish();
}

// The keys of a "simplification" section, the scene's or an object's override of it.
void read_simplification(Reader& s, SimplificationSettings& x) {
  s.get("enabled", x.enabled);
  s.get("h", x.h);
  std::string model;
  s.get("lambda_model", model);  // one of the key table's choices, or absent
  if (!model.empty()) {
    x.lambda_model = model == "linear" ? SimplificationSettings::LambdaModel::linear
                                       : SimplificationSettings::LambdaModel::footprint;
  }
  s.get("transition", x.transition);
  s.get("area", x.area);
  s.get("depth", x.depth);
  s.get("coverage", x.coverage);
  s.get("coverage_curves", x.coverage_curves);
  s.get("contrast", x.contrast);
  s.get("occluders", x.occluders);
  s.get("visibility_correction", x.visibility_correction);
  s.get("visibility_correction_curves", x.visibility_correction_curves);
  // Both correct the kept elements' light: a section that asks for occluders without naming
  // visibility_correction (on by default) means the occluders alone.
  if (s.has("occluders") && x.occluders && !s.has("visibility_correction")) {
    x.visibility_correction = false;
  }
  // The silhouette factor's smaller kept leaves let more light into the crown, which the
  // weights remove: a section that turns them off without naming coverage means it off too.
  if (!x.visibility_correction && !s.has("coverage") &&
      (s.has("visibility_correction") || s.has("occluders"))) {
    x.coverage = false;
  }
  if (x.occluders && x.visibility_correction) {
    s.fail("visibility_correction",
           "cannot be used with occluders: both correct the kept elements' light, each its own way");
  }
  s.get("lambda", x.lambda_override);
  s.get("patches", x.patches);
  s.get("patch_blend", x.patch_blend);
  s.get("faces_per_pixel", x.faces_per_pixel);
  s.get("h_blur", x.h_blur);
  s.get("instance_levels", x.instance_levels);
  s.get("max_element_faces", x.classification.max_element_faces);
  s.get("max_element_relative_size", x.classification.max_element_relative_size);
  s.get("min_aggregate_elements", x.classification.min_aggregate_elements);
  s.finish();
}

// "motion": {"velocity", "spin"} of an object or instance.
void read_motion(Reader& parent, MotionDescription& motion) {
  if (!parent.has("motion")) return;
  Reader m(parent.raw("motion"), parent.source(), parent.at("motion"));
  m.get("velocity", motion.velocity);
  m.get("spin", motion.spin);
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(motion.velocity[a])) m.fail("velocity", "must be finite");
    if (!std::isfinite(motion.spin[a])) m.fail("spin", "must be finite");
  }
  m.finish();
}

// One entry of "instances": the object it places and its transform.
InstanceDescription read_instance(Reader& in, const std::vector<ObjectDescription>& objects,
                                  size_t index) {
  InstanceDescription instance;
  instance.name = "instance" + std::to_string(index);
  in.get("name", instance.name);
  std::string object;
  in.get("object", object);
  if (object.empty()) in.fail("object", "must name one of the scene's objects");
  const auto found = std::find_if(objects.begin(), objects.end(),
                                  [&](const ObjectDescription& o) { return o.name == object; });
  if (found == objects.end())
    in.fail("object", "names no object of the scene (\"" + object + "\")");
  instance.object = static_cast<size_t>(found - objects.begin());
  if (std::count_if(objects.begin(), objects.end(),
                    [&](const ObjectDescription& o) { return o.name == object; }) > 1) {
    in.fail("object", "is ambiguous: two objects are named \"" + object + "\"");
  }
  const bool matrix = in.has("transform");
  if (matrix) {
    const json& v = in.raw("transform");
    if (!v.is_array() || v.size() != 12 ||
        !std::all_of(v.begin(), v.end(), [](const json& x) { return x.is_number(); })) {
      in.fail("transform", "must be 12 numbers: a row-major 3x4 matrix [m00 m01 m02 t0 m10 ...]");
    }
    for (int k = 0; k < 12; ++k) instance.transform[k] = v[k].get<float>();
  } else {
    InstancePlacement p;
    in.get("position", p.position);
    in.get("rotation", p.rotation);
    if (in.has("scale")) {
      const json& v = in.raw("scale");
      if (v.is_number()) {
        p.scale.fill(v.get<float>());
      } else {
        in.get("scale", p.scale);
      }
    }
    instance.transform = compose_transform(p.position, p.rotation, p.scale);
  }
  if (matrix && (in.has("position") || in.has("rotation") || in.has("scale"))) {
    in.fail("transform", "cannot be combined with position, rotation or scale");
  }
  for (float x : instance.transform) {
    if (!std::isfinite(x)) in.fail(matrix ? "transform" : "", "must be finite");
  }
  const auto& m = instance.transform;
  if (!(std::abs(transform_determinant(m)) > 1e-30)) {
    in.fail(matrix ? "transform" : "scale", "is singular: it flattens the object");
  }
  read_motion(in, instance.motion);
  in.finish();
  return instance;
}

// "camera": the still camera, its lens and shutter, and an animated path.
void read_camera(Reader& c, const std::string& source, SceneDescription& scene) {
  c.get("eye", scene.camera.eye);
  c.get("look_at", scene.camera.look_at);
  c.get("up", scene.camera.up);
  c.get("fov", scene.camera.vertical_fov_degrees);
  c.get("lens_radius", scene.lens.lens_radius);
  c.get("focus_distance", scene.lens.focus_distance);
  if (c.has("shutter")) {
    std::array<float, 3> shutter{0, 0, 0};
    const json& v = c.raw("shutter");
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
      c.fail("shutter", "must be [open, close] in frame time");
    }
    shutter[0] = v[0].get<float>(), shutter[1] = v[1].get<float>();
    const SceneKey& k = c.key_of("shutter");
    if (!(k.min <= shutter[0] && shutter[0] <= shutter[1] && shutter[1] <= k.max)) {
      c.fail("shutter", k.range_error);
    }
    scene.lens.shutter_open = shutter[0], scene.lens.shutter_close = shutter[1];
  }
  c.get("velocity", scene.lens.velocity);
  if (c.has("path")) {
    const json& keys = c.raw("path");
    const SceneKey& path_key = c.key_of("path");
    if (!keys.is_array() || double(keys.size()) < path_key.min) {
      c.fail("path", path_key.range_error);
    }
    for (size_t k = 0; k < keys.size(); ++k) {
      Reader key(keys[k], source, "camera.path[" + std::to_string(k) + "]");
      CameraKey ck;
      ck.eye = scene.camera.eye;
      ck.look_at = scene.camera.look_at;
      ck.fov = scene.camera.vertical_fov_degrees;
      key.get("frame", ck.frame);
      key.get("eye", ck.eye);
      key.get("look_at", ck.look_at);
      key.get("fov", ck.fov);
      if (!scene.camera_path.empty() && !(ck.frame > scene.camera_path.back().frame)) {
        key.fail("frame", "must be greater than the previous key's frame");
      }
      if (ck.eye == ck.look_at) key.fail("look_at", "must differ from eye (no view direction)");
      key.finish();
      scene.camera_path.push_back(ck);
    }
  }
  // A camera that cannot look anywhere: the renderer's basis would be NaN.
  const auto& cam = scene.camera;
  if (cam.eye == cam.look_at) c.fail("look_at", "must differ from camera.eye (no view direction)");
  const double view[3] = {double(cam.look_at[0]) - cam.eye[0], double(cam.look_at[1]) - cam.eye[1],
                          double(cam.look_at[2]) - cam.eye[2]};
  const double cross[3] = {view[1] * cam.up[2] - view[2] * cam.up[1],
                           view[2] * cam.up[0] - view[0] * cam.up[2],
                           view[0] * cam.up[1] - view[1] * cam.up[0]};
  if (cross[0] == 0 && cross[1] == 0 && cross[2] == 0) {
    c.fail("up", "must be a non-zero vector not along the view direction");
  }
  c.finish();
}

// "render": image size, samples, seed, threads, shadows and sky rays.
void read_render(Reader& r, SceneDescription& scene) {
  r.get("width", scene.camera.width);
  r.get("height", scene.camera.height);
  int spp = scene.render.samples_per_axis * scene.render.samples_per_axis;
  r.get("spp", spp);
  const int n = static_cast<int>(std::lround(std::sqrt(std::max(spp, 0))));
  if (spp < 1 || n * n != spp)
    r.fail("spp", "must be a perfect square in [1, 65536] (1, 4, 9, 16, ...)");
  scene.render.samples_per_axis = n;
  r.get("seed", scene.render.seed);
  r.get("threads", scene.render.threads);
  r.get("shadows", scene.render.shadows);
  r.get("sky_samples", scene.render.sky_samples);
  std::string quality;
  r.get("bvh_quality", quality);  // one of the key table's choices, or absent
  if (!quality.empty()) scene.render.bvh_quality = *render::parse_bvh_quality(quality);
  r.finish();
}

// "lights": the sun and the sky.
void read_lights(Reader& l, const std::string& source, SceneDescription& scene) {
  if (l.has("sun")) {
    Reader s(l.raw("sun"), source, "lights.sun");
    s.get("direction", scene.lighting.sun_direction);
    const auto& d = scene.lighting.sun_direction;
    if (d[0] == 0 && d[1] == 0 && d[2] == 0) s.fail("direction", "must be a non-zero vector");
    s.get("irradiance", scene.lighting.sun_irradiance);
    s.finish();
  }
  if (l.has("sky")) {
    Reader s(l.raw("sky"), source, "lights.sky");
    s.get("radiance", scene.lighting.sky_radiance);
    s.finish();
  }
  l.finish();
}

// One of "objects": exactly one source of geometry, its placement, motion and own settings.
ObjectDescription read_object(Reader& o, const std::string& path, size_t i,
                              const std::string& source, const std::string& base_folder,
                              const SimplificationSettings& scene_settings) {
  ObjectDescription object;
  object.name = "object" + std::to_string(i);
  o.get("name", object.name);
  std::string mesh, elements, curves;
  o.get("mesh", mesh);
  o.get("elements", elements);
  o.get("curves", curves);
  if (o.has("generator")) read_generator(o, object, source);
  const bool generated = !std::holds_alternative<std::monostate>(object.source);
  if (!mesh.empty() + !elements.empty() + !curves.empty() + generated != 1) {
    o.fail("", "needs exactly one of \"mesh\", \"elements\", \"curves\" or \"generator\"");
  }
  const auto resolved = [&](const std::string& file) {
    return std::filesystem::path(file).is_relative()
               ? (std::filesystem::path(base_folder) / file).string()
               : file;
  };
  if (!mesh.empty()) object.source = MeshSource{resolved(mesh)};
  if (!elements.empty()) object.source = ElementsSource{resolved(elements)};
  if (!curves.empty()) object.source = CurvesSource{resolved(curves)};
  o.get("color", object.color);
  o.get("position", object.position);
  o.get("scale", object.scale);
  o.get("simplify", object.simplify);
  o.get("smooth", object.smooth);
  o.get("crease_angle", object.crease_angle);
  o.get("order_seed", object.order_seed);
  read_motion(o, object.motion);
  if (o.has("simplification")) {
    // Per-object override: the scene's settings with this object's keys on top.
    Reader section(o.raw("simplification"), source, path + ".simplification",
                   o.key_of("simplification").same_as);
    SimplificationSettings own = scene_settings;
    read_simplification(section, own);
    object.simplification = own;
  }
  o.finish();
  return object;
}

}  // namespace

bool MotionDescription::moves() const {
  for (int a = 0; a < 3; ++a) {
    if (velocity[a] != 0.f || spin[a] != 0.f) return true;
  }
  return false;
}

std::array<float, 12> MotionDescription::end_transform(const std::array<float, 12>& start,
                                                       const std::array<float, 3>& pivot) const {
  // x1 = R (x0 - pivot) + pivot + velocity, x0 = start x.
  const std::array<float, 12> r = compose_transform({0, 0, 0}, spin, {1, 1, 1});
  std::array<float, 12> out{};
  for (int row = 0; row < 3; ++row) {
    double shift = double(pivot[row]) + velocity[row];
    for (int k = 0; k < 3; ++k) shift -= double(r[4 * row + k]) * pivot[k];
    for (int col = 0; col < 4; ++col) {
      double v = col == 3 ? shift : 0.0;
      for (int k = 0; k < 3; ++k) v += double(r[4 * row + k]) * start[4 * k + col];
      out[4 * row + col] = static_cast<float>(v);
    }
  }
  return out;
}

std::optional<std::array<float, 12>> InstanceDescription::transform_end() const {
  if (!motion.moves()) return std::nullopt;
  return motion.end_transform(transform, {transform[3], transform[7], transform[11]});
}

bool SceneDescription::motion_blurs() const {
  if (!(lens.shutter_close > lens.shutter_open)) return false;
  if (lens.velocity[0] != 0 || lens.velocity[1] != 0 || lens.velocity[2] != 0) return true;
  for (const ObjectDescription& o : objects) {
    if (o.motion.moves()) return true;
  }
  for (const InstanceDescription& i : instances) {
    if (i.motion.moves()) return true;
  }
  return false;
}

double transform_determinant(const std::array<float, 12>& m) {
  return double(m[0]) * (double(m[5]) * m[10] - double(m[6]) * m[9]) -
         double(m[1]) * (double(m[4]) * m[10] - double(m[6]) * m[8]) +
         double(m[2]) * (double(m[4]) * m[9] - double(m[5]) * m[8]);
}

std::array<float, 12> compose_transform(const std::array<float, 3>& position,
                                        const std::array<float, 3>& rotation_degrees,
                                        const std::array<float, 3>& scale) {
  // R = Rz * Ry * Rx: a point is turned about x first, then y, then z.
  double c[3], s[3];
  for (int a = 0; a < 3; ++a) {
    const double r = double(rotation_degrees[a]) * M_PI / 180.0;
    c[a] = std::cos(r), s[a] = std::sin(r);
  }
  const double R[3][3] = {
      {c[1] * c[2], s[0] * s[1] * c[2] - c[0] * s[2], c[0] * s[1] * c[2] + s[0] * s[2]},
      {c[1] * s[2], s[0] * s[1] * s[2] + c[0] * c[2], c[0] * s[1] * s[2] - s[0] * c[2]},
      {-s[1], s[0] * c[1], c[0] * c[1]}};
  std::array<float, 12> m{};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col)
      m[4 * row + col] = static_cast<float>(R[row][col] * scale[col]);
    m[4 * row + 3] = position[row];
  }
  return m;
}

SceneDescription parse_scene(const json& j, const std::string& source,
                             const std::string& base_folder) {
  SceneDescription scene;
  scene.source = source;
  Reader root(j, source, "");
  std::string schema;  // for editors (data/scene.schema.json); the reader has its own checks
  root.get("$schema", schema);
  if (root.has("camera")) {
    Reader c(root.raw("camera"), source, "camera");
    read_camera(c, source, scene);
  }
  if (root.has("render")) {
    Reader r(root.raw("render"), source, "render");
    read_render(r, scene);
  }
  if (root.has("lights")) {
    Reader l(root.raw("lights"), source, "lights");
    read_lights(l, source, scene);
  }
  if (root.has("simplification")) {
    Reader section(root.raw("simplification"), source, "simplification");
    read_simplification(section, scene.simplification);
  }
  if (root.has("objects")) {
    const json& list = root.raw("objects");
    if (!list.is_array()) root.fail("objects", "must be an array");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string path = "objects[" + std::to_string(i) + "]";
      Reader o(list[i], source, path);
      ObjectDescription object = read_object(o, path, i, source, base_folder, scene.simplification);
      scene.objects.push_back(std::move(object));
    }
  }
  if (root.has("instances")) {
    const json& list = root.raw("instances");
    if (!list.is_array()) root.fail("instances", "must be an array");
    for (size_t i = 0; i < list.size(); ++i) {
      Reader in(list[i], source, "instances[" + std::to_string(i) + "]");
      scene.instances.push_back(read_instance(in, scene.objects, i));
    }
  }
  root.finish();
  if (scene.objects.empty()) {
    throw InputError(source + ": the scene has no objects (\"objects\" is missing or empty)");
  }
  return scene;
}

render::PinholeCamera camera_at(const SceneDescription& scene, double frame) {
  render::PinholeCamera camera = scene.camera;
  const auto& path = scene.camera_path;
  if (path.empty()) return camera;
  size_t k = 0;
  while (k + 1 < path.size() && path[k + 1].frame <= frame) ++k;
  const CameraKey& a = path[k];
  const CameraKey& b = path[std::min(k + 1, path.size() - 1)];
  const double t =
      b.frame > a.frame ? std::clamp((frame - a.frame) / (b.frame - a.frame), 0.0, 1.0) : 0.0;
  const float w = static_cast<float>(t);
  for (int i = 0; i < 3; ++i) {
    camera.eye[i] = a.eye[i] + w * (b.eye[i] - a.eye[i]);
    camera.look_at[i] = a.look_at[i] + w * (b.look_at[i] - a.look_at[i]);
  }
  camera.vertical_fov_degrees = a.fov + w * (b.fov - a.fov);
  return camera;
}

SceneDescription load_scene(const std::string& path) {
  return load_scene(path, std::vector<std::string>{});  // scene_overrides.h: no overrides
}

namespace {
// Floats as the shortest decimal that reads back as the same float, so written scene files say
// 0.35 rather than 0.3499999940395355.
double tidy(float f) {
  char text[32];
  for (int digits = 6; digits < 10; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, static_cast<double>(f));
    if (std::strtof(text, nullptr) == f) break;
  }
  return std::strtod(text, nullptr);
}
json tidy(const std::array<float, 3>& v) {
  return json::array({tidy(v[0]), tidy(v[1]), tidy(v[2])});
}
}  // namespace

namespace {

// A simplification section with every key (the inverse of read_simplification).
json simplification_json(const SimplificationSettings& x) {
  return json{{"enabled", x.enabled},
              {"h", x.h},
              {"lambda_model",
               x.lambda_model == SimplificationSettings::LambdaModel::linear ? "linear" : "footprint"},
              {"transition", x.transition},
              {"area", x.area},
              {"depth", x.depth},
              {"coverage", x.coverage},
              {"coverage_curves", x.coverage_curves},
              {"contrast", x.contrast},
              {"occluders", x.occluders},
              {"visibility_correction", x.visibility_correction},
              {"visibility_correction_curves", x.visibility_correction_curves},
              {"lambda", x.lambda_override},
              {"patches", x.patches},
              {"patch_blend", x.patch_blend},
              {"faces_per_pixel", x.faces_per_pixel},
              {"h_blur", x.h_blur},
              {"instance_levels", x.instance_levels},
              {"max_element_faces", x.classification.max_element_faces},
              {"max_element_relative_size", x.classification.max_element_relative_size},
              {"min_aggregate_elements", x.classification.min_aggregate_elements}};
}

// Every generator's keys (the inverse of read_sagebrush and the others); null for a file.
json generator_json(const ObjectDescription& o) {
  if (const SagebrushSettings* g = o.get<SagebrushSettings>()) {
    return {{"type", "sagebrush"},
            {"seed", g->seed},
            {"leaves", g->leaves},
            {"height", tidy(g->height)},
            {"width", tidy(g->width)},
            {"leaf_length", tidy(g->leaf_length)},
            {"leaf_width", tidy(g->leaf_width)},
            {"flower_fraction", tidy(g->flower_fraction)},
            {"leaves_per_twig", g->leaves_per_twig},
            {"cards", g->cards}};
  }
  if (const TerrainSettings* g = o.get<TerrainSettings>()) {
    return {{"type", "terrain"},         {"seed", g->seed},
            {"size", tidy(g->size)},     {"resolution", g->resolution},
            {"height", tidy(g->height)}, {"flat_radius", tidy(g->flat_radius)}};
  }
  if (const GrassSettings* g = o.get<GrassSettings>()) {
    return {{"type", "grass"},
            {"seed", g->seed},
            {"blades", g->blades},
            {"size", tidy(g->size)},
            {"height", tidy(g->height)},
            {"width", tidy(g->width)},
            {"seed_head_fraction", tidy(g->seed_head_fraction)},
            {"patches", g->patches}};
  }
  if (const FurballSettings* g = o.get<FurballSettings>()) {
    return {{"type", "furball"},
            {"seed", g->seed},
            {"hairs", g->hairs},
            {"radius", tidy(g->radius)},
            {"hair_length", tidy(g->hair_length)},
            {"hair_width", tidy(g->hair_width)},
            {"rings", g->rings},
            {"segments", g->segments}};
  }
  if (const RockSettings* g = o.get<RockSettings>()) {
    return {{"type", "rock"},          {"seed", g->seed},   {"radius", tidy(g->radius)},
            {"segments", g->segments}, {"rings", g->rings}, {"roughness", tidy(g->roughness)},
            {"color", tidy(g->color)}};
  }
  return nullptr;
}

json motion_json(const MotionDescription& m) {
  return {{"velocity", tidy(m.velocity)}, {"spin", tidy(m.spin)}};
}

// The keys written are those to_json writes (the lens and motion only when they do something)
// or, with `complete`, every key the reader reads, defaults included.
json camera_json(const SceneDescription& s, bool complete) {
  json camera = {{"eye", tidy(s.camera.eye)},
                 {"look_at", tidy(s.camera.look_at)},
                 {"up", tidy(s.camera.up)},
                 {"fov", tidy(s.camera.vertical_fov_degrees)}};
  if (complete || s.lens.blurs() || s.lens.focus_distance > 0) {
    camera["lens_radius"] = tidy(s.lens.lens_radius);
    camera["focus_distance"] = tidy(s.lens.focus_distance);
    camera["shutter"] = json::array({tidy(s.lens.shutter_open), tidy(s.lens.shutter_close)});
    camera["velocity"] = tidy(s.lens.velocity);
  }
  if (!s.camera_path.empty()) {
    json path = json::array();
    for (const CameraKey& k : s.camera_path) {
      path.push_back({{"frame", k.frame},
                      {"eye", tidy(k.eye)},
                      {"look_at", tidy(k.look_at)},
                      {"fov", tidy(k.fov)}});
    }
    camera["path"] = path;
  }
  return camera;
}

json render_json(const SceneDescription& s, bool complete) {
  json render = {{"width", s.camera.width},
                 {"height", s.camera.height},
                 {"spp", s.render.samples_per_axis * s.render.samples_per_axis},
                 {"seed", s.render.seed},
                 {"shadows", s.render.shadows},
                 {"sky_samples", s.render.sky_samples},
                 {"bvh_quality", render::bvh_quality_name(s.render.bvh_quality)}};
  if (complete) render["threads"] = s.render.threads;
  return render;
}

// A file path made absolute, so that a scene written elsewhere still names the same file.
std::string absolute(const std::string& path) {
  return std::filesystem::absolute(path).lexically_normal().string();
}

json object_json(const ObjectDescription& o, bool complete) {
  json object = {{"name", o.name},
                 {"color", tidy(o.color)},
                 {"position", tidy(o.position)},
                 {"scale", tidy(o.scale)},
                 {"simplify", o.simplify},
                 {"order_seed", o.order_seed},
                 {"smooth", o.smooth},
                 {"crease_angle", tidy(static_cast<float>(o.crease_angle))}};
  const auto path = [&](const std::string& p) { return complete ? absolute(p) : p; };
  if (const MeshSource* m = o.get<MeshSource>()) object["mesh"] = path(m->path);
  if (const ElementsSource* e = o.get<ElementsSource>()) object["elements"] = path(e->path);
  if (const CurvesSource* c = o.get<CurvesSource>()) object["curves"] = path(c->path);
  if (complete || o.motion.moves()) object["motion"] = motion_json(o.motion);
  if (o.simplification) object["simplification"] = simplification_json(*o.simplification);
  const json generator = generator_json(o);
  if (!generator.is_null()) object["generator"] = generator;
  return object;
}

json scene_json(const SceneDescription& s, bool complete) {
  json j;
  j["camera"] = camera_json(s, complete);
  j["render"] = render_json(s, complete);
  j["lights"] = {{"sun",
                  {{"direction", tidy(s.lighting.sun_direction)},
                   {"irradiance", tidy(s.lighting.sun_irradiance)}}},
                 {"sky", {{"radiance", tidy(s.lighting.sky_radiance)}}}};
  j["simplification"] = simplification_json(s.simplification);
  j["objects"] = json::array();
  for (const auto& o : s.objects) j["objects"].push_back(object_json(o, complete));
  if (!s.instances.empty()) {
    j["instances"] = json::array();
    for (const InstanceDescription& i : s.instances) {
      json transform = json::array();
      for (float x : i.transform) transform.push_back(tidy(x));
      json instance = {
          {"name", i.name}, {"object", s.objects.at(i.object).name}, {"transform", transform}};
      if (complete || i.motion.moves()) instance["motion"] = motion_json(i.motion);
      j["instances"].push_back(instance);
    }
  }
  return j;
}

}  // namespace

json to_json(const SceneDescription& s) { return scene_json(s, false); }

json resolved_json(const SceneDescription& s) { return scene_json(s, true); }

}  // namespace thicket::hybrid
