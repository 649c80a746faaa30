// PLY, OFF and STL import through CGAL's readers (CGAL/IO/PLY.h, CGAL/IO/OFF.h, CGAL/IO/STL.h),
// kept in this one translation unit because CGAL's headers are heavy to compile. For PLY, CGAL's
// header parser and property readers drive a loop of our own (CGAL's polygon-soup read_PLY does
// not return vertex normals, texture coordinates or a face's group).
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <type_traits>
#include <vector>

#include "hybrid/input_error.h"
#include "hybrid/io/detail/mesh_import_formats.h"
#include "hybrid/io/polygon_triangulation.h"
#include "hybrid/io/srgb.h"

namespace thicket::hybrid {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;

// CGAL sizes its arrays from the header's counts. Check them against what the file can hold
// first, so a corrupt header is an error instead of a huge allocation. Returns whether the file
// is ASCII (read_ply bounds its lists' counts by that).
bool check_ply_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) {
    throw InputError(path + ":1: not a PLY file (expected 'ply')");
  }
  const auto file_size = std::filesystem::file_size(path);
  size_t line_number = 1;
  bool ended = false, any_element = false, in_vertex = false, ascii = false;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream tokens(line);
    std::string keyword, name;
    tokens >> keyword;
    // CGAL takes the format from the second word of the second line, whatever the first is.
    if (line_number == 2) {
      std::string format;
      tokens >> format;
      ascii = format == "ascii";
    }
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
  return ascii;
}

// What a PLY file gives: CGAL's polygon soup and colours, plus per-vertex normals and texture
// coordinates when the vertex element has them, and each face's group (thicket's own output).
struct PlyContents {
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  std::vector<CGAL::IO::Color> face_colors, vertex_colors;  // 8-bit: sRGB-encoded
  std::vector<float> linear_vertex_colors;  // float red green blue: linear, 3 per point
  std::vector<float> normals;    // 3 per point, or empty
  std::vector<float> texcoords;  // 2 per point, or empty
  std::vector<int64_t> face_groups;  // one per polygon, or empty
};

// One face element item's vertex indices, whichever of the names and integer types it uses.
template <typename Index>
bool read_indices(CGAL::IO::internal::PLY_element& element, const char* tag,
                  std::vector<std::size_t>& polygon) {
  if (!element.has_property<std::vector<Index>>(tag)) return false;
  std::vector<Index> indices;
  element.assign(indices, tag);
  polygon.clear();
  for (Index i : indices) {
    // A negative index is out of range like any other (to_soup names it).
    polygon.push_back(i < 0 ? std::numeric_limits<std::size_t>::max() : std::size_t(i));
  }
  return true;
}

namespace ply = CGAL::IO::internal;

// How to peek at the count of a list property of CGAL's reader before it reads the list: the
// count is read and the stream put back (cheap: read_ply's stream is in memory).
struct ListCount {
  // The count, the largest count for a negative one, or nothing where it cannot be read.
  std::optional<std::uint64_t> (*peek)(const ply::PLY_read_number&, std::istream&) = nullptr;
  std::size_t item_bytes = 0;
};

template <typename Size, typename Item>
bool match_list(const ply::PLY_read_number& property, ListCount& list) {
  if (!dynamic_cast<const ply::PLY_read_typed_list_with_typed_size<Size, Item>*>(&property)) {
    return false;
  }
  list.peek = [](const ply::PLY_read_number& p, std::istream& is) -> std::optional<std::uint64_t> {
    const auto at = is.tellg();
    const Size n = p.template read<Size>(is);
    if (is.fail()) return std::nullopt;
    is.seekg(at);
    if constexpr (std::is_signed_v<Size>) {
      if (n < 0) return std::numeric_limits<std::uint64_t>::max();
    }
    return std::uint64_t(n);
  };
  list.item_bytes = sizeof(Item);
  return true;
}

