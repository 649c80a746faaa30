// Progressive mesh (H. Hoppe, "Progressive Meshes", SIGGRAPH 1996) from the recorded collapse
// sequence of collapse_engine.cpp, its level errors (measure_error, CGAL, in error.cpp) and its
// cache file. No OpenMesh or CGAL here: this file only reorders plain arrays.
#include "meshlod/progressive_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <type_traits>

#include "files/atomic_file.h"
#include "meshlod/collapse_engine.h"
#include "meshlod/error.h"

namespace thicket::meshlod {
namespace {

// 2: RepairReport::reoriented_faces; 3: normals and texture coordinates (and lock_seams in the
// fingerprint). Older files are refused as stale and rebuilt (load_or_build_progressive_mesh).
constexpr uint32_t kFormatVersion = 3;
// The collapse engine's rules, hashed into the fingerprint: bumped whenever the same mesh and
// settings would record another collapse sequence. 2: boundary_weight, fallback placements,
// inherited overlaps, no seams without attributes (issue 21); 3: the cumulative normal limit
// against the surface a face stands for (collapse_engine.cpp, drifts()); 4: the aspect-ratio limit
// defers (DecimationSettings::aspect_penalty), positions rounded to float when chosen; 5: the
// distance hold (DecimationSettings::distance_hold); 6: the intersection test against every face
// the new faces' box meets (face_tree.h), crossings inherited from the faces around a collapse.
constexpr uint32_t kEngineRevision = 6;
constexpr char kMagic[8] = {'T', 'H', 'K', 'P', 'M', '\r', '\n', '\x1a'};  // catches text mangling
constexpr uint32_t kByteOrderMark = 0x01020304u;

struct Fnv {
  uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, size_t n) {
    const unsigned char* c = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  }
  template <class T>
  void value(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes(&v, sizeof v);
  }
  template <class T>
  void array(const std::vector<T>& v) {
    value(uint64_t(v.size()));
    bytes(v.data(), v.size() * sizeof(T));
  }
};

}  // namespace

uint64_t progressive_fingerprint(const Mesh& mesh, const ProgressiveSettings& settings) {
  Fnv f;
  f.value(kFormatVersion);
  f.array(mesh.positions);
  f.array(mesh.indices);
  f.array(mesh.vertex_colors);
  f.array(mesh.vertex_normals);
  f.array(mesh.texcoords);
  const DecimationSettings& d = settings.decimation;
  f.value(d.max_normal_deviation_degrees);
  f.value(d.max_aspect_ratio);
  f.value(d.aspect_penalty);
  f.value(uint8_t(d.lock_boundary));
  f.value(uint8_t(d.placement));
  f.value(uint8_t(d.area_weighted_quadrics));
  f.value(uint8_t(d.prevent_local_intersections));
  f.value(uint8_t(d.lock_seams));
  f.value(d.boundary_weight);
  f.value(d.distance_hold);
  f.value(uint8_t(settings.measure_errors));
  // The collapse rules themselves: a cache recorded by an engine with other rules (before
  // fallback placements, inherited overlaps and attribute-free seams) is stale.
  f.value(kEngineRevision);
  return f.h;
}

namespace {

// The quadric estimate of each checkpoint's error: sqrt of the largest collapse cost so far over
// the area per vertex (the cost is an area-weighted sum of squared distances).
void quadric_error_estimate(const Mesh& in, const detail::CollapseRun& run,
                            const std::vector<size_t>& checkpoints, std::vector<double>& error) {
  const size_t nv = in.vertex_count(), nf = in.face_count(), n = run.collapses.size();
  double max_cost = 0;
  std::vector<double> cost_at_level(n + 1, 0.0);
  for (size_t ci = 0; ci < n; ++ci) {
    max_cost = std::max(max_cost, run.collapses[ci].cost);
    cost_at_level[n - 1 - ci] = max_cost;
  }
  double area = 0;
  for (size_t f = 0; f < nf; ++f) {
    const float* a = &in.positions[3 * size_t(in.indices[3 * f])];
    const float* b = &in.positions[3 * size_t(in.indices[3 * f + 1])];
    const float* c = &in.positions[3 * size_t(in.indices[3 * f + 2])];
    const double u[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
    const double w[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
    const double x = u[1] * w[2] - u[2] * w[1], y = u[2] * w[0] - u[0] * w[2],
                 z = u[0] * w[1] - u[1] * w[0];
    area += 0.5 * std::sqrt(x * x + y * y + z * z);
  }
  const double area_per_vertex = area / double(std::max<size_t>(nv, 1));
  for (size_t i = 0; i < checkpoints.size(); ++i)
    error[i] =
        area_per_vertex > 0 ? std::sqrt(cost_at_level[checkpoints[i]] / area_per_vertex) : 0.0;
}

// The diagonal of the mesh's bounding box, when measure_error did not give it.
double bounding_box_diagonal(const Mesh& in) {
  const size_t nv = in.vertex_count();
  float lo[3] = {in.positions[0], in.positions[1], in.positions[2]}, hi[3] = {lo[0], lo[1], lo[2]};
  for (size_t v = 0; v < nv; ++v)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], in.positions[3 * v + c]);
      hi[c] = std::max(hi[c], in.positions[3 * v + c]);
    }
  return std::sqrt(double(hi[0] - lo[0]) * (hi[0] - lo[0]) +
                   double(hi[1] - lo[1]) * (hi[1] - lo[1]) +
                   double(hi[2] - lo[2]) * (hi[2] - lo[2]));
}

