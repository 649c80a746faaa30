// meshlod against the anchors on real meshes: CGAL's edge collapse with Garland-Heckbert plane
// policies, meshoptimizer's meshopt_simplify, OpenMesh's stock DecimaterT + ModQuadricT, and
// meshlod's own DecimaterT path (Placement::input_vertex), each from plain arrays to plain
// arrays, at 50 %, 10 % and 1 % of the faces. Time per call is Google Benchmark's; error
// (measure_error, relative to the bbox diagonal) and CGAL's manifold / self-intersection checks
// are computed once on the last output, outside the timing. At the end a markdown table of all
// rows is printed (bench/meshlod.md is that table).
//
// Other modes (bench/meshlod.md): --breadth (29 meshes, every method once), --one-off THICKET
// (the command's total time), --worst MESH PERMILLE ... (where meshlod's largest distance lies
// and which collapse put it there), --cpu MESH PERMILLE ... (meshlod's CPU time per call).
// THICKET_MESHLOD_ASPECT_PENALTY and THICKET_MESHLOD_DISTANCE_HOLD override those settings.
//
// Needs THICKET_MESH_DIR = the CGAL data set's data/meshes folder (see bench/meshlod.md).
// This is the benchmark's only CGAL translation unit.
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_plane_policies.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_probabilistic_plane_policies.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <benchmark/benchmark.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <unistd.h>

#include "meshlod/collapse_engine.h"
#include "meshlod/decimate.h"
#include "meshlod/repair.h"
#include "meshlod/error.h"
#include "meshlod/simplify.h"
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

SurfaceMesh to_surface_mesh(const Mesh& in) {
  SurfaceMesh sm;
  using VI = SurfaceMesh::Vertex_index;
  for (size_t v = 0; v < in.vertex_count(); ++v)
    sm.add_vertex(K::Point_3(in.positions[3 * v], in.positions[3 * v + 1], in.positions[3 * v + 2]));
  for (size_t f = 0; f < in.face_count(); ++f)
    sm.add_face(VI(in.indices[3 * f]), VI(in.indices[3 * f + 1]), VI(in.indices[3 * f + 2]));
  return sm;
}

Mesh from_surface_mesh(SurfaceMesh& sm) {
  sm.collect_garbage();
  Mesh out;
  for (const auto v : sm.vertices())
    for (int c = 0; c < 3; ++c) out.positions.push_back(static_cast<float>(sm.point(v)[c]));
  for (const auto f : sm.faces())
    for (const auto v : CGAL::vertices_around_face(sm.halfedge(f), sm))
      out.indices.push_back(static_cast<uint32_t>(v.idx()));
  return out;
}

// CGAL's edge collapse with one of its Garland-Heckbert policy classes (default arguments: the
// discontinuity multiplier 100 on boundary planes, CGAL's default variances).
template <class Policies>
Mesh cgal_policies(const Mesh& in, size_t target) {
  SurfaceMesh sm = to_surface_mesh(in);
  Policies gh(sm);
  SMS::edge_collapse(sm, StopAtFaces{&sm, target},
                     CGAL::parameters::get_cost(gh.get_cost()).get_placement(gh.get_placement()));
  return from_surface_mesh(sm);
}

Mesh cgal_garland_heckbert(const Mesh& in, size_t target) {
  return cgal_policies<SMS::GarlandHeckbert_plane_policies<SurfaceMesh, K>>(in, target);
}

