#include "hybrid/io/gltf_import.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>

#include "hybrid/diagnostics.h"
#include "hybrid/input_error.h"
#include "stochastic/contrast.h"

namespace thicket::hybrid {
namespace {

// A column-major 4x4 affine matrix, as glTF stores node matrices.
using Mat4 = std::array<double, 16>;
constexpr Mat4 kIdentity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 c{};
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a[4 * k + row] * b[4 * col + k];
      c[4 * col + row] = s;
    }
  }
  return c;
}

// T * R * S (glTF's node TRS), rotation a unit quaternion (x, y, z, w).
Mat4 trs(const std::array<double, 3>& t, std::array<double, 4> q, const std::array<double, 3>& s) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& c : q) c /= n;
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  const double r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),
                       2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                       2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y)};
  Mat4 m{};
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row) m[4 * col + row] = r[3 * col + row] * s[col];
  }
  m[12] = t[0], m[13] = t[1], m[14] = t[2], m[15] = 1;
  return m;
}

std::array<double, 12> row_major_3x4(const Mat4& m) {
  return {m[0], m[4], m[8], m[12], m[1], m[5], m[9], m[13], m[2], m[6], m[10], m[14]};
}

// The file's bytes, read whole (glTF buffers are addressed by offset, so nothing streams).
std::vector<unsigned char> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path + ": cannot read the file");
  return bytes;
}

uint32_t u32_at(const std::vector<unsigned char>& b, size_t offset) {
  uint32_t v;
  std::memcpy(&v, b.data() + offset, 4);  // GLB is little-endian, as are x86-64 and aarch64
  return v;
}

// The GLB container's header and chunk lengths, checked before tinygltf reads them.
void check_glb(const std::string& path, const std::vector<unsigned char>& b) {
  if (b.size() < 20) throw InputError(path + ": truncated GLB header");
  if (u32_at(b, 4) != 2) {
    throw InputError(path + ": GLB version " + std::to_string(u32_at(b, 4)) + " (expected 2)");
  }
  const size_t length = u32_at(b, 8), json_length = u32_at(b, 12);
  if (length > b.size()) {
    throw InputError(path + ": the GLB header says " + std::to_string(length) +
                     " bytes, the file has " + std::to_string(b.size()));
  }
  if (length < 20) {  // before length - 20 below
    throw InputError(path + ": the GLB header says " + std::to_string(length) +
                     " bytes, less than its own 20-byte header");
  }
  if (u32_at(b, 16) != 0x4E4F534Au) throw InputError(path + ": the first GLB chunk is not JSON");
  if (json_length > length - 20) throw InputError(path + ": the GLB JSON chunk is truncated");
  const size_t bin_header = 20 + size_t{json_length};
  if (bin_header + 8 <= length) {
    const size_t bin_length = u32_at(b, bin_header);
    if (bin_length > length - bin_header - 8) {
      throw InputError(path + ": the GLB binary chunk is truncated");
    }
  }
}

// tinygltf's file access: paths as written (no shell expansion), images never decoded (thicket
// takes geometry and base colours only, and a hostile image should not reach a decoder).
bool file_exists(const std::string& name, void*) {
  std::error_code ec;
  return std::filesystem::is_regular_file(name, ec);
}
std::string expand_nothing(const std::string& name, void*) { return name; }
bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& name,
                     void*) {
  std::ifstream in(name, std::ios::binary);
  if (!in) {
    if (err) *err += "cannot open '" + name + "'\n";
    return false;
  }
  out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}
bool write_nothing(std::string*, const std::string&, const std::vector<unsigned char>&, void*) {
  return false;
}
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}

std::string trimmed(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  for (char& c : s) {
    if (c == '\n') c = ';';
  }
  return s;
}

