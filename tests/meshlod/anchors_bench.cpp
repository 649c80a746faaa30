// meshlod against the anchors on real meshes: CGAL's edge collapse with Garland-Heckbert plane
// policies, meshoptimizer's meshopt_simplify, OpenMesh's stock DecimaterT + ModQuadricT, and
// meshlod's own DecimaterT path (Placement::input_vertex), each from plain arrays to plain
// arrays, at 50 %, 10 % and 1 % of the faces. Time per call is Google Benchmark's; error
// (measure_error, relative to the bbox diagonal) and CGAL's manifold / self-intersection checks
// are computed once on the last output, outside the timing. At the end a markdown table of all
// rows is printed (bench/meshlod.md is that table).
//
// Needs THICKET_MESH_DIR = the CGAL data set's data/meshes folder (see bench/meshlod.md).
// This is the benchmark's only CGAL translation unit.
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_plane_policies.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <benchmark/benchmark.h>
#include <meshoptimizer.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "meshlod/decimate.h"
#include "meshlod/error.h"
#include "off_reader.h"

namespace thicket::meshlod {
namespace {

using K = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<K::Point_3>;
namespace SMS = CGAL::Surface_mesh_simplification;

// CGAL 5.5's num_faces() counts removed faces too (BUILD-NOTES): stop on number_of_faces().
struct StopAtFaces {
  const SurfaceMesh* sm;
  size_t target;
  template <class F, class Profile>
  bool operator()(const F&, const Profile&, std::size_t, std::size_t) const {
    return sm->number_of_faces() <= target;
  }
};

Mesh cgal_garland_heckbert(const Mesh& in, size_t target) {
  SurfaceMesh sm;
  using VI = SurfaceMesh::Vertex_index;
  for (size_t v = 0; v < in.vertex_count(); ++v)
    sm.add_vertex(K::Point_3(in.positions[3 * v], in.positions[3 * v + 1], in.positions[3 * v + 2]));
  for (size_t f = 0; f < in.face_count(); ++f)
    sm.add_face(VI(in.indices[3 * f]), VI(in.indices[3 * f + 1]), VI(in.indices[3 * f + 2]));
  SMS::GarlandHeckbert_plane_policies<SurfaceMesh, K> gh(sm);
  SMS::edge_collapse(sm, StopAtFaces{&sm, target},
                     CGAL::parameters::get_cost(gh.get_cost()).get_placement(gh.get_placement()));
  sm.collect_garbage();
  Mesh out;
  for (const auto v : sm.vertices())
    for (int c = 0; c < 3; ++c) out.positions.push_back(static_cast<float>(sm.point(v)[c]));
  for (const auto f : sm.faces())
    for (const auto v : CGAL::vertices_around_face(sm.halfedge(f), sm))
      out.indices.push_back(static_cast<uint32_t>(v.idx()));
  return out;
}

Mesh meshopt(const Mesh& in, size_t target) {
  Mesh out;
  out.positions = in.positions;  // meshopt_simplify keeps the vertex buffer; unused ones are fine
  out.indices.resize(in.indices.size());
  float error = 0;
  // target_error 1 = no error limit (relative to the extent): stop on the face count only.
  const size_t n = meshopt_simplify(out.indices.data(), in.indices.data(), in.indices.size(),
                                    in.positions.data(), in.vertex_count(), 3 * sizeof(float),
                                    3 * target, 1.0f, 0, &error);
  out.indices.resize(n);
  return out;
}

Mesh openmesh_stock(const Mesh& in, size_t target) {
  using OmMesh = OpenMesh::TriMesh_ArrayKernelT<>;
  OmMesh om;
  om.request_vertex_status();
  om.request_edge_status();
  om.request_halfedge_status();
  om.request_face_status();
  for (size_t v = 0; v < in.vertex_count(); ++v)
    om.add_vertex(OmMesh::Point(in.positions[3 * v], in.positions[3 * v + 1], in.positions[3 * v + 2]));
  for (size_t f = 0; f < in.face_count(); ++f)
    om.add_face(OmMesh::VertexHandle(int(in.indices[3 * f])),
                OmMesh::VertexHandle(int(in.indices[3 * f + 1])),
                OmMesh::VertexHandle(int(in.indices[3 * f + 2])));
  {
    OpenMesh::Decimater::DecimaterT<OmMesh> decimater(om);
    OpenMesh::Decimater::ModQuadricT<OmMesh>::Handle quadric;
    decimater.add(quadric);
    decimater.initialize();
    decimater.decimate_to_faces(0, target);
    om.garbage_collection();
  }
  Mesh out;
  for (const auto v : om.vertices())
    for (int c = 0; c < 3; ++c) out.positions.push_back(om.point(v)[c]);
  for (const auto f : om.faces())
    for (const auto v : om.fv_range(f)) out.indices.push_back(uint32_t(v.idx()));
  return out;
}

Mesh meshlod_with(const Mesh& in, size_t target, Placement placement) {
  DecimationSettings s;
  s.target_faces = target;
  s.placement = placement;
  return decimate(in, s).mesh;
}

struct Row {
  std::string mesh, method;
  int percent;
  size_t faces_in, faces_out;
  double ms, cpu_ms, hausdorff, rms;
  MeshCheck check;
};
std::vector<Row>& rows() {
  static std::vector<Row> r;
  return r;
}

using Method = std::function<Mesh(const Mesh&, size_t)>;

void run(benchmark::State& state, const std::string& name, const Mesh& in, int percent,
         const std::string& method_name, const Method& method) {
  const size_t target = in.face_count() * size_t(percent) / 100;
  Mesh out;
  double seconds = 0, cpu_seconds = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    out = method(in, target);
    cpu_seconds += double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    benchmark::DoNotOptimize(out.indices.data());
  }
  const MeshError e = measure_error(in, out);
  const MeshCheck c = check_mesh(out);
  state.counters["faces"] = double(out.face_count());
  state.counters["hausdorff"] = e.hausdorff;
  state.counters["rms"] = e.rms;
  state.counters["self_intersects"] = c.self_intersects;
  state.counters["manifold"] = c.manifold;
  // Google Benchmark may run a benchmark more than once (to pick the iteration count): the last
  // run is the one it reports.
  Row row{name, method_name, percent, in.face_count(), out.face_count(),
          1e3 * seconds / double(state.iterations()),
          1e3 * cpu_seconds / double(state.iterations()), e.hausdorff, e.rms, c};
  for (Row& r : rows())
    if (r.mesh == name && r.method == method_name && r.percent == percent) {
      r = row;
      return;
    }
  rows().push_back(row);
}

}  // namespace
}  // namespace thicket::meshlod

