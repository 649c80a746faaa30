// Element file format version 4 (element_file.h): the escape weights in the statistics block,
// the card sections (texture coordinates, coverage, texture means) read by prefix, and the
// texture record; version 3 files still read; crafted values are refused by name even when every
// checksum matches.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "stochastic/coverage_table.h"
#include "stochastic/element_file.h"
#include "stochastic/element_scaling.h"
#include "stochastic/priority_order.h"
#include "stochastic/simplify.h"
#include "test_aggregates.h"

namespace thicket::stochastic {
namespace {

namespace fs = std::filesystem;

// The fixed sizes of version 4 on (element_file.md): the header, the statistics' fixed part (64
// bytes, two level tables of 8 + 40 * 4, the escape table of 8 + 40 * 16 * 4), each group's
// record (version 5 and 6, written now: 32 bytes and the group's coverage table of 8 + 40 * 4; 32
// before).
constexpr size_t kHeader = 128, kFixed = 64 + 2 * 168 + 2568, kGroup = 32 + 168, kGroupV4 = 32;
constexpr size_t kEscapeAt = kHeader + 64 + 2 * 168;  // the escape table's file offset
constexpr size_t kEscape = 40 * 16;

std::vector<char> read_bytes(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void write_bytes(const std::string& p, const std::vector<char>& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}
template <typename T>
T get(const std::vector<char>& b, size_t at) {
  T v;
  std::memcpy(&v, &b[at], sizeof(T));
  return v;
}
template <typename T>
void set(std::vector<char>& b, size_t at, T v) {
  std::memcpy(&b[at], &v, sizeof(T));
}
// The statistics checksum (at 72, over the block: its size from the header's counts and R) and
// the header checksum (at 120), recomputed as a crafter would.
void forge_metadata(std::vector<char>& b) {
  const size_t groups = get<uint32_t>(b, 40), texture = get<uint32_t>(b, 100);
  set(b, 72, element_file_checksum(&b[kHeader], kFixed + kGroup * groups + texture, 0));
  set(b, 120, element_file_checksum(b.data(), 120, 0));
}
// The error message of opening and reading all of a file, or "".
std::string error_of(const std::string& p) {
  try {
    ElementFile file(p);
    file.prefix(file.element_count());
  } catch (const ElementFileError& e) {
    return e.what();
  }
  return "";
}

// n leaves as cards: texture coordinates over the unit square, a coverage in (0, 1] and a texture
// mean per element, all distinct per element so that a shifted section would show.
Aggregate cards(size_t n) {
  Aggregate a = reorder(testing::make_square_leaves(n, 17), random_priority_order(n, 4));
  a.scaling = choose_scaling(a);
  for (size_t e = 0; e < n; ++e) {
    const float u = 0.001f * static_cast<float>(e);
    a.texcoords.insert(a.texcoords.end(), {u, 0.f, u + 1.f, 0.f, u + 1.f, 1.f, u, 1.f});
    a.coverage.push_back(0.25f + 0.5f * static_cast<float>(e % 7) / 7.f);
    a.texture_means.push_back(
        Color{0.5f + 0.001f * static_cast<float>(e), 0.6f, 0.4f + 0.0005f * static_cast<float>(e)});
  }
  return a;
}

std::vector<float> escape_table() {
  std::vector<float> t(kEscape);
  for (size_t k = 0; k < kEscape; ++k) t[k] = 0.6f + 0.002f * static_cast<float>(k);
  return t;
}

class ElementFileV4Test : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("thicket_element_file_v4_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "assets" / "textures");
    fs::create_directories(dir_ / "packed");
    std::ofstream(dir_ / "assets" / "textures" / "leaf.png") << "not read by the element file";
    std::ofstream(dir_ / "assets" / "textures" / "leaf-alpha.png") << "nor this";
  }
  void TearDown() override {
    fs::remove_all(dir_);
    fs::remove_all(fs::path(dir_.string() + "-moved"));
  }

  // 300 cards, chunks of 50, with the escape table and a texture whose images are in another
  // folder than the element file's.
  std::string pack(const std::string& name = "cards.thk") {
    aggregate_ = cards(300);
    statistics_ = compute_statistics(aggregate_);
    statistics_.escape_weights = escape_table();
    ElementFileSettings settings;
    settings.chunk_elements = 50;
    settings.texture.albedo = (dir_ / "assets" / "textures" / "leaf.png").string();
    settings.texture.alpha = (dir_ / "assets" / "textures" / "leaf-alpha.png").string();
    settings.texture.alpha_cutoff = 0.375f;
    const std::string p = (dir_ / "packed" / name).string();
    write_element_file(p, aggregate_, statistics_, settings);
    return p;
  }

  fs::path dir_;
  Aggregate aggregate_;
  AggregateStatistics statistics_;
};

TEST_F(ElementFileV4Test, EscapeWeightsCardSectionsAndTextureRoundTrip) {
  const std::string p = pack();
  ElementFile file(p);
  EXPECT_EQ(file.version(), 6u);
  EXPECT_EQ(file.statistics().escape_weights, statistics_.escape_weights);  // bit for bit
  EXPECT_TRUE(file.has_texcoords());
  EXPECT_TRUE(file.has_coverage());
  EXPECT_TRUE(file.has_texture_means());
  EXPECT_EQ(file.texture().alpha_cutoff, 0.375f);
  EXPECT_TRUE(fs::equivalent(file.texture().albedo, dir_ / "assets" / "textures" / "leaf.png"))
      << file.texture().albedo;
  EXPECT_TRUE(
      fs::equivalent(file.texture().alpha, dir_ / "assets" / "textures" / "leaf-alpha.png"));

  const AggregateView all = file.prefix(300);
  ASSERT_NE(all.texcoords, nullptr);
  ASSERT_NE(all.coverage, nullptr);
  ASSERT_NE(all.texture_means, nullptr);
  EXPECT_EQ(0, std::memcmp(all.texcoords, aggregate_.texcoords.data(), 4 * 2 * 1200));
  EXPECT_EQ(0, std::memcmp(all.coverage, aggregate_.coverage.data(), 4 * 300));
  EXPECT_EQ(0, std::memcmp(all.texture_means, aggregate_.texture_means.data(), 12 * 300));
  EXPECT_EQ(0, std::memcmp(all.positions, aggregate_.positions.data(), 12 * 1200));

  // Simplifying the mapped prefix carries the texture coordinates and the texture pull (Eq 13
  // on the texture means) exactly as in memory.
  SimplifySettings s;
  s.lambda = 0.2;
  s.alpha = 0.7;
  const SimplifiedAggregate from_file =
      simplify(file.prefix_for(s.lambda, s.transition), file.statistics(), s);
  const SimplifiedAggregate in_memory = simplify(aggregate_, statistics_, s);
  ASSERT_FALSE(in_memory.texcoords.empty());
  ASSERT_FALSE(in_memory.face_offsets.empty());
  EXPECT_EQ(from_file.texcoords, in_memory.texcoords);
  EXPECT_EQ(from_file.face_offsets, in_memory.face_offsets);
  EXPECT_EQ(from_file.face_colors, in_memory.face_colors);
  EXPECT_EQ(from_file.positions, in_memory.positions);
}

TEST_F(ElementFileV4Test, CardSectionsAreReadByPrefix) {
  ElementFile file(pack());
  const size_t at_open = file.counters().bytes_touched;
  file.prefix(10);  // the first chunk of 50 only
  EXPECT_EQ(file.counters().elements_verified, 50u);
  // 97 bytes per leaf (element_file_test.cpp) plus its card bytes: 4 vertices x 8 (texture
  // coordinates), 4 (coverage), 12 (texture mean); the chunk adds an offset entry each and
  // its table entry.
  EXPECT_EQ(file.counters().bytes_touched - at_open, 50u * (97 + 32 + 4 + 12) + 8 + 8);
  // Poison every card byte past the first chunk: the prefix still reads, the next chunk fails.
  std::vector<char> b = read_bytes(pack());
  const AggregateView v = file.prefix(0);
  // The file ends with the texture means; an address sits at size - (end - address).
  const char* end = reinterpret_cast<const char*>(v.texture_means + 300);
  auto offset_of = [&](const void* a) {
    return b.size() - static_cast<size_t>(end - static_cast<const char*>(a));
  };
  std::memset(&b[offset_of(v.texcoords + 2 * 200)], 0xFF, 8 * 1000);
  std::memset(&b[offset_of(v.coverage + 50)], 0xFF, 4 * 250);
  std::memset(&b[offset_of(v.texture_means + 50)], 0xFF, 12 * 250);
  const std::string poisoned = (dir_ / "packed" / "poisoned.thk").string();
  write_bytes(poisoned, b);
  ElementFile bad(poisoned);
  EXPECT_EQ(bad.prefix(50).available, 50u);
  EXPECT_NE(error_of(poisoned).find("poisoned.thk: chunk 1 (elements 50-99): checksum mismatch"),
            std::string::npos)
      << error_of(poisoned);
}

TEST_F(ElementFileV4Test, TexturePathsAreRelativeToTheFileSoTheyMoveWithIt) {
  const std::string p = pack();
  const std::vector<char> b = read_bytes(p);
  // The record sits after the groups: f32 cutoff, u32 and u32 lengths, u32 zero, the paths.
  const size_t record = kHeader + kFixed + kGroup * 2;
  const uint32_t albedo = get<uint32_t>(b, record + 4), alpha = get<uint32_t>(b, record + 8);
  EXPECT_EQ(std::string(&b[record + 16], albedo), "../assets/textures/leaf.png");
  EXPECT_EQ(std::string(&b[record + 16 + albedo], alpha), "../assets/textures/leaf-alpha.png");
  EXPECT_EQ(get<uint32_t>(b, 100), 16 + albedo + alpha);  // R
  // The whole folder moved: the file still finds its texture, in the new place.
  const fs::path moved(dir_.string() + "-moved");
  fs::rename(dir_, moved);
  ElementFile file((moved / "packed" / "cards.thk").string());
  EXPECT_TRUE(fs::equivalent(file.texture().albedo, moved / "assets" / "textures" / "leaf.png"))
      << file.texture().albedo;
  fs::rename(moved, dir_);
}

// Version 5: each group's own coverage table (statistics.h group_coverage_factors) in its
// group record, read back exactly; every group has one or none, and a crafted file that gives
// one to some groups only, or a factor out of range, is refused by name.
TEST_F(ElementFileV4Test, GroupCoverageTablesRoundTripAndComeForEveryGroupOrNone) {
  Aggregate a = reorder(testing::make_square_leaves(100, 3), random_priority_order(100, 1));
  ASSERT_GE(a.group_count, 2u);
  AggregateStatistics st = compute_statistics(a);
  for (size_t g = 0; g < a.group_count; ++g) {
    for (int k = 0; k < kCoverageLevels; ++k) {
      st.group_coverage_factors.push_back(1.f + k / 64.f + 0.5f * float(g));
    }
  }
  const std::string p = (dir_ / "packed" / "groups.thk").string();
  write_element_file(p, a, st);
  {
    ElementFile file(p);
    EXPECT_EQ(file.statistics().group_coverage_factors, st.group_coverage_factors);
  }
  const std::string plain = (dir_ / "packed" / "plain.thk").string();
  write_element_file(plain, a, compute_statistics(a));
  EXPECT_TRUE(ElementFile(plain).statistics().group_coverage_factors.empty());

  const std::vector<char> good = read_bytes(p);
  const std::string bad = (dir_ / "packed" / "bad.thk").string();
  auto crafted = [&](size_t at, auto value) {
    std::vector<char> b = good;
    set(b, at, value);
    forge_metadata(b);
    write_bytes(bad, b);
    return error_of(bad);
  };
  const size_t group1 = kHeader + kFixed + kGroup;  // group 1's record
  const std::string some = crafted(group1 + 32, uint32_t{0});
  EXPECT_NE(some.find("1 of " + std::to_string(a.group_count) +
                      " groups have a coverage table: every group or none"),
            std::string::npos)
      << some;
  const std::string negative = crafted(group1 + 32 + 8 + 4 * 3, -1.f);
  EXPECT_NE(negative.find("invalid coverage table of group 1 (value"), std::string::npos)
      << negative;

  st.group_coverage_factors.pop_back();  // one value short
  EXPECT_THROW(write_element_file(p, a, st), std::invalid_argument);
}

TEST_F(ElementFileV4Test, FilesWithoutCardsOrEscapeWeightsHaveNone) {
  Aggregate a = reorder(testing::make_square_leaves(100, 3), random_priority_order(100, 1));
  const std::string p = (dir_ / "packed" / "plain.thk").string();
  write_element_file(p, a, compute_statistics(a));
  ElementFile file(p);
  EXPECT_EQ(file.version(), 6u);
  EXPECT_TRUE(file.statistics().escape_weights.empty());
  EXPECT_FALSE(file.has_texcoords() || file.has_coverage() || file.has_texture_means());
  EXPECT_TRUE(file.texture().empty());
  const AggregateView v = file.prefix(100);
  EXPECT_EQ(v.texcoords, nullptr);
  EXPECT_EQ(v.coverage, nullptr);
  EXPECT_EQ(v.texture_means, nullptr);
  const std::vector<char> b = read_bytes(p);
  EXPECT_EQ(get<uint32_t>(b, 96), 0u);         // no card sections
  EXPECT_EQ(get<uint32_t>(b, 100), 0u);        // no texture record
  EXPECT_EQ(get<uint32_t>(b, kEscapeAt), 0u);  // the escape table: 0 levels
}

TEST_F(ElementFileV4Test, WriterRefusesWhatTheReaderWould) {
  aggregate_ = cards(60);
  statistics_ = compute_statistics(aggregate_);
  const std::string p = (dir_ / "packed" / "x.thk").string();
  AggregateStatistics st = statistics_;
  st.escape_weights.assign(7, 1.f);
  EXPECT_THROW(write_element_file(p, aggregate_, st), std::invalid_argument);
  st.escape_weights = escape_table();
  st.escape_weights[5] = 0.f;
  EXPECT_THROW(write_element_file(p, aggregate_, st), std::invalid_argument);
  Aggregate untextured = aggregate_;
  untextured.texcoords.clear();
  ElementFileSettings textured;
  textured.texture.albedo = (dir_ / "assets" / "textures" / "leaf.png").string();
  EXPECT_THROW(write_element_file(p, untextured, statistics_, textured), std::invalid_argument);
  textured.texture.alpha_cutoff = 0.f;
  EXPECT_THROW(write_element_file(p, aggregate_, statistics_, textured), std::invalid_argument);
  EXPECT_FALSE(fs::exists(p));
}

TEST_F(ElementFileV4Test, CraftedEscapeWeightsAndTextureRecordsAreRefusedByName) {
  const std::string p = pack();
  const std::vector<char> good = read_bytes(p);
  const std::string bad = (dir_ / "packed" / "crafted.thk").string();
  auto crafted = [&](auto change) {
    std::vector<char> b = good;
    change(b);
    forge_metadata(b);
    write_bytes(bad, b);
    return error_of(bad);
  };
  auto expect_error = [&](const std::string& message, const std::string& part) {
    EXPECT_NE(message.find(bad + ": "), std::string::npos) << message;  // names the file
    EXPECT_NE(message.find(part), std::string::npos) << message;
  };
  const size_t weight = kEscapeAt + 8 + 4 * (3 * 16 + 9);  // level 3, bin 9
  for (float w : {0.f, -1.f, 16.5f, std::numeric_limits<float>::quiet_NaN(),
                  std::numeric_limits<float>::infinity()}) {
    expect_error(crafted([&](std::vector<char>& b) { set(b, weight, w); }),
                 "invalid escape weights (level 3, bin 9");
  }
  // 16 is the largest weight allowed.
  EXPECT_EQ(crafted([&](std::vector<char>& b) { set(b, weight, 16.f); }), "");
  expect_error(crafted([&](std::vector<char>& b) { set(b, kEscapeAt, uint32_t{39}); }),
               "invalid escape weights (39 levels of 16 bins");
  expect_error(crafted([&](std::vector<char>& b) { set(b, kEscapeAt + 4, uint32_t{0}); }),
               "invalid escape weights (40 levels of 0 bins");
  // The texture record: lengths that do not add up to R, a NUL in a path, a cutoff out of
  // range, an R out of range or without texture coordinates, unknown card bits.
  const size_t record = kHeader + kFixed + kGroup * 2;
  expect_error(
      crafted([&](std::vector<char>& b) { set(b, record + 4, get<uint32_t>(b, record + 4) + 1); }),
      "invalid texture record (path lengths");
  expect_error(crafted([&](std::vector<char>& b) { b[record + 16 + 3] = '\0'; }),
               "invalid texture record (a path with a NUL byte)");
  expect_error(crafted([&](std::vector<char>& b) { set(b, record, 1.5f); }),
               "invalid texture record (alpha cutoff");
  expect_error(crafted([&](std::vector<char>& b) { set(b, 100, uint32_t{9}); }),
               "texture record of 9 bytes");
  expect_error(crafted([&](std::vector<char>& b) { set(b, 96, uint32_t{6}); }),
               "a texture record but no texture coordinates section");
  expect_error(crafted([&](std::vector<char>& b) { set(b, 96, uint32_t{15}); }),
               "unknown card sections 15");
  // A longer R with the file's size unchanged: the layout no longer matches.
  expect_error(crafted([&](std::vector<char>& b) { set(b, 100, get<uint32_t>(b, 100) + 64); }),
               "header records");
}

// The chunk checksum of elements [e0, e1) of a card file of leaves without curves (four
// vertices and two triangles per element), over the slices of `b` at the sections' offsets:
// what a crafter computes to make a forged value pass the checksum.
uint64_t forged_chunk_checksum(const std::vector<char>& b, const std::vector<size_t>& sections,
                               size_t e0, size_t e1) {
  const size_t m = e1 - e0, v0 = 4 * e0, v1 = 4 * e1, t0 = 2 * e0, t1 = 2 * e1;
  const std::pair<size_t, size_t> slices[] = {{sections[0] + 4 * e0, 4 * (m + 1)},
                                              {sections[1] + 4 * e0, 4 * (m + 1)},
                                              {sections[2] + 12 * e0, 12 * m},
                                              {sections[3] + 4 * e0, 4 * m},
                                              {sections[4] + e0, m},
                                              {sections[5] + 12 * v0, 12 * (v1 - v0)},
                                              {sections[6] + 12 * t0, 12 * (t1 - t0)},
                                              {sections[7] + 8 * v0, 8 * (v1 - v0)},
                                              {sections[8] + 4 * e0, 4 * m},
                                              {sections[9] + 12 * e0, 12 * m}};
  uint64_t h = e0;
  for (const auto& [at, bytes] : slices) h = element_file_checksum(&b[at], bytes, h);
  return h;
}

TEST_F(ElementFileV4Test, CraftedCardValuesAreRefusedDespiteAValidChecksum) {
  const std::string p = pack();
  const std::vector<char> good = read_bytes(p);
  // Section offsets from the mapping: the file ends with the texture means.
  std::vector<size_t> sections;
  size_t table = 0;
  {
    ElementFile file(p);
    const AggregateView v = file.prefix(0);
    const char* end = reinterpret_cast<const char*>(v.texture_means + 300);
    auto offset_of = [&](const void* a) {
      return good.size() - static_cast<size_t>(end - static_cast<const char*>(a));
    };
    sections = {offset_of(v.vertex_offsets), offset_of(v.triangle_offsets), offset_of(v.colors),
                offset_of(v.groups),         offset_of(v.scaling),          offset_of(v.positions),
                offset_of(v.indices),        offset_of(v.texcoords),        offset_of(v.coverage),
                offset_of(v.texture_means)};
    table = (kHeader + kFixed + kGroup * 2 + get<uint32_t>(good, 100) + 63) / 64 * 64;
  }
  // Sanity: the forger reproduces the writer's checksum of chunk 2.
  ASSERT_EQ(forged_chunk_checksum(good, sections, 100, 150), get<uint64_t>(good, table + 8 * 2));
  const std::string bad = (dir_ / "packed" / "crafted.thk").string();
  auto crafted = [&](size_t at, float value) {
    std::vector<char> b = good;
    set(b, at, value);
    set(b, table + 8 * 2, forged_chunk_checksum(b, sections, 100, 150));
    write_bytes(bad, b);
    return error_of(bad);
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Element 123: its coverage, a texture coordinate of its third vertex, its mean's green.
  for (float c : {0.f, -0.5f, 1.01f, nan}) {
    const std::string e = crafted(sections[8] + 4 * 123, c);
    EXPECT_NE(e.find(bad + ": chunk 2 (elements 100-149): element 123 has a coverage of"),
              std::string::npos)
        << e;
  }
  EXPECT_NE(crafted(sections[7] + 8 * (4 * 123 + 2) + 4, nan)
                .find("element 123 has a non-finite texture coordinate"),
            std::string::npos);
  for (float c : {-0.1f, nan, std::numeric_limits<float>::infinity(), 2e6f}) {
    EXPECT_NE(crafted(sections[9] + 12 * 123 + 4, c).find("element 123 has a texture mean"),
              std::string::npos)
        << c;
  }
  EXPECT_EQ(crafted(sections[8] + 4 * 123, 1.f), "");  // a whole card is a valid coverage
}

// tests/stochastic/data/leaves-v3.thk was written by the version 3 writer from
// make_square_leaves(100, 7) in random_priority_order(100, 3), with choose_scaling's kinds,
// chunks of 16, order "random" seed 3, and both level tables: coverage factor 1 + k / 64 and
// kept share k / 40 at level k.
TEST_F(ElementFileV4Test, Version3FilesStillRead) {
  const std::string v3 = std::string(THICKET_SOURCE_DIR) + "/tests/stochastic/data/leaves-v3.thk";
  Aggregate a = reorder(testing::make_square_leaves(100, 7), random_priority_order(100, 3));
  a.scaling = choose_scaling(a);
  ElementFile file(v3);
  EXPECT_EQ(file.version(), 3u);
  EXPECT_EQ(file.element_count(), 100u);
  EXPECT_EQ(file.chunk_elements(), 16u);
  ASSERT_EQ(file.statistics().coverage_factors.size(), 40u);
  ASSERT_EQ(file.statistics().kept_shares.size(), 40u);
  for (int k = 0; k < 40; ++k) {
    EXPECT_EQ(file.statistics().coverage_factors[size_t(k)], 1.f + k / 64.f);
    EXPECT_EQ(file.statistics().kept_shares[size_t(k)], k / 40.f);
  }
  EXPECT_GT(file.statistics().element_length, 0.0);  // recorded from version 3 on
  // Before version 4: no escape weights, no card sections, no texture.
  EXPECT_TRUE(file.statistics().escape_weights.empty());
  EXPECT_FALSE(file.has_texcoords() || file.has_coverage() || file.has_texture_means());
  EXPECT_TRUE(file.texture().empty());
  const AggregateView v = file.prefix(100);
  EXPECT_EQ(v.texcoords, nullptr);
  EXPECT_EQ(0, std::memcmp(v.positions, a.positions.data(), 4 * a.positions.size()));
  EXPECT_EQ(0, std::memcmp(v.colors, a.colors.data(), 12 * 100));
  EXPECT_EQ(0, std::memcmp(v.scaling, a.scaling.data(), 100));
  // Rewritten with its statistics, version 6 has the same body from the chunk table on (its
  // statistics block is longer by the escape table and the groups' coverage tables).
  const std::string v4 = (dir_ / "packed" / "v4.thk").string();
  ElementFileSettings settings;
  settings.chunk_elements = 16;
  settings.order = PriorityOrderKind::random;
  settings.order_seed = 3;
  write_element_file(v4, a, file.statistics(), settings);
  const std::vector<char> b3 = read_bytes(v3), b4 = read_bytes(v4);
  const size_t table3 = (kHeader + 64 + 2 * 168 + 2 * kGroupV4 + 63) / 64 * 64;
  const size_t table4 = (kHeader + kFixed + 2 * kGroup + 63) / 64 * 64;
  ASSERT_EQ(b3.size() - table3, b4.size() - table4);
  EXPECT_TRUE(std::equal(b3.begin() + long(table3), b3.end(), b4.begin() + long(table4)));
  // Version 3's bytes 96-119 are reserved: the card fields mean nothing there.
  std::vector<char> b = b3;
  set(b, 96, uint32_t{1});
  set(b, 120, element_file_checksum(b.data(), 120, 0));
  const std::string bad = (dir_ / "packed" / "bad.thk").string();
  write_bytes(bad, b);
  EXPECT_NE(error_of(bad).find("malformed header"), std::string::npos) << error_of(bad);
}

// The fuzzing corpus's version 4 seed (40 cards, chunks of 8, escape weights 0.93 and a texture
// record naming leaf.exr beside it) and version 3 seed (the file above) read.
TEST_F(ElementFileV4Test, FuzzCorpusSeedsRead) {
  const std::string corpus = std::string(THICKET_SOURCE_DIR) + "/tests/fuzz/corpus/elements/";
  ElementFile cards(corpus + "cards-v4.elements");
  EXPECT_EQ(cards.version(), 4u);
  EXPECT_EQ(cards.statistics().escape_weights, std::vector<float>(640, 0.93f));
  EXPECT_TRUE(cards.has_texcoords() && cards.has_coverage() && cards.has_texture_means());
  EXPECT_EQ(cards.texture().albedo, (fs::path(corpus) / "leaf.exr").lexically_normal().string());
  EXPECT_EQ(cards.prefix(cards.element_count()).available, 40u);
  ElementFile v3(corpus + "leaves-v3.elements");
  EXPECT_EQ(v3.version(), 3u);
  EXPECT_EQ(v3.prefix(v3.element_count()).available, 100u);
}

}  // namespace
}  // namespace thicket::stochastic

namespace thicket::stochastic {
namespace {

// Version 6 records whether the escape weights were measured with the silhouette factor (the
// whole-file coverage table's second word), so a scene that builds its kept elements the other
// way can be told; a version 5 file's weights were measured without it, and its word must be 0.
TEST_F(ElementFileV4Test, EscapeWeightsRecordWhetherTheSilhouetteFactorWasOn) {
  Aggregate a = reorder(testing::make_square_leaves(100, 3), random_priority_order(100, 1));
  AggregateStatistics st = compute_statistics(a);
  st.escape_weights.assign(size_t{kCoverageLevels} * kElementFileEscapeBins, 0.9f);
  const std::string with = (dir_ / "packed" / "with.thk").string();
  const std::string without = (dir_ / "packed" / "without.thk").string();
  st.escape_weights_with_silhouette = true;
  write_element_file(with, a, st);
  st.escape_weights_with_silhouette = false;
  write_element_file(without, a, st);
  EXPECT_EQ(ElementFile(with).version(), 6u);
  EXPECT_TRUE(ElementFile(with).statistics().escape_weights_with_silhouette);
  EXPECT_FALSE(ElementFile(without).statistics().escape_weights_with_silhouette);

  // The same bytes as version 5: the word is reserved there (0: read as measured without).
  const std::string old = (dir_ / "packed" / "old.thk").string();
  std::vector<char> b = read_bytes(without);
  set(b, 8, uint32_t{5});
  forge_metadata(b);
  write_bytes(old, b);
  EXPECT_EQ(ElementFile(old).version(), 5u);
  EXPECT_FALSE(ElementFile(old).statistics().escape_weights_with_silhouette);
  b = read_bytes(with);
  set(b, 8, uint32_t{5});
  forge_metadata(b);
  write_bytes(old, b);
  EXPECT_NE(error_of(old).find("invalid coverage table"), std::string::npos) << error_of(old);
  // In version 6 only 0 and 1 mean something.
  b = read_bytes(with);
  set(b, kHeader + 68, uint32_t{2});
  forge_metadata(b);
  write_bytes(old, b);
  EXPECT_NE(error_of(old).find("invalid coverage table"), std::string::npos) << error_of(old);
}

}  // namespace
}  // namespace thicket::stochastic