tinygltf::Model parse(const std::string& path) {
  const std::vector<unsigned char> bytes = read_bytes(path);
  if (bytes.size() > std::numeric_limits<unsigned int>::max()) {
    throw InputError(path + ": larger than 4 GB, which tinygltf cannot read");
  }
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&skip_image, nullptr);
  loader.SetFsCallbacks({&file_exists, &expand_nothing, &read_whole_file, &write_nothing, nullptr});
  tinygltf::Model model;
  std::string err, warn;
  const std::string base = std::filesystem::path(path).parent_path().string();
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  bool ok;
  if (binary) {
    check_glb(path, bytes);
    ok = loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                     static_cast<unsigned int>(bytes.size()), base);
  } else {
    ok =
        loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                   static_cast<unsigned int>(bytes.size()), base);
  }
  if (!ok) {
    // tinygltf's messages, said in the terms of the file.
    // tinygltf sometimes says why only in its warnings (an unknown required extension, ...).
    std::string problem = !err.empty()    ? trimmed(err)
                          : !warn.empty() ? "not a readable glTF file: " + trimmed(warn)
                                          : "not a readable glTF file";
    const std::string json_error = "[json.exception.parse_error.101] ";
    if (const size_t at = problem.find(json_error); at != std::string::npos) {
      problem = "bad JSON: " + problem.substr(at + json_error.size());
    } else if (problem.find("File size mismatch") != std::string::npos) {
      problem = "a buffer is too short for its byteLength (" + problem + ")";
    }
    throw InputError(path + ": " + problem);
  }
  return model;
}

// One accessor's elements, bounds-checked against its buffer view and buffer once, so that
// reading element i component c is always in range.
class AccessorReader {
 public:
  AccessorReader(const tinygltf::Model& model, int index, const std::string& what,
                 const std::string& path) {
    auto fail = [&](const std::string& problem) -> void {
      throw InputError(path + ": " + what + ": " + problem);
    };
    if (index < 0 || static_cast<size_t>(index) >= model.accessors.size()) {
      fail("accessor " + std::to_string(index) + " out of range (the file has " +
           std::to_string(model.accessors.size()) + ")");
    }
    const tinygltf::Accessor& a = model.accessors[index];
    const std::string name = "accessor " + std::to_string(index);
    if (a.sparse.isSparse) fail(name + " is sparse, which thicket does not read");
    components_ = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
    component_size_ = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType));
    if (components_ <= 0 || component_size_ <= 0 ||
        a.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE) {
      fail(name + " has an unknown type or component type");
    }
    type_ = a.componentType;
    normalized_ = a.normalized;
    count_ = a.count;
    // Without a view, glTF's accessor is all zeros (a base for sparse values, which thicket does
    // not read); its count would then size arrays that no byte of the file bounds.
    if (a.bufferView < 0) fail(name + " has no buffer view");
    if (static_cast<size_t>(a.bufferView) >= model.bufferViews.size()) {
      fail(name + ": buffer view " + std::to_string(a.bufferView) + " out of range");
    }
    const tinygltf::BufferView& v = model.bufferViews[a.bufferView];
    if (v.buffer < 0 || static_cast<size_t>(v.buffer) >= model.buffers.size()) {
      fail("buffer view " + std::to_string(a.bufferView) + ": buffer " + std::to_string(v.buffer) +
           " out of range");
    }
    const std::vector<unsigned char>& data = model.buffers[v.buffer].data;
    if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset) {
      fail("buffer view " + std::to_string(a.bufferView) + " reaches past its buffer (" +
           std::to_string(data.size()) + " bytes): the buffer is too short");
    }
    const size_t element = static_cast<size_t>(components_) * static_cast<size_t>(component_size_);
    stride_ = v.byteStride ? v.byteStride : element;
    if (stride_ < element)
      fail(name + ": byte stride " + std::to_string(stride_) + " < element size");
    if (count_ > 0) {
      const size_t limit = v.byteLength;
      const bool fits = a.byteOffset <= limit && element <= limit - a.byteOffset &&
                        (count_ - 1) <= (limit - a.byteOffset - element) / stride_;
      if (!fits) {
        fail(name + " (" + std::to_string(count_) + " elements) reaches past buffer view " +
             std::to_string(a.bufferView) + " (" + std::to_string(limit) + " bytes)");
      }
    }
    base_ = data.data() + v.byteOffset + a.byteOffset;
  }

  size_t count() const { return count_; }
  int components() const { return components_; }
  int component_type() const { return type_; }
  bool normalized() const { return normalized_; }

  // Component c of element i as a number: normalized integers mapped to [0, 1] or [-1, 1] as
  // glTF defines them, other integers as they are.
  double get(size_t i, int c) const {
    if (!base_) return 0;
    const unsigned char* p = base_ + i * stride_ + static_cast<size_t>(c) * component_size_;
    switch (type_) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT:
        return load<float>(p);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return scaled(load<uint8_t>(p), 255.0);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return scaled(load<uint16_t>(p), 65535.0);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        return load<uint32_t>(p);
      case TINYGLTF_COMPONENT_TYPE_BYTE:
        return signed_scaled(load<int8_t>(p), 127.0);
      case TINYGLTF_COMPONENT_TYPE_SHORT:
        return signed_scaled(load<int16_t>(p), 32767.0);
      default:
        return load<int32_t>(p);
    }
  }

 private:
  template <typename T>
  static T load(const unsigned char* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  double scaled(double v, double max) const { return normalized_ ? v / max : v; }
  double signed_scaled(double v, double max) const {
    return normalized_ ? std::max(v / max, -1.0) : v;
  }

  const unsigned char* base_ = nullptr;
  size_t stride_ = 0, count_ = 0;
  int components_ = 0, component_size_ = 0, type_ = 0;
  bool normalized_ = false;
};

