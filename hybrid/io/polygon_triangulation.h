// Triangulation of a file's polygon faces (OBJ, OFF, PLY) into the triangles thicket imports.
//
// Ear clipping (Meisters 1975) on the polygon projected to its plane (Newell's normal), always
// clipping the ear whose longest edge is shortest. On a convex polygon this clips every other
// corner, then every other of the rest, and so on: layers of small triangles along the boundary,
// whose longest edges add up to about log2(n) / 2 perimeters. A fan from one corner (what the
// importers did before) makes n - 2 slivers through that corner, n / pi perimeters of edges: a
// 1,000-gon's fan made every distance query of simplify --error visit all 998 of them, and was
// wrong for concave polygons, whose fan covers what the polygon does not.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace thicket::hybrid {

// The most point-in-triangle tests one polygon may take (each ear is tested against the reflex
// corners left): about a second. A convex polygon takes none, whatever its size; a star of
// 20,000 corners (half of them reflex) takes about 2^28.
constexpr uint64_t kMaxTriangulationTests = uint64_t{1} << 28;

// Triangles (as corner numbers 0 .. n - 1, in the polygon's winding) of the polygon whose n >= 3
// corners are at corners[0 .. n - 1] (x, y, z each): n - 2 of them, covering it once when it is
// simple. A polygon with no ear left to clip (self-intersecting, or every corner on one line)
// has the rest fanned. Throws std::length_error (what it would take) when the polygon needs more
// than kMaxTriangulationTests tests, std::invalid_argument for n < 3.
std::vector<std::array<uint32_t, 3>> triangulate_polygon(
    const std::vector<std::array<double, 3>>& corners);

}  // namespace thicket::hybrid
