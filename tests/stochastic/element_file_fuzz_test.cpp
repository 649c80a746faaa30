// The element file reader against damaged and crafted files: deterministic random mutations of
// valid files (leaves; leaves and hairs; cards with escape weights and a texture; versions 1 and
// 3), by byte flips, truncation, extreme
// header fields with the header checksum forged so that the deeper checks are reached. Opening and
// reading must either succeed or throw ElementFileError; never crash, hang, allocate from a bad
// count or throw anything else.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "stochastic/element_file.h"
#include "stochastic/priority_order.h"
#include "stochastic/random.h"
#include "stochastic/simplify.h"
#include "test_aggregates.h"

namespace thicket::stochastic {
namespace {

std::vector<char> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Mutates `bytes` `trials` times and opens, reads and simplifies each result; returns how many
// were rejected. header_checksum_at: where this version's header checksum sits (it covers the
// bytes before it); fields: header fields (offset, size) worth setting to extreme values;
// statistics_bytes: when not 0, the statistics block's size (from byte 128), and a fifth kind of
// mutation sets a word in it to an extreme value with both checksums forged, so that the table
// and texture record checks behind the statistics checksum are reached.
int fuzz(const std::vector<char>& bytes, const std::string& bad, size_t header_checksum_at,
         const std::vector<std::pair<size_t, size_t>>& fields, uint64_t seed, int trials,
         size_t statistics_bytes = 0) {
  Random random(seed);
  int rejected = 0;
  for (int trial = 0; trial < trials; ++trial) {
    std::vector<char> b = bytes;
    const int kind = static_cast<int>(random.below(statistics_bytes > 0 ? 5 : 4));
    if (kind == 4) {  // a statistics word: 0, 1, -1, a NaN, 17.0f, 0.5f or random
      const uint32_t values[] = {0,
                                 1,
                                 0xFFFFFFFFu,
                                 0x7FC00000u,
                                 0x41880000u,
                                 0x3F000000u,
                                 static_cast<uint32_t>(random.next_u64())};
      const uint32_t v = values[random.below(7)];
      std::memcpy(&b[128 + 4 * random.below(statistics_bytes / 4)], &v, 4);
      const uint64_t stats = element_file_checksum(&b[128], statistics_bytes, 0);
      std::memcpy(&b[72], &stats, 8);
      const uint64_t h = element_file_checksum(b.data(), header_checksum_at, 0);
      std::memcpy(&b[header_checksum_at], &h, 8);
    } else if (kind == 0) {  // flip bits anywhere
      for (int k = 0; k < 1 + static_cast<int>(random.below(4)); ++k) {
        b[random.below(b.size())] ^= static_cast<char>(1u << random.below(8));
      }
    } else if (kind == 1) {  // truncate
      b.resize(random.below(b.size()));
    } else {  // a header field set to an extreme or random value, checksum forged
      const auto [at, size] = fields[random.below(fields.size())];
      const uint64_t values[] = {0,
                                 1,
                                 2,
                                 0xFFFFFFFFull,
                                 0xFFFFFFFFFFFFFFFFull,
                                 1ull << 31,
                                 random.next_u64(),
                                 random.below(1000)};
      const uint64_t v = values[random.below(8)];
      std::memcpy(&b[at], &v, size);
      if (kind == 3) b[128 + random.below(b.size() - 128)] ^= 0x55;  // and damage the body
      const uint64_t h = element_file_checksum(b.data(), header_checksum_at, 0);
      std::memcpy(&b[header_checksum_at], &h, 8);
    }
    {
      std::ofstream out(bad, std::ios::binary | std::ios::trunc);
      out.write(b.data(), static_cast<std::streamsize>(b.size()));
    }
    try {
      ElementFile file(bad);
      const AggregateView v = file.prefix(file.element_count());
      SimplifySettings s;
      s.lambda = 0.5;
      const SimplifiedAggregate out = simplify(v, file.statistics(), s);
      EXPECT_LE(out.elements_read, file.element_count());
      // What simplify wrote indexes what it wrote: a bad segment start never got through.
      for (uint32_t first : out.curve_indices) {
        EXPECT_LE(size_t{first} + points_per_segment(out.curve_basis), out.curve_points.size() / 4);
      }
      for (uint32_t i : out.indices) EXPECT_LT(size_t{i}, out.positions.size() / 3);
    } catch (const ElementFileError&) {
      ++rejected;
    }
  }
  return rejected;
}

TEST(ElementFileFuzz, DamagedFilesAreRejectedCleanly) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("thicket_fuzz_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string good = (dir / "good.thk").string(), bad = (dir / "bad.thk").string();
  ElementFileSettings settings;
  settings.chunk_elements = 32;
  // Version 2 header fields: sizes, counts, chunk, order, curve basis, file bytes, P, S, and
  // a reserved byte.
  const std::vector<std::pair<size_t, size_t>> v2_fields = {{12, 4}, {16, 8}, {24, 8}, {32, 8},
                                                            {40, 4}, {44, 4}, {48, 4}, {52, 4},
                                                            {64, 8}, {80, 8}, {88, 8}, {96, 8}};

  // Leaves only (a version 2 file without curve sections).
  Aggregate leaves = reorder(testing::make_square_leaves(300, 3), random_priority_order(300, 1));
  leaves.scaling = choose_scaling(leaves);
  write_element_file(good, leaves, compute_statistics(leaves), settings);
  int rejected = fuzz(read_bytes(good), bad, 120, v2_fields, 2024, 1200);
  // Nearly everything is rejected (1162 of 1200 when written); the few accepted files are
  // harmless mutations (a seed or order kind changed with the checksum forged, a flip in
  // alignment padding).
  EXPECT_GT(rejected, 1000) << "leaves: " << 1200 - rejected << " accepted";

  // Leaves and hairs mixed: every curve section present.
  Aggregate mixed = reorder(testing::make_mixed(300, 4), random_priority_order(300, 2));
  mixed.scaling = choose_scaling(mixed);
  write_element_file(good, mixed, compute_statistics(mixed), settings);
  rejected = fuzz(read_bytes(good), bad, 120, v2_fields, 2025, 1200);
  // Also accepted: the curve basis changed between the two cubic bases (same layout, still
  // 4 points per segment), checksum forged. 1164 of 1200 rejected when written.
  EXPECT_GT(rejected, 1000) << "mixed: " << 1200 - rejected << " accepted";

  // Cards (version 4's card sections and texture record) with escape weights; the fields add
  // the card bits and the texture record's size R.
  Aggregate cards = leaves;
  for (size_t e = 0; e < cards.element_count(); ++e) {
    cards.texcoords.insert(cards.texcoords.end(), {0.f, 0.f, 1.f, 0.f, 1.f, 1.f, 0.f, 1.f});
    cards.coverage.push_back(0.5f);
    cards.texture_means.push_back(Color{0.8f, 0.9f, 0.7f});
  }
  AggregateStatistics card_statistics = compute_statistics(cards);
  card_statistics.escape_weights.assign(40 * 16, 0.9f);
  ElementFileSettings textured = settings;
  textured.texture.albedo = (dir / "leaf.png").string();
  textured.texture.alpha = (dir / "leaf.png").string();
  write_element_file(good, cards, card_statistics, textured);
  std::vector<std::pair<size_t, size_t>> v4_fields = v2_fields;
  v4_fields.insert(v4_fields.end(), {{96, 4}, {100, 4}, {104, 8}});
  const std::vector<char> card_bytes = read_bytes(good);
  uint32_t record = 0;  // R
  std::memcpy(&record, &card_bytes[100], 4);
  rejected = fuzz(card_bytes, bad, 120, v4_fields, 2027, 1500, 2968 + (32 + 168) * 2 + record);
  // A statistics word set to a value in range (a share, a bound, a colour) is accepted: about
  // a fifth of the trials change the statistics block, a few of them harmlessly (1354 of 1500
  // rejected when written).
  EXPECT_GT(rejected, 1150) << "cards: " << 1500 - rejected << " accepted";

  // A version 3 file (before the card sections and escape weights).
  const std::vector<char> v3 =
      read_bytes(std::string(THICKET_SOURCE_DIR) + "/tests/stochastic/data/leaves-v3.thk");
  rejected = fuzz(v3, bad, 120, v2_fields, 2028, 600);
  EXPECT_GT(rejected, 500) << "version 3: " << 600 - rejected << " accepted";

  // A version 1 file (written before curves): its header checksum covers [0, 80) at 80.
  const std::vector<char> v1 =
      read_bytes(std::string(THICKET_SOURCE_DIR) + "/tests/stochastic/data/leaves-v1.thk");
  ASSERT_GT(v1.size(), 1000u);
  rejected = fuzz(v1, bad, 80,
                  {{12, 4}, {16, 8}, {24, 8}, {32, 8}, {40, 4}, {44, 4}, {48, 4}, {52, 4}, {64, 8}},
                  2026, 600);
  EXPECT_GT(rejected, 500) << "version 1: " << 600 - rejected << " accepted";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace thicket::stochastic