std::string mesh_label(const tinygltf::Model& model, size_t m) {
  const std::string& name = model.meshes[m].name;
  return "mesh " + std::to_string(m) + (name.empty() ? "" : " ('" + name + "')");
}

// The accessor `attribute` of a primitive, or -1.
int attribute(const tinygltf::Primitive& p, const char* name) {
  auto it = p.attributes.find(name);
  return it == p.attributes.end() ? -1 : it->second;
}

std::array<double, 4> base_color(const tinygltf::Model& model, int material,
                                 const std::string& what, const std::string& path) {
  if (material < 0) return {1, 1, 1, 1};
  if (static_cast<size_t>(material) >= model.materials.size()) {
    throw InputError(path + ": " + what + ": material " + std::to_string(material) +
                     " out of range");
  }
  const std::vector<double>& f = model.materials[material].pbrMetallicRoughness.baseColorFactor;
  if (f.size() != 4)
    throw InputError(path + ": material " + std::to_string(material) +
                     ": baseColorFactor must have 4 numbers");
  return {f[0], f[1], f[2], f[3]};
}

// The running totals of what the file asks for, checked against kGltfMaxVertices and
// kGltfMaxTriangles before each allocation they size.
struct Totals {
  uint64_t read_vertices = 0, read_triangles = 0;      // the meshes, each once
  uint64_t placed_vertices = 0, placed_triangles = 0;  // every instance of them

  static std::string over(uint64_t vertices, uint64_t triangles) {
    return std::to_string(vertices) + " vertices and " + std::to_string(triangles) +
           " triangles, more than thicket reads (" + std::to_string(kGltfMaxVertices) +
           " vertices, " + std::to_string(kGltfMaxTriangles) + " triangles)";
  }
  // Before reading a primitive of `vertices` and `triangles`.
  void read(uint64_t vertices, uint64_t triangles, const std::string& what,
            const std::string& path) {
    if (vertices > kGltfMaxVertices - read_vertices ||
        triangles > kGltfMaxTriangles - read_triangles) {
      throw InputError(path + ": " + what + " brings the meshes to " +
                       over(read_vertices + vertices, read_triangles + triangles));
    }
    read_vertices += vertices, read_triangles += triangles;
  }
  // Before placing `instances` copies of `mesh`.
  void place(uint64_t instances, const TriangleSoup& mesh, const std::string& what,
             const std::string& path) {
    const uint64_t v = mesh.vertex_count(), t = mesh.face_count();
    const bool fits = (v == 0 || instances <= (kGltfMaxVertices - placed_vertices) / v) &&
                      (t == 0 || instances <= (kGltfMaxTriangles - placed_triangles) / t);
    if (!fits) {
      // The totals in long double: they may not fit 64 bits (or only just).
      const auto total = [&](uint64_t placed, uint64_t each) {
        const long double n = static_cast<long double>(placed) +
                              static_cast<long double>(each) * static_cast<long double>(instances);
        char text[48];
        std::snprintf(text, sizeof text, "%.0Lf", n);
        return std::string(text);
      };
      const std::string copies =
          instances == 1 ? "a mesh of " : std::to_string(instances) + " instances of a mesh of ";
      throw InputError(path + ": " + what + ": " + copies + std::to_string(v) + " vertices and " +
                       std::to_string(t) + " triangles " + (instances == 1 ? "brings" : "bring") +
                       " the scene to " + total(placed_vertices, v) + " vertices and " +
                       total(placed_triangles, t) +
                       " triangles once placed, more than thicket reads (" +
                       std::to_string(kGltfMaxVertices) + " vertices, " +
                       std::to_string(kGltfMaxTriangles) + " triangles)");
    }
    placed_vertices += instances * v, placed_triangles += instances * t;
  }
};

