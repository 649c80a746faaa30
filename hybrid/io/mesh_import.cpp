#include "hybrid/io/mesh_import.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hybrid/input_error.h"
#include "hybrid/io/detail/mesh_import_formats.h"
#include "hybrid/io/gltf_import.h"
#include "hybrid/io/obj_numbers.h"
#include "hybrid/io/polygon_triangulation.h"
#include "hybrid/io/srgb.h"
#include "hybrid/io/weld.h"
#include "stochastic/contrast.h"

namespace thicket::hybrid {
namespace {

std::string lowercase_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void check_soup(const std::string& path, const TriangleSoup& soup) {
  for (size_t i = 0; i < soup.positions.size(); ++i) {
    if (!std::isfinite(soup.positions[i])) {
      throw InputError(path + ": vertex " + std::to_string(i / 3 + 1) +
                       " has a non-finite coordinate");
    }
  }
  auto check = [&](const std::vector<float>& values, size_t width,
                   const std::vector<uint32_t>& indices, const char* what) {
    for (size_t i = 0; i < values.size(); ++i) {
      if (!std::isfinite(values[i])) {
        throw InputError(path + ": " + what + " " + std::to_string(i / width + 1) +
                         " has a non-finite value");
      }
    }
    for (uint32_t i : indices) {
      if (size_t{i} >= values.size() / width) {
        throw InputError(path + ": a face uses " + what + " " + std::to_string(i + 1) + " of " +
                         std::to_string(values.size() / width));
      }
    }
  };
  // Colours are albedos in stochastic::kMaxColor's range (an OFF face colour or an .mtl Kd of
  // 1e300 would otherwise reach the image as NaN).
  for (size_t i = 0; i < soup.face_colors.size(); ++i) {
    const float c = soup.face_colors[i];
    if (!stochastic::valid_color_component(c)) {
      throw InputError(path + ": face " + std::to_string(i / 3 + 1) + " has colour component " +
                       std::to_string(c) + ", outside [0, 1e6]");
    }
  }
  if (!soup.vertex_colors.empty() && soup.vertex_colors.size() != soup.positions.size()) {
    throw InputError(path + ": " + std::to_string(soup.vertex_colors.size() / 3) +
                     " vertex colours for " + std::to_string(soup.vertex_count()) + " vertices");
  }
  for (size_t i = 0; i < soup.vertex_colors.size(); ++i) {
    const float c = soup.vertex_colors[i];
    if (!stochastic::valid_color_component(c)) {
      throw InputError(path + ": vertex " + std::to_string(i / 3 + 1) + " has colour component " +
                       std::to_string(c) + ", outside [0, 1e6]");
    }
  }
  check(soup.normals, 3, soup.normal_indices, "normal");
  check(soup.texcoords, 2, soup.texcoord_indices, "texture coordinate");
  if (soup.face_count() == 0) throw InputError(path + ": the mesh has no faces");
}

// The .mtl textures: map_Kd (albedo) and map_d (alpha) of each material, plus none for "(no
// material)"; empty when no material has either. Paths are relative to the folder tinyobjloader
// reads the .mtl from (the OBJ's); a texture that does not exist is bad input.
std::vector<GroupTexture> obj_material_textures(const std::string& path,
                                                const std::vector<tinyobj::material_t>& materials) {
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  std::vector<GroupTexture> textures(materials.size() + 1);
  bool any = false;
  auto resolve = [&](const std::string& name, const std::string& material, const char* key) {
    if (name.empty()) return std::string();
    const std::filesystem::path file = folder / name;
    if (!std::filesystem::is_regular_file(file)) {
      throw InputError(path + ": material '" + material + "': " + key + " texture '" +
                       file.string() + "' does not exist");
    }
    any = true;
    return file.string();
  };
  for (size_t m = 0; m < materials.size(); ++m) {
    textures[m].albedo = resolve(materials[m].diffuse_texname, materials[m].name, "map_Kd");
    textures[m].alpha = resolve(materials[m].alpha_texname, materials[m].name, "map_d");
  }
  if (!any) textures.clear();
  return textures;
}

TriangleSoup load_obj(const std::string& path) {
  std::vector<uint32_t> face_corners;  // the true counts (num_face_vertices is a byte)
  const bool colored = check_obj_numbers(path, &face_corners);
  tinyobj::ObjReaderConfig config;
  // Polygons are triangulated here (polygon_triangulation.h), not by tinyobjloader's fan.
  config.triangulate = false;
  // "v x y z r g b": tinyobjloader gives a vertex without one 1 1 1, so colours are kept only
  // when every vertex line has them (check_obj_numbers).
  config.vertex_color = true;
  config.mtl_search_path = std::filesystem::path(path).parent_path().string();
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path, config)) {
    std::string message = reader.Error();
    while (!message.empty() && std::isspace(static_cast<unsigned char>(message.back()))) {
      message.pop_back();
    }
    throw InputError(path + ": " + (message.empty() ? "cannot read the OBJ file" : message));
  }
  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  const auto& materials = reader.GetMaterials();
  TriangleSoup soup;
  soup.positions = attrib.vertices;
  const size_t vertex_count = soup.vertex_count();
  if (colored && attrib.colors.size() == attrib.vertices.size()) {
    // OBJ vertex colours are sRGB-encoded floats in [0, 1], as Blender and MeshLab write them.
    soup.vertex_colors.reserve(attrib.colors.size());
    for (float c : attrib.colors) soup.vertex_colors.push_back(srgb_to_linear(c));
  }
  // Normals and texture coordinates are kept only if every corner has one (a file that gives
  // them to some faces only has no usable per-vertex attribute).
  bool normals = !attrib.normals.empty(), texcoords = !attrib.texcoords.empty();
  const bool has_materials = !materials.empty();
  if (has_materials) {
    for (const auto& m : materials) soup.group_names.push_back(m.name);
    soup.group_names.push_back("(no material)");
    soup.group_textures = obj_material_textures(path, materials);
  }
  size_t file_face = 0;  // the face's number among the file's faces (face_corners)
  for (const auto& shape : reader.GetShapes()) {
    const auto& mesh = shape.mesh;
    size_t first = 0;  // the face's first corner in mesh.indices
    std::vector<std::array<double, 3>> corners;
    for (size_t f = 0; f < mesh.num_face_vertices.size(); ++f, ++file_face) {
      const std::string face = path + ": face " + std::to_string(f + 1) +
                               (shape.name.empty() ? "" : " of '" + shape.name + "'");
      // tinyobjloader's count is the true one modulo 256; the file's line says the rest.
      if (file_face >= face_corners.size() ||
          face_corners[file_face] % 256 != mesh.num_face_vertices[f] ||
          first + face_corners[file_face] > mesh.indices.size()) {
        throw InputError(face + ": its corners do not match the file's face lines");
      }
      const size_t n = face_corners[file_face];
      corners.clear();
      for (size_t k = 0; k < n; ++k) {
        const int v = mesh.indices[first + k].vertex_index;
        if (v < 0 || static_cast<size_t>(v) >= vertex_count) {
          throw InputError(face + " uses vertex " + std::to_string(v + 1) + " of " +
                           std::to_string(vertex_count));
        }
        const float* x = &attrib.vertices[3 * size_t(v)];
        corners.push_back({x[0], x[1], x[2]});
      }
      std::vector<std::array<uint32_t, 3>> triangles;
      try {
        triangles = triangulate_polygon(corners);
      } catch (const std::length_error& e) {
        throw InputError(face + ": " + e.what());
      }
      uint32_t group = 0;
      const float* kd = nullptr;
      if (has_materials) {
        const int m = mesh.material_ids[f];
        const bool valid = m >= 0 && static_cast<size_t>(m) < materials.size();
        group = valid ? static_cast<uint32_t>(m) : static_cast<uint32_t>(materials.size());
        // MTL diffuse colours are taken as linear albedo.
        kd = valid ? materials[m].diffuse : nullptr;
      }
      for (const auto& triangle : triangles) {
        for (uint32_t k : triangle) {
          const tinyobj::index_t& corner = mesh.indices[first + k];
          soup.indices.push_back(static_cast<uint32_t>(corner.vertex_index));
          normals = normals && corner.normal_index >= 0;
          texcoords = texcoords && corner.texcoord_index >= 0;
          if (normals) soup.normal_indices.push_back(static_cast<uint32_t>(corner.normal_index));
          if (texcoords) {
            soup.texcoord_indices.push_back(static_cast<uint32_t>(corner.texcoord_index));
          }
        }
        if (has_materials) {
          soup.face_groups.push_back(group);
          soup.face_colors.insert(soup.face_colors.end(),
                                  {kd ? kd[0] : 0.5f, kd ? kd[1] : 0.5f, kd ? kd[2] : 0.5f});
        }
      }
      first += n;
    }
  }
  if (normals) {
    soup.normals = attrib.normals;
  } else {
    soup.normal_indices.clear();
  }
  if (texcoords) {
    soup.texcoords = attrib.texcoords;
  } else {
    soup.texcoord_indices.clear();
  }
  return soup;
}