// The levels whose errors are measured: the base, then those with ~F/2, F/4, ... faces
// (F = input_faces), in increasing order.
std::vector<size_t> checkpoint_levels(const ProgressiveMesh& pm, size_t input_faces) {
  std::vector<size_t> checkpoints = {0};
  for (size_t faces = input_faces / 2; faces > pm.base_face_count; faces /= 2)
    checkpoints.push_back(level_for_faces(pm, faces));
  std::sort(checkpoints.begin(), checkpoints.end());
  checkpoints.erase(std::unique(checkpoints.begin(), checkpoints.end()), checkpoints.end());
  return checkpoints;
}

// pm.level_error and pm.diagonal: errors measured at checkpoints (base, then ~F/2, F/4, ...) with
// measure_error, or estimated from the quadrics, made non-increasing from fine to coarse, and
// each level given the error of the nearest checkpoint at or below it.
void assign_level_errors(const Mesh& in, const detail::CollapseRun& run, bool measure_errors,
                         ProgressiveMesh& pm) {
  const size_t n = run.collapses.size();
  const std::vector<size_t> checkpoints = checkpoint_levels(pm, in.face_count());
  std::vector<double> error(checkpoints.size(), 0.0);
  pm.level_error.assign(n + 1, 0.0);
  if (measure_errors) {
    for (size_t i = 0; i < checkpoints.size(); ++i) {
      if (checkpoints[i] == n) continue;  // the input itself
      const MeshError e = measure_error(in, extract_level(pm, checkpoints[i]));
      pm.diagonal = e.diagonal;
      error[i] = e.hausdorff * e.diagonal;
    }
  } else {
    quadric_error_estimate(in, run, checkpoints, error);
  }
  if (pm.diagonal == 0) pm.diagonal = bounding_box_diagonal(in);
  for (size_t i = checkpoints.size() - 1; i-- > 0;) error[i] = std::max(error[i], error[i + 1]);
  for (size_t level = 0, i = 0; level < n; ++level) {
    while (i + 1 < checkpoints.size() && checkpoints[i + 1] <= level) ++i;
    pm.level_error[level] = error[i];
  }
}

}  // namespace