// The file's materials as groups, as OBJ's are (mesh_import.h); their names are the file's.
std::vector<std::string> group_names(const tinygltf::Model& model) {
  std::vector<std::string> names;
  names.reserve(model.materials.size() + 1);
  for (const tinygltf::Material& material : model.materials) {
    names.push_back(material.name.empty() ? "material " + std::to_string(names.size())
                                          : material.name);
  }
  names.push_back("(no material)");
  return names;
}

// One glTF mesh as a soup, in its own space (its face_groups index group_names(model)).
TriangleSoup read_mesh(const tinygltf::Model& model, size_t m, const std::string& path,
                       Totals& totals) {
  TriangleSoup soup;
  const std::string label = mesh_label(model, m);
  const auto& primitives = model.meshes[m].primitives;
  bool normals = true, texcoords = true, colors = false;
  for (const tinygltf::Primitive& p : primitives) {
    normals = normals && attribute(p, "NORMAL") >= 0;
    texcoords = texcoords && attribute(p, "TEXCOORD_0") >= 0;
    colors = colors || attribute(p, "COLOR_0") >= 0;
  }
  for (size_t k = 0; k < primitives.size(); ++k) {
    const tinygltf::Primitive& p = primitives[k];
    const std::string what = label + " primitive " + std::to_string(k);
    if (p.mode != -1 && p.mode != TINYGLTF_MODE_TRIANGLES) {
      throw InputError(path + ": " + what + " has mode " + std::to_string(p.mode) +
                       "; thicket reads triangles (mode 4) only");
    }
    const int position = attribute(p, "POSITION");
    if (position < 0) throw InputError(path + ": " + what + " has no POSITION");
    const AccessorReader x(model, position, what + " POSITION", path);
    if (x.components() != 3 || x.component_type() != TINYGLTF_COMPONENT_TYPE_FLOAT) {
      throw InputError(path + ": " + what + ": POSITION must be float VEC3");
    }
    const size_t base = soup.vertex_count(), n = x.count();
    std::optional<AccessorReader> ix;
    if (p.indices >= 0) ix.emplace(model, p.indices, what + " indices", path);
    totals.read(n, (ix ? ix->count() : n) / 3, what, path);  // also bounds base + n by 2^32 - 1
    for (size_t i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) soup.positions.push_back(static_cast<float>(x.get(i, c)));
    }
    // Indices: given (any unsigned type), else the vertices in order.
    std::vector<uint32_t> corners;
    if (ix) {
      const int t = ix->component_type();
      if (ix->components() != 1 ||
          (t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
           t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
           t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) ||
          ix->normalized()) {
        throw InputError(path + ": " + what +
                         ": indices must be unsigned byte, short or int SCALAR");
      }
      corners.resize(ix->count());
      for (size_t i = 0; i < ix->count(); ++i) {
        const double v = ix->get(i, 0);
        if (v >= static_cast<double>(n)) {
          throw InputError(path + ": " + what + ": index " +
                           std::to_string(static_cast<uint64_t>(v)) + " out of range (" +
                           std::to_string(n) + " vertices)");
        }
        corners[i] = static_cast<uint32_t>(v);
      }
    } else {
      corners.resize(n);
      for (size_t i = 0; i < n; ++i) corners[i] = static_cast<uint32_t>(i);
    }
    if (corners.size() % 3 != 0) {
      throw InputError(path + ": " + what + ": " + std::to_string(corners.size()) +
                       " indices, not a multiple of 3");
    }
    for (uint32_t c : corners) soup.indices.push_back(static_cast<uint32_t>(base) + c);
    const size_t faces = corners.size() / 3;
    const std::array<double, 4> factor = base_color(model, p.material, what, path);
    const uint32_t group = p.material >= 0 ? static_cast<uint32_t>(p.material)
                                           : static_cast<uint32_t>(model.materials.size());
    soup.face_groups.insert(soup.face_groups.end(), faces, group);
    // A per-vertex attribute: one value per POSITION.
    auto per_vertex = [&](const char* name, int width, int min_width, bool floats_only) {
      const AccessorReader a(model, attribute(p, name), what + " " + name, path);
      const int t = a.component_type();
      const bool type_ok =
          t == TINYGLTF_COMPONENT_TYPE_FLOAT || (!floats_only && a.normalized() &&
                                                 (t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                                                  t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT));
      if (a.count() != n || a.components() < min_width ||
          a.components() > std::max(width, min_width) || !type_ok) {
        throw InputError(path + ": " + what + ": " + name + " has " + std::to_string(a.count()) +
                         " elements of " + std::to_string(a.components()) + " components of type " +
                         std::to_string(t) + " (expected " + std::to_string(n) +
                         (floats_only ? " float" : " float or normalized") + ")");
      }
      return a;
    };
    if (normals) {
      const AccessorReader a = per_vertex("NORMAL", 3, 3, true);
      for (size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) soup.normals.push_back(static_cast<float>(a.get(i, c)));
      }
    }
    if (texcoords) {
      const AccessorReader a = per_vertex("TEXCOORD_0", 2, 2, false);
      for (size_t i = 0; i < n; ++i) {
        soup.texcoords.push_back(static_cast<float>(a.get(i, 0)));
        soup.texcoords.push_back(static_cast<float>(1.0 - a.get(i, 1)));  // glTF's v runs down
      }
    }
    if (colors) {
      const bool own = attribute(p, "COLOR_0") >= 0;
      const AccessorReader* a = nullptr;
      std::optional<AccessorReader> reader;
      if (own) reader.emplace(per_vertex("COLOR_0", 4, 3, false)), a = &*reader;
      for (size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) {
          soup.vertex_colors.push_back(static_cast<float>((a ? a->get(i, c) : 1.0) * factor[c]));
        }
      }
    } else {
      for (size_t f = 0; f < faces; ++f) {
        for (int c = 0; c < 3; ++c) soup.face_colors.push_back(static_cast<float>(factor[c]));
      }
    }
  }
  if (normals) soup.normal_indices = soup.indices;
  if (texcoords) soup.texcoord_indices = soup.indices;
  // Colours are albedos in stochastic::kMaxColor's range, as every reader checks them.
  for (const std::vector<float>* colours : {&soup.vertex_colors, &soup.face_colors}) {
    for (size_t i = 0; i < colours->size(); ++i) {
      if (!stochastic::valid_color_component((*colours)[i])) {
        throw InputError(path + ": " + label + " has colour component " +
                         std::to_string((*colours)[i]) + ", outside [0, 1e6]");
      }
    }
  }
  return soup;
}

