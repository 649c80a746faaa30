// Minimal OFF reader for the meshlod benchmarks (CGAL's data set is in OFF): vertices and
// polygons (fan-triangulated), '#' comments, no colours. Throws std::runtime_error on bad input.
#pragma once

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "meshlod/mesh.h"

namespace thicket::meshlod::test_meshes {

inline Mesh read_off(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::stringstream text;
  for (std::string line; std::getline(in, line);) {
    const size_t hash = line.find('#');
    text << (hash == std::string::npos ? line : line.substr(0, hash)) << '\n';
  }
  std::string magic;
  size_t nv = 0, nf = 0, ne = 0;
  text >> magic >> nv >> nf >> ne;
  if (magic != "OFF" || !text) throw std::runtime_error(path + ": not an OFF file");
  Mesh m;
  m.positions.resize(3 * nv);
  for (float& c : m.positions) text >> c;
  for (size_t f = 0; f < nf; ++f) {
    size_t n = 0;
    text >> n;
    std::vector<uint32_t> poly(n);
    for (uint32_t& v : poly) text >> v;
    std::string rest;  // optional face colour
    std::getline(text, rest);
    for (size_t k = 1; k + 1 < n; ++k) m.indices.insert(m.indices.end(), {poly[0], poly[k], poly[k + 1]});
  }
  if (!text) throw std::runtime_error(path + ": truncated");
  validate_mesh(m, path.c_str());
  return m;
}

// The CGAL data set's mesh folder: $THICKET_MESH_DIR (e.g. data/meshes of libcgal-demo's
// data.tar.gz, see bench/meshlod.md). Empty if unset.
inline std::string mesh_dir() {
  const char* d = std::getenv("THICKET_MESH_DIR");
  return d ? std::string(d) : std::string();
}

}  // namespace thicket::meshlod::test_meshes
