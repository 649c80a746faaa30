// Throughput of the stochastic path: simplify() in memory, and reading a prefix of a
// memory-mapped element file, for N from 1e4 to 1e7 and lambda from 1e-4 to 1, beside the
// machine's memcpy bandwidth measured in the same run; the same for curve elements (hairs,
// N up to 1e6). Results: bench/stochastic.md.
#include <benchmark/benchmark.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "stochastic/element_file.h"
#include "stochastic/patches.h"
#include "stochastic/simplify.h"
#include "stochastic/statistics.h"
#include "test_aggregates.h"

namespace thicket::stochastic {
namespace {

struct Asset {
  Aggregate aggregate;
  AggregateStatistics statistics;
  std::string file;
};

enum class Kind { leaves, hairs };

// One asset per (kind, N), built once and kept for the whole run (the largest is about 1 GB).
Asset& asset(size_t n, Kind kind = Kind::leaves) {
  static std::map<std::pair<Kind, size_t>, std::unique_ptr<Asset>> assets;
  auto& slot = assets[{kind, n}];
  if (!slot) {
    slot = std::make_unique<Asset>();
    // Random positions: a random order.
    slot->aggregate = kind == Kind::leaves ? testing::make_square_leaves(n, 1)
                                           : testing::make_hairs(n, 1, CurveBasis::bezier);
    slot->statistics = compute_statistics(slot->aggregate);
    slot->file = (std::filesystem::temp_directory_path() /
                  ("thicket_bench_" + std::to_string(::getpid()) + "_" +
                   (kind == Kind::leaves ? "leaves_" : "hairs_") + std::to_string(n) + ".thk"))
                     .string();
    write_element_file(slot->file, slot->aggregate, slot->statistics);
  }
  return *slot;
}

struct Cleanup {
  ~Cleanup() {
    for (const auto& entry :
         std::filesystem::directory_iterator(std::filesystem::temp_directory_path())) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("thicket_bench_" + std::to_string(::getpid()) + "_", 0) == 0) {
        std::filesystem::remove(entry.path());
      }
    }
  }
} cleanup;

// Bytes simplify() reads and writes per kept element of the test asset: reads 4 vertices (48),
// 2 triangles (24), colour (12), group (4), offsets (8); writes 48 + 24 + 2 x 12 face colours.
constexpr double kBytesPerElement = 48 + 24 + 12 + 4 + 8 + 48 + 24 + 24;
// The same for a hair (a Bezier chain of 7 control points, 2 segments): reads 7 x 16 (points),
// 2 x 4 (segments), colour (12), group (4), 4 offset arrays (16); writes 112 + 8 + 2 x 12
// segment colours.
constexpr double kBytesPerHair = 112 + 8 + 12 + 4 + 16 + 112 + 8 + 24;

double lambda_of(const benchmark::State& state) { return 1.0 / static_cast<double>(state.range(1)); }

void BM_Memcpy(benchmark::State& state) {
  const size_t bytes = static_cast<size_t>(state.range(0));
  std::vector<char> from(bytes, 1), to(bytes, 0);
  for (auto _ : state) {
    std::memcpy(to.data(), from.data(), bytes);
    benchmark::DoNotOptimize(to.data());
    benchmark::ClobberMemory();
  }
  // Bytes moved = read + written, the same accounting as the simplify counters.
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * 2 * bytes));
}
BENCHMARK(BM_Memcpy)->Arg(1 << 28)->Unit(benchmark::kMillisecond);

// args: N, 1/lambda
void BM_Simplify(benchmark::State& state) {
  const Asset& a = asset(static_cast<size_t>(state.range(0)));
  SimplifySettings settings;
  settings.lambda = lambda_of(state);
  settings.alpha = 0.5;
  size_t read = 0;
  for (auto _ : state) {
    const SimplifiedAggregate out = simplify(a.aggregate, a.statistics, settings);
    read = out.elements_read;
    benchmark::DoNotOptimize(out.positions.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * read));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * read * kBytesPerElement));
  state.counters["read"] = static_cast<double>(read);
}