Mesh cgal_probabilistic(const Mesh& in, size_t target) {
  return cgal_policies<SMS::GarlandHeckbert_probabilistic_plane_policies<SurfaceMesh, K>>(in,
                                                                                          target);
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
  // THICKET_MESHLOD_ASPECT_PENALTY=inf: the aspect-ratio limit refuses (bench/meshlod.md's
  // comparison of deferring and refusing).
  if (const char* penalty = std::getenv("THICKET_MESHLOD_ASPECT_PENALTY"))
    s.aspect_penalty = std::strtod(penalty, nullptr);
  // THICKET_MESHLOD_DISTANCE_HOLD=0: without the distance hold (bench/meshlod.md's before rows).
  if (const char* hold = std::getenv("THICKET_MESHLOD_DISTANCE_HOLD"))
    s.distance_hold = std::strtod(hold, nullptr);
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


// What kind of input a mesh is: open (boundary edges), several components, self-intersecting.
struct InputShape {
  size_t boundary_edges = 0, components = 0;
  bool self_intersects = false;
};

InputShape input_shape(const Mesh& in) {
  InputShape s;
  SurfaceMesh sm = to_surface_mesh(in);
  for (const auto e : sm.edges()) s.boundary_edges += sm.is_border(e);
  auto component = sm.add_property_map<SurfaceMesh::Face_index, std::size_t>("f:c").first;
  s.components = CGAL::Polygon_mesh_processing::connected_components(sm, component);
  s.self_intersects = CGAL::Polygon_mesh_processing::does_self_intersect(sm);
  return s;
}

std::map<std::string, bool>& input_self_intersections() {
  static std::map<std::string, bool> m;
  return m;
}
bool input_self_intersects(const std::string& mesh) { return input_self_intersections()[mesh]; }

// --breadth: every method once on many meshes of the data set, none of them used by the tests
// (so the goals of issue 21 are measured on meshes the code was not tuned against).
const char* const kBreadthMeshes[] = {
    // open: holes, rims, many boundary loops
    "mask_cone.off", "head.off", "horizons.off", "three_peaks.off", "elephant-with-holes.off",
    "mushroom.off", "holes.off", "mech-holes-shark.off", "lion.off", "blade.off",
    "lion-head.off", "mannequin-devil.off", "polygon_mesh.off",
    // several components (open)
    "b9_mesh.off", "blobby_3cc.off",
    // closed (bones.off: 26 components, knot2.off: 2)
    "hand.off", "elk.off", "bones.off", "knot1.off", "cow.off", "homer.off", "bull.off",
    "camel.off", "turbine.off", "bear.off", "man.off", "diplodocus.off", "bunny00.off",
    "knot2.off"};
// Levels in thousandths of the input's faces: 10 %, 2 %, 0.5 %.
const int kBreadthPermille[] = {100, 20, 5};

struct BreadthRow {
  std::string mesh, method;
  int permille;
  size_t faces_in, target, faces_out;
  double ms, hausdorff, rms;
  MeshCheck check;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

BreadthRow breadth_row(const std::string& file, const Mesh& in, int permille,
                       const std::string& method_name, const Method& method) {
  const size_t target = std::max<size_t>(1, in.face_count() * size_t(permille) / 1000);
  const auto start = std::chrono::steady_clock::now();
  const Mesh out = method(in, target);
  const double ms =
      1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  BreadthRow r{file, method_name, permille, in.face_count(), target, out.face_count(), ms, 0, 0, {}};
  if (out.face_count() > 0) {
    const MeshError e = measure_error(in, out);
    r.hausdorff = e.hausdorff;
    r.rms = e.rms;
    r.check = check_mesh(out);
  }
  return r;
}

// Per level and method: median and worst of Hausdorff (and RMS, and time) over CGAL GH plane's,
// over the meshes that have both rows.
void print_breadth_summary(const std::vector<BreadthRow>& rows,
                           const std::vector<std::string>& methods) {
  const std::string reference = "CGAL GH plane";
  std::printf("\n| level | method | median Hausdorff ratio | worst (mesh) | within 1.2x | "
              "median RMS ratio | target missed (CGAL GH missed) | self-intersections the input "
              "did not have | median ms ratio |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const int permille : kBreadthPermille)
    for (const std::string& method : methods) {
      if (method == reference) continue;
      std::vector<double> h, rms, ms;
      double worst = 0;
      std::string worst_mesh;
      int within = 0, missed = 0, reference_missed = 0, intersections = 0;
      for (const BreadthRow& r : rows) {
        if (r.permille != permille || r.method != method) continue;
        const BreadthRow* ref = nullptr;
        for (const BreadthRow& q : rows)
          if (q.permille == permille && q.mesh == r.mesh && q.method == reference) ref = &q;
        if (ref == nullptr || !(ref->hausdorff > 0)) continue;
        const double ratio = r.faces_out ? r.hausdorff / ref->hausdorff : 1e9;
        h.push_back(ratio);
        rms.push_back(r.faces_out ? r.rms / ref->rms : 1e9);
        ms.push_back(r.ms / ref->ms);
        within += ratio <= 1.2;
        missed += r.faces_out > r.target;
        reference_missed += ref->faces_out > ref->target;
        intersections += r.check.self_intersects && !input_self_intersects(r.mesh);
        if (ratio > worst) worst = ratio, worst_mesh = r.mesh;
      }
      std::printf("| %.1f %% | %s | %.3f | %.3f (%s) | %d of %zu | %.3f | %d (%d) | %d | %.2f |\n",
                  permille / 10.0, method.c_str(), median(h), worst, worst_mesh.c_str(), within,
                  h.size(), median(rms), missed, reference_missed, intersections, median(ms));
    }
}

// --one-off THICKET: the total time of `THICKET simplify MESH -o OUT --faces N` (10 % of the
// faces; a process, start-up and file I/O included) against CGAL GH's decimation of the same
// mesh (arrays to arrays, in this process) and against reading the OFF file here, on the data
// set's meshes over 40,000 faces. Each time is the best of 3 runs (the machine is shared), as
// wall-clock time and as CPU time (the command's: its processes', from getrusage; the in-process
// calls': this process's), which a loaded machine inflates less.
struct Timing {
  double wall_ms = 1e300, cpu_ms = 1e300;
};

double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * double(t.tv_sec) + 1e-6 * double(t.tv_nsec);
}

double children_cpu_ms() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return 1e3 * double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-3 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

template <class F>
Timing best_of_3(F&& f, bool child) {
  Timing best;
  for (int k = 0; k < 3; ++k) {
    const double cpu0 = child ? children_cpu_ms() : process_cpu_ms();
    const auto start = std::chrono::steady_clock::now();
    f();
    const double wall =
        1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best.wall_ms = std::min(best.wall_ms, wall);
    best.cpu_ms = std::min(best.cpu_ms, (child ? children_cpu_ms() : process_cpu_ms()) - cpu0);
  }
  return best;
}

int run_one_off(const std::string& dir, const std::string& thicket) {
  char folder[] = "/tmp/thicket-one-off-XXXXXX";
  if (!mkdtemp(folder)) return 1;
  const std::string out = std::string(folder) + "/out.ply";
  // The start-up: the same command on a tetrahedron.
  const std::string tetrahedron = std::string(folder) + "/tetrahedron.off";
  std::ofstream(tetrahedron) << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const Timing startup = best_of_3([&] {
    const std::string command = thicket + " simplify " + tetrahedron + " -o " + out +
                                " --faces 2 2> /dev/null";
    if (std::system(command.c_str()) != 0) std::abort();
  }, true);
  std::printf("| mesh | faces in | target | `thicket simplify --faces` ms (CPU) | of which start-up "
              "(the same on a tetrahedron) ms (CPU) | meshlod::simplify in-process ms (CPU) | "
              "CGAL GH ms (CPU) | reading the OFF ms | thicket / CGAL GH, wall (CPU) |\n"
              "|---|---|---|---|---|---|---|---|---|\n");
  for (const char* file : {"diplodocus.off", "armadillo.off", "bunny00.off",
                           "refined_elephant.off"}) {
    const std::string path = dir + "/" + file;
    Mesh in;
    const Timing read = best_of_3([&] { in = test_meshes::read_off(path); }, false);
    const size_t target = in.face_count() / 10;
    const std::string command = thicket + " simplify " + path + " -o " + out + " --faces " +
                                std::to_string(target) + " 2> /dev/null";
    const Timing total = best_of_3([&] {
      if (std::system(command.c_str()) != 0) std::abort();
    }, true);
    SimplifyRequest request;
    request.target_faces = target;
    const Timing in_process = best_of_3([&] { simplify(in, request); }, false);
    const Timing cgal = best_of_3([&] { cgal_garland_heckbert(in, target); }, false);
    std::printf("| %s | %zu | %zu | %.0f (%.0f) | %.0f (%.0f) | %.0f (%.0f) | %.0f (%.0f) | %.0f | "
                "%.2f (%.2f) |\n",
                file, in.face_count(), target, total.wall_ms, total.cpu_ms, startup.wall_ms,
                startup.cpu_ms, in_process.wall_ms, in_process.cpu_ms, cgal.wall_ms, cgal.cpu_ms,
                read.wall_ms, total.wall_ms / cgal.wall_ms, total.cpu_ms / cgal.cpu_ms);
    std::fflush(stdout);
  }
  std::remove(out.c_str());
  std::remove(tetrahedron.c_str());
  rmdir(folder);
  return 0;
}


// --worst MESH PERMILLE: where the largest distance of meshlod's output (and CGAL GH's) lies.
// Diagnostic for a mesh whose Hausdorff ratio is high: the worst sample in each direction
// (input -> output and output -> input), the output face nearest it, and for that face's
// vertices the collapse that last placed them (its quadric cost against the vertex's real
// distance to the input surface).
struct Sampled {
  std::vector<K::Triangle_3> tris;
  std::vector<size_t> face;  // tris[i] is face face[i]
};
Sampled soup_of(const Mesh& m) {
  Sampled s;
  for (size_t f = 0; f < m.face_count(); ++f) {
    K::Point_3 p[3];
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = m.indices[3 * f + k];
      p[k] = K::Point_3(m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]);
    }
    K::Triangle_3 t(p[0], p[1], p[2]);
    if (t.is_degenerate()) continue;
    s.tris.push_back(t);
    s.face.push_back(f);
  }
  return s;
}
using DiagPrimitive = CGAL::AABB_triangle_primitive<K, std::vector<K::Triangle_3>::const_iterator>;
using DiagTree = CGAL::AABB_tree<CGAL::AABB_traits<K, DiagPrimitive>>;