// Faces with a repeated corner (after welding) or zero area draw nothing and break the
// decimator's and the classifier's assumptions: they are dropped. A mesh with nothing else is
// an error.
void drop_degenerate_faces(const std::string& path, TriangleSoup& soup) {
  size_t kept = 0;
  const size_t n = soup.face_count();
  const bool colors = !soup.face_colors.empty(), groups = !soup.face_groups.empty();
  const bool normals = !soup.normal_indices.empty(), texcoords = !soup.texcoord_indices.empty();
  for (size_t f = 0; f < n; ++f) {
    const uint32_t* t = &soup.indices[3 * f];
    const float* p0 = &soup.positions[3 * size_t{t[0]}];
    const float* p1 = &soup.positions[3 * size_t{t[1]}];
    const float* p2 = &soup.positions[3 * size_t{t[2]}];
    const double u[3] = {double(p1[0]) - p0[0], double(p1[1]) - p0[1], double(p1[2]) - p0[2]};
    const double v[3] = {double(p2[0]) - p0[0], double(p2[1]) - p0[1], double(p2[2]) - p0[2]};
    const double cx = u[1] * v[2] - u[2] * v[1], cy = u[2] * v[0] - u[0] * v[2],
                 cz = u[0] * v[1] - u[1] * v[0];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || cx * cx + cy * cy + cz * cz == 0.0) continue;
    for (int k = 0; k < 3; ++k) soup.indices[3 * kept + k] = t[k];
    if (colors) {
      for (int k = 0; k < 3; ++k) soup.face_colors[3 * kept + k] = soup.face_colors[3 * f + k];
    }
    if (groups) soup.face_groups[kept] = soup.face_groups[f];
    for (int k = 0; k < 3; ++k) {
      if (normals) soup.normal_indices[3 * kept + k] = soup.normal_indices[3 * f + k];
      if (texcoords) soup.texcoord_indices[3 * kept + k] = soup.texcoord_indices[3 * f + k];
    }
    ++kept;
  }
  if (kept == 0) {
    throw InputError(path + ": all " + std::to_string(n) + " faces are degenerate (zero area)");
  }
  soup.indices.resize(3 * kept);
  if (colors) soup.face_colors.resize(3 * kept);
  if (groups) soup.face_groups.resize(kept);
  if (normals) soup.normal_indices.resize(3 * kept);
  if (texcoords) soup.texcoord_indices.resize(3 * kept);
}

}  // namespace

TriangleSoup load_mesh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path + ": no such file");
  }
  const std::string ext = lowercase_extension(path);
  TriangleSoup soup;
  if (ext == ".obj") {
    soup = load_obj(path);
  } else if (ext == ".off") {
    soup = load_off(path);
  } else if (ext == ".ply") {
    soup = load_ply(path);
  } else if (ext == ".stl") {
    soup = load_stl(path);
  } else if (ext == ".gltf" || ext == ".glb") {
    soup = load_gltf(path);
  } else {
    throw InputError(path + ": unsupported mesh format '" + ext +
                     "' (expected .obj, .ply, .off, .stl, .gltf or .glb)");
  }
  check_soup(path, soup);
  weld_vertices(soup);
  drop_degenerate_faces(path, soup);
  return soup;
}

}  // namespace thicket::hybrid