// The same with one output kept across iterations, as a renderer keeps one per object across
// frames: no allocation, no page faults once the buffers have grown.
void BM_SimplifyInto(benchmark::State& state) {
  const Asset& a = asset(static_cast<size_t>(state.range(0)));
  SimplifySettings settings;
  settings.lambda = lambda_of(state);
  settings.alpha = 0.5;
  SimplifiedAggregate out;
  const AggregateView view = view_of(a.aggregate);
  simplify_into(view, a.statistics, settings, out);  // grow the buffers once, untimed
  for (auto _ : state) {
    simplify_into(view, a.statistics, settings, out);
    benchmark::DoNotOptimize(out.positions.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * out.elements_read));
  state.SetBytesProcessed(
      static_cast<int64_t>(state.iterations() * out.elements_read * kBytesPerElement));
}

// Open the mapped file and verify the prefix a frame at this lambda needs (warm page cache).
void BM_FilePrefix(benchmark::State& state) {
  const Asset& a = asset(static_cast<size_t>(state.range(0)));
  size_t touched = 0, read = 0;
  for (auto _ : state) {
    ElementFile file(a.file);
    const AggregateView v = file.prefix_for(lambda_of(state), 0.1);
    benchmark::DoNotOptimize(v.positions);
    touched = file.counters().bytes_touched;
    read = v.available;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * read));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * touched));
  state.counters["touched_MB"] = static_cast<double>(touched) / 1e6;
  state.counters["file_MB"] = static_cast<double>(std::filesystem::file_size(a.file)) / 1e6;
}

// A whole frame from disk: open, verify the prefix, simplify it into a reused output.
void BM_FileSimplify(benchmark::State& state) {
  const Asset& a = asset(static_cast<size_t>(state.range(0)));
  SimplifySettings settings;
  settings.lambda = lambda_of(state);
  settings.alpha = 0.5;
  SimplifiedAggregate out;
  simplify_into(view_of(a.aggregate), a.statistics, settings, out);  // grow once, untimed
  for (auto _ : state) {
    ElementFile file(a.file);
    simplify_into(file.prefix_for(settings.lambda, settings.transition), file.statistics(),
                  settings, out);
    benchmark::DoNotOptimize(out.positions.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * out.elements_read));
}

// Curves: hairs (Bezier, 7 control points, 2 segments each) through simplify, a fresh output
// and a reused one, and a whole frame from the element file. args: N, 1/lambda
void BM_SimplifyCurves(benchmark::State& state) {
  const Asset& a = asset(static_cast<size_t>(state.range(0)), Kind::hairs);
  SimplifySettings settings;
  settings.lambda = lambda_of(state);
  settings.alpha = 0.5;
  size_t read = 0;
  for (auto _ : state) {
    const SimplifiedAggregate out = simplify(a.aggregate, a.statistics, settings);
    read = out.elements_read;
    benchmark::DoNotOptimize(out.curve_points.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * read));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * read * kBytesPerHair));
  state.counters["read"] = static_cast<double>(read);
}

void BM_SimplifyIntoCurves(benchmark::State& state) {
  const Asset& a = asset(static_cast<size_t>(state.range(0)), Kind::hairs);
  SimplifySettings settings;
  settings.lambda = lambda_of(state);
  settings.alpha = 0.5;
  SimplifiedAggregate out;
  const AggregateView view = view_of(a.aggregate);
  simplify_into(view, a.statistics, settings, out);  // grow the buffers once, untimed
  for (auto _ : state) {
    simplify_into(view, a.statistics, settings, out);
    benchmark::DoNotOptimize(out.curve_points.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * out.elements_read));
  state.SetBytesProcessed(
      static_cast<int64_t>(state.iterations() * out.elements_read * kBytesPerHair));
}

void BM_FileSimplifyCurves(benchmark::State& state) {
  const Asset& a = asset(static_cast<size_t>(state.range(0)), Kind::hairs);
  SimplifySettings settings;
  settings.lambda = lambda_of(state);
  settings.alpha = 0.5;
  SimplifiedAggregate out;
  simplify_into(view_of(a.aggregate), a.statistics, settings, out);  // grow once, untimed
  size_t touched = 0;
  for (auto _ : state) {
    ElementFile file(a.file);
    simplify_into(file.prefix_for(settings.lambda, settings.transition), file.statistics(),
                  settings, out);
    benchmark::DoNotOptimize(out.curve_points.data());
    touched = file.counters().bytes_touched;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * out.elements_read));
  state.counters["touched_MB"] = static_cast<double>(touched) / 1e6;
  state.counters["file_MB"] = static_cast<double>(std::filesystem::file_size(a.file)) / 1e6;
}