struct Worst {
  double d = 0;
  K::Point_3 at, nearest;
  size_t from_face = 0, to_face = 0;  // the face sampled, the face nearest
};
// The farthest sample of `from` from `to` (vertices and a grid of about `spacing`).
Worst farthest(const Sampled& from, const Sampled& to, double spacing,
               const DiagTree* given = nullptr) {
  DiagTree own;
  if (!given) {
    own.insert(to.tris.begin(), to.tris.end());
    own.accelerate_distance_queries();
  }
  const DiagTree& tree = given ? *given : own;
  Worst w;
  for (size_t i = 0; i < from.tris.size(); ++i) {
    const K::Triangle_3& t = from.tris[i];
    double longest = 0;
    for (int k = 0; k < 3; ++k)
      longest = std::max(longest, std::sqrt(CGAL::squared_distance(t[k], t[(k + 1) % 3])));
    const int n = std::max(1, std::min(200, int(std::ceil(longest / spacing))));
    for (int a = 0; a <= n; ++a)
      for (int b = 0; a + b <= n; ++b) {
        const double u = double(a) / n, v = double(b) / n;
        const K::Point_3 p = t[0] + u * (t[1] - t[0]) + v * (t[2] - t[0]);
        const auto [q, prim] = tree.closest_point_and_primitive(p);
        const double d = std::sqrt(CGAL::squared_distance(p, q));
        if (d > w.d) {
          w.d = d, w.at = p, w.nearest = q, w.from_face = from.face[i];
          w.to_face = to.face[size_t(prim - to.tris.begin())];
        }
      }
  }
  return w;
}

