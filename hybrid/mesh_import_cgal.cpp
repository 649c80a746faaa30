// PLY and STL import through CGAL's polygon-soup readers (CGAL/IO/PLY.h, CGAL/IO/STL.h), kept in
// this one translation unit because CGAL's headers are heavy to compile.
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Simple_cartesian.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hybrid/input_error.h"
#include "hybrid/mesh_import_formats.h"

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
  bool ended = false, any_element = false;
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
    if (keyword != "element") continue;
    any_element = true;
    long long count = -1;
    tokens >> name >> count;
    // Every vertex or face takes at least 3 bytes (binary) even in the most compact encoding.
    if (count < 0 || static_cast<unsigned long long>(count) * 3 > file_size) {
      throw InputError(path + ":" + std::to_string(line_number) + ": element '" + name +
                       "' count " + std::to_string(count) + " does not fit in a file of " +
                       std::to_string(file_size) + " bytes");
    }
  }
  if (!ended) throw InputError(path + ": PLY header has no end_header");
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
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  std::vector<CGAL::IO::Color> face_colors, vertex_colors;
  // CGAL's reader throws for some malformed lists (a negative count: std::length_error; a huge
  // one: std::bad_alloc; found by fuzz_ply): those are the file's fault too.
  bool read = false;
  try {
    read = CGAL::IO::read_PLY(in, points, polygons, face_colors, vertex_colors, false);
  } catch (const std::exception& e) {
    throw InputError(path + ": malformed PLY file (" + e.what() + ")");
  }
  if (!read) throw InputError(path + ": malformed or truncated PLY file");
  return to_soup(path, points, polygons, face_colors, vertex_colors);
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
