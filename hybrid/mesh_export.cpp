#include "hybrid/mesh_export.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "hybrid/atomic_file.h"
#include "hybrid/input_error.h"

namespace thicket::hybrid {
namespace {

// A face's colour: its own, else the mean of its vertices', else the object's.
std::array<float, 3> face_color(const SimplifiedPart& p, size_t f, const std::array<float, 3>& fallback) {
  if (!p.face_colors.empty()) return {p.face_colors[3 * f], p.face_colors[3 * f + 1], p.face_colors[3 * f + 2]};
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

void write_parts(const std::string& path, const std::vector<const SimplifiedPart*>& parts,
                 const std::array<float, 3>& fallback) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  size_t vertices = 0, faces = 0;
  for (const SimplifiedPart* p : parts) vertices += p->positions.size() / 3, faces += p->indices.size() / 3;
  std::string out;
  if (ext == ".ply") {
    std::ostringstream header;
    header << "ply\nformat binary_little_endian 1.0\ncomment thicket simplified geometry\n"
           << "element vertex " << vertices << "\nproperty float x\nproperty float y\n"
           << "property float z\nelement face " << faces
           << "\nproperty list uchar uint vertex_indices\nproperty uchar red\n"
           << "property uchar green\nproperty uchar blue\nproperty int group\nend_header\n";
    out = header.str();
    out.reserve(out.size() + 12 * vertices + 20 * faces);
    for (const SimplifiedPart* p : parts) {
      for (float v : p->positions) put(out, v);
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
  } else if (ext == ".obj" || ext == ".off") {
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
    uint32_t base = 0;
    for (const SimplifiedPart* p : parts) {
      for (size_t f = 0; f < p->indices.size() / 3; ++f) {
        const uint32_t a = base + p->indices[3 * f], b = base + p->indices[3 * f + 1],
                       c = base + p->indices[3 * f + 2];
        if (obj) {
          text << "f " << a + 1 << " " << b + 1 << " " << c + 1 << "\n";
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
    }
    out = text.str();
  } else {
    throw InputError(path + ": output must be .ply, .obj or .off (got '" + ext + "')");
  }
  write_file_atomically(path, out);
}

}  // namespace thicket::hybrid
