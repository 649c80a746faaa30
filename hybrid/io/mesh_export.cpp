#include "hybrid/io/mesh_export.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "hybrid/input_error.h"
#include "files/atomic_file.h"

namespace thicket::hybrid {
namespace {

// A face's colour: its own, else the mean of its vertices', else the object's.
std::array<float, 3> face_color(const SimplifiedPart& p, size_t f,
                                const std::array<float, 3>& fallback) {
  if (!p.face_colors.empty())
    return {p.face_colors[3 * f], p.face_colors[3 * f + 1], p.face_colors[3 * f + 2]};
  if (!p.vertex_colors.empty()) {
    std::array<float, 3> c{0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      for (int a = 0; a < 3; ++a) c[a] += p.vertex_colors[3 * size_t{p.indices[3 * f + k]} + a] / 3;
    }
    return c;
  }
  return fallback;
}

unsigned char to_byte(float v) {
  return static_cast<unsigned char>(std::lround(std::clamp(v, 0.f, 1.f) * 255.f));
}

template <typename T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));  // x86-64 and aarch64 are little-endian, as declared
  out.append(bytes, sizeof(T));
}

}  // namespace

namespace {

bool has_normals(const SimplifiedPart* p) { return !p->vertex_normals.empty(); }
bool has_texcoords(const SimplifiedPart* p) { return !p->texcoords.empty(); }

// The binary PLY file: per-vertex positions (normals and uvs when every part has them), per-face
// colours and groups.
std::string ply_bytes(const std::vector<const SimplifiedPart*>& parts,
                      const std::array<float, 3>& fallback, size_t vertices, size_t faces) {
  std::string out;
  // A PLY property is on every vertex or none: normals and uvs are written when every part
  // has them.
  const bool normals = !parts.empty() && std::all_of(parts.begin(), parts.end(), has_normals);
  const bool texcoords = !parts.empty() && std::all_of(parts.begin(), parts.end(), has_texcoords);
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\ncomment thicket simplified geometry\n"
         << "element vertex " << vertices << "\nproperty float x\nproperty float y\n"
         << "property float z\n";
  if (normals) header << "property float nx\nproperty float ny\nproperty float nz\n";
  if (texcoords) header << "property float s\nproperty float t\n";
  header << "element face " << faces
         << "\nproperty list uchar uint vertex_indices\nproperty uchar red\n"
         << "property uchar green\nproperty uchar blue\nproperty int group\nend_header\n";
  out = header.str();
  out.reserve(out.size() + (12 + 12 * normals + 8 * texcoords) * vertices + 20 * faces);
  for (const SimplifiedPart* p : parts) {
    for (size_t v = 0; v < p->positions.size() / 3; ++v) {
      for (int a = 0; a < 3; ++a) put(out, p->positions[3 * v + a]);
      if (normals) {
        for (int a = 0; a < 3; ++a) put(out, p->vertex_normals[3 * v + a]);
      }
      if (texcoords) {
        for (int a = 0; a < 2; ++a) put(out, p->texcoords[2 * v + a]);
      }
    }
  }
  uint32_t base = 0;
  for (const SimplifiedPart* p : parts) {
    const size_t n = p->indices.size() / 3;
    for (size_t f = 0; f < n; ++f) {
      put<uint8_t>(out, 3);
      for (int k = 0; k < 3; ++k) put<uint32_t>(out, base + p->indices[3 * f + k]);
      const auto c = face_color(*p, f, fallback);
      for (float v : c) put<uint8_t>(out, to_byte(v));
      put<int32_t>(out, p->face_groups.size() == n ? static_cast<int32_t>(p->face_groups[f]) : -1);
    }
    base += static_cast<uint32_t>(p->positions.size() / 3);
  }
  return out;
}

// The OBJ or OFF text.
std::string text_mesh(const std::vector<const SimplifiedPart*>& parts,
                      const std::array<float, 3>& fallback, size_t vertices, size_t faces,
                      const std::string& ext) {
  std::string out;
  std::ostringstream text;
  text.precision(9);
  const bool obj = ext == ".obj";
  const bool vertex_colors = std::all_of(parts.begin(), parts.end(), [](const SimplifiedPart* p) {
    return !p->vertex_colors.empty();
  });
  if (obj) {
    text << "# thicket simplified geometry\n";
  } else {
    text << "OFF\n" << vertices << " " << faces << " 0\n";  // face colours follow each face
  }
  for (const SimplifiedPart* p : parts) {
    for (size_t v = 0; v < p->positions.size() / 3; ++v) {
      text << (obj ? "v " : "") << p->positions[3 * v] << " " << p->positions[3 * v + 1] << " "
           << p->positions[3 * v + 2];
      if (obj && vertex_colors) {
        text << " " << p->vertex_colors[3 * v] << " " << p->vertex_colors[3 * v + 1] << " "
             << p->vertex_colors[3 * v + 2];
      }
      text << "\n";
    }
  }
  // OBJ: vt and vn of every part that has them, one per vertex, so a face's corners index
  // them like its positions (parts without them get plain "f v v v" faces).
  if (obj) {
    for (const SimplifiedPart* p : parts) {
      for (size_t v = 0; v < p->texcoords.size() / 2; ++v) {
        text << "vt " << p->texcoords[2 * v] << " " << p->texcoords[2 * v + 1] << "\n";
      }
    }
    for (const SimplifiedPart* p : parts) {
      for (size_t v = 0; v < p->vertex_normals.size() / 3; ++v) {
        text << "vn " << p->vertex_normals[3 * v] << " " << p->vertex_normals[3 * v + 1] << " "
             << p->vertex_normals[3 * v + 2] << "\n";
      }
    }
  }
  uint32_t base = 0, texcoord_base = 0, normal_base = 0;
  for (const SimplifiedPart* p : parts) {
    const bool texcoords = has_texcoords(p), normals = has_normals(p);
    for (size_t f = 0; f < p->indices.size() / 3; ++f) {
      const uint32_t a = base + p->indices[3 * f], b = base + p->indices[3 * f + 1],
                     c = base + p->indices[3 * f + 2];
      if (obj) {
        text << "f";
        for (int k = 0; k < 3; ++k) {
          const uint32_t v = p->indices[3 * f + k];
          text << " " << base + v + 1;
          if (texcoords || normals) text << "/";
          if (texcoords) text << texcoord_base + v + 1;
          if (normals) text << "/" << normal_base + v + 1;
        }
        text << "\n";
      } else {
        text << "3 " << a << " " << b << " " << c;
        if (!vertex_colors) {
          const auto color = face_color(*p, f, fallback);
          text << " " << color[0] << " " << color[1] << " " << color[2];
        }
        text << "\n";
      }
    }
    base += static_cast<uint32_t>(p->positions.size() / 3);
    texcoord_base += static_cast<uint32_t>(p->texcoords.size() / 2);
    normal_base += static_cast<uint32_t>(p->vertex_normals.size() / 3);
  }
  out = text.str();
  return out;
}

}  // namespace

void write_parts(const std::string& path, const std::vector<const SimplifiedPart*>& parts,
                 const std::array<float, 3>& fallback) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  size_t vertices = 0, faces = 0;
  for (const SimplifiedPart* p : parts)
    vertices += p->positions.size() / 3, faces += p->indices.size() / 3;
  std::string out;
  if (ext == ".ply") {
    out = ply_bytes(parts, fallback, vertices, faces);
  } else if (ext == ".obj" || ext == ".off") {
    out = text_mesh(parts, fallback, vertices, faces, ext);
  } else {
    throw InputError(path + ": output must be .ply, .obj or .off (got '" + ext + "')");
  }
  files::write_file_atomically(path, out);
}

}  // namespace thicket::hybrid