int main(int argc, char** argv) {
  using namespace thicket::meshlod;
  benchmark::Initialize(&argc, argv);
  const std::string dir = test_meshes::mesh_dir();
  if (dir.empty())
    std::fprintf(stderr,
                 "THICKET_MESH_DIR is not set: no anchor comparison (point it at the CGAL data "
                 "set's data/meshes folder, see bench/meshlod.md)\n");
  static std::map<std::string, Mesh> meshes;
  const std::vector<std::pair<std::string, Method>> methods = {
      {"meshlod", [](const Mesh& m, size_t t) { return meshlod_with(m, t, Placement::optimal); }},
      {"meshlod input_vertex (DecimaterT)",
       [](const Mesh& m, size_t t) { return meshlod_with(m, t, Placement::input_vertex); }},
      {"OpenMesh stock ModQuadricT", openmesh_stock},
      {"CGAL GH plane", cgal_garland_heckbert},
      {"meshopt_simplify", meshopt},
  };
  for (const char* file : {"armadillo.off", "fandisk.off", "refined_elephant.off"}) {
    if (dir.empty()) break;
    try {
      meshes[file] = test_meshes::read_off(dir + "/" + file);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "skipping %s: %s\n", file, e.what());
      continue;
    }
    for (const int percent : {50, 10, 1})
      for (const auto& [method_name, method] : methods) {
        const std::string name = std::string(file) + "/" + std::to_string(percent) + "%/" + method_name;
        benchmark::RegisterBenchmark(name.c_str(),
                                     [file, percent, method_name = method_name,
                                      method = method](benchmark::State& s) {
                                       run(s, file, meshes[file], percent, method_name, method);
                                     })
            ->Unit(benchmark::kMillisecond);
      }
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();

  if (rows().empty()) return 0;
  std::printf("\n| mesh | faces in | target | method | faces out | wall ms | CPU ms | Hausdorff | "
              "RMS | manifold | self-intersects |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows())
    std::printf("| %s | %zu | %d %% | %s | %zu | %.1f | %.1f | %.3e | %.3e | %s | %s |\n",
                r.mesh.c_str(), r.faces_in, r.percent, r.method.c_str(), r.faces_out, r.ms, r.cpu_ms,
                r.hausdorff, r.rms, r.check.manifold ? "yes" : "no",
                r.check.self_intersects ? "yes" : "no");
  return 0;
}