std::array<double, 3> vec3_of(const std::vector<double>& v, std::array<double, 3> fallback,
                              const std::string& what, const std::string& path) {
  if (v.empty()) return fallback;
  if (v.size() != 3) throw InputError(path + ": " + what + " must have 3 numbers");
  return {v[0], v[1], v[2]};
}

Mat4 local_transform(const tinygltf::Node& node, const std::string& what, const std::string& path) {
  Mat4 m = kIdentity;
  if (!node.matrix.empty()) {
    if (node.matrix.size() != 16)
      throw InputError(path + ": " + what + ": matrix must have 16 numbers");
    std::copy(node.matrix.begin(), node.matrix.end(), m.begin());
  } else if (!node.translation.empty() || !node.rotation.empty() || !node.scale.empty()) {
    std::array<double, 4> q{0, 0, 0, 1};
    if (!node.rotation.empty()) {
      if (node.rotation.size() != 4)
        throw InputError(path + ": " + what + ": rotation must have 4 numbers");
      std::copy(node.rotation.begin(), node.rotation.end(), q.begin());
    }
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(norm > 1e-12) || !std::isfinite(norm)) {
      throw InputError(path + ": " + what + ": rotation is not a unit quaternion");
    }
    m = trs(vec3_of(node.translation, {0, 0, 0}, what + " translation", path), q,
            vec3_of(node.scale, {1, 1, 1}, what + " scale", path));
  }
  for (double v : m) {
    if (!std::isfinite(v)) throw InputError(path + ": " + what + " has a non-finite transform");
  }
  return m;
}