ProgressiveMesh build_progressive_mesh(const Mesh& mesh, const ProgressiveSettings& settings) {
  if (settings.decimation.placement != Placement::optimal)
    throw std::invalid_argument(
        "thicket::meshlod::build_progressive_mesh: needs Placement::optimal (the input_vertex "
        "placement runs OpenMesh's DecimaterT, which does not record its collapses)");
  detail::validate_decimation_settings(settings.decimation);
  const RepairedMesh repaired = repair_mesh(mesh);
  const Mesh& in = repaired.mesh;
  const detail::CollapseRun run = detail::run_collapses(in, settings.decimation, 0, true);
  const size_t nv = in.vertex_count(), nf = in.face_count(), n = run.collapses.size();
  const detail::AttributeLayout& layout = run.layout;
  const size_t stride = size_t(layout.stride);

  ProgressiveMesh pm;
  pm.repair = repaired.report;
  pm.source_fingerprint = progressive_fingerprint(mesh, settings);
  std::vector<uint32_t> vertex_id(nv, detail::kNone), face_id(nf, detail::kNone);
  pm.positions.resize(3 * nv);
  // Interleaved attributes (layout) of vertices and splits, split into pm's arrays at the end.
  std::vector<float> vertex_attributes(stride * nv), split_attributes(stride * n);
  uint32_t next_vertex = 0, next_face = 0;
  auto add_vertex = [&](uint32_t v, const float* p, const float* a) {
    vertex_id[v] = next_vertex;
    std::copy(p, p + 3, &pm.positions[3 * size_t(next_vertex)]);
    std::copy(a, a + stride, vertex_attributes.data() + stride * next_vertex);
    ++next_vertex;
  };
  for (uint32_t v = 0; v < nv; ++v)
    if (run.vertex_alive[v])
      add_vertex(v, &run.positions[3 * size_t(v)], run.attributes.data() + stride * v);
  for (uint32_t f = 0; f < nf; ++f)
    if (run.face_alive[f]) face_id[f] = next_face++;
  pm.base_vertex_count = next_vertex;
  pm.base_face_count = next_face;

  // Split k undoes collapse n - 1 - k.
  pm.split_vertex.resize(n);
  pm.split_position.resize(3 * n);
  pm.face_end.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const detail::Collapse& c = run.collapses[n - 1 - k];
    add_vertex(c.removed, c.removed_position, run.removed_attributes.data() + stride * (n - 1 - k));
    for (const uint32_t f : c.faces)
      if (f != detail::kNone) face_id[f] = next_face++;
    pm.face_end[k] = next_face;
  }
  if (next_vertex != nv || next_face != nf)
    throw std::logic_error("thicket::meshlod::build_progressive_mesh: collapse record covers " +
                           std::to_string(next_vertex) + " of " + std::to_string(nv) +
                           " vertices and " + std::to_string(next_face) + " of " +
                           std::to_string(nf) + " faces");
  pm.indices.resize(3 * nf);
  for (size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      pm.indices[3 * size_t(face_id[f]) + k] = vertex_id[run.corners[3 * f + k]];
  for (size_t k = 0; k < n; ++k) {
    const size_t ci = n - 1 - k;
    const detail::Collapse& c = run.collapses[ci];
    pm.split_vertex[k] = vertex_id[c.kept];
    std::copy(c.kept_position, c.kept_position + 3, &pm.split_position[3 * k]);
    const float* kept = run.kept_attributes.data() + stride * ci;
    std::copy(kept, kept + stride, split_attributes.data() + stride * k);
    for (uint32_t i = run.change_begin[ci]; i < run.change_begin[ci + 1]; ++i) {
      const uint32_t corner = run.changed_corners[i];
      pm.changed_corners.push_back(3 * face_id[corner / 3] + corner % 3);
    }
    pm.change_begin.push_back(uint32_t(pm.changed_corners.size()));
  }
  {
    Mesh vertices, splits;  // only their attribute arrays are used
    for (size_t v = 0; v < nv; ++v)
      layout.append_to(vertices, vertex_attributes.data() + stride * v);
    for (size_t k = 0; k < n; ++k) layout.append_to(splits, split_attributes.data() + stride * k);
    pm.colors = std::move(vertices.vertex_colors);
    pm.normals = std::move(vertices.vertex_normals);
    pm.texcoords = std::move(vertices.texcoords);
    pm.split_color = std::move(splits.vertex_colors);
    pm.split_normal = std::move(splits.vertex_normals);
    pm.split_texcoord = std::move(splits.texcoords);
  }

  assign_level_errors(in, run, settings.measure_errors, pm);
  return pm;
}

size_t level_for_faces(const ProgressiveMesh& pm, size_t target_faces) {
  if (target_faces < pm.base_face_count) return 0;
  // face_end is increasing: the number of splits whose face_end <= target.
  return size_t(std::upper_bound(pm.face_end.begin(), pm.face_end.end(), target_faces) -
                pm.face_end.begin());
}

size_t level_for_error(const ProgressiveMesh& pm, double max_error) {
  if (!(max_error >= 0))
    throw std::invalid_argument("thicket::meshlod::level_for_error: max_error = " +
                                std::to_string(max_error) + " must be >= 0");
  // level_error is non-increasing: the first level at or under the bound.
  return size_t(std::partition_point(pm.level_error.begin(), pm.level_error.end(),
                                     [&](double e) { return e > max_error; }) -
                pm.level_error.begin());
}