// A landscape frame (`thicket bench landscape`): K plants of 320k leaves, each its own element
// file (here one file opened K times: every open is a new mapping with its own page faults,
// as K files would be, while the page cache holds 31 MB instead of K x 31 MB), every plant's
// output kept until the frame is done, as the renderer keeps them. K = 313 is N = 1e8 leaves.
// args: K, 100 lambda, mode:
//   0  today's pipeline: open K files, simplify() into a fresh output each, free it all
//   1  the files opened per frame, the outputs kept across frames (simplify_into)
//   2  steady state: files and outputs both kept across frames
constexpr size_t kPlantLeaves = 320000;
void BM_Landscape(benchmark::State& state) {
  const Asset& a = asset(kPlantLeaves);
  const size_t plants = static_cast<size_t>(state.range(0));
  SimplifySettings settings;
  settings.lambda = static_cast<double>(state.range(1)) / 100.0;
  settings.alpha = 0.5;
  const int mode = static_cast<int>(state.range(2));
  std::vector<SimplifiedAggregate> kept(mode == 0 ? 0 : plants);
  std::vector<ElementFile> open_files;
  auto open_all = [&] {
    open_files.clear();
    for (size_t k = 0; k < plants; ++k) open_files.emplace_back(a.file);
  };
  if (mode != 0) {  // grow the kept outputs (and, in mode 2, map the prefixes) once, untimed
    open_all();
    for (size_t k = 0; k < plants; ++k) {
      simplify_into(open_files[k].prefix_for(settings.lambda, settings.transition),
                    a.statistics, settings, kept[k]);
    }
    if (mode == 1) open_files.clear();
  }
  size_t read = 0, touched = 0, output = 0;
  for (auto _ : state) {
    if (mode != 2) open_all();
    std::vector<SimplifiedAggregate> fresh(mode == 0 ? plants : 0);
    std::vector<SimplifiedAggregate>& outs = mode == 0 ? fresh : kept;
    read = touched = output = 0;
    for (size_t k = 0; k < plants; ++k) {
      const AggregateView v = open_files[k].prefix_for(settings.lambda, settings.transition);
      if (mode == 0) {
        outs[k] = simplify(v, open_files[k].statistics(), settings);
      } else {
        simplify_into(v, open_files[k].statistics(), settings, outs[k]);
      }
      read += outs[k].elements_read;
      touched += open_files[k].counters().bytes_touched;
      output += 4 * (outs[k].positions.size() + outs[k].indices.size() +
                     outs[k].face_colors.size());
    }
    benchmark::DoNotOptimize(outs.data());
    if (mode != 2) open_files.clear();  // unmap, as the frame's end does
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * read));
  state.counters["read_M"] = static_cast<double>(read) / 1e6;
  state.counters["touched_GB"] = static_cast<double>(touched) / 1e9;
  state.counters["output_GB"] = static_cast<double>(output) / 1e9;
}
BENCHMARK(BM_Landscape)
    ->ArgNames({"plants", "lambda_pct", "mode"})
    ->Args({313, 10, 0})
    ->Args({313, 10, 1})
    ->Args({313, 10, 2})
    ->Args({100, 30, 0})
    ->Args({100, 30, 1})
    ->Args({100, 30, 2})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.5);

// What fresh memory costs on this machine, beside memcpy: first touch of `bytes` of new
// anonymous memory in 4 KB pages (mode 0), in transparent huge pages requested with
// madvise(MADV_HUGEPAGE) before the first touch (1), and a second touch of memory already
// faulted in (2). args: bytes, mode
void BM_FirstTouch(benchmark::State& state) {
  const size_t bytes = static_cast<size_t>(state.range(0));
  const int mode = static_cast<int>(state.range(1));
  constexpr size_t kHuge = size_t{2} << 20;
  auto fresh = [&] {
    void* p = std::aligned_alloc(kHuge, bytes);
    if (mode == 1) ::madvise(p, bytes, MADV_HUGEPAGE);
    return static_cast<char*>(p);
  };
  char* kept = mode == 2 ? fresh() : nullptr;
  if (kept) std::memset(kept, 1, bytes);
  for (auto _ : state) {
    char* p = kept ? kept : fresh();
    std::memset(p, 2, bytes);
    benchmark::DoNotOptimize(p);
    benchmark::ClobberMemory();
    if (!kept) std::free(p);
  }
  std::free(kept);
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes));
}
BENCHMARK(BM_FirstTouch)
    ->ArgNames({"bytes", "mode"})
    ->Args({1 << 28, 0})
    ->Args({1 << 28, 1})
    ->Args({1 << 28, 2})
    ->Unit(benchmark::kMillisecond);