template <typename Size>
bool match_list_of_any_item(const ply::PLY_read_number& property, ListCount& list) {
  // The item types CGAL 5.5's header parser makes lists of (TRY_TO_GENERATE_LIST_PROPERTY).
  return match_list<Size, std::int8_t>(property, list) ||
         match_list<Size, std::uint8_t>(property, list) ||
         match_list<Size, std::int16_t>(property, list) ||
         match_list<Size, std::uint16_t>(property, list) ||
         match_list<Size, std::int32_t>(property, list) ||
         match_list<Size, std::uint32_t>(property, list) ||
         match_list<Size, float>(property, list) || match_list<Size, double>(property, list);
}

// CGAL's list reader resizes its buffer to the count it reads before reading the items, so a
// corrupt count is a huge allocation (found by fuzz_ply: 7 GB from a uint count). Only a 32-bit
// count can ask for more than a few hundred kilobytes (a negative 8- or 16-bit one throws
// std::length_error, which load_ply reports), so those lists are found once per element and
// their counts checked against what is left of the file: in binary every item takes its type's
// bytes, in ASCII at least a digit and a separator.
std::vector<ListCount> wide_list_counts(const ply::PLY_element& element) {
  std::vector<ListCount> lists(element.number_of_properties());
  for (std::size_t k = 0; k < lists.size(); ++k) {
    const auto& property = *const_cast<ply::PLY_element&>(element).property(k);
    match_list_of_any_item<std::uint32_t>(property, lists[k]) ||
        match_list_of_any_item<std::int32_t>(property, lists[k]);
  }
  return lists;
}

// False where the count cannot be read: CGAL's reader would then size the list from an
// uninitialised count (found by fuzz_ply: an ASCII file ending before a list).
bool check_list_fits(const std::string& path, const ply::PLY_element& element, std::size_t item,
                     const ply::PLY_read_number& property, const ListCount& list,
                     std::istream& is, bool ascii, std::uint64_t file_size) {
  if (!list.peek) return true;
  const std::optional<std::uint64_t> read = list.peek(property, is);
  if (!read) return false;
  const std::uint64_t count = *read;
  const auto at = is.tellg();
  const std::uint64_t left =
      at < 0 ? 0 : file_size - std::min<std::uint64_t>(file_size, std::uint64_t(at));
  const std::uint64_t most = ascii ? (left + 1) / 2 : left / list.item_bytes;
  if (count <= most) return true;
  const std::string what = count == std::numeric_limits<std::uint64_t>::max()
                               ? "a negative count"
                               : std::to_string(count) + " entries";
  throw InputError(path + ": malformed PLY file (element '" + element.name() + "' item " +
                   std::to_string(item) + ": list '" + property.name() + "' has " + what +
                   ", more than the " + std::to_string(left) + " bytes left in the file hold)");
}