// EXT_mesh_gpu_instancing: the instances' TRS transforms (empty without the extension).
std::vector<Mat4> gpu_instances(const tinygltf::Model& model, const tinygltf::Node& node,
                                const std::string& what, const std::string& path,
                                const TriangleSoup& mesh, Totals& totals) {
  auto it = node.extensions.find("EXT_mesh_gpu_instancing");
  if (it == node.extensions.end()) return {};
  const tinygltf::Value& attributes = it->second.Get("attributes");
  if (!attributes.IsObject()) {
    throw InputError(path + ": " + what + ": EXT_mesh_gpu_instancing has no attributes");
  }
  std::optional<AccessorReader> t, r, s;
  size_t count = 0;
  bool any = false;
  auto open = [&](const char* name, std::optional<AccessorReader>& reader, int components) {
    const tinygltf::Value& index = attributes.Get(name);
    if (!index.IsNumber()) return;
    const std::string label = what + " EXT_mesh_gpu_instancing " + name;
    reader.emplace(model, static_cast<int>(index.GetNumberAsInt()), label, path);
    if (reader->components() != components) {
      throw InputError(path + ": " + label + " must be VEC" + std::to_string(components));
    }
    if (any && reader->count() != count) {
      throw InputError(path + ": " + label + ": " + std::to_string(reader->count()) +
                       " instances, another attribute has " + std::to_string(count));
    }
    count = reader->count(), any = true;
  };
  open("TRANSLATION", t, 3);
  open("ROTATION", r, 4);
  open("SCALE", s, 3);
  totals.place(count, mesh, what, path);
  std::vector<Mat4> out;
  out.reserve(count);
  for (size_t i = 0; i < count; ++i) {
    std::array<double, 3> tv{0, 0, 0}, sv{1, 1, 1};
    std::array<double, 4> q{0, 0, 0, 1};
    for (int c = 0; c < 3; ++c) {
      if (t) tv[c] = t->get(i, c);
      if (s) sv[c] = s->get(i, c);
    }
    if (r) {
      for (int c = 0; c < 4; ++c) q[c] = r->get(i, c);
    }
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(norm > 1e-12) || !std::isfinite(norm)) {
      throw InputError(path + ": " + what + ": instance " + std::to_string(i) +
                       " has no valid rotation");
    }
    out.push_back(trs(tv, q, sv));
  }
  return out;
}

