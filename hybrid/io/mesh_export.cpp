#include "hybrid/io/mesh_export.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <unordered_map>

#include "files/atomic_file.h"
#include "hybrid/input_error.h"
#include "hybrid/io/srgb.h"

namespace thicket::hybrid {
namespace {

// One part with a colour on every vertex: a face colour becomes its corners' colour, and a
// vertex whose faces have different colours is copied once per colour (a colour seam, as
// extract_element_detail makes one), so that no colour is blended across faces.
struct VertexColored {
  std::vector<float> positions, colors, normals, texcoords;  // colors: linear, 3 per vertex
  std::vector<uint32_t> indices;
  std::vector<int32_t> groups;  // per face, -1 for none
};

VertexColored vertex_colored(const SimplifiedPart& p, const std::array<float, 3>& fallback) {
  VertexColored out;
  const size_t nv = p.positions.size() / 3, nf = p.indices.size() / 3;
  const bool normals = !p.vertex_normals.empty(), texcoords = !p.texcoords.empty();
  out.positions = p.positions;
  if (normals) out.normals = p.vertex_normals;
  if (texcoords) out.texcoords = p.texcoords;
  out.indices = p.indices;
  out.groups.assign(nf, -1);
  if (p.face_groups.size() == nf) {
    for (size_t f = 0; f < nf; ++f) out.groups[f] = static_cast<int32_t>(p.face_groups[f]);
  }
  if (p.face_colors.size() != 3 * nf) {
    if (p.vertex_colors.size() == 3 * nv) {
      out.colors = p.vertex_colors;
    } else {
      for (size_t v = 0; v < nv; ++v)
        out.colors.insert(out.colors.end(), fallback.begin(), fallback.end());
    }
    return out;
  }
  out.colors.assign(3 * nv, 0.0f);
  std::vector<uint8_t> colored(nv, 0);
  struct Key {
    uint32_t vertex;
    uint32_t bits[3];
    bool operator==(const Key& o) const {
      return vertex == o.vertex && std::equal(bits, bits + 3, o.bits);
    }
  };
  struct KeyHash {
    size_t operator()(const Key& k) const {
      uint64_t h = 1469598103934665603ull ^ k.vertex;
      for (uint32_t b : k.bits) h = (h ^ b) * 1099511628211ull;
      return static_cast<size_t>(h);
    }
  };
  std::unordered_map<Key, uint32_t, KeyHash> copies;
  for (size_t f = 0; f < nf; ++f) {
    const float* c = &p.face_colors[3 * f];
    for (int k = 0; k < 3; ++k) {
      uint32_t& index = out.indices[3 * f + k];
      const uint32_t v = index;
      if (!colored[v]) {
        colored[v] = 1;
        std::copy(c, c + 3, &out.colors[3 * size_t{v}]);
        continue;
      }
      if (std::equal(c, c + 3, &out.colors[3 * size_t{v}])) continue;
      Key key{v, {}};
      std::memcpy(key.bits, c, sizeof key.bits);
      const auto [it, inserted] =
          copies.emplace(key, static_cast<uint32_t>(out.positions.size() / 3));
      if (inserted) {
        auto copy = [v](std::vector<float>& values, size_t width) {
          for (size_t a = 0; a < width; ++a) values.push_back(values[width * v + a]);
        };
        copy(out.positions, 3);
        if (normals) copy(out.normals, 3);
        if (texcoords) copy(out.texcoords, 2);
        out.colors.insert(out.colors.end(), c, c + 3);
      }
      index = it->second;
    }
  }
  return out;
}

template <typename T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));  // x86-64 and aarch64 are little-endian, as declared
  out.append(bytes, sizeof(T));
}

