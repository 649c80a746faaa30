// PLY and STL import through CGAL's readers (CGAL/IO/PLY.h, CGAL/IO/STL.h), kept in this one
// translation unit because CGAL's headers are heavy to compile. For PLY, CGAL's header parser and
// property readers drive a loop of our own (CGAL's polygon-soup read_PLY does not return vertex
// normals or texture coordinates).
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Simple_cartesian.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "hybrid/input_error.h"
#include "hybrid/io/detail/mesh_import_formats.h"

namespace thicket::hybrid {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;

// CGAL sizes its arrays from the header's counts. Check them against what the file can hold
// first, so a corrupt header is an error instead of a huge allocation.
void check_ply_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) {
    throw InputError(path + ":1: not a PLY file (expected 'ply')");
  }
  const auto file_size = std::filesystem::file_size(path);
  size_t line_number = 1;
  bool ended = false, any_element = false, in_vertex = false;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream tokens(line);
    std::string keyword, name;
    tokens >> keyword;
    if (keyword == "end_header") {
      // CGAL ends the header only on a line that is exactly "end_header" and reads on past
      // one with more on it; such a line is an error here, so both agree where the header ends.
      std::string rest;
      if (tokens >> rest) {
        throw InputError(path + ":" + std::to_string(line_number) +
                         ": text after end_header ('" + rest + "')");
      }
      ended = true;
      break;
    }
    // CGAL 5.5's reader attaches a property to the last element without checking there is one
    // (found by fuzz_ply): a header that declares a property first is rejected here.
    if (keyword == "property" && !any_element) {
      throw InputError(path + ":" + std::to_string(line_number) +
                       ": a property before any element");
    }
    // CGAL 5.5 reads a vertex coordinate through a cast to a float or double property and
    // dereferences the null result for a coordinate of any other type (found by fuzz_ply).
    if (keyword == "property" && in_vertex) {
      std::string type, count_type, item_type;
      tokens >> type;
      if (type == "list") {
        tokens >> count_type >> item_type;
      }
      tokens >> name;
      const bool real =
          type == "float" || type == "float32" || type == "double" || type == "float64";
      if ((name == "x" || name == "y" || name == "z") && !real) {
        throw InputError(path + ":" + std::to_string(line_number) + ": vertex coordinate '" +
                         name + "' is " + (type == "list" ? "a list" : "'" + type + "'") +
                         ", not float or double");
      }
    }
    if (keyword != "element") continue;
    any_element = true;
    long long count = -1;
    tokens >> name >> count;
    in_vertex = name == "vertex" || name == "vertices";  // the element read_ply takes points from
    // Every vertex or face takes at least 3 bytes (binary) even in the most compact encoding.
    if (count < 0 || static_cast<unsigned long long>(count) * 3 > file_size) {
      throw InputError(path + ":" + std::to_string(line_number) + ": element '" + name +
                       "' count " + std::to_string(count) + " does not fit in a file of " +
                       std::to_string(file_size) + " bytes");
    }
  }
  if (!ended) throw InputError(path + ": PLY header has no end_header");
}

// What a PLY file gives: CGAL's polygon soup and colours, plus per-vertex normals and texture
// coordinates when the vertex element has them.
struct PlyContents {
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  std::vector<CGAL::IO::Color> face_colors, vertex_colors;
  std::vector<float> normals;    // 3 per point, or empty
  std::vector<float> texcoords;  // 2 per point, or empty
};