int run_worst(const std::string& dir, const std::string& file, int permille) {
  const Mesh in = test_meshes::read_off(dir + "/" + file);
  const size_t target = std::max<size_t>(1, in.face_count() * size_t(permille) / 1000);
  RepairSettings lenient;
  lenient.max_nonmanifold_fraction = 1.0;
  const RepairedMesh repaired = repair_mesh(in, lenient);
  DecimationSettings s;
  s.target_faces = target;
  if (const char* penalty = std::getenv("THICKET_MESHLOD_ASPECT_PENALTY"))
    s.aspect_penalty = std::strtod(penalty, nullptr);
  if (const char* hold = std::getenv("THICKET_MESHLOD_DISTANCE_HOLD"))
    s.distance_hold = std::strtod(hold, nullptr);
  const detail::CollapseRun run = detail::run_collapses(repaired.mesh, s, target, true);
  Mesh out;  // the run's output, vertex indices kept
  out.positions = run.positions;
  for (size_t f = 0; f < run.face_alive.size(); ++f)
    if (run.face_alive[f])
      for (int k = 0; k < 3; ++k) out.indices.push_back(run.corners[3 * f + k]);
  const Sampled a = soup_of(in), b = soup_of(out), c = soup_of(cgal_garland_heckbert(in, target));
  double area = 0;
  for (const auto& t : a.tris) area += std::sqrt(t.squared_area());
  const double spacing = std::sqrt(area / 1e5);
  const MeshError e = measure_error(in, out);
  const double diag = e.diagonal;
  // The last collapse that placed each vertex, and each vertex's position history.
  std::vector<long> last(run.positions.size() / 3, -1);
  std::vector<int> merged(last.size(), 1);
  for (size_t i = 0; i < run.collapses.size(); ++i) {
    last[run.collapses[i].kept] = long(i);
    merged[run.collapses[i].kept] += merged[run.collapses[i].removed];
  }
  DiagTree in_tree(a.tris.begin(), a.tris.end());
  in_tree.accelerate_distance_queries();
  auto describe = [&](const char* what, const Worst& w, bool forward) {
    std::printf("  %s: %.4e of the diagonal at (%.4g %.4g %.4g), nearest (%.4g %.4g %.4g)\n", what,
                w.d / diag, w.at.x(), w.at.y(), w.at.z(), w.nearest.x(), w.nearest.y(),
                w.nearest.z());
    const size_t face = forward ? w.to_face : w.from_face;
    // out.indices are packed: face index -> its corners.
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = out.indices[3 * face + k];
      const K::Point_3 p(run.positions[3 * v], run.positions[3 * v + 1], run.positions[3 * v + 2]);
      const double d = std::sqrt(in_tree.squared_distance(p));
      if (last[v] < 0) {
        std::printf("    vertex %u: never moved, distance %.3e\n", v, d / diag);
        continue;
      }
      const detail::Collapse& col = run.collapses[size_t(last[v])];
      std::printf("    vertex %u: %d input vertices, distance %.3e; last placed by collapse %ld of "
                  "%zu, sqrt(cost) %.3e\n",
                  v, merged[v], d / diag, last[v], run.collapses.size(), std::sqrt(col.cost) / diag);
    }
  };
  std::printf("%s at %.1f %% (%zu faces): meshlod %zu faces, Hausdorff %.4e\n", file.c_str(),
              permille / 10.0, target, out.face_count(), e.hausdorff);
  describe("input -> meshlod", farthest(a, b, spacing), true);
  describe("meshlod -> input", farthest(b, a, spacing), false);
  const Worst cf = farthest(a, c, spacing), cb = farthest(c, a, spacing);
  std::printf("  CGAL GH: input -> output %.4e at (%.4g %.4g %.4g), output -> input %.4e at "
              "(%.4g %.4g %.4g)\n",
              cf.d / diag, cf.at.x(), cf.at.y(), cf.at.z(), cb.d / diag, cb.at.x(), cb.at.y(),
              cb.at.z());
  // The output faces farthest from the input (output -> input), with their shape.
  auto top_faces = [&](const char* who, const Mesh& m, const Sampled& sm) {
    std::vector<std::pair<double, size_t>> fd;
    for (size_t i = 0; i < sm.tris.size(); ++i) {
      Sampled one;
      one.tris = {sm.tris[i]};
      one.face = {sm.face[i]};
      const Worst w = farthest(one, a, spacing, &in_tree);
      fd.push_back({w.d, i});
    }
    std::sort(fd.rbegin(), fd.rend());
    std::printf("  %s: output faces farthest from the input:\n", who);
    for (size_t j = 0; j < std::min<size_t>(6, fd.size()); ++j) {
      const K::Triangle_3& t = sm.tris[fd[j].second];
      double l[3];
      for (int k = 0; k < 3; ++k) l[k] = std::sqrt(CGAL::squared_distance(t[k], t[(k + 1) % 3]));
      const double longest = std::max({l[0], l[1], l[2]});
      const double aspect_ratio = longest * longest / (2 * std::sqrt(t.squared_area()));
      std::printf("    face %zu: %.3e, longest edge %.3e, aspect %.1f", sm.face[fd[j].second],
                  fd[j].first / diag, longest / diag, aspect_ratio);
      if (&m == &out) {
        long latest = -1;
        for (int k = 0; k < 3; ++k) latest = std::max(latest, last[out.indices[3 * sm.face[fd[j].second] + k]]);
        std::printf(", shaped by collapse %ld (sqrt cost %.3e)", latest,
                    latest >= 0 ? std::sqrt(run.collapses[size_t(latest)].cost) / diag : 0.0);
      }
      std::printf("\n");
    }
  };
  top_faces("meshlod", out, b);
  const Mesh cgal_out = cgal_garland_heckbert(in, target);
  top_faces("CGAL GH", cgal_out, c);
  // How the quadric cost of the collapses compares with the real distance of the vertex they
  // place, over the whole run: the ratio distance / sqrt(cost) of the final vertices.
  std::vector<double> ratio;
  double worst_ratio = 0;
  uint32_t worst_v = 0;
  for (size_t v = 0; v < last.size(); ++v) {
    if (!run.vertex_alive[v] || last[v] < 0) continue;
    const K::Point_3 p(run.positions[3 * v], run.positions[3 * v + 1], run.positions[3 * v + 2]);
    const double d = std::sqrt(in_tree.squared_distance(p));
    const double q = std::sqrt(run.collapses[size_t(last[v])].cost);
    if (q > 0) ratio.push_back(d / q);
    if (d / diag > 0.5 * e.hausdorff && (q == 0 || d / q > worst_ratio))
      worst_ratio = q > 0 ? d / q : 1e9, worst_v = uint32_t(v);
  }
  std::printf("  vertex distance / sqrt(last cost): median %.3f over %zu moved vertices; among "
              "vertices farther than half the Hausdorff distance the largest is %.3f (vertex %u)\n",
              median(ratio), ratio.size(), worst_ratio, worst_v);
  return 0;
}