void sizes(benchmark::internal::Benchmark* b) {
  for (int64_t n : {10000, 100000, 1000000, 10000000}) {
    for (int64_t inverse_lambda : {10000, 1000, 100, 10, 1}) {
      if (n / inverse_lambda >= 1) b->Args({n, inverse_lambda});
    }
  }
  b->ArgNames({"N", "inv_lambda"})->Unit(benchmark::kMicrosecond);
}
BENCHMARK(BM_Simplify)->Apply(sizes);
BENCHMARK(BM_SimplifyInto)->Apply(sizes);
BENCHMARK(BM_FilePrefix)->Apply(sizes);
BENCHMARK(BM_FileSimplify)->Apply(sizes);

// Hairs up to 1e6 (7 M control points, 112 MB in memory and as much on disk).
void curve_sizes(benchmark::internal::Benchmark* b) {
  for (int64_t n : {10000, 100000, 1000000}) {
    for (int64_t inverse_lambda : {1000, 100, 10, 1}) {
      if (n / inverse_lambda >= 1) b->Args({n, inverse_lambda});
    }
  }
  b->ArgNames({"N", "inv_lambda"})->Unit(benchmark::kMicrosecond);
}
// Lambda per patch (patches.h): a million hairs in P slabs of their roots' x, each slab in its
// own stratified order, lambdas alternating 0.05 and 0.15 (mean 0.1), without and with the
// blend across borders. Beside BM_SimplifyCurves at N = 1e6, lambda = 0.1: patches must not cost
// more than a constant per element. args: patches, blend (0 or 1)
struct PatchedHairs {
  Aggregate aggregate;
  AggregateStatistics statistics;
  std::vector<uint32_t> offsets;
  PatchBlend blend;
};
PatchedHairs& patched_hairs(uint32_t patches) {
  static std::map<uint32_t, std::unique_ptr<PatchedHairs>> assets;
  auto& slot = assets[patches];
  if (!slot) {
    slot = std::make_unique<PatchedHairs>();
    const Aggregate hairs = testing::make_hairs(1000000, 1, CurveBasis::bezier);
    std::vector<uint32_t> patch(hairs.element_count());
    for (size_t e = 0; e < patch.size(); ++e) {
      const float x = hairs.curve_points[4 * size_t{hairs.curve_point_offsets[e]}];
      patch[e] = std::min(patches - 1, static_cast<uint32_t>(x / 100.f * float(patches)));
    }
    slot->aggregate =
        reorder(hairs, patch_priority_order(hairs, patch, patches, 7, &slot->offsets));
    slot->statistics = compute_statistics(slot->aggregate);
    slot->blend = patch_blend_of(slot->aggregate, slot->offsets);
  }
  return *slot;
}

void BM_SimplifyPatches(benchmark::State& state) {
  const auto patches = static_cast<uint32_t>(state.range(0));
  const PatchedHairs& a = patched_hairs(patches);
  std::vector<PatchLevel> levels(patches);
  for (uint32_t p = 0; p < patches; ++p) levels[p] = {p % 2 ? 0.15 : 0.05, 0.5};
  SimplifySettings settings;
  const PatchBlend* blend = state.range(1) ? &a.blend : nullptr;
  size_t read = 0;
  for (auto _ : state) {
    const SimplifiedAggregate out =
        simplify_patches(view_of(a.aggregate), a.offsets, levels, a.statistics, settings, blend);
    read = out.elements_read;
    benchmark::DoNotOptimize(out.curve_points.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * read));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * read * kBytesPerHair));
  state.counters["read"] = static_cast<double>(read);
}
BENCHMARK(BM_SimplifyPatches)
    ->ArgNames({"patches", "blend"})
    ->Args({1, 0})
    ->Args({16, 0})
    ->Args({256, 0})
    ->Args({16, 1})
    ->Args({256, 1})
    ->Unit(benchmark::kMillisecond);

BENCHMARK(BM_SimplifyCurves)->Apply(curve_sizes);
BENCHMARK(BM_SimplifyIntoCurves)->Apply(curve_sizes);
BENCHMARK(BM_FileSimplifyCurves)->Apply(curve_sizes);

}  // namespace
}  // namespace thicket::stochastic

BENCHMARK_MAIN();