// The binary PLY file: per-vertex positions, normals and uvs (when every part has them) and
// colours; per-face groups.
std::string ply_bytes(const std::vector<VertexColored>& parts, bool normals, bool texcoords) {
  size_t vertices = 0, faces = 0;
  for (const VertexColored& p : parts)
    vertices += p.positions.size() / 3, faces += p.indices.size() / 3;
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\ncomment thicket simplified geometry\n"
         << "comment vertex colours are sRGB-encoded\n"
         << "element vertex " << vertices << "\nproperty float x\nproperty float y\n"
         << "property float z\n";
  if (normals) header << "property float nx\nproperty float ny\nproperty float nz\n";
  if (texcoords) header << "property float s\nproperty float t\n";
  header << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
         << "element face " << faces
         << "\nproperty list uchar uint vertex_indices\nproperty int group\nend_header\n";
  std::string out = header.str();
  out.reserve(out.size() + (15 + 12 * normals + 8 * texcoords) * vertices + 17 * faces);
  for (const VertexColored& p : parts) {
    for (size_t v = 0; v < p.positions.size() / 3; ++v) {
      for (int a = 0; a < 3; ++a) put(out, p.positions[3 * v + a]);
      if (normals) {
        for (int a = 0; a < 3; ++a) put(out, p.normals[3 * v + a]);
      }
      if (texcoords) {
        for (int a = 0; a < 2; ++a) put(out, p.texcoords[2 * v + a]);
      }
      for (int a = 0; a < 3; ++a) put<uint8_t>(out, linear_to_srgb_byte(p.colors[3 * v + a]));
    }
  }
  uint32_t base = 0;
  for (const VertexColored& p : parts) {
    for (size_t f = 0; f < p.indices.size() / 3; ++f) {
      put<uint8_t>(out, 3);
      for (int k = 0; k < 3; ++k) put<uint32_t>(out, base + p.indices[3 * f + k]);
      put<int32_t>(out, p.groups[f]);
    }
    base += static_cast<uint32_t>(p.positions.size() / 3);
  }
  return out;
}

// The OBJ text: v x y z r g b (sRGB-encoded floats), vt and vn of the parts that have them.
std::string obj_text(const std::vector<VertexColored>& parts) {
  std::ostringstream text;
  text.precision(9);
  text << "# thicket simplified geometry (vertex colours sRGB-encoded)\n";
  for (const VertexColored& p : parts) {
    for (size_t v = 0; v < p.positions.size() / 3; ++v) {
      text << "v " << p.positions[3 * v] << " " << p.positions[3 * v + 1] << " "
           << p.positions[3 * v + 2];
      text.precision(6);
      for (int a = 0; a < 3; ++a) text << " " << linear_to_srgb(p.colors[3 * v + a]);
      text.precision(9);
      text << "\n";
    }
  }
  // vt and vn of every part that has them, one per vertex, so a face's corners index them like
  // its positions (parts without them get plain "f v v v" faces).
  for (const VertexColored& p : parts) {
    for (size_t v = 0; v < p.texcoords.size() / 2; ++v) {
      text << "vt " << p.texcoords[2 * v] << " " << p.texcoords[2 * v + 1] << "\n";
    }
  }
  for (const VertexColored& p : parts) {
    for (size_t v = 0; v < p.normals.size() / 3; ++v) {
      text << "vn " << p.normals[3 * v] << " " << p.normals[3 * v + 1] << " "
           << p.normals[3 * v + 2] << "\n";
    }
  }
  uint32_t base = 0, texcoord_base = 0, normal_base = 0;
  for (const VertexColored& p : parts) {
    const bool texcoords = !p.texcoords.empty(), normals = !p.normals.empty();
    for (size_t f = 0; f < p.indices.size() / 3; ++f) {
      text << "f";
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = p.indices[3 * f + k];
        text << " " << base + v + 1;
        if (texcoords || normals) text << "/";
        if (texcoords) text << texcoord_base + v + 1;
        if (normals) text << "/" << normal_base + v + 1;
      }
      text << "\n";
    }
    base += static_cast<uint32_t>(p.positions.size() / 3);
    texcoord_base += static_cast<uint32_t>(p.texcoords.size() / 2);
    normal_base += static_cast<uint32_t>(p.normals.size() / 3);
  }
  return text.str();
}