// "a,b,c" -> {"a", "b", "c"}
std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> out;
  for (std::string rest = list; !rest.empty();) {
    const size_t comma = rest.find(',');
    out.push_back(rest.substr(0, comma));
    rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
  }
  return out;
}

int run_breadth(const std::string& dir, std::vector<std::pair<std::string, Method>> methods) {
  // THICKET_BREADTH_METHODS="meshlod,CGAL GH plane" runs only those (by name; the summary needs
  // CGAL GH plane, its reference).
  if (const char* list = std::getenv("THICKET_BREADTH_METHODS")) {
    const std::vector<std::string> wanted = split_list(list);
    methods.erase(std::remove_if(methods.begin(), methods.end(),
                                 [&](const auto& m) {
                                   return std::find(wanted.begin(), wanted.end(), m.first) ==
                                          wanted.end();
                                 }),
                  methods.end());
  }
  std::vector<BreadthRow> rows;
  std::vector<std::string> names;
  for (const auto& m : methods) names.push_back(m.first);
  std::printf("| mesh | faces in | boundary edges | components | input self-intersects | level | "
              "method | target | faces out | ms | Hausdorff | RMS | manifold | self-intersects |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  // THICKET_BREADTH_MESHES=a.off,b.off runs those instead (to split a run across processes).
  std::vector<std::string> files(std::begin(kBreadthMeshes), std::end(kBreadthMeshes));
  if (const char* list = std::getenv("THICKET_BREADTH_MESHES")) files = split_list(list);
  for (const std::string& name : files) {
    const char* file = name.c_str();
    Mesh in;
    try {
      in = test_meshes::read_off(dir + "/" + file);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "skipping %s: %s\n", file, e.what());
      continue;
    }
    const InputShape shape = input_shape(in);
    input_self_intersections()[file] = shape.self_intersects;
    for (const int permille : kBreadthPermille)
      for (const auto& [method_name, method] : methods) {
        rows.push_back(breadth_row(file, in, permille, method_name, method));
        const BreadthRow& r = rows.back();
        std::printf("| %s | %zu | %zu | %zu | %s | %.1f %% | %s | %zu | %zu | %.1f | %.3e | %.3e "
                    "| %s | %s |\n",
                    file, r.faces_in, shape.boundary_edges, shape.components,
                    shape.self_intersects ? "yes" : "no", permille / 10.0, method_name.c_str(),
                    r.target, r.faces_out, r.ms, r.hausdorff, r.rms,
                    r.check.manifold ? "yes" : "no", r.check.self_intersects ? "yes" : "no");
        std::fflush(stdout);
      }
  }
  print_breadth_summary(rows, names);
  return 0;
}
}  // namespace
}  // namespace thicket::meshlod