// CGAL::IO::internal::read_PLY (CGAL 5.5, CGAL/IO/PLY.h) for the vertex and face elements, with
// the vertex element also read for nx ny nz and a texture coordinate pair: s t, u v, texture_u
// texture_v or texture_s texture_t (float or double). Other elements (CGAL's own "halfedge" uvs
// included) are read and ignored, as CGAL's reader does when not asked for them.
bool read_ply(std::istream& is, PlyContents& out) {
  namespace ply = CGAL::IO::internal;
  if (!is.good()) return false;
  ply::PLY_reader reader(false);
  if (!reader.init(is)) {
    is.setstate(std::ios::failbit);
    return false;
  }
  for (std::size_t i = 0; i < reader.number_of_elements(); ++i) {
    ply::PLY_element& element = reader.element(i);
    auto read_item = [&] {
      for (std::size_t k = 0; k < element.number_of_properties(); ++k) {
        element.property(k)->get(is);
        if (is.fail()) return false;
      }
      return true;
    };
    if (element.name() == "vertex" || element.name() == "vertices") {
      auto has_byte = [&](const char* tag) { return element.has_property<std::uint8_t>(tag); };
      const bool colors = (has_byte("red") || has_byte("r")) &&
                          (has_byte("green") || has_byte("g")) &&
                          (has_byte("blue") || has_byte("b"));
      const bool long_names = has_byte("red");
      auto has_real = [&](const char* tag) { return element.has_property<double>(tag); };
      const bool normals = has_real("nx") && has_real("ny") && has_real("nz");
      const char* uv[2] = {nullptr, nullptr};
      for (const auto& tags : {std::array<const char*, 2>{"s", "t"},
                               {"u", "v"},
                               {"texture_u", "texture_v"},
                               {"texture_s", "texture_t"}}) {
        if (!uv[0] && has_real(tags[0]) && has_real(tags[1])) uv[0] = tags[0], uv[1] = tags[1];
      }
      for (std::size_t j = 0; j < element.number_of_items(); ++j) {
        if (!read_item()) return false;
        double x, y, z;
        element.assign(x, "x");
        element.assign(y, "y");
        element.assign(z, "z");
        out.points.emplace_back(x, y, z);
        if (colors) {
          std::uint8_t r, g, b;
          element.assign(r, long_names ? "red" : "r");
          element.assign(g, long_names ? "green" : "g");
          element.assign(b, long_names ? "blue" : "b");
          out.vertex_colors.emplace_back(r, g, b);
        }
        if (normals) {
          for (const char* tag : {"nx", "ny", "nz"}) {
            double n;
            element.assign(n, tag);
            out.normals.push_back(static_cast<float>(n));
          }
        }
        if (uv[0]) {
          for (const char* tag : uv) {
            double t;
            element.assign(t, tag);
            out.texcoords.push_back(static_cast<float>(t));
          }
        }
      }
    } else if (element.name() == "face" || element.name() == "faces") {
      auto faces = std::back_inserter(out.face_colors);
      bool read = false;
      if (element.has_property<std::vector<std::int32_t>>("vertex_indices")) {
        read =
            ply::read_PLY_faces<std::int32_t>(is, element, out.polygons, faces, "vertex_indices");
      } else if (element.has_property<std::vector<std::uint32_t>>("vertex_indices")) {
        read =
            ply::read_PLY_faces<std::uint32_t>(is, element, out.polygons, faces, "vertex_indices");
      } else if (element.has_property<std::vector<std::int32_t>>("vertex_index")) {
        read = ply::read_PLY_faces<std::int32_t>(is, element, out.polygons, faces, "vertex_index");
      } else if (element.has_property<std::vector<std::uint32_t>>("vertex_index")) {
        read = ply::read_PLY_faces<std::uint32_t>(is, element, out.polygons, faces, "vertex_index");
      }
      if (!read) return false;  // no vertex indices (or a failed read)
    } else {
      for (std::size_t j = 0; j < element.number_of_items(); ++j) {
        if (!read_item()) return false;
      }
    }
  }
  return !is.fail();
}