LevelForError level_for_error_measured(const ProgressiveMesh& pm, double max_error) {
  if (!(max_error >= 0))
    throw std::invalid_argument("thicket::meshlod::level_for_error_measured: max_error = " +
                                std::to_string(max_error) + " must be >= 0");
  const size_t n = pm.split_count();
  LevelForError r{n, 0.0};
  // The last level is the repaired input build_progressive_mesh measured against (the same
  // triangles with the same corners, so the same samples and distances).
  const Mesh input = extract_level(pm, n);
  const std::vector<size_t> checkpoints = checkpoint_levels(pm, input.face_count());
  // From fine to coarse, the running maximum is the error build_progressive_mesh gives each
  // checkpoint (it makes the errors non-increasing with the level the same way); the first
  // checkpoint above max_error ends the search, and all coarser ones would be above it too.
  double running = 0;
  for (size_t i = checkpoints.size(); i-- > 0;) {
    if (checkpoints[i] == n) continue;  // the input itself
    const MeshError e = measure_error(input, extract_level(pm, checkpoints[i]));
    running = std::max(running, e.hausdorff * e.diagonal);
    if (running > max_error) break;
    r.level = checkpoints[i];
    r.error = running;
  }
  return r;
}

Mesh extract_level(const ProgressiveMesh& pm, size_t level) {
  if (level > pm.split_count())
    throw std::out_of_range("thicket::meshlod::extract_level: level " + std::to_string(level) +
                            " past the last (" + std::to_string(pm.split_count()) + ")");
  const size_t nv = pm.vertex_count(level), nf = pm.face_count(level);
  Mesh m;
  m.positions.assign(pm.positions.begin(), pm.positions.begin() + 3 * ptrdiff_t(nv));
  // Each attribute: the first nv vertices' values, then each split's value for its vertex.
  struct Attribute {
    const std::vector<float>& of_vertex;
    const std::vector<float>& of_split;
    std::vector<float>& out;
    size_t width;
  };
  Attribute attributes[] = {{pm.colors, pm.split_color, m.vertex_colors, 3},
                            {pm.normals, pm.split_normal, m.vertex_normals, 3},
                            {pm.texcoords, pm.split_texcoord, m.texcoords, 2}};
  for (Attribute& a : attributes)
    if (!a.of_vertex.empty())
      a.out.assign(a.of_vertex.begin(), a.of_vertex.begin() + ptrdiff_t(a.width * nv));
  m.indices.assign(pm.indices.begin(), pm.indices.begin() + 3 * ptrdiff_t(nf));
  for (size_t k = 0; k < level; ++k) {
    const size_t v = pm.split_vertex[k];
    std::copy(&pm.split_position[3 * k], &pm.split_position[3 * k] + 3, &m.positions[3 * v]);
    for (Attribute& a : attributes)
      if (!a.of_vertex.empty())
        std::copy(&a.of_split[a.width * k], &a.of_split[a.width * k] + a.width,
                  &a.out[a.width * v]);
    const uint32_t created = uint32_t(pm.base_vertex_count + k);
    for (uint32_t i = pm.change_begin[k]; i < pm.change_begin[k + 1]; ++i)
      m.indices[pm.changed_corners[i]] = created;
  }
  return m;
}

Mesh extract_for_faces(const ProgressiveMesh& pm, size_t target_faces) {
  return extract_level(pm, level_for_faces(pm, target_faces));
}

std::string progressive_cache_path(const std::string& asset_path) { return asset_path + ".thkpm"; }

namespace {

struct Writer {
  std::vector<char> out;
  template <class T>
  void value(const T& v) {
    const char* p = reinterpret_cast<const char*>(&v);
    out.insert(out.end(), p, p + sizeof v);
  }
  template <class T>
  void array(const std::vector<T>& v) {
    value(uint64_t(v.size()));
    const char* p = reinterpret_cast<const char*>(v.data());
    out.insert(out.end(), p, p + v.size() * sizeof(T));
  }
};

struct Reader {
  const char* p;
  const char* end;
  const std::string& path;
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("thicket::meshlod::load_progressive_mesh: " + path + ": " + why);
  }
  template <class T>
  T value() {
    T v;
    if (size_t(end - p) < sizeof v) fail("truncated");
    std::memcpy(&v, p, sizeof v);
    p += sizeof v;
    return v;
  }
  template <class T>
  std::vector<T> array() {
    const uint64_t n = value<uint64_t>();
    if (n > size_t(end - p) / sizeof(T)) fail("truncated (array of " + std::to_string(n) + ")");
    std::vector<T> v(n);
    if (n > 0) std::memcpy(v.data(), p, n * sizeof(T));  // an empty vector's data() may be null
    p += n * sizeof(T);
    return v;
  }
};

