// The element file reader against damaged and crafted files: deterministic random mutations of
// a valid file (byte flips, truncation, extreme header fields with the header checksum forged
// so that the deeper checks are reached). Opening and reading must either succeed or throw
// ElementFileError; never crash, hang, allocate from a bad count or throw anything else.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "stochastic/element_file.h"
#include "stochastic/priority_order.h"
#include "stochastic/random.h"
#include "stochastic/simplify.h"
#include "test_aggregates.h"

namespace thicket::stochastic {
namespace {

TEST(ElementFileFuzz, DamagedFilesAreRejectedCleanly) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("thicket_fuzz_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  Aggregate a = reorder(testing::make_square_leaves(300, 3), random_priority_order(300, 1));
  a.scaling = choose_scaling(a);
  ElementFileSettings settings;
  settings.chunk_elements = 32;
  const std::string good = (dir / "good.thk").string(), bad = (dir / "bad.thk").string();
  write_element_file(good, a, compute_statistics(a), settings);
  std::vector<char> bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  Random random(2024);
  int rejected = 0, accepted = 0;
  for (int trial = 0; trial < 1200; ++trial) {
    std::vector<char> b = bytes;
    const int kind = static_cast<int>(random.below(4));
    if (kind == 0) {  // flip bits anywhere
      for (int k = 0; k < 1 + static_cast<int>(random.below(4)); ++k) {
        b[random.below(b.size())] ^= static_cast<char>(1u << random.below(8));
      }
    } else if (kind == 1) {  // truncate
      b.resize(random.below(b.size()));
    } else {  // a header field set to an extreme or random value, checksum forged
      static const size_t fields[] = {12, 16, 24, 32, 40, 44, 48, 52, 64};
      const size_t at = fields[random.below(9)];
      const uint64_t values[] = {0, 1, 0xFFFFFFFFull, 0xFFFFFFFFFFFFFFFFull, 1ull << 31,
                                 random.next_u64(), random.below(1000)};
      const uint64_t v = values[random.below(7)];
      const size_t size = (at == 12 || at == 40 || at == 44 || at == 48 || at == 52) ? 4 : 8;
      std::memcpy(&b[at], &v, size);
      if (kind == 3) b[128 + random.below(b.size() - 128)] ^= 0x55;  // and damage the body
      const uint64_t h = element_file_checksum(b.data(), 80, 0);
      std::memcpy(&b[80], &h, 8);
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
      ASSERT_LE(out.elements_read, file.element_count());
      ++accepted;
    } catch (const ElementFileError&) {
      ++rejected;
    }
  }
  fs::remove_all(dir);
  // Nearly everything is rejected; the few accepted files are harmless mutations (a seed or
  // order kind changed with the checksum forged, a flip in alignment padding).
  EXPECT_GT(rejected, 1000) << accepted << " accepted";
}

}  // namespace
}  // namespace thicket::stochastic