// Walks the node tree from `roots`, each node at most once (glTF's hierarchy is a tree: a node
// reached twice is a cycle or a second parent, both invalid, and either could multiply a small
// file into an unbounded one).
void place_nodes(const tinygltf::Model& model, const std::vector<int>& roots,
                 const std::string& path, std::vector<int>& mesh_slot, GltfAsset& asset,
                 Totals& totals) {
  std::vector<bool> seen(model.nodes.size(), false);
  struct Pending {
    int node;
    Mat4 parent;
  };
  std::vector<Pending> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, kIdentity});
  while (!stack.empty()) {
    const Pending p = stack.back();
    stack.pop_back();
    if (p.node < 0 || static_cast<size_t>(p.node) >= model.nodes.size()) {
      throw InputError(path + ": node " + std::to_string(p.node) + " out of range (the file has " +
                       std::to_string(model.nodes.size()) + ")");
    }
    if (seen[p.node]) {
      throw InputError(path + ": node " + std::to_string(p.node) +
                       " is reached twice (a cycle or a second parent)");
    }
    seen[p.node] = true;
    const tinygltf::Node& node = model.nodes[p.node];
    const std::string what =
        "node " + std::to_string(p.node) + (node.name.empty() ? "" : " ('" + node.name + "')");
    const Mat4 world = multiply(p.parent, local_transform(node, what, path));
    if (node.mesh >= 0) {
      if (static_cast<size_t>(node.mesh) >= model.meshes.size()) {
        throw InputError(path + ": " + what + ": mesh " + std::to_string(node.mesh) +
                         " out of range");
      }
      if (mesh_slot[node.mesh] < 0) {
        mesh_slot[node.mesh] = static_cast<int>(asset.meshes.size());
        asset.meshes.push_back(read_mesh(model, static_cast<size_t>(node.mesh), path, totals));
        asset.mesh_names.push_back(model.meshes[node.mesh].name);
      }
      const auto slot = static_cast<size_t>(mesh_slot[node.mesh]);
      const TriangleSoup& mesh = asset.meshes[slot];
      const std::vector<Mat4> gpu = gpu_instances(model, node, what, path, mesh, totals);
      if (gpu.empty() && node.extensions.count("EXT_mesh_gpu_instancing") == 0) {
        totals.place(1, mesh, what, path);
        asset.instances.push_back({slot, row_major_3x4(world), node.name});
      }
      for (size_t i = 0; i < gpu.size(); ++i) {
        asset.instances.push_back({slot, row_major_3x4(multiply(world, gpu[i])),
                                   node.name + "[" + std::to_string(i) + "]"});
      }
    }
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) {
      stack.push_back({*it, world});
    }
  }
}

}  // namespace

GltfAsset read_gltf(const std::string& path) {
  const tinygltf::Model model = parse(path);
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const int s = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (static_cast<size_t>(s) >= model.scenes.size()) {
      throw InputError(path + ": the default scene " + std::to_string(s) + " is out of range");
    }
    roots = model.scenes[s].nodes;
  } else {
    // No scene: every node that is nobody's child.
    std::vector<bool> child(model.nodes.size(), false);
    for (const tinygltf::Node& n : model.nodes) {
      for (int c : n.children) {
        if (c >= 0 && static_cast<size_t>(c) < child.size()) child[c] = true;
      }
    }
    for (size_t i = 0; i < model.nodes.size(); ++i) {
      if (!child[i]) roots.push_back(static_cast<int>(i));
    }
  }
  GltfAsset asset;
  asset.group_names = group_names(model);
  std::vector<int> mesh_slot(model.meshes.size(), -1);
  Totals totals;
  place_nodes(model, roots, path, mesh_slot, asset, totals);
  if (asset.instances.empty()) throw InputError(path + ": the scene shows no mesh");
  return asset;
}

namespace {

// The normal matrix (inverse transpose of the linear part), row-major 3x3, up to a positive scale
// (normals are renormalized after): the cofactor matrix times the determinant's sign.
std::array<double, 9> normal_matrix(const std::array<double, 12>& m, double& det) {
  const double a = m[0], b = m[1], c = m[2], d = m[4], e = m[5], f = m[6], g = m[8], h = m[9],
               i = m[10];
  det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
  const double s = det < 0 ? -1 : 1;
  return {s * (e * i - f * h), s * (f * g - d * i), s * (d * h - e * g),
          s * (c * h - b * i), s * (a * i - c * g), s * (b * g - a * h),
          s * (b * f - c * e), s * (c * d - a * f), s * (a * e - b * d)};
}

}  // namespace

