// What carrying vertex attributes costs decimation: the procedural terrain (201 x 201 grid, 80,000
// faces) decimated to 50 %, 10 % and 1 % without attributes, with normals, and with normals and
// texture coordinates (u = x, v = y). Attributes never change which collapses happen (except the
// texture-space fold test), only the interpolation of the kept vertex from the input surface.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>

#include "meshlod/decimate.h"
#include "test_meshes.h"

namespace thicket::meshlod {
namespace {

// 0: none, 1: normals, 2: normals and texcoords.
const Mesh& terrain_with(int attributes) {
  static const std::array<Mesh, 3> all = [] {
    Mesh plain = test_meshes::terrain(201);
    Mesh normals = plain;
    normals.vertex_normals.resize(plain.positions.size());
    for (size_t v = 0; v < plain.vertex_count(); ++v) {
      // The heightfield's normal (-dh/dx, -dh/dy, 1), by central differences.
      const double x = plain.positions[3 * v], y = plain.positions[3 * v + 1], e = 1e-4;
      const double dx =
          (test_meshes::terrain_height(x + e, y) - test_meshes::terrain_height(x - e, y)) / (2 * e);
      const double dy =
          (test_meshes::terrain_height(x, y + e) - test_meshes::terrain_height(x, y - e)) / (2 * e);
      const double l = std::sqrt(dx * dx + dy * dy + 1);
      normals.vertex_normals[3 * v] = static_cast<float>(-dx / l);
      normals.vertex_normals[3 * v + 1] = static_cast<float>(-dy / l);
      normals.vertex_normals[3 * v + 2] = static_cast<float>(1 / l);
    }
    Mesh both = normals;
    for (size_t v = 0; v < plain.vertex_count(); ++v)
      both.texcoords.insert(both.texcoords.end(),
                            {plain.positions[3 * v], plain.positions[3 * v + 1]});
    return std::array<Mesh, 3>{plain, normals, both};
  }();
  return all[size_t(attributes)];
}

void BM_DecimateTerrain(benchmark::State& state) {
  const Mesh& in = terrain_with(int(state.range(1)));
  DecimationSettings s;
  s.target_faces = in.face_count() * size_t(state.range(0)) / 100;
  size_t faces = 0;
  for (auto _ : state) {
    const DecimationResult r = decimate(in, s);
    faces = r.faces_after;
    benchmark::DoNotOptimize(r.mesh.indices.data());
  }
  state.counters["faces"] = double(faces);
}

// Args: percent of the faces kept, attributes (0 none, 1 normals, 2 normals + texcoords).
BENCHMARK(BM_DecimateTerrain)
    ->ArgsProduct({{50, 10, 1}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace
}  // namespace thicket::meshlod