// The COFF text: x y z r g b a per vertex (sRGB-encoded bytes, alpha 255), triangles.
std::string off_text(const std::vector<VertexColored>& parts) {
  size_t vertices = 0, faces = 0;
  for (const VertexColored& p : parts)
    vertices += p.positions.size() / 3, faces += p.indices.size() / 3;
  std::ostringstream text;
  text.precision(9);
  text << "COFF\n" << vertices << " " << faces << " 0\n";
  for (const VertexColored& p : parts) {
    for (size_t v = 0; v < p.positions.size() / 3; ++v) {
      text << p.positions[3 * v] << " " << p.positions[3 * v + 1] << " " << p.positions[3 * v + 2];
      for (int a = 0; a < 3; ++a) text << " " << int{linear_to_srgb_byte(p.colors[3 * v + a])};
      text << " 255\n";
    }
  }
  uint32_t base = 0;
  for (const VertexColored& p : parts) {
    for (size_t f = 0; f < p.indices.size() / 3; ++f) {
      text << "3 " << base + p.indices[3 * f] << " " << base + p.indices[3 * f + 1] << " "
           << base + p.indices[3 * f + 2] << "\n";
    }
    base += static_cast<uint32_t>(p.positions.size() / 3);
  }
  return text.str();
}

}  // namespace

std::vector<std::string> write_parts(const std::string& path,
                                     const std::vector<const SimplifiedPart*>& parts,
                                     const std::array<float, 3>& fallback) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext != ".ply" && ext != ".obj" && ext != ".off") {
    throw InputError(path + ": output must be .ply, .obj or .off (got '" + ext + "')");
  }
  std::vector<VertexColored> colored;
  size_t with_normals = 0, with_texcoords = 0, grouped_faces = 0;
  for (const SimplifiedPart* p : parts) {
    colored.push_back(vertex_colored(*p, fallback));
    with_normals += !p->vertex_normals.empty();
    with_texcoords += !p->texcoords.empty();
    if (p->face_groups.size() == p->indices.size() / 3) grouped_faces += p->face_groups.size();
  }
  // What the format cannot carry of what the parts hold, once per file.
  std::vector<std::string> dropped;
  std::string out;
  if (ext == ".ply") {
    // A PLY property is on every vertex or none: normals and uvs when every part has them.
    const bool normals = !parts.empty() && with_normals == parts.size();
    const bool texcoords = !parts.empty() && with_texcoords == parts.size();
    if (with_normals > 0 && !normals)
      dropped.push_back(
          "normals not written (only some parts have them; a PLY property is on "
          "every vertex or none)");
    if (with_texcoords > 0 && !texcoords)
      dropped.push_back(
          "texture coordinates not written (only some parts have them; a PLY "
          "property is on every vertex or none)");
    out = ply_bytes(colored, normals, texcoords);
  } else if (ext == ".obj") {
    if (grouped_faces > 0)
      dropped.push_back("the groups of " + std::to_string(grouped_faces) +
                        " faces not written (OBJ has no group property; write .ply to keep them)");
    out = obj_text(colored);
  } else {
    if (with_normals > 0) dropped.push_back("normals not written (COFF carries colours only)");
    if (with_texcoords > 0)
      dropped.push_back("texture coordinates not written (OFF cannot carry them)");
    if (grouped_faces > 0)
      dropped.push_back("the groups of " + std::to_string(grouped_faces) +
                        " faces not written (OFF has no group property; write .ply to keep them)");
    for (VertexColored& p : colored) p.normals.clear(), p.texcoords.clear();
    out = off_text(colored);
  }
  files::write_file_atomically(path, out);
  return dropped;
}

}  // namespace thicket::hybrid
