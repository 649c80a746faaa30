// Per-frame extraction from a progressive mesh against decimating again, at 50 %, 10 % and 1 %
// of the faces. Mesh: $THICKET_MESH_DIR/armadillo.off if set, else a procedural 40k-face sphere.
// The progressive mesh is built once (untimed, measure_errors off: its cost is not the point).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "meshlod/decimate.h"
#include "meshlod/progressive_mesh.h"
#include "off_reader.h"
#include "test_meshes.h"

namespace thicket::meshlod {
namespace {

const Mesh& input() {
  static const Mesh m = [] {
    const std::string dir = test_meshes::mesh_dir();
    if (!dir.empty()) return test_meshes::read_off(dir + "/armadillo.off");
    std::fprintf(stderr, "THICKET_MESH_DIR unset: using a procedural sphere\n");
    return test_meshes::uv_sphere(1.0, 100, 200);
  }();
  return m;
}

const ProgressiveMesh& progressive() {
  static const ProgressiveMesh pm = [] {
    ProgressiveSettings s;
    s.measure_errors = false;
    return build_progressive_mesh(input(), s);
  }();
  return pm;
}

void BM_ExtractLevel(benchmark::State& state) {
  const ProgressiveMesh& pm = progressive();
  const size_t target = input().face_count() * size_t(state.range(0)) / 100;
  size_t faces = 0;
  for (auto _ : state) {
    const Mesh m = extract_for_faces(pm, target);
    faces = m.face_count();
    benchmark::DoNotOptimize(m.indices.data());
  }
  state.counters["faces"] = double(faces);
}

void BM_Redecimate(benchmark::State& state) {
  DecimationSettings s;
  s.target_faces = input().face_count() * size_t(state.range(0)) / 100;
  size_t faces = 0;
  for (auto _ : state) {
    const DecimationResult r = decimate(input(), s);
    faces = r.faces_after;
    benchmark::DoNotOptimize(r.mesh.indices.data());
  }
  state.counters["faces"] = double(faces);
}

void BM_BuildProgressive(benchmark::State& state) {
  ProgressiveSettings s;
  s.measure_errors = state.range(0) != 0;
  for (auto _ : state) benchmark::DoNotOptimize(build_progressive_mesh(input(), s).split_count());
}

BENCHMARK(BM_ExtractLevel)->Arg(50)->Arg(10)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Redecimate)->Arg(50)->Arg(10)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildProgressive)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
}  // namespace thicket::meshlod