// Everything extract_level, level_for_faces and level_for_error rely on, so that no file can make
// them read out of bounds.
void check_consistent(const ProgressiveMesh& pm, const Reader& r) {
  const size_t n = pm.split_count(), nv = pm.base_vertex_count + n;
  const size_t nf = pm.indices.size() / 3;
  if (pm.positions.size() != 3 * nv) r.fail("positions do not match the split count");
  if (!pm.colors.empty() && pm.colors.size() != pm.positions.size()) r.fail("colour count");
  if (!pm.normals.empty() && pm.normals.size() != pm.positions.size()) r.fail("normal count");
  if (!pm.texcoords.empty() && pm.texcoords.size() != 2 * nv) r.fail("texcoord count");
  if (pm.split_position.size() != 3 * n || pm.face_end.size() != n ||
      pm.change_begin.size() != n + 1 || pm.level_error.size() != n + 1 ||
      pm.split_color.size() != (pm.colors.empty() ? 0 : 3 * n) ||
      pm.split_normal.size() != (pm.normals.empty() ? 0 : 3 * n) ||
      pm.split_texcoord.size() != (pm.texcoords.empty() ? 0 : 2 * n))
    r.fail("split arrays of inconsistent sizes");
  if (pm.indices.size() % 3 || pm.base_face_count > nf) r.fail("face count");
  if (pm.change_begin[0] != 0 || pm.change_begin[n] != pm.changed_corners.size())
    r.fail("corner-change ranges");
  size_t faces = pm.base_face_count;
  for (size_t f = 0; f < pm.base_face_count; ++f)
    for (int k = 0; k < 3; ++k)
      if (pm.indices[3 * f + k] >= pm.base_vertex_count) r.fail("base face past base vertices");
  for (size_t k = 0; k < n; ++k) {
    if (pm.face_end[k] < faces || pm.face_end[k] > nf) r.fail("face ranges");
    if (pm.split_vertex[k] >= pm.base_vertex_count + k) r.fail("split of an absent vertex");
    for (size_t f = faces; f < pm.face_end[k]; ++f)
      for (int c = 0; c < 3; ++c)
        if (pm.indices[3 * f + c] > pm.base_vertex_count + k) r.fail("face past its level");
    faces = pm.face_end[k];
    if (pm.change_begin[k + 1] < pm.change_begin[k]) r.fail("corner-change ranges");
    for (uint32_t i = pm.change_begin[k]; i < pm.change_begin[k + 1]; ++i)
      if (pm.changed_corners[i] >= 3 * faces) r.fail("corner change past its level");
  }
  if (faces != nf) r.fail("faces not covered by the splits");
  for (size_t k = 0; k < n; ++k)
    if (!(pm.level_error[k] >= pm.level_error[k + 1])) r.fail("level errors not non-increasing");
}

}  // namespace

void save_progressive_mesh(const ProgressiveMesh& pm, const std::string& path) {
  Writer w;
  w.value(uint64_t(pm.base_vertex_count));
  w.value(uint64_t(pm.base_face_count));
  w.value(pm.diagonal);
  w.value(pm.source_fingerprint);
  const RepairReport& r = pm.repair;
  for (const size_t v :
       {r.degenerate_faces, r.duplicate_faces, r.reoriented_faces, r.nonmanifold_faces,
        r.isolated_vertices, r.zero_area_faces, r.boundary_edges})
    w.value(uint64_t(v));
  w.array(pm.positions);
  w.array(pm.colors);
  w.array(pm.normals);
  w.array(pm.texcoords);
  w.array(pm.indices);
  w.array(pm.split_vertex);
  w.array(pm.split_position);
  w.array(pm.split_color);
  w.array(pm.split_normal);
  w.array(pm.split_texcoord);
  w.array(pm.face_end);
  w.array(pm.change_begin);
  w.array(pm.changed_corners);
  w.array(pm.level_error);
  Fnv checksum;
  checksum.bytes(w.out.data(), w.out.size());

  // files::AtomicFile: a unique temporary (two processes caching one mesh never share one),
  // every write checked, fsynced and renamed into place.
  try {
    files::AtomicFile f(path);
    f.write(kMagic, sizeof kMagic);
    const uint32_t version = kFormatVersion, order = kByteOrderMark;
    const uint64_t size = w.out.size(), sum = checksum.h;
    f.write(&version, sizeof version);
    f.write(&order, sizeof order);
    f.write(&size, sizeof size);
    f.write(&sum, sizeof sum);
    f.write(w.out.data(), w.out.size());
    f.commit();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("thicket::meshlod::save_progressive_mesh: ") + e.what());
  }
}

