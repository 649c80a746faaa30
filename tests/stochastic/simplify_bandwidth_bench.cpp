// The simplify step against the machine's copy bandwidth, measured interleaved in one run:
// every iteration times simplify_into (the reported time) and then a memcpy of as many bytes
// as simplify read and wrote, between buffers of the same size (so both see the same caches),
// and reports both rates and their ratio, in this thread's CPU time. Paths: the aggregate in
// memory, a mapped element file kept open across frames (its prefix verified once, as a
// renderer keeping the file does; warm page cache), and the file opened and its prefix
// verified every frame. Results: bench/stochastic.md.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <ctime>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "stochastic/element_file.h"
#include "stochastic/simplify.h"
#include "stochastic/statistics.h"
#include "test_aggregates.h"

namespace thicket::stochastic {
namespace {

struct LeafAsset {
  Aggregate aggregate;
  AggregateStatistics statistics;
  std::string file;
  ~LeafAsset() { std::filesystem::remove(file); }
};

// N square leaves (4 vertices, 2 triangles, two groups) in a random order, in memory and in an
// element file; built once per N and kept for the run (1e7: about 1 GB each).
LeafAsset& leaves(size_t n) {
  static std::map<size_t, std::unique_ptr<LeafAsset>> assets;
  auto& slot = assets[n];
  if (!slot) {
    slot = std::make_unique<LeafAsset>();
    slot->aggregate = testing::make_square_leaves(n, 1);
    slot->statistics = compute_statistics(slot->aggregate);
    slot->file = (std::filesystem::temp_directory_path() /
                  ("thicket_bandwidth_" + std::to_string(::getpid()) + "_" + std::to_string(n) +
                   ".thk"))
                     .string();
    write_element_file(slot->file, slot->aggregate, slot->statistics);
  }
  return *slot;
}

// What simplify_into read from the view and wrote: every array it touches, each byte once
// (the offsets of the elements read, their colours, groups and scaling kinds, the vertices,
// triangles, texture coordinates and texture means they own; the output arrays).
struct Traffic {
  size_t read = 0, written = 0;
};
Traffic traffic(const AggregateView& v, const SimplifiedAggregate& out) {
  const size_t n = out.elements_read;
  Traffic t;
  const size_t vertices = v.vertex_offsets[n] - v.vertex_offsets[0];
  const size_t triangles = v.triangle_offsets[n] - v.triangle_offsets[0];
  t.read = 2 * 4 * (n + 1) + 12 * n + 4 * n + (v.scaling ? n : 0) + 12 * vertices + 12 * triangles;
  if (v.texcoords) t.read += 8 * vertices;
  if (v.texture_means) t.read += 12 * n;
  if (v.has_curves()) {
    const size_t points = v.curve_point_offsets[n] - v.curve_point_offsets[0];
    const size_t segments = v.curve_segment_offsets[n] - v.curve_segment_offsets[0];
    t.read += 2 * 4 * (n + 1) + 16 * points + 4 * segments;
  }
  t.written = 4 * (out.positions.size() + out.indices.size() + out.face_colors.size() +
                   out.texcoords.size() + out.face_offsets.size() + out.curve_points.size() +
                   out.curve_indices.size() + out.curve_segment_colors.size());
  return t;
}

// This thread's CPU time: on a machine shared with other jobs, the time it was descheduled
// would otherwise count against whichever of the two was running.
double thread_seconds() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

enum Path { kMemory = 0, kMappedKept = 1, kMappedPerFrame = 2 };

// args: N, path. lambda = 0.9 with the paper's band t = 0.1 reads every element (lambda + t =
// 1): the last fifth in the band (per-element scale), the rest at the flat 1/lambda.
void BM_SimplifyBandwidth(benchmark::State& state) {
  const size_t n = static_cast<size_t>(state.range(0));
  const auto path = static_cast<Path>(state.range(1));
  LeafAsset& a = leaves(n);
  SimplifySettings settings;
  settings.lambda = 0.9;
  settings.alpha = 0.5;
  std::unique_ptr<ElementFile> kept_file;
  AggregateView view = view_of(a.aggregate);
  if (path != kMemory) {
    kept_file = std::make_unique<ElementFile>(a.file);
    view = kept_file->prefix_for(settings.lambda, settings.transition);  // verified once
  }
  SimplifiedAggregate out;
  simplify_into(view, a.statistics, settings, out);  // grow the output once, untimed
  const Traffic bytes = traffic(view, out);
  if (path == kMappedPerFrame) kept_file.reset();  // each frame opens its own
  // memcpy's buffers: as many bytes moved (read + written) as simplify moves, faulted in.
  const size_t copy_bytes = (bytes.read + bytes.written) / 2;
  std::vector<char> from(copy_bytes, 1), to(copy_bytes, 2);
  double simplify_seconds = 0, copy_seconds = 0;
  for (auto _ : state) {
    double start = thread_seconds();
    if (path == kMappedPerFrame) {
      ElementFile file(a.file);
      simplify_into(file.prefix_for(settings.lambda, settings.transition), file.statistics(),
                    settings, out);
    } else {
      simplify_into(view, a.statistics, settings, out);
    }
    benchmark::DoNotOptimize(out.positions.data());
    benchmark::ClobberMemory();
    const double s = thread_seconds() - start;
    simplify_seconds += s;
    state.SetIterationTime(s);
    start = thread_seconds();
    std::memcpy(to.data(), from.data(), copy_bytes);
    benchmark::DoNotOptimize(to.data());
    benchmark::ClobberMemory();
    copy_seconds += thread_seconds() - start;
  }
  const double moved = static_cast<double>(bytes.read + bytes.written);
  const double iterations = static_cast<double>(state.iterations());
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * (bytes.read + bytes.written)));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * out.elements_read));
  state.counters["GBps"] = moved * iterations / simplify_seconds / 1e9;
  state.counters["memcpy_GBps"] = moved * iterations / copy_seconds / 1e9;
  state.counters["share"] = copy_seconds / simplify_seconds;  // of memcpy's bandwidth
  state.counters["B_per_el"] = moved / static_cast<double>(out.elements_read);
}
BENCHMARK(BM_SimplifyBandwidth)
    ->ArgNames({"N", "path"})
    ->ArgsProduct({{100000, 1000000, 10000000}, {kMemory, kMappedKept, kMappedPerFrame}})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace thicket::stochastic