TriangleSoup flatten_gltf(const GltfAsset& asset, const std::string& path) {
  TriangleSoup out;
  bool normals = true, texcoords = true, vertex_colors = false;
  // The totals first (read_gltf checked them; an asset made otherwise is checked here), then
  // every array allocated once at its size.
  Totals totals;
  for (const GltfInstance& inst : asset.instances) {
    const TriangleSoup& s = asset.meshes[inst.mesh];
    normals = normals && !s.normal_indices.empty();
    texcoords = texcoords && !s.texcoord_indices.empty();
    vertex_colors = vertex_colors || !s.vertex_colors.empty();
    totals.place(1, s, "instance '" + inst.name + "'", path);
  }
  const size_t vertices = totals.placed_vertices, faces = totals.placed_triangles;
  out.positions.reserve(3 * vertices);
  out.indices.reserve(3 * faces);
  out.face_groups.reserve(faces);
  if (normals) out.normals.reserve(3 * vertices), out.normal_indices.reserve(3 * faces);
  if (texcoords) out.texcoords.reserve(2 * vertices), out.texcoord_indices.reserve(3 * faces);
  if (vertex_colors) {
    out.vertex_colors.reserve(3 * vertices);
  } else {
    out.face_colors.reserve(3 * faces);
  }
  // One list: the file's materials (an asset put together by hand may keep them in its meshes).
  out.group_names = asset.group_names.empty() && !asset.meshes.empty()
                        ? asset.meshes.front().group_names
                        : asset.group_names;
  for (const GltfInstance& inst : asset.instances) {
    const TriangleSoup& s = asset.meshes[inst.mesh];
    const auto base = static_cast<uint32_t>(out.vertex_count());
    const std::array<double, 12>& m = inst.transform;
    double det = 0;
    const std::array<double, 9> nm = normal_matrix(m, det);
    for (size_t v = 0; v < s.vertex_count(); ++v) {
      const float* p = &s.positions[3 * v];
      for (int r = 0; r < 3; ++r) {
        out.positions.push_back(static_cast<float>(m[4 * r] * p[0] + m[4 * r + 1] * p[1] +
                                                   m[4 * r + 2] * p[2] + m[4 * r + 3]));
      }
    }
    const bool mirrored = det < 0;
    for (size_t f = 0; f < s.face_count(); ++f) {
      // A mirroring transform turns the front face round (glTF 2.0, 3.7.4): reverse the corners.
      const int order[3] = {0, mirrored ? 2 : 1, mirrored ? 1 : 2};
      for (int k : order) out.indices.push_back(base + s.indices[3 * f + k]);
      if (normals) {
        for (int k : order) out.normal_indices.push_back(base + s.normal_indices[3 * f + k]);
      }
      if (texcoords) {
        for (int k : order) out.texcoord_indices.push_back(base + s.texcoord_indices[3 * f + k]);
      }
    }
    if (normals) {
      for (size_t v = 0; v < s.normals.size() / 3; ++v) {
        const float* n = &s.normals[3 * v];
        double t[3];
        for (int r = 0; r < 3; ++r)
          t[r] = nm[3 * r] * n[0] + nm[3 * r + 1] * n[1] + nm[3 * r + 2] * n[2];
        const double len = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
        for (double c : t) out.normals.push_back(static_cast<float>(len > 0 ? c / len : c));
      }
    }
    if (texcoords)
      out.texcoords.insert(out.texcoords.end(), s.texcoords.begin(), s.texcoords.end());
    out.face_groups.insert(out.face_groups.end(), s.face_groups.begin(), s.face_groups.end());
    if (vertex_colors) {
      if (!s.vertex_colors.empty()) {
        out.vertex_colors.insert(out.vertex_colors.end(), s.vertex_colors.begin(),
                                 s.vertex_colors.end());
      } else {
        // This mesh has no COLOR_0: each vertex takes its face's base colour.
        std::vector<float> c(s.positions.size(), 1.f);
        for (size_t f = 0; f < s.face_count(); ++f) {
          for (int k = 0; k < 3; ++k) {
            std::copy_n(&s.face_colors[3 * f], 3, &c[3 * size_t{s.indices[3 * f + k]}]);
          }
        }
        out.vertex_colors.insert(out.vertex_colors.end(), c.begin(), c.end());
      }
    } else {
      out.face_colors.insert(out.face_colors.end(), s.face_colors.begin(), s.face_colors.end());
    }
  }
  return out;
}

TriangleSoup load_gltf(const std::string& path) { return flatten_gltf(read_gltf(path), path); }

}  // namespace thicket::hybrid
