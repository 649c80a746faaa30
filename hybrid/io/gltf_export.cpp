#include "hybrid/io/gltf_export.h"

#include <tiny_gltf.h>

// GCC 12 sees Eigen's fixed-size SVD copies as maybe uninitialized once inlined (a false
// positive, as in meshlod/CMakeLists.txt's OpenMesh note).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/LU>  // determinant()
#include <Eigen/SVD>
#pragma GCC diagnostic pop
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <unordered_map>

#include "files/atomic_file.h"
#include "hybrid/diagnostics.h"
#include "hybrid/input_error.h"

namespace thicket::hybrid {
namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// The double whose shortest decimal form is the float's: a matrix entry 0.3f is written "0.3",
// not "0.30000001192092896", and reads back as the same float.
double tidy(float f) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text - 1, f).ptr;
  *end = '\0';
  return std::strtod(text, nullptr);
}

tinygltf::Value to_value(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::boolean:
      return tinygltf::Value(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned: {
      const double d = j.get<double>();
      if (std::abs(d) < 2147483647.0) return tinygltf::Value(j.get<int>());
      return tinygltf::Value(d);
    }
    case nlohmann::json::value_t::number_float:
      return tinygltf::Value(j.get<double>());
    case nlohmann::json::value_t::string:
      return tinygltf::Value(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      tinygltf::Value::Array a;
      for (const auto& e : j) a.push_back(to_value(e));
      return tinygltf::Value(std::move(a));
    }
    case nlohmann::json::value_t::object: {
      tinygltf::Value::Object o;
      for (auto it = j.begin(); it != j.end(); ++it) o[it.key()] = to_value(it.value());
      return tinygltf::Value(std::move(o));
    }
    default:
      return tinygltf::Value();
  }
}

// A part's vertices as glTF wants them: one value of every attribute per vertex.
struct PrimitiveData {
  std::vector<float> positions, normals, texcoords, colors;
  std::vector<uint32_t> indices;
};

struct ColorKey {
  uint32_t vertex;
  uint32_t rgb[3];
  bool operator==(const ColorKey& o) const {
    return vertex == o.vertex && std::equal(rgb, rgb + 3, o.rgb);
  }
};
struct ColorKeyHash {
  size_t operator()(const ColorKey& k) const {
    uint64_t h = k.vertex * 0x9E3779B97F4A7C15ull;
    for (uint32_t c : k.rgb) h = (h ^ c) * 0xBF58476D1CE4E5B9ull;
    return static_cast<size_t>(h ^ (h >> 31));
  }
};

uint32_t bits(float f) {
  uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}

PrimitiveData primitive_data(const SimplifiedPart& p, const std::array<float, 3>& color,
                             size_t& clamped, bool& dropped_normals) {
  const size_t vertices = p.positions.size() / 3, faces = p.indices.size() / 3;
  const bool face_colors = p.face_colors.size() == 3 * faces && faces > 0;
  const bool vertex_colors = !face_colors && p.vertex_colors.size() == 3 * vertices;
  bool normals = p.vertex_normals.size() == 3 * vertices;
  const bool texcoords = p.texcoords.size() == 2 * vertices;
  PrimitiveData d;
  // Corner k of face f takes vertex (v, its colour); a vertex whose faces disagree on the colour
  // is split, one copy per colour, so that no face's colour bleeds into its neighbour's.
  std::unordered_map<ColorKey, uint32_t, ColorKeyHash> made;
  made.reserve(face_colors ? 3 * faces : 0);
  std::vector<uint32_t> plain(face_colors ? 0 : vertices, UINT32_MAX);
  auto emit = [&](uint32_t v, const float* c) {
    const auto index = static_cast<uint32_t>(d.positions.size() / 3);
    d.positions.insert(d.positions.end(), &p.positions[3 * size_t{v}],
                       &p.positions[3 * size_t{v}] + 3);
    if (normals) {
      const float* n = &p.vertex_normals[3 * size_t{v}];
      const double len = std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
      if (!(len > 1e-20) || !std::isfinite(len)) normals = false;
      for (int a = 0; a < 3; ++a) d.normals.push_back(static_cast<float>(n[a] / len));
    }
    if (texcoords) {
      d.texcoords.push_back(p.texcoords[2 * size_t{v}]);
      d.texcoords.push_back(1.f - p.texcoords[2 * size_t{v} + 1]);  // glTF's v runs down
    }
    for (int a = 0; a < 3; ++a) {
      const float x = std::isfinite(c[a]) ? c[a] : 0.f;
      const float y = std::clamp(x, 0.f, 1.f);
      clamped += y != c[a];
      d.colors.push_back(y);
    }
    return index;
  };
  d.indices.reserve(p.indices.size());
  for (size_t f = 0; f < faces; ++f) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = p.indices[3 * f + k];
      if (face_colors) {
        const float* c = &p.face_colors[3 * f];
        const ColorKey key{v, {bits(c[0]), bits(c[1]), bits(c[2])}};
        auto it = made.find(key);
        d.indices.push_back(it != made.end() ? it->second : made[key] = emit(v, c));
      } else {
        if (plain[v] == UINT32_MAX) {
          plain[v] = emit(v, vertex_colors ? &p.vertex_colors[3 * size_t{v}] : color.data());
        }
        d.indices.push_back(plain[v]);
      }
    }
  }
  if (!normals) {
    dropped_normals = dropped_normals || !d.normals.empty();
    d.normals.clear();
  }
  if (!texcoords) d.texcoords.clear();
  return d;
}

}  // namespace