// CGAL::IO::internal::read_PLY (CGAL 5.5, CGAL/IO/PLY.h) for the vertex and face elements, with
// the vertex element also read for nx ny nz and a texture coordinate pair: s t, u v, texture_u
// texture_v or texture_s texture_t (float or double). Other elements (CGAL's own "halfedge" uvs
// included) are read and ignored, as CGAL's reader does when not asked for them.
bool read_ply(const std::string& path, std::istream& is, std::uint64_t file_size, bool ascii,
              PlyContents& out) {
  if (!is.good()) return false;
  ply::PLY_reader reader(false);
  if (!reader.init(is)) {
    is.setstate(std::ios::failbit);
    return false;
  }
  for (std::size_t i = 0; i < reader.number_of_elements(); ++i) {
    ply::PLY_element& element = reader.element(i);
    const std::vector<ListCount> lists = wide_list_counts(element);
    std::size_t item = 0;
    auto read_item = [&] {
      for (std::size_t k = 0; k < element.number_of_properties(); ++k) {
        if (!check_list_fits(path, element, item, *element.property(k), lists[k], is, ascii,
                             file_size)) {
          return false;
        }
        element.property(k)->get(is);
        if (is.fail()) return false;
      }
      ++item;
      return true;
    };
    if (element.name() == "vertex" || element.name() == "vertices") {
      auto has_byte = [&](const char* tag) { return element.has_property<std::uint8_t>(tag); };
      const bool colors = (has_byte("red") || has_byte("r")) &&
                          (has_byte("green") || has_byte("g")) &&
                          (has_byte("blue") || has_byte("b"));
      const bool long_names = has_byte("red");
      auto has_real = [&](const char* tag) { return element.has_property<double>(tag); };
      const bool real_colors = !colors && has_real("red") && has_real("green") && has_real("blue");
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
        if (real_colors) {
          for (const char* tag : {"red", "green", "blue"}) {
            double c;
            element.assign(c, tag);
            out.linear_vertex_colors.push_back(static_cast<float>(c));
          }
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
      auto has_byte = [&](const char* tag) { return element.has_property<std::uint8_t>(tag); };
      const bool colors = has_byte("red") && has_byte("green") && has_byte("blue");
      const bool signed_group = element.has_property<std::int32_t>("group");
      const bool unsigned_group = element.has_property<std::uint32_t>("group");
      bool read = true;
      for (std::size_t j = 0; j < element.number_of_items() && read; ++j) {
        if (!read_item()) return false;
        std::vector<std::size_t> polygon;
        read = false;
        for (const char* tag : {"vertex_indices", "vertex_index"}) {
          read = read || read_indices<std::int32_t>(element, tag, polygon) ||
                 read_indices<std::uint32_t>(element, tag, polygon);
        }
        out.polygons.push_back(std::move(polygon));
        if (colors) {
          std::uint8_t r, g, b;
          element.assign(r, "red");
          element.assign(g, "green");
          element.assign(b, "blue");
          out.face_colors.emplace_back(r, g, b);
        }
        if (signed_group) {
          std::int32_t group;
          element.assign(group, "group");
          out.face_groups.push_back(group);
        } else if (unsigned_group) {
          std::uint32_t group;
          element.assign(group, "group");
          out.face_groups.push_back(group);
        }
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

// The soup of a file's polygons (triangulated: polygon_triangulation.h), its colours decoded to
// linear, its groups numbered densely in the order of their ids.
TriangleSoup to_soup(const std::string& path, const PlyContents& in) {
  const auto& points = in.points;
  const auto& polygons = in.polygons;
  TriangleSoup soup;
  soup.positions.reserve(3 * points.size());
  for (const Point& p : points) {
    soup.positions.insert(soup.positions.end(), {static_cast<float>(p.x()),
                                                 static_cast<float>(p.y()),
                                                 static_cast<float>(p.z())});
  }
  const bool per_face = in.face_colors.size() == polygons.size() && !polygons.empty();
  auto linear = [](const CGAL::IO::Color& c) {
    return std::array<float, 3>{srgb_byte_to_linear(c.red()), srgb_byte_to_linear(c.green()),
                                srgb_byte_to_linear(c.blue())};
  };
  if (in.vertex_colors.size() == points.size() && !points.empty()) {
    for (const auto& c : in.vertex_colors) {
      const auto rgb = linear(c);
      soup.vertex_colors.insert(soup.vertex_colors.end(), rgb.begin(), rgb.end());
    }
  } else if (in.linear_vertex_colors.size() == 3 * points.size()) {
    soup.vertex_colors = in.linear_vertex_colors;
  }
  // Groups: thicket writes -1 for faces of no group (element detail).
  const bool grouped =
      in.face_groups.size() == polygons.size() &&
      std::any_of(in.face_groups.begin(), in.face_groups.end(), [](int64_t g) { return g >= 0; });
  std::map<int64_t, uint32_t> dense_group;
  if (grouped) {
    for (int64_t g : in.face_groups) dense_group.emplace(g, 0);
    for (auto& [id, dense] : dense_group) {
      dense = static_cast<uint32_t>(soup.group_names.size());
      soup.group_names.push_back(id < 0 ? "(no group)" : "group " + std::to_string(id));
    }
  }
  for (size_t f = 0; f < polygons.size(); ++f) {
    const auto& polygon = polygons[f];
    if (polygon.size() < 3) {
      throw InputError(path + ": face " + std::to_string(f) + " has " +
                       std::to_string(polygon.size()) + " vertices");
    }
    for (size_t index : polygon) {
      if (index >= points.size()) {
        throw InputError(path + ": face " + std::to_string(f) + " uses vertex " +
                         (index == std::numeric_limits<std::size_t>::max()
                              ? std::string("-1")
                              : std::to_string(index)) +
                         " of " + std::to_string(points.size()));
      }
    }
    const std::array<float, 3> color =
        per_face ? linear(in.face_colors[f]) : std::array<float, 3>{0, 0, 0};
    std::vector<std::array<double, 3>> corners;
    corners.reserve(polygon.size());
    for (size_t index : polygon) {
      corners.push_back({points[index].x(), points[index].y(), points[index].z()});
    }
    std::vector<std::array<uint32_t, 3>> triangles;
    try {
      triangles = triangulate_polygon(corners);
    } catch (const std::length_error& e) {
      throw InputError(path + ": face " + std::to_string(f) + ": " + e.what());
    }
    for (const auto& triangle : triangles) {
      for (uint32_t k : triangle) soup.indices.push_back(static_cast<uint32_t>(polygon[k]));
      if (per_face) soup.face_colors.insert(soup.face_colors.end(), color.begin(), color.end());
      if (grouped) soup.face_groups.push_back(dense_group.at(in.face_groups[f]));
    }
  }
  // Per-vertex attributes: each corner's is its vertex's (indices as read, before welding).
  if (in.normals.size() == 3 * points.size() && !points.empty()) {
    soup.normals = in.normals;
    soup.normal_indices = soup.indices;
  }
  if (in.texcoords.size() == 2 * points.size() && !points.empty()) {
    soup.texcoords = in.texcoords;
    soup.texcoord_indices = soup.indices;
  }
  return soup;
}

}  // namespace

TriangleSoup load_ply(const std::string& path) {
  const bool ascii = check_ply_header(path);
  // In memory, so that read_ply's look at a list's count and back is cheap.
  std::ifstream file(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const std::uint64_t file_size = bytes.size();
  std::istringstream in(std::move(bytes));
  PlyContents ply;
  // CGAL's reader throws for some malformed lists (a negative count: std::length_error; a huge
  // one: std::bad_alloc; found by fuzz_ply): those are the file's fault too.
  bool read = false;
  try {
    read = read_ply(path, in, file_size, ascii, ply);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path + ": malformed PLY file (" + e.what() + ")");
  }
  if (!read) throw InputError(path + ": malformed or truncated PLY file");
  return to_soup(path, ply);
}

TriangleSoup load_off(const std::string& path) {
  const OffLayout layout = off_check(path);  // a well-formed file from here on, or InputError
  std::ifstream file(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  // CGAL's File_scanner_OFF sets the index of a vertex's texture coordinates (first_color_index
  // + color_entries) only under a C header, and reads them from uninitialised indices without
  // one (found by fuzz_off: "STOFF" overran its buffer). Read as STCOFF, whose colour count it
  // computes as 0 for these lines (off_check refused colours under a header without C).
  if (layout.textures && !layout.colors) text.insert(layout.header_offset + 2, "C");
  std::istringstream in(text);
  PlyContents off;
  std::vector<Kernel::Vector_3> normals;
  std::vector<Kernel::Point_2> texcoords;
  const bool read = CGAL::IO::read_OFF(
      in, off.points, off.polygons,
      CGAL::parameters::vertex_normal_output_iterator(std::back_inserter(normals))
          .vertex_color_output_iterator(std::back_inserter(off.vertex_colors))
          .vertex_texture_output_iterator(std::back_inserter(texcoords))
          .face_color_output_iterator(std::back_inserter(off.face_colors))
          .verbose(false));
  if (!read) throw InputError(path + ": malformed OFF file (CGAL's reader stopped)");
  for (const auto& n : normals) {
    off.normals.insert(off.normals.end(), {static_cast<float>(n.x()), static_cast<float>(n.y()),
                                           static_cast<float>(n.z())});
  }
  for (const auto& t : texcoords) {
    off.texcoords.insert(off.texcoords.end(),
                         {static_cast<float>(t.x()), static_cast<float>(t.y())});
  }
  return to_soup(path, off);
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
  PlyContents stl;
  stl.points = std::move(points);
  stl.polygons.reserve(triangles.size());
  for (const auto& t : triangles) stl.polygons.push_back({t[0], t[1], t[2]});
  return to_soup(path, stl);
}

}  // namespace thicket::hybrid