int main(int argc, char** argv) {
  using namespace thicket::meshlod;
  const std::string dir = test_meshes::mesh_dir();
  const bool breadth = argc > 1 && std::string(argv[1]) == "--breadth";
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
  if (argc > 2 && std::string(argv[1]) == "--one-off") {
    if (dir.empty()) {
      std::fprintf(stderr, "--one-off needs THICKET_MESH_DIR (see bench/meshlod.md)\n");
      return 1;
    }
    return run_one_off(dir, argv[2]);
  }
  if (argc > 3 && (std::string(argv[1]) == "--cpu" || std::string(argv[1]) == "--worst") &&
      dir.empty()) {
    std::fprintf(stderr, "%s needs THICKET_MESH_DIR (see bench/meshlod.md)\n", argv[1]);
    return 1;
  }
  if (argc > 3 && std::string(argv[1]) == "--cpu") {
    // --cpu MESH PERMILLE ...: meshlod's CPU time per call (best of 3), nothing else.
    for (int i = 2; i + 1 < argc; i += 2) {
      const Mesh in = test_meshes::read_off(dir + "/" + argv[i]);
      const size_t target = std::max<size_t>(1, in.face_count() * size_t(std::atoi(argv[i + 1])) / 1000);
      const Timing t = best_of_3([&] { meshlod_with(in, target, Placement::optimal); }, false);
      DecimationSettings s;
      s.target_faces = target;
      if (const char* hold = std::getenv("THICKET_MESHLOD_DISTANCE_HOLD"))
        s.distance_hold = std::strtod(hold, nullptr);
      const DecimationResult r = decimate(in, s);
      std::printf("%s %s: %.1f ms CPU, %zu collapses taken after the distance hold\n", argv[i],
                  argv[i + 1], t.cpu_ms, r.held_collapses);
    }
    return 0;
  }
  if (argc > 3 && std::string(argv[1]) == "--worst") {
    for (int i = 2; i + 1 < argc; i += 2) run_worst(dir, argv[i], std::atoi(argv[i + 1]));
    return 0;
  }
  if (breadth) {
    if (dir.empty()) {
      std::fprintf(stderr, "--breadth needs THICKET_MESH_DIR (see bench/meshlod.md)\n");
      return 1;
    }
    // "meshlod simplify": `thicket simplify --faces`'s path (simplify(): the strict repair, the
    // distance hold measuring only the end of the run), against decimate()'s "meshlod".
    const Method one_off = [](const Mesh& m, size_t t) {
      SimplifyRequest request;
      request.target_faces = t;
      return simplify(m, request).mesh;
    };
    return run_breadth(dir, {methods[0], {"meshlod simplify", one_off}, methods[3],
                             {"CGAL GH probabilistic", cgal_probabilistic}, methods[2],
                             methods[4]});
  }
  benchmark::Initialize(&argc, argv);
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