struct GltfWriter::Impl {
  tinygltf::Model model;
  std::vector<std::array<double, 6>> mesh_bounds;  // per mesh: min xyz, max xyz
  std::array<double, 6> world{
      std::numeric_limits<double>::infinity(),  std::numeric_limits<double>::infinity(),
      std::numeric_limits<double>::infinity(),  -std::numeric_limits<double>::infinity(),
      -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  bool has_camera = false;
  render::PinholeCamera camera;
  size_t curve_segments = 0;
  int material = -1;

  std::vector<unsigned char>& buffer() { return model.buffers[0].data; }

  // Appends `bytes` as a buffer view (4-byte aligned, as every accessor's component needs).
  int add_view(const void* bytes, size_t size, int target) {
    std::vector<unsigned char>& b = buffer();
    b.resize((b.size() + 3) / 4 * 4, 0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = b.size();
    view.byteLength = size;
    view.target = target;
    const auto* p = static_cast<const unsigned char*>(bytes);
    b.insert(b.end(), p, p + size);
    model.bufferViews.push_back(view);
    return static_cast<int>(model.bufferViews.size() - 1);
  }

  int add_floats(const std::vector<float>& values, int type, int width, bool bounds = false) {
    tinygltf::Accessor a;
    a.bufferView =
        add_view(values.data(), values.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = type;
    a.count = values.size() / static_cast<size_t>(width);
    if (bounds) {
      // Exact doubles of the floats: glTF-Validator compares them with the data.
      a.minValues.assign(static_cast<size_t>(width), std::numeric_limits<double>::infinity());
      a.maxValues.assign(static_cast<size_t>(width), -std::numeric_limits<double>::infinity());
      for (size_t i = 0; i < values.size(); ++i) {
        const size_t c = i % static_cast<size_t>(width);
        a.minValues[c] = std::min<double>(a.minValues[c], values[i]);
        a.maxValues[c] = std::max<double>(a.maxValues[c], values[i]);
      }
    }
    model.accessors.push_back(a);
    return static_cast<int>(model.accessors.size() - 1);
  }

  int add_indices(const std::vector<uint32_t>& indices, size_t vertices) {
    tinygltf::Accessor a;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = indices.size();
    // 16-bit indices when they fit: 65535 is the primitive restart value glTF reserves.
    if (vertices < 65535) {
      std::vector<uint16_t> small(indices.begin(), indices.end());
      a.bufferView = add_view(small.data(), small.size() * 2, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
      a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    } else {
      a.bufferView =
          add_view(indices.data(), indices.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
      a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    }
    model.accessors.push_back(a);
    return static_cast<int>(model.accessors.size() - 1);
  }

  int albedo_material() {
    if (material >= 0) return material;
    tinygltf::Material m;
    m.name = "thicket albedo (COLOR_0)";
    m.pbrMetallicRoughness.baseColorFactor = {1, 1, 1, 1};
    m.pbrMetallicRoughness.metallicFactor = 0;
    m.pbrMetallicRoughness.roughnessFactor = 1;
    // Aggregates are thin elements (leaves, blades) seen from both sides; thicket's renderer
    // culls no back faces either.
    m.doubleSided = true;
    model.materials.push_back(m);
    return material = static_cast<int>(model.materials.size() - 1);
  }
};

GltfWriter::GltfWriter() : impl_(std::make_unique<Impl>()) {
  tinygltf::Model& m = impl_->model;
  m.asset.version = "2.0";
  m.asset.generator = "thicket";
  m.buffers.emplace_back();
  m.scenes.emplace_back();
  m.defaultScene = 0;
}

GltfWriter::~GltfWriter() = default;

size_t GltfWriter::curve_segments() const { return impl_->curve_segments; }

size_t GltfWriter::add_mesh(const std::string& name,
                            const std::vector<const SimplifiedPart*>& parts,
                            const std::array<float, 3>& color, const nlohmann::json& extras) {
  Impl& w = *impl_;
  tinygltf::Mesh mesh;
  mesh.name = name;
  std::array<double, 6> bounds = w.world;  // starts empty (+inf, -inf)
  size_t clamped = 0;
  bool dropped_normals = false;
  for (const SimplifiedPart* p : parts) {
    if (p->kind == SimplifiedPart::Kind::kOccluders) continue;
    w.curve_segments += p->curve_indices.size();
    if (p->indices.empty()) continue;
    const PrimitiveData d = primitive_data(*p, color, clamped, dropped_normals);
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.material = w.albedo_material();
    prim.attributes["POSITION"] = w.add_floats(d.positions, TINYGLTF_TYPE_VEC3, 3, true);
    const tinygltf::Accessor& x = w.model.accessors.back();
    for (int a = 0; a < 3; ++a) {
      bounds[a] = std::min(bounds[a], x.minValues[a]);
      bounds[3 + a] = std::max(bounds[3 + a], x.maxValues[a]);
    }
    if (!d.normals.empty())
      prim.attributes["NORMAL"] = w.add_floats(d.normals, TINYGLTF_TYPE_VEC3, 3);
    if (!d.texcoords.empty()) {
      prim.attributes["TEXCOORD_0"] = w.add_floats(d.texcoords, TINYGLTF_TYPE_VEC2, 2);
    }
    prim.attributes["COLOR_0"] = w.add_floats(d.colors, TINYGLTF_TYPE_VEC3, 3);
    prim.indices = w.add_indices(d.indices, d.positions.size() / 3);
    mesh.primitives.push_back(std::move(prim));
  }
  if (clamped > 0) {
    note(name + ": " + std::to_string(clamped) +
         " colour components outside [0, 1] are clamped (glTF's COLOR_0 holds [0, 1])");
  }
  if (dropped_normals)
    note(name + ": vertex normals of zero length: the mesh is written without NORMAL");
  if (mesh.primitives.empty()) return SIZE_MAX;  // nothing glTF can hold (curves only)
  if (!extras.is_null()) mesh.extras = to_value(extras);
  w.model.meshes.push_back(std::move(mesh));
  w.mesh_bounds.push_back(bounds);
  return w.model.meshes.size() - 1;
}

namespace {

// A column-major glTF matrix of a linear part (row-major 3x3 in l) and a translation.
std::vector<double> gltf_matrix(const float* l, const float* t) {
  return {tidy(l[0]), tidy(l[3]), tidy(l[6]), 0, tidy(l[1]), tidy(l[4]), tidy(l[7]), 0,
          tidy(l[2]), tidy(l[5]), tidy(l[8]), 0, tidy(t[0]), tidy(t[1]), tidy(t[2]), 1};
}

// glTF node matrices must be decomposable into translation, rotation and scale: orthogonal
// columns. A sheared linear part L is split by its singular value decomposition L = U S V^T
// (U and V rotations, S a diagonal scale, its signs taking any reflection) into a parent node
// T U S and a child node V^T, whose product is the transform.
bool has_orthogonal_columns(const std::array<float, 12>& m) {
  for (int a = 0; a < 3; ++a) {
    for (int b = a + 1; b < 3; ++b) {
      double dot = 0, na = 0, nb = 0;
      for (int r = 0; r < 3; ++r) {
        dot += double(m[4 * r + a]) * m[4 * r + b];
        na += double(m[4 * r + a]) * m[4 * r + a];
        nb += double(m[4 * r + b]) * m[4 * r + b];
      }
      // 1e-6: a rotation composed in floats (compose_transform) is orthogonal to about 1e-7.
      if (std::abs(dot) > 1e-6 * std::sqrt(na * nb)) return false;
    }
  }
  return true;
}

}  // namespace

void GltfWriter::add_node(const std::string& name, size_t mesh, const std::array<float, 12>& m,
                          const nlohmann::json& extras) {
  Impl& w = *impl_;
  tinygltf::Node node;
  node.name = name;
  const std::array<float, 12> identity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  const bool turned = m[0] != 1 || m[1] != 0 || m[2] != 0 || m[4] != 0 || m[5] != 1 || m[6] != 0 ||
                      m[8] != 0 || m[9] != 0 || m[10] != 1;
  const float translation[3] = {m[3], m[7], m[11]};
  std::optional<tinygltf::Node> sheared;  // the child carrying V^T and the mesh
  if (!turned && m != identity) {
    node.translation = {tidy(m[3]), tidy(m[7]), tidy(m[11])};  // shorter than a matrix
  } else if (m != identity && has_orthogonal_columns(m)) {
    const float l[9] = {m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]};
    node.matrix = gltf_matrix(l, translation);
  } else if (m != identity) {
    Eigen::Matrix3d l;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) l(r, c) = m[4 * r + c];
    }
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(l, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d u = svd.matrixU(), v = svd.matrixV();
    Eigen::Vector3d s = svd.singularValues();
#pragma GCC diagnostic pop
    if (u.determinant() < 0) u.col(2) *= -1, s(2) *= -1;
    if (v.determinant() < 0) v.col(2) *= -1, s(2) *= -1;
    float parent[9], child[9];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        parent[3 * r + c] = static_cast<float>(u(r, c) * s(c));
        child[3 * r + c] = static_cast<float>(v(c, r));
      }
    }
    node.matrix = gltf_matrix(parent, translation);
    sheared.emplace();
    sheared->name = name + " (shear)";
    const float none[3] = {0, 0, 0};
    sheared->matrix = gltf_matrix(child, none);
  }
  tinygltf::Node& shows = sheared ? *sheared : node;
  if (mesh != SIZE_MAX) {
    shows.mesh = static_cast<int>(mesh);
    const std::array<double, 6>& b = w.mesh_bounds.at(mesh);
    for (int corner = 0; corner < 8; ++corner) {
      const double p[3] = {b[(corner & 1) ? 3 : 0], b[(corner & 2) ? 4 : 1],
                           b[(corner & 4) ? 5 : 2]};
      for (int r = 0; r < 3; ++r) {
        const double x = m[4 * r] * p[0] + m[4 * r + 1] * p[1] + m[4 * r + 2] * p[2] + m[4 * r + 3];
        w.world[r] = std::min(w.world[r], x);
        w.world[3 + r] = std::max(w.world[3 + r], x);
      }
    }
  }
  if (!extras.is_null()) node.extras = to_value(extras);
  if (sheared) node.children.push_back(static_cast<int>(w.model.nodes.size() + 1));
  w.model.nodes.push_back(std::move(node));
  w.model.scenes[0].nodes.push_back(static_cast<int>(w.model.nodes.size() - 1));
  if (sheared) w.model.nodes.push_back(std::move(*sheared));
}

void GltfWriter::set_camera(const render::PinholeCamera& camera) {
  impl_->has_camera = true;
  impl_->camera = camera;
}

uint64_t glb_bytes(uint64_t json_bytes, uint64_t bin_bytes) {
  const auto padded = [](uint64_t n) { return (n + 3) / 4 * 4; };
  return 12 + 8 + padded(json_bytes) + (bin_bytes > 0 ? 8 + padded(bin_bytes) : 0);
}

namespace {

void refuse_glb_of(const std::string& path, uint64_t bytes, uint64_t bin_bytes) {
  if (bytes > kGlbMaxBytes) {
    throw InputError(path + ": the .glb would be " + std::to_string(bytes) + " bytes (" +
                     std::to_string(bin_bytes) + " of geometry), more than the " +
                     std::to_string(kGlbMaxBytes) +
                     " its uint32 lengths can hold: simplify further or write fewer objects");
  }
}

}  // namespace

void check_glb_size(const std::string& path, uint64_t json_bytes, uint64_t bin_bytes) {
  refuse_glb_of(path, glb_bytes(json_bytes, bin_bytes), bin_bytes);
}

void GltfWriter::write(const std::string& path) const {
  const std::string ext = lower_extension(path);
  if (ext != ".gltf" && ext != ".glb") {
    throw InputError(path + ": output must be .gltf or .glb (got '" + ext + "')");
  }
  // The geometry alone may be too much for a .glb: said before it is copied and serialized.
  const size_t bin = impl_->model.buffers.empty() ? 0 : impl_->model.buffers[0].data.size();
  if (ext == ".glb") check_glb_size(path, 0, bin);
  tinygltf::Model model =
      impl_->model;  // the camera is placed now, when the scene's extent is known
  if (impl_->has_camera) {
    const render::PinholeCamera& c = impl_->camera;
    const render::CameraFrame f = render::camera_frame(c);
    tinygltf::Camera camera;
    camera.type = "perspective";
    camera.name = "camera";
    camera.perspective.yfov = c.vertical_fov_degrees * (3.14159265358979323846 / 180.0);
    camera.perspective.aspectRatio = double(c.width) / c.height;
    // The depth range: everything written, seen from the eye (glTF needs a finite zfar > znear).
    double far = 0;
    const auto& b = impl_->world;
    if (b[0] <= b[3]) {
      for (int corner = 0; corner < 8; ++corner) {
        const double p[3] = {b[(corner & 1) ? 3 : 0], b[(corner & 2) ? 4 : 1],
                             b[(corner & 4) ? 5 : 2]};
        const double dx = p[0] - c.eye[0], dy = p[1] - c.eye[1], dz = p[2] - c.eye[2];
        far = std::max(far, std::sqrt(dx * dx + dy * dy + dz * dz));
      }
    }
    camera.perspective.zfar = std::max(2 * far, 1e-3);
    camera.perspective.znear = camera.perspective.zfar * 1e-5;
    model.cameras.push_back(camera);
    tinygltf::Node node;
    node.name = "camera";
    node.camera = 0;
    // Columns: the camera's right, up and backward axes (glTF cameras look down -z), then the eye.
    node.matrix = {tidy(f.right[0]),    tidy(f.right[1]),    tidy(f.right[2]),    0,
                   tidy(f.up[0]),       tidy(f.up[1]),       tidy(f.up[2]),       0,
                   tidy(-f.forward[0]), tidy(-f.forward[1]), tidy(-f.forward[2]), 0,
                   tidy(c.eye[0]),      tidy(c.eye[1]),      tidy(c.eye[2]),      1};
    model.nodes.push_back(node);
    model.scenes[0].nodes.push_back(static_cast<int>(model.nodes.size() - 1));
  }
  if (model.buffers[0].data.empty()) {
    model.buffers.clear();  // a buffer of zero bytes is not valid glTF
  } else {
    model.buffers[0].data.resize((model.buffers[0].data.size() + 3) / 4 * 4, 0);
  }
  tinygltf::TinyGLTF writer;
  std::ostringstream out;
  if (!writer.WriteGltfSceneToStream(&model, out, false, ext == ".glb")) {
    throw std::runtime_error(path + ": tinygltf could not serialize the glTF");
  }
  // With the JSON: tinygltf would write lengths cut to 32 bits, a file no reader can follow.
  if (ext == ".glb") refuse_glb_of(path, static_cast<uint64_t>(out.tellp()), bin);
  files::write_file_atomically(path, out.str());
}

void write_gltf(const std::string& path, const std::vector<const SimplifiedPart*>& parts,
                const std::array<float, 3>& color, const nlohmann::json& extras) {
  GltfWriter writer;
  const size_t mesh =
      writer.add_mesh(std::filesystem::path(path).stem().string(), parts, color, extras);
  if (mesh == SIZE_MAX) throw InputError(path + ": nothing to write: no triangles were kept");
  writer.add_node(std::filesystem::path(path).stem().string(), mesh,
                  {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0});
  writer.write(path);
}

bool is_gltf_path(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".gltf" || ext == ".glb";
}

}  // namespace thicket::hybrid