ProgressiveMesh load_progressive_mesh(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f)
    throw std::runtime_error("thicket::meshlod::load_progressive_mesh: " + path + ": cannot open");
  const std::vector<char> bytes((std::istreambuf_iterator<char>(f)),
                                std::istreambuf_iterator<char>());
  Reader header{bytes.data(), bytes.data() + bytes.size(), path};
  char magic[sizeof kMagic];
  if (bytes.size() < sizeof magic) header.fail("not a thicket progressive mesh (too short)");
  std::memcpy(magic, bytes.data(), sizeof magic);
  header.p += sizeof magic;
  if (std::memcmp(magic, kMagic, sizeof magic) != 0)
    header.fail("not a thicket progressive mesh (bad magic)");
  const uint32_t version = header.value<uint32_t>();
  if (version != kFormatVersion)
    header.fail("format version " + std::to_string(version) + ", this build reads " +
                std::to_string(kFormatVersion) + " (a stale cache: rebuild it)");
  if (header.value<uint32_t>() != kByteOrderMark) header.fail("written with another byte order");
  const uint64_t size = header.value<uint64_t>(), sum = header.value<uint64_t>();
  if (size != uint64_t(header.end - header.p))
    header.fail("payload of " + std::to_string(header.end - header.p) + " bytes, header says " +
                std::to_string(size) + " (truncated or appended to)");
  Fnv checksum;
  checksum.bytes(header.p, size_t(size));
  if (checksum.h != sum) header.fail("checksum mismatch (corrupted)");

  Reader r{header.p, header.end, path};
  ProgressiveMesh pm;
  pm.base_vertex_count = r.value<uint64_t>();
  pm.base_face_count = r.value<uint64_t>();
  pm.diagonal = r.value<double>();
  pm.source_fingerprint = r.value<uint64_t>();
  RepairReport& rep = pm.repair;
  for (size_t* v :
       {&rep.degenerate_faces, &rep.duplicate_faces, &rep.reoriented_faces, &rep.nonmanifold_faces,
        &rep.isolated_vertices, &rep.zero_area_faces, &rep.boundary_edges})
    *v = r.value<uint64_t>();
  pm.positions = r.array<float>();
  pm.colors = r.array<float>();
  pm.normals = r.array<float>();
  pm.texcoords = r.array<float>();
  pm.indices = r.array<uint32_t>();
  pm.split_vertex = r.array<uint32_t>();
  pm.split_position = r.array<float>();
  pm.split_color = r.array<float>();
  pm.split_normal = r.array<float>();
  pm.split_texcoord = r.array<float>();
  pm.face_end = r.array<uint32_t>();
  pm.change_begin = r.array<uint32_t>();
  pm.changed_corners = r.array<uint32_t>();
  pm.level_error = r.array<double>();
  if (r.p != r.end) r.fail("trailing bytes");
  if (pm.change_begin.empty()) r.fail("corner-change ranges");
  check_consistent(pm, r);
  return pm;
}

ProgressiveMesh load_or_build_progressive_mesh(const Mesh& mesh,
                                               const ProgressiveSettings& settings,
                                               const std::string& cache_path, bool* loaded) {
  const uint64_t fingerprint = progressive_fingerprint(mesh, settings);
  try {
    ProgressiveMesh pm = load_progressive_mesh(cache_path);
    if (pm.source_fingerprint == fingerprint) {
      if (loaded) *loaded = true;
      return pm;
    }
  } catch (const std::runtime_error&) {
    // Missing, stale format or corrupted: rebuilt below.
  }
  ProgressiveMesh pm = build_progressive_mesh(mesh, settings);
  try {
    save_progressive_mesh(pm, cache_path);
  } catch (const std::runtime_error&) {
    // A read-only asset folder costs a rebuild next time, nothing else.
  }
  if (loaded) *loaded = false;
  return pm;
}

}  // namespace thicket::meshlod