TriangleSoup to_soup(const std::string& path, const std::vector<Point>& points,
                     const std::vector<std::vector<std::size_t>>& polygons,
                     const std::vector<CGAL::IO::Color>& face_colors,
                     const std::vector<CGAL::IO::Color>& vertex_colors) {
  TriangleSoup soup;
  soup.positions.reserve(3 * points.size());
  for (const Point& p : points) {
    soup.positions.insert(soup.positions.end(), {static_cast<float>(p.x()),
                                                 static_cast<float>(p.y()),
                                                 static_cast<float>(p.z())});
  }
  const bool per_face = face_colors.size() == polygons.size() && !polygons.empty();
  const bool per_vertex = !per_face && vertex_colors.size() == points.size() && !points.empty();
  auto color_of = [](const CGAL::IO::Color& c, int k) {
    const unsigned char v = k == 0 ? c.red() : k == 1 ? c.green() : c.blue();
    return static_cast<float>(v) / 255.0f;  // 8-bit colours, taken as linear albedo
  };
  for (size_t f = 0; f < polygons.size(); ++f) {
    const auto& polygon = polygons[f];
    if (polygon.size() < 3) {
      throw InputError(path + ": face " + std::to_string(f) + " has " +
                       std::to_string(polygon.size()) + " vertices");
    }
    for (size_t index : polygon) {
      if (index >= points.size()) {
        throw InputError(path + ": face " + std::to_string(f) + " uses vertex " +
                         std::to_string(index) + " of " + std::to_string(points.size()));
      }
    }
    for (size_t k = 1; k + 1 < polygon.size(); ++k) {  // fan triangulation
      const size_t corners[3] = {polygon[0], polygon[k], polygon[k + 1]};
      for (size_t v : corners) soup.indices.push_back(static_cast<uint32_t>(v));
      for (int c = 0; c < 3; ++c) {
        if (per_face) {
          soup.face_colors.push_back(color_of(face_colors[f], c));
        } else if (per_vertex) {
          float sum = 0;
          for (size_t v : corners) sum += color_of(vertex_colors[v], c);
          soup.face_colors.push_back(sum / 3);
        }
      }
    }
  }
  return soup;
}

}  // namespace

TriangleSoup load_ply(const std::string& path) {
  check_ply_header(path);
  std::ifstream in(path, std::ios::binary);
  PlyContents ply;
  // CGAL's reader throws for some malformed lists (a negative count: std::length_error; a huge
  // one: std::bad_alloc; found by fuzz_ply): those are the file's fault too.
  bool read = false;
  try {
    read = read_ply(in, ply);
  } catch (const std::exception& e) {
    throw InputError(path + ": malformed PLY file (" + e.what() + ")");
  }
  if (!read) throw InputError(path + ": malformed or truncated PLY file");
  TriangleSoup soup = to_soup(path, ply.points, ply.polygons, ply.face_colors, ply.vertex_colors);
  // Per-vertex attributes: each corner's is its vertex's (indices as read, before welding).
  if (!ply.normals.empty()) {
    soup.normals = std::move(ply.normals);
    soup.normal_indices = soup.indices;
  }
  if (!ply.texcoords.empty()) {
    soup.texcoords = std::move(ply.texcoords);
    soup.texcoord_indices = soup.indices;
  }
  return soup;
}

TriangleSoup load_stl(const std::string& path) {
  std::vector<Point> points;
  std::vector<std::array<std::size_t, 3>> triangles;
  // CGAL accepts an ASCII file cut off inside its first facet as an empty mesh: say what it is.
  bool read = false;
  try {
    read = CGAL::IO::read_STL(path, points, triangles, CGAL::parameters::verbose(false));
  } catch (const std::exception& e) {
    throw InputError(path + ": malformed STL file (" + e.what() + ")");
  }
  if (!read || triangles.empty()) {
    throw InputError(path + ": malformed or truncated STL file (no complete facet)");
  }
  std::vector<std::vector<std::size_t>> polygons;
  polygons.reserve(triangles.size());
  for (const auto& t : triangles) polygons.push_back({t[0], t[1], t[2]});
  return to_soup(path, points, polygons, {}, {});
}

}  // namespace thicket::hybrid
