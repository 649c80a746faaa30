#include "stochastic/element_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "stochastic/coverage_table.h"
#include "stochastic/priority_order.h"
#include "stochastic/simplify.h"
#include "stochastic/transition.h"
#include "test_aggregates.h"

namespace thicket::stochastic {
namespace {

// The layout's fixed sizes (element_file.md): the header, the statistics' fixed part (version 4
// on: 64 bytes, two level tables of 168 and the escape table of 8 + 640 * 4; version 3 without
// the escape table; 64 before), each group's record (version 5: 32 bytes and its coverage
// table of 168; 32 before); sections start on 64-byte boundaries, so a file of 2 groups has its
// chunk table at kTable2.
constexpr size_t kHeader = 128, kStatistics = 64 + 2 * 168 + 2568, kStatisticsV3 = 64 + 2 * 168,
                 kStatisticsV2 = 64, kGroup = 32 + 168, kGroupV4 = 32;
constexpr size_t kTable2 = (kHeader + kStatistics + 2 * kGroup + 63) / 64 * 64;
constexpr size_t kTable2V3 = (kHeader + kStatisticsV3 + 2 * kGroupV4 + 63) / 64 * 64;
constexpr size_t kTable2V2 = (kHeader + kStatisticsV2 + 2 * kGroupV4 + 63) / 64 * 64;

namespace fs = std::filesystem;

class ElementFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("thicket_element_file_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // 1000 leaves in random priority order, packed with chunks of 50 elements.
  std::string pack(const std::string& name, size_t n = 1000, uint32_t chunk = 50) {
    aggregate_ = reorder(testing::make_square_leaves(n, 11), random_priority_order(n, 5));
    aggregate_.scaling = choose_scaling(aggregate_);
    statistics_ = compute_statistics(aggregate_);
    ElementFileSettings settings;
    settings.order = PriorityOrderKind::random;
    settings.order_seed = 5;
    settings.chunk_elements = chunk;
    write_element_file(path(name), aggregate_, statistics_, settings);
    return path(name);
  }

  static std::vector<char> read_bytes(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  static void write_bytes(const std::string& p, const std::vector<char>& bytes) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  // Version 2's header checksum: bytes [0, 120), stored at 120.
  static void forge_header_checksum(std::vector<char>& b) {
    const uint64_t h = element_file_checksum(b.data(), 120, 0);
    std::memcpy(&b[120], &h, 8);
  }
  // The error message of opening (and reading all of) a file, or "" if it succeeds.
  static std::string error_of(const std::string& p) {
    try {
      ElementFile file(p);
      file.prefix(file.element_count());
    } catch (const ElementFileError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
  Aggregate aggregate_;
  AggregateStatistics statistics_;
};

TEST_F(ElementFileTest, RoundTripKeepsElementsStatisticsAndProvenance) {
  const std::string p = pack("leaves.thk");
  ElementFile file(p);
  EXPECT_EQ(file.element_count(), 1000u);
  EXPECT_EQ(file.vertex_count(), 4000u);
  EXPECT_EQ(file.triangle_count(), 2000u);
  EXPECT_EQ(file.group_count(), 2u);
  EXPECT_EQ(file.order(), PriorityOrderKind::random);
  EXPECT_EQ(file.order_seed(), 5u);
  const AggregateStatistics& st = file.statistics();
  EXPECT_EQ(st.r, statistics_.r);  // stored bit for bit
  EXPECT_EQ(st.k1, statistics_.k1);
  EXPECT_EQ(st.mean_element_area, statistics_.mean_element_area);
  EXPECT_EQ(st.bounds_max, statistics_.bounds_max);
  ASSERT_EQ(st.groups.size(), 2u);
  EXPECT_EQ(st.groups[1].count, 500u);
  EXPECT_EQ(st.groups[1].mean, statistics_.groups[1].mean);
  EXPECT_EQ(st.groups[0].variance, statistics_.groups[0].variance);

  const AggregateView all = file.prefix(1000);
  EXPECT_EQ(0, std::memcmp(all.positions, aggregate_.positions.data(), 4000 * 12));
  EXPECT_EQ(0, std::memcmp(all.indices, aggregate_.indices.data(), 2000 * 12));
  EXPECT_EQ(0, std::memcmp(all.colors, aggregate_.colors.data(), 1000 * 12));
  EXPECT_EQ(0, std::memcmp(all.groups, aggregate_.groups.data(), 1000 * 4));
  EXPECT_EQ(0, std::memcmp(all.scaling, aggregate_.scaling.data(), 1000));
  EXPECT_EQ(file.counters().elements_verified, 1000u);
  // Every byte of the file except alignment padding is covered by some checksum and counted.
  EXPECT_LE(file.counters().bytes_touched, file.counters().file_bytes);
  EXPECT_GT(file.counters().bytes_touched + 7 * 64, file.counters().file_bytes);
}

TEST_F(ElementFileTest, SimplifyingTheMappedPrefixEqualsSimplifyingInMemory) {
  const std::string p = pack("leaves.thk");
  ElementFile file(p);
  SimplifySettings settings;
  settings.lambda = 0.13;
  settings.alpha = 0.6;
  const SimplifiedAggregate from_file =
      simplify(file.prefix_for(settings.lambda, settings.transition), file.statistics(), settings);
  const SimplifiedAggregate in_memory = simplify(aggregate_, statistics_, settings);
  EXPECT_EQ(from_file.positions, in_memory.positions);  // the same arithmetic on the same bytes
  EXPECT_EQ(from_file.indices, in_memory.indices);
  EXPECT_EQ(from_file.face_colors, in_memory.face_colors);
  EXPECT_EQ(from_file.elements_read, 230u);  // x < lambda + t = 0.23
  // Reusing an output that held a larger frame gives the same result, nothing left over.
  SimplifiedAggregate reused = simplify(aggregate_, statistics_, SimplifySettings{});
  simplify_into(file.prefix_for(settings.lambda, settings.transition), file.statistics(),
                settings, reused);
  EXPECT_EQ(reused.positions, in_memory.positions);
  EXPECT_EQ(reused.indices, in_memory.indices);
  EXPECT_EQ(reused.face_colors, in_memory.face_colors);
  EXPECT_EQ(reused.elements_rendered, in_memory.elements_rendered);
}

TEST_F(ElementFileTest, TouchesOnlyTheChunksOfThePrefix) {
  const std::string p = pack("leaves.thk");
  ElementFile file(p);
  const size_t at_open = file.counters().bytes_touched;
  EXPECT_EQ(at_open, kHeader + kStatistics + 2 * kGroup);  // header and statistics of 2 groups, nothing more
  EXPECT_EQ(file.counters().elements_verified, 0u);
  // lambda = 0.02: (0.02 + 0.02) * 1000 = 40 elements, inside the first chunk of 50.
  file.prefix_for(0.02, 0.1);
  EXPECT_EQ(file.counters().elements_verified, 50u);
  // Each element is 4 + 4 (offsets) + 12 (colour) + 4 (group) + 1 (kind) + 48 (4 vertices)
  // + 24 (2 triangles) = 97 bytes; a chunk adds one more entry of each offset array.
  EXPECT_EQ(file.counters().bytes_touched - at_open, 50u * 97 + 8 + 8);  // + table entry
  file.prefix(120);  // chunks 1 and 2 are new; chunk 0 is not verified again
  EXPECT_EQ(file.counters().elements_verified, 150u);
  EXPECT_EQ(file.counters().bytes_touched - at_open, 150u * 97 + 3 * (8 + 8));
}

TEST_F(ElementFileTest, PoisonedTailIsNeverRead) {
  const std::string p = pack("leaves.thk");
  std::vector<char> bytes = read_bytes(p);
  {
    // The file ends with the last triangle's indices, so an address in the mapping sits at
    // file offset size - (end of indices - address).
    ElementFile reference(p);
    const AggregateView v = reference.prefix(0);
    const char* end = reinterpret_cast<const char*>(v.indices + 3 * 2000);
    auto offset_of = [&](const void* address) {
      return bytes.size() - static_cast<size_t>(end - static_cast<const char*>(address));
    };
    // Overwrite the vertices, triangles and colours of elements 100..999 with 0xFF bytes, a
    // NaN as a float and an out-of-range index as a u32: a reader that touched them would fail
    // its checksum, and a simplify that used them would output NaNs.
    std::memset(&bytes[offset_of(v.positions + 3 * 400)], 0xFF, 12 * 3600);
    std::memset(&bytes[offset_of(v.indices + 3 * 200)], 0xFF, 12 * 1800);
    std::memset(&bytes[offset_of(v.colors + 100)], 0xFF, 12 * 900);
  }
  const std::string poisoned = path("poisoned.thk");
  write_bytes(poisoned, bytes);
  ElementFile file(poisoned);
  SimplifySettings settings;
  settings.lambda = 0.05;  // reads (0.05 + 0.05) * 1000 = 100 elements: chunks 0 and 1
  const SimplifiedAggregate out =
      simplify(file.prefix_for(settings.lambda, settings.transition), file.statistics(), settings);
  EXPECT_EQ(out.elements_read, 100u);
  for (float x : out.positions) ASSERT_TRUE(std::isfinite(x));
  EXPECT_EQ(file.counters().elements_verified, 100u);
  // Reading one element more reaches the poison, and the chunk is rejected by name.
  try {
    file.prefix(101);
    FAIL() << "the poisoned chunk was accepted";
  } catch (const ElementFileError& e) {
    EXPECT_NE(std::string(e.what()).find("poisoned.thk: chunk 2 (elements 100-149)"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(ElementFileTest, TruncatedFilesAreRejectedBeforeAnyAllocation) {
  const std::string p = pack("leaves.thk");
  const std::vector<char> bytes = read_bytes(p);
  const std::string cut = path("cut.thk");
  write_bytes(cut, {bytes.begin(), bytes.begin() + static_cast<long>(bytes.size() - 1)});
  EXPECT_NE(error_of(cut).find("cut.thk: truncated: " + std::to_string(bytes.size() - 1) +
                               " bytes"),
            std::string::npos)
      << error_of(cut);
  write_bytes(cut, {bytes.begin(), bytes.begin() + 100});
  EXPECT_NE(error_of(cut).find("cut.thk: truncated: 100 bytes, an element file starts with a "
                               "128-byte header"),
            std::string::npos)
      << error_of(cut);
  std::vector<char> longer = bytes;
  longer.push_back(0);
  write_bytes(cut, longer);
  EXPECT_NE(error_of(cut).find("1 unexpected bytes past the end"), std::string::npos);
  write_bytes(cut, {});
  EXPECT_NE(error_of(cut).find("truncated: 0 bytes"), std::string::npos);
}

TEST_F(ElementFileTest, HugeCountsInAShortFileAreRejectedNotAllocated) {
  // A crafted header (valid checksum) claiming 4 billion groups would need 128 GB of
  // statistics: the layout check must fail on the file size before anything is resized from
  // the count (which would throw bad_alloc, or worse, succeed).
  const std::string p = pack("leaves.thk");
  const std::vector<char> bytes = read_bytes(p);
  auto forge = [&](size_t at, const void* value, size_t size) {
    std::vector<char> b = bytes;
    std::memcpy(&b[at], value, size);
    forge_header_checksum(b);
    write_bytes(path("forged.thk"), b);
    return error_of(path("forged.thk"));
  };
  const uint32_t groups = 0xFFFFFFF0u;
  EXPECT_NE(forge(40, &groups, 4).find("forged.thk: header records " +
                                       std::to_string(bytes.size()) + " bytes, its counts need"),
            std::string::npos);
  const uint64_t elements = 0xFFFFFFFFull;
  EXPECT_NE(forge(16, &elements, 8).find("counts out of range: 4294967295 elements"),
            std::string::npos);
  // Counts and recorded size forged together: the real size is what disagrees.
  std::vector<char> b = bytes;
  const uint64_t vertices = 4000 + 1000000, recorded = bytes.size() + 12 * 1000000;
  std::memcpy(&b[24], &vertices, 8);
  std::memcpy(&b[64], &recorded, 8);
  forge_header_checksum(b);
  write_bytes(path("forged.thk"), b);
  EXPECT_NE(error_of(path("forged.thk")).find("truncated: " + std::to_string(bytes.size()) +
                                              " bytes, the header's counts (1000 elements, "
                                              "1004000 vertices"),
            std::string::npos)
      << error_of(path("forged.thk"));
}

TEST_F(ElementFileTest, CorruptionAnywhereIsNamed) {
  const std::string p = pack("leaves.thk");
  const std::vector<char> bytes = read_bytes(p);
  auto corrupt_at = [&](size_t at) {
    std::vector<char> b = bytes;
    b[at] = static_cast<char>(b[at] ^ 0x10);
    write_bytes(path("bad.thk"), b);
    return error_of(path("bad.thk"));
  };
  EXPECT_NE(corrupt_at(0).find("not a thicket element file"), std::string::npos);
  EXPECT_NE(corrupt_at(8).find("format version 22, this reader reads versions 1 to 6"),
            std::string::npos)
      << corrupt_at(8);
  EXPECT_NE(corrupt_at(20).find("header checksum mismatch"), std::string::npos);
  EXPECT_NE(corrupt_at(130).find("statistics checksum mismatch"), std::string::npos);
  // The chunk table starts at kTable2 (header, statistics, 2 groups, aligned to 64): entry 3 belongs
  // to chunk 3, and corrupting it fails that chunk only.
  EXPECT_NE(corrupt_at(kTable2 + 8 * 3 + 2).find("chunk 3 (elements 150-199): checksum mismatch"),
            std::string::npos);
  // The last byte is in the last triangle's indices: the last chunk.
  EXPECT_NE(corrupt_at(bytes.size() - 1).find("chunk 19 (elements 950-999): checksum mismatch"),
            std::string::npos);
  EXPECT_NE(error_of(path("missing.thk")).find("missing.thk: cannot open"), std::string::npos);
}

TEST_F(ElementFileTest, WritingReplacesAtomically) {
  const std::string p = pack("leaves.thk");
  pack("leaves.thk", 300, 7);  // rewrite the same path with another asset
  ElementFile file(p);
  EXPECT_EQ(file.element_count(), 300u);
  EXPECT_EQ(file.chunk_elements(), 7u);
  size_t entries = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) entries += entry.is_regular_file();
  EXPECT_EQ(entries, 1u);  // no temporary file left behind
  EXPECT_THROW(write_element_file(path("no/such/dir/x.thk"), aggregate_, statistics_),
               ElementFileError);
  AggregateStatistics wrong = statistics_;
  wrong.groups.pop_back();
  EXPECT_THROW(write_element_file(path("x.thk"), aggregate_, wrong), std::invalid_argument);
  EXPECT_FALSE(fs::exists(path("x.thk")));
}

TEST_F(ElementFileTest, EmptyAggregateRoundTrips) {
  Aggregate empty;
  empty.group_count = 0;
  write_element_file(path("empty.thk"), empty, compute_statistics(empty));
  ElementFile file(path("empty.thk"));
  EXPECT_EQ(file.element_count(), 0u);
  EXPECT_EQ(file.prefix(0).available, 0u);
}

// ---- curves (format version 2) and version 1 files ----

// The offset in `bytes` (the file) of an address in a mapped prefix, from the file's last
// section: the file ends at `end`.
size_t offset_in_file(const std::vector<char>& bytes, const void* end, const void* address) {
  return bytes.size() -
         static_cast<size_t>(static_cast<const char*>(end) - static_cast<const char*>(address));
}

TEST_F(ElementFileTest, MixedTrianglesAndCurvesRoundTrip) {
  for (CurveBasis basis : {CurveBasis::bezier, CurveBasis::bspline, CurveBasis::linear}) {
    Aggregate a = reorder(testing::make_mixed(1000, 21, basis), random_priority_order(1000, 8));
    a.scaling = choose_scaling(a);
    AggregateStatistics st = compute_statistics(a);
    st.coverage_factors = measure_coverage_factors(a, st);
    st.kept_shares.assign(kCoverageLevels, 0.25f);
    st.kept_shares[3] = 0.f;
    ElementFileSettings settings;
    settings.chunk_elements = 64;
    write_element_file(path("mixed.thk"), a, st, settings);
    ElementFile file(path("mixed.thk"));
    EXPECT_EQ(file.version(), 6u);
    EXPECT_EQ(file.curve_basis(), basis);
    EXPECT_EQ(file.element_count(), 1000u);
    EXPECT_EQ(file.vertex_count(), a.positions.size() / 3);
    EXPECT_EQ(file.triangle_count(), a.triangle_count());
    EXPECT_EQ(file.curve_point_count(), a.curve_point_count());
    EXPECT_EQ(file.curve_segment_count(), a.curve_segment_count());
    EXPECT_EQ(file.statistics().mean_element_area, st.mean_element_area);
    EXPECT_GT(st.element_length, 0.0);  // version 3 records it (statistics.h)
    EXPECT_EQ(file.statistics().element_length, st.element_length);
    EXPECT_EQ(file.statistics().r, st.r);
    EXPECT_EQ(file.statistics().k1, st.k1);
    ASSERT_EQ(st.coverage_factors.size(), size_t(kCoverageLevels));
    EXPECT_EQ(file.statistics().coverage_factors, st.coverage_factors);
    EXPECT_EQ(file.statistics().kept_shares, st.kept_shares);
    const AggregateView v = file.prefix(1000);
    ASSERT_TRUE(v.has_curves());
    EXPECT_EQ(v.curve_basis, basis);
    EXPECT_EQ(0, std::memcmp(v.positions, a.positions.data(), 4 * a.positions.size()));
    EXPECT_EQ(0, std::memcmp(v.indices, a.indices.data(), 4 * a.indices.size()));
    EXPECT_EQ(0, std::memcmp(v.vertex_offsets, a.vertex_offsets.data(), 4 * 1001));
    EXPECT_EQ(0, std::memcmp(v.triangle_offsets, a.triangle_offsets.data(), 4 * 1001));
    EXPECT_EQ(0, std::memcmp(v.curve_points, a.curve_points.data(), 4 * a.curve_points.size()));
    EXPECT_EQ(0, std::memcmp(v.curve_indices, a.curve_indices.data(), 4 * a.curve_indices.size()));
    EXPECT_EQ(0, std::memcmp(v.curve_point_offsets, a.curve_point_offsets.data(), 4 * 1001));
    EXPECT_EQ(0, std::memcmp(v.curve_segment_offsets, a.curve_segment_offsets.data(), 4 * 1001));
    EXPECT_EQ(0, std::memcmp(v.colors, a.colors.data(), 12 * 1000));
    EXPECT_EQ(0, std::memcmp(v.groups, a.groups.data(), 4 * 1000));
    EXPECT_EQ(0, std::memcmp(v.scaling, a.scaling.data(), 1000));
    // Simplifying the mapped prefix is the same arithmetic on the same bytes as in memory.
    SimplifySettings s;
    s.lambda = 0.17;
    s.alpha = 0.7;
    const SimplifiedAggregate from_file =
        simplify(file.prefix_for(s.lambda, s.transition), file.statistics(), s);
    const SimplifiedAggregate in_memory = simplify(a, st, s);
    EXPECT_EQ(from_file.positions, in_memory.positions);
    EXPECT_EQ(from_file.face_colors, in_memory.face_colors);
    EXPECT_EQ(from_file.curve_points, in_memory.curve_points);
    EXPECT_EQ(from_file.curve_indices, in_memory.curve_indices);
    EXPECT_EQ(from_file.curve_segment_colors, in_memory.curve_segment_colors);
    EXPECT_EQ(from_file.curve_basis, basis);
    EXPECT_FALSE(from_file.curve_indices.empty());
  }
  // Without stored kinds the file records width for curves, area for triangles.
  Aggregate plain = testing::make_mixed(30, 22);
  write_element_file(path("plain.thk"), plain, compute_statistics(plain));
  ElementFile file(path("plain.thk"));
  const AggregateView v = file.prefix(30);
  for (size_t e = 0; e < 30; ++e) {
    EXPECT_EQ(v.scaling[e], e % 3 == 2 ? ElementScaling::width : ElementScaling::area) << e;
  }
}

TEST_F(ElementFileTest, TriangleOnlyFilesHaveNoCurveSections) {
  // A version 3 file without curves lays out like version 1: the same 97 bytes per leaf, and
  // a view without curve arrays.
  const std::string p = pack("leaves.thk");
  ElementFile file(p);
  EXPECT_EQ(file.version(), 6u);
  EXPECT_EQ(file.curve_point_count(), 0u);
  EXPECT_FALSE(file.prefix(10).has_curves());
  file.prefix(1000);
  // 20 chunks of 50 leaves: 97 bytes each, two offset entries and a table entry per chunk.
  EXPECT_EQ(file.counters().bytes_touched, kHeader + kStatistics + 2 * kGroup + 1000 * 97 + 20 * (8 + 8));
}

TEST_F(ElementFileTest, PrefixOfACurveFileTouchesOnlyItsChunks) {
  Aggregate hairs = reorder(testing::make_hairs(1000, 23), random_priority_order(1000, 2));
  ElementFileSettings settings;
  settings.chunk_elements = 50;
  write_element_file(path("hairs.thk"), hairs, compute_statistics(hairs), settings);
  ElementFile file(path("hairs.thk"));
  const size_t at_open = file.counters().bytes_touched;
  EXPECT_EQ(at_open, kHeader + kStatistics + 2 * kGroup);
  // lambda = 0.02: 40 hairs, inside the first chunk of 50.
  const AggregateView v = file.prefix_for(0.02, 0.1);
  EXPECT_EQ(file.counters().elements_verified, 50u);
  // Each hair is 4 x 4 (vertex, triangle, curve point and segment offsets) + 12 (colour) + 4
  // (group) + 1 (kind) + 7 x 16 (Bezier control points) + 2 x 4 (segments) = 153 bytes; a
  // chunk adds one more entry of each of the 4 offset arrays and its table entry.
  EXPECT_EQ(file.counters().bytes_touched - at_open, 50u * 153 + 4 * 4 + 8);
  EXPECT_EQ(v.curve_point_offsets[40], 7u * 40);
  file.prefix(120);  // chunks 1 and 2
  EXPECT_EQ(file.counters().elements_verified, 150u);
  EXPECT_EQ(file.counters().bytes_touched - at_open, 150u * 153 + 3 * (16 + 8));
  file.prefix(1000);
  EXPECT_EQ(file.counters().bytes_touched - at_open, 1000u * 153 + 20 * (16 + 8));
  // Every byte but alignment padding (at most 63 before each of 11 sections) is counted.
  EXPECT_GT(file.counters().bytes_touched + 11 * 64, file.counters().file_bytes);
}

TEST_F(ElementFileTest, PoisonedCurveTailIsNeverRead) {
  const Aggregate hairs = reorder(testing::make_hairs(1000, 24), random_priority_order(1000, 3));
  ElementFileSettings settings;
  settings.chunk_elements = 50;
  write_element_file(path("hairs.thk"), hairs, compute_statistics(hairs), settings);
  std::vector<char> bytes = read_bytes(path("hairs.thk"));
  {
    ElementFile reference(path("hairs.thk"));
    const AggregateView v = reference.prefix(0);
    const void* end = v.curve_indices + 2000;  // the last section
    // The control points and segments of hairs 100..999 become 0xFF: NaN radii and positions,
    // segment starts far outside the file.
    std::memset(&bytes[offset_in_file(bytes, end, v.curve_points + 4 * 700)], 0xFF, 16 * 6300);
    std::memset(&bytes[offset_in_file(bytes, end, v.curve_indices + 200)], 0xFF, 4 * 1800);
  }
  write_bytes(path("poisoned.thk"), bytes);
  ElementFile file(path("poisoned.thk"));
  SimplifySettings s;
  s.lambda = 0.05;  // reads 100 hairs: chunks 0 and 1
  const SimplifiedAggregate out = simplify(file.prefix_for(0.05, 0.1), file.statistics(), s);
  EXPECT_EQ(out.elements_read, 100u);
  EXPECT_EQ(out.curve_indices.size(), 200u);
  for (float x : out.curve_points) ASSERT_TRUE(std::isfinite(x));
  EXPECT_NE(error_of(path("poisoned.thk")).find("chunk 2 (elements 100-149): checksum mismatch"),
            std::string::npos);
}

TEST_F(ElementFileTest, CraftedCurveSegmentsAreRejectedDespiteAValidChecksum) {
  // A segment start moved outside its hair, with the chunk's checksum recomputed: the reader
  // must not rely on the checksum for what simplify() needs to stay inside the mapping.
  Aggregate hairs = testing::make_hairs(40, 25);
  ElementFileSettings settings;
  settings.chunk_elements = 40;
  write_element_file(path("hairs.thk"), hairs, compute_statistics(hairs), settings);
  std::vector<char> bytes = read_bytes(path("hairs.thk"));
  ElementFile reference(path("hairs.thk"));
  const AggregateView v = reference.prefix(0);
  const void* end = v.curve_indices + 80;
  const uint32_t moved = 4;  // hair 0's second segment reads points 4-7; hair 0 owns 0-6
  std::memcpy(&bytes[offset_in_file(bytes, end, v.curve_indices + 1)], &moved, 4);
  // Chunk 0's checksum: every section's slice in file order, chained from element 0. Hairs
  // have no vertices and no triangles: empty slices, chained all the same.
  const std::pair<const void*, size_t> slices[] = {{v.vertex_offsets, 4 * 41},
                                                   {v.triangle_offsets, 4 * 41},
                                                   {v.curve_point_offsets, 4 * 41},
                                                   {v.curve_segment_offsets, 4 * 41},
                                                   {v.colors, 12 * 40},
                                                   {v.groups, 4 * 40},
                                                   {v.scaling, 40},
                                                   {v.positions, 0},
                                                   {v.indices, 0},
                                                   {v.curve_points, 16 * 280},
                                                   {v.curve_indices, 4 * 80}};
  uint64_t h = 0;
  for (const auto& [address, size] : slices) {
    h = element_file_checksum(&bytes[offset_in_file(bytes, end, address)], size, h);
  }
  std::memcpy(&bytes[kTable2], &h, 8);  // the chunk table
  write_bytes(path("crafted.thk"), bytes);
  EXPECT_NE(error_of(path("crafted.thk"))
                .find("chunk 0 (elements 0-39): element 0 has a curve segment reading control "
                      "points outside itself"),
            std::string::npos)
      << error_of(path("crafted.thk"));
  // The same bytes without the move pass: the recomputed checksum is the format's.
  std::memcpy(&bytes[offset_in_file(bytes, end, v.curve_indices + 1)], &hairs.curve_indices[1], 4);
  h = 0;
  for (const auto& [address, size] : slices) {
    h = element_file_checksum(&bytes[offset_in_file(bytes, end, address)], size, h);
  }
  std::memcpy(&bytes[kTable2], &h, 8);
  write_bytes(path("crafted.thk"), bytes);
  EXPECT_EQ(error_of(path("crafted.thk")), "");
}

TEST_F(ElementFileTest, CurveCountsAreCheckedBeforeAnyAllocation) {
  Aggregate hairs = testing::make_hairs(100, 26);
  write_element_file(path("hairs.thk"), hairs, compute_statistics(hairs));
  const std::vector<char> bytes = read_bytes(path("hairs.thk"));
  auto forged = [&](size_t at, uint64_t value, size_t size) {
    std::vector<char> b = bytes;
    std::memcpy(&b[at], &value, size);
    forge_header_checksum(b);
    write_bytes(path("forged.thk"), b);
    return error_of(path("forged.thk"));
  };
  EXPECT_NE(forged(88, 0, 8).find("700 curve control points but 0 curve segments"),
            std::string::npos)
      << forged(88, 0, 8);
  EXPECT_NE(forged(52, 9, 4).find("unknown curve basis 9"), std::string::npos);
  EXPECT_NE(forged(80, 0xFFFFFFFFFull, 8).find("counts out of range"), std::string::npos);
  EXPECT_NE(forged(80, 701, 8)
                .find("header records " + std::to_string(bytes.size()) + " bytes, its counts need"),
            std::string::npos)
      << forged(80, 701, 8);
  EXPECT_NE(forged(104, 1, 1).find("malformed header"), std::string::npos);  // reserved
  const std::vector<char> cut(bytes.begin(), bytes.end() - 4);
  write_bytes(path("cut.thk"), cut);
  EXPECT_NE(error_of(path("cut.thk"))
                .find("truncated: " + std::to_string(cut.size()) +
                      " bytes, the header's counts (100 elements, 0 "
                      "vertices, 0 triangles, 700 curve points, 200 curve "
                      "segments)"),
            std::string::npos)
      << error_of(path("cut.thk"));
  // A flip in the control points fails the chunk holding them.
  std::vector<char> b = bytes;
  b[b.size() - 4 * 200 - 1] ^= 0x08;  // the last control point's radius, just before segments
  write_bytes(path("bad.thk"), b);
  EXPECT_NE(error_of(path("bad.thk")).find("chunk 0 (elements 0-99): checksum mismatch"),
            std::string::npos)
      << error_of(path("bad.thk"));
}

// tests/stochastic/data/leaves-v1.thk was written by the version 1 writer (before curves) from
// make_square_leaves(100, 7) in random_priority_order(100, 3), with choose_scaling's kinds,
// chunks of 16, order "random" seed 3.
Aggregate leaves_v1_source() {
  Aggregate a = reorder(testing::make_square_leaves(100, 7), random_priority_order(100, 3));
  a.scaling = choose_scaling(a);
  return a;
}
const std::string kLeavesV1 =
    std::string(THICKET_SOURCE_DIR) + "/tests/stochastic/data/leaves-v1.thk";

TEST_F(ElementFileTest, Version1FilesStillRead) {
  const Aggregate a = leaves_v1_source();
  const AggregateStatistics st = compute_statistics(a);
  ElementFile file(kLeavesV1);
  EXPECT_EQ(file.version(), 1u);
  EXPECT_EQ(file.element_count(), 100u);
  EXPECT_EQ(file.chunk_elements(), 16u);
  EXPECT_EQ(file.order(), PriorityOrderKind::random);
  EXPECT_EQ(file.order_seed(), 3u);
  EXPECT_EQ(file.curve_point_count(), 0u);
  // Before version 3, r was the bounding-box estimate and the element length not recorded.
  EXPECT_EQ(file.statistics().r, st.r_estimate);
  EXPECT_EQ(file.statistics().element_length, 0.0);
  EXPECT_EQ(file.statistics().mean_element_area, st.mean_element_area);
  EXPECT_EQ(file.statistics().groups[1].mean, st.groups[1].mean);
  const AggregateView v = file.prefix(100);
  EXPECT_FALSE(v.has_curves());
  EXPECT_EQ(0, std::memcmp(v.positions, a.positions.data(), 4 * a.positions.size()));
  EXPECT_EQ(0, std::memcmp(v.indices, a.indices.data(), 4 * a.indices.size()));
  EXPECT_EQ(0, std::memcmp(v.colors, a.colors.data(), 12 * 100));
  EXPECT_EQ(0, std::memcmp(v.scaling, a.scaling.data(), 100));
  EXPECT_EQ(file.counters().bytes_touched, 128u + 64 + 64 + 100 * 97 + 7 * (8 + 8));
  SimplifySettings s;
  s.lambda = 0.3;
  const SimplifiedAggregate from_file = simplify(file.prefix_for(0.3, 0.1), file.statistics(), s);
  AggregateStatistics as_recorded = st;  // the statistics version 1 recorded
  as_recorded.r = file.statistics().r;
  as_recorded.k1 = file.statistics().k1;
  as_recorded.element_length = 0;
  EXPECT_EQ(from_file.positions, simplify(a, as_recorded, s).positions);
  // Rewriting it with those statistics gives a version 4 file with the same body.
  write_element_file(path("v2.thk"), a, as_recorded, [] {
    ElementFileSettings settings;
    settings.chunk_elements = 16;
    settings.order = PriorityOrderKind::random;
    settings.order_seed = 3;
    return settings;
  }());
  const std::vector<char> v1 = read_bytes(kLeavesV1), v2 = read_bytes(path("v2.thk"));
  // From the chunk table on (version 4's statistics block is longer by the level and escape
  // tables).
  ASSERT_EQ(v1.size() - kTable2V2, v2.size() - kTable2);
  EXPECT_TRUE(std::equal(v1.begin() + kTable2V2, v1.end(), v2.begin() + kTable2));
  // Version 1's checks still apply: its header checksum (at 80) and its chunks.
  std::vector<char> b = v1;
  b[20] ^= 0x01;
  write_bytes(path("bad.thk"), b);
  EXPECT_NE(error_of(path("bad.thk")).find("header checksum mismatch"), std::string::npos);
  b = v1;
  b[b.size() - 1] ^= 0x01;
  write_bytes(path("bad.thk"), b);
  EXPECT_NE(error_of(path("bad.thk")).find("chunk 6 (elements 96-99): checksum mismatch"),
            std::string::npos)
      << error_of(path("bad.thk"));
  b = v1;
  b[52] = 1;  // version 1's reserved field, with its checksum forged
  const uint64_t h = element_file_checksum(b.data(), 80, 0);
  std::memcpy(&b[80], &h, 8);
  write_bytes(path("bad.thk"), b);
  EXPECT_NE(error_of(path("bad.thk")).find("malformed header"), std::string::npos);
  // The fuzzing corpus's version 1 seed (a 300-leaf plant packed by thicket pack) reads too.
  ElementFile plant(std::string(THICKET_SOURCE_DIR) +
                    "/tests/fuzz/corpus/elements/plant-300.elements");
  EXPECT_EQ(plant.version(), 1u);
  EXPECT_EQ(plant.prefix(plant.element_count()).available, 300u);
}

}  // namespace
}  // namespace thicket::stochastic

namespace thicket::stochastic {
namespace {

TEST_F(ElementFileTest, ATruncationWhileInUseIsAnErrorNotSigbus) {
  ElementFile file(pack("leaves.thk"));
  file.prefix_for(0.5, 0.1);  // read once, as a first frame does
  fs::resize_file(path("leaves.thk"), fs::file_size(path("leaves.thk")) / 2);
  // The next frame's read would touch pages past the new end (SIGBUS): refused instead.
  try {
    file.prefix_for(0.9, 0.1);
    FAIL() << "a truncated file was read";
  } catch (const ElementFileError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated while in use"), std::string::npos) << e.what();
  }
}

TEST_F(ElementFileTest, ColoursAndStatisticsThatAreNotFiniteAreRefusedDespiteTheirChecksums) {
  // A file whose checksums are right but whose content a writer could not have produced.
  aggregate_ = reorder(testing::make_square_leaves(100, 11), random_priority_order(100, 5));
  aggregate_.scaling = choose_scaling(aggregate_);
  statistics_ = compute_statistics(aggregate_);
  aggregate_.colors[7][1] = std::numeric_limits<float>::quiet_NaN();
  ElementFileSettings settings;
  settings.chunk_elements = 50;
  write_element_file(path("nan.thk"), aggregate_, statistics_, settings);
  ElementFile file(path("nan.thk"));
  try {
    file.prefix_for(1.0, 0.0);
    FAIL() << "a NaN colour was read";
  } catch (const ElementFileError& e) {
    EXPECT_NE(std::string(e.what()).find("element 7 has a colour"), std::string::npos) << e.what();
  }
  statistics_.groups[0].mean[2] = std::numeric_limits<float>::infinity();
  aggregate_ = reorder(testing::make_square_leaves(100, 11), random_priority_order(100, 5));
  aggregate_.scaling = choose_scaling(aggregate_);
  write_element_file(path("inf.thk"), aggregate_, statistics_, settings);
  try {
    ElementFile opened(path("inf.thk"));
    FAIL() << "an infinite group mean was read";
  } catch (const ElementFileError& e) {
    EXPECT_NE(std::string(e.what()).find("group 0 has a mean colour"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace thicket::stochastic

namespace thicket::stochastic {
namespace {

// The window check_not_truncated cannot close: the file shrinks after the frame's read began.
// The views point into the mapping, so without the guard the loop below dies of SIGBUS.
TEST_F(ElementFileTest, ATruncationDuringAGuardedReadIsAnErrorNotSigbus) {
  const std::string p = pack("leaves.thk", 20000, 1000);
  const auto bytes = fs::file_size(p);
  ElementFile file(p);
  const AggregateView view = file.prefix(file.element_count());  // verified, as a frame does
  double sum = 0;
  try {
    file.read_guarded([&] {
      fs::resize_file(p, 128);  // another program rewrites the file in place meanwhile
      for (size_t e = 0; e < view.available; ++e) sum += view.colors[e][0];
    });
    FAIL() << "a truncated file was read to its end (sum " << sum << ")";
  } catch (const ElementFileError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(
                  p + ": truncated while in use (128 of " + std::to_string(bytes) + " bytes)", 0),
              0u)
        << e.what();
  }
  // Found shrunk, the mapping is never trusted again, even once the file has its size back.
  fs::resize_file(p, bytes);
  EXPECT_THROW(file.prefix(10), ElementFileError);
  EXPECT_THROW(file.read_guarded([] {}), ElementFileError);
}

TEST_F(ElementFileTest, AGuardedReadOfAWholeFileRunsToItsEnd) {
  ElementFile file(pack("leaves.thk"));
  const AggregateView view = file.prefix(file.element_count());
  double sum = 0, expected = 0;
  file.read_guarded([&] {
    for (size_t e = 0; e < view.available; ++e) sum += view.colors[e][0];
  });
  for (const Color& c : aggregate_.colors) expected += c[0];
  EXPECT_EQ(sum, expected);  // the same elements in the same order: the same bits
  // An exception from the read passes through, and the file stays usable.
  EXPECT_THROW(file.read_guarded([] { throw std::out_of_range("from the read"); }),
               std::out_of_range);
  EXPECT_EQ(file.prefix(10).available, 10u);
}

}  // namespace
}  // namespace thicket::stochastic
