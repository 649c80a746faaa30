// The element file (element_file.h). POSIX mmap is the one non-standard facility used in
// stochastic/: mapping is what lets a frame read a prefix of a large asset without reading,
// or allocating for, the rest.
#include "stochastic/element_file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <utility>

#include "files/atomic_file.h"
#include "files/mapped_read.h"
#include "stochastic/contrast.h"
#include "stochastic/coverage_table.h"
#include "stochastic/occluders.h"
#include "stochastic/transition.h"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the element file is little-endian");
static_assert(sizeof(thicket::stochastic::Color) == 12, "Color must be three packed floats");
static_assert(sizeof(thicket::stochastic::ElementScaling) == 1, "scaling kinds are bytes");

namespace thicket::stochastic {
namespace {

constexpr char kMagic[8] = {'T', 'H', 'K', 'T', 'E', 'L', 'E', 'M'};
// Written; versions 1 to 6 are read. Version 3 has version 2's layout; its statistics add the
// element length (bytes 56-63, zero before) and hold the measured r and k1 (statistics.h), where
// version 2 held the bounding-box estimates. Version 4 adds the escape weights to the statistics,
// the card sections (header byte 96) and the texture record (header byte 100). Version 5 adds
// each group's own coverage table to its group record (group_bytes). Version 6 records in the
// whole-file coverage table's second word (zero before) whether the escape weights were measured
// with the silhouette factor (AggregateStatistics::escape_weights_with_silhouette).
constexpr uint32_t kVersion = 6;
constexpr size_t kHeaderBytes = 128;
// The header checksum covers bytes [0, 120) and sits at 120; version 1's covered [0, 80) and
// sat at 80.
constexpr size_t kHeaderChecksummed = 120;
constexpr size_t kHeaderChecksummedV1 = 80;
// The statistics block's fixed part: 64 bytes before version 3; version 3 adds two tables of
// one f32 per coverage level (coverage_table.h), each u32 levels (0 or kCoverageLevels), u32
// zero, f32 [kCoverageLevels]: the coverage factors, then the occluders' kept shares; version 4
// adds the escape weights, u32 levels (0 or kCoverageLevels), u32 bins (0 or
// kElementFileEscapeBins), f32 [kCoverageLevels * kElementFileEscapeBins].
constexpr size_t kStatisticsFixedV2 = 64;
constexpr size_t kLevelTableBytes = 8 + 4 * kCoverageLevels;
constexpr size_t kEscapeEntries = size_t{kCoverageLevels} * kElementFileEscapeBins;
constexpr size_t kEscapeTableBytes = 8 + 4 * kEscapeEntries;
constexpr size_t statistics_fixed(uint32_t version) {
  return version >= 4   ? kStatisticsFixedV2 + 2 * kLevelTableBytes + kEscapeTableBytes
         : version >= 3 ? kStatisticsFixedV2 + 2 * kLevelTableBytes
                        : kStatisticsFixedV2;
}
// The largest escape weight a file may hold: the coverage table's bound (a weight is a ratio of
// escape probabilities, near 1; 16 is far beyond anything measured and keeps radiance finite).
constexpr float kMaxEscapeWeight = 16.f;
// Header byte 96 (version 4): which card sections are present.
constexpr uint32_t kCardTexcoords = 1, kCardCoverage = 2, kCardTextureMeans = 4;
constexpr uint32_t kCardBits = kCardTexcoords | kCardCoverage | kCardTextureMeans;
// The texture record (header byte 100 gives its size R): f32 cutoff, u32 albedo path bytes, u32
// alpha path bytes, u32 zero, then the paths.
constexpr size_t kTextureRecordFixed = 16;
constexpr size_t kMaxTextureRecord = kTextureRecordFixed + 2 * kMaxTexturePath;

// A group record: u64 count, f32 mean colour [3], f32 colour variance [3]; from version 5 also
// the group's coverage table (AggregateStatistics::group_coverage_factors), a level table.
constexpr size_t group_bytes(uint32_t version) {
  return version >= 5 ? 32 + kLevelTableBytes : 32;
}
constexpr size_t kAlign = 64;
constexpr uint64_t kMaxCount = UINT32_MAX;  // offsets and indices are u32

size_t align_up(size_t x) { return (x + kAlign - 1) / kAlign * kAlign; }

// 64-bit checksum: eight independent lanes h = rotl((h ^ w) * K, 31) over 8-byte words, so
// that the multiplies overlap (several bytes per cycle), then folded through a full avalanche
// with the length. Each step is a bijection of the word for a fixed lane state and of the
// state for a fixed word, so a single corrupted word always changes its lane, and the
// difference survives every later step. Chained over slices through `h`.
constexpr uint64_t kLaneMultiplier = 0x9E3779B97F4A7C15ull;
uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
uint64_t lane(uint64_t h, uint64_t w) { return rotl((h ^ w) * kLaneMultiplier, 31); }
uint64_t avalanche(uint64_t z) {  // SplitMix64's finaliser
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
uint64_t checksum(const void* data, size_t bytes, uint64_t h) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  uint64_t l[8];
  for (int k = 0; k < 8; ++k) l[k] = avalanche(h + static_cast<uint64_t>(k));
  size_t i = 0;
  for (; i + 64 <= bytes; i += 64) {
    uint64_t w[8];
    std::memcpy(w, p + i, 64);
    for (int k = 0; k < 8; ++k) l[k] = lane(l[k], w[k]);
  }
  int k = 0;
  for (; i + 8 <= bytes; i += 8, ++k) {
    uint64_t w;
    std::memcpy(&w, p + i, 8);
    l[k] = lane(l[k], w);
  }
  if (i < bytes) {
    uint64_t w = 0;
    std::memcpy(&w, p + i, bytes - i);
    l[k] = lane(l[k], w);  // a partial word; the length, folded in below, tells it apart
  }
  uint64_t out = avalanche(bytes);
  for (int j = 0; j < 8; ++j) out = avalanche(out ^ l[j]);
  return out;
}

enum Section {
  kVertexOffsets,
  kTriangleOffsets,
  kCurvePointOffsets,
  kCurveSegmentOffsets,
  kColors,
  kGroups,
  kScaling,
  kPositions,
  kIndices,
  kCurvePoints,
  kCurveIndices,
  kTexcoords,
  kCoverage,
  kTextureMeans,
  kSectionCount
};
static_assert(kSectionCount == 14, "ElementFile::section_ holds the fourteen sections");
constexpr bool is_curve_section(int s) {
  return s == kCurvePointOffsets || s == kCurveSegmentOffsets || s == kCurvePoints ||
         s == kCurveIndices;
}
// The card bit of a card section, 0 for the others.
constexpr uint32_t card_bit(int s) {
  return s == kTexcoords      ? kCardTexcoords
         : s == kCoverage     ? kCardCoverage
         : s == kTextureMeans ? kCardTextureMeans
                              : 0;
}
// Whether section s is in a file with (or without) curves and these card sections.
constexpr bool present(int s, bool curves, uint32_t cards) {
  return (!is_curve_section(s) || curves) && (card_bit(s) == 0 || (cards & card_bit(s)) != 0);
}

// Sections in file order. The four curve sections are present only in a file with curves
// (P > 0), the three card sections only in a version 4 file whose header says so; an absent
// section takes no space and no alignment, so a file without curves lays out its sections
// exactly as version 1 did.
struct Layout {
  size_t statistics = kHeaderBytes, statistics_bytes = 0;
  size_t texture = 0;  // the texture record's offset, inside the statistics block
  size_t table = 0, chunks = 0;
  bool curves = false;
  uint32_t cards = 0;
  size_t section[kSectionCount] = {};  // byte offsets; 0 for an absent section
  size_t total = 0;
};

// Only called with N < 2^32, V, T, P, S <= 2^32 - 1, G < 2^32, C >= 1, R <= kMaxTextureRecord:
// every size below is < 2^40, so no sum overflows 64 bits.
Layout layout_of(uint32_t version, uint64_t n, uint64_t v, uint64_t t, uint64_t g, uint64_t c,
                 uint64_t p, uint64_t s, uint32_t cards, uint64_t texture_bytes) {
  Layout l;
  l.texture = l.statistics + statistics_fixed(version) + group_bytes(version) * g;
  l.statistics_bytes = statistics_fixed(version) + group_bytes(version) * g + texture_bytes;
  l.table = align_up(l.statistics + l.statistics_bytes);
  l.chunks = (n + c - 1) / c;
  l.curves = p > 0;
  l.cards = cards;
  const size_t sizes[kSectionCount] = {4 * (n + 1), 4 * (n + 1), 4 * (n + 1), 4 * (n + 1), 12 * n,
                                       4 * n,       n,           12 * v,      12 * t,      16 * p,
                                       4 * s,       8 * v,       4 * n,       12 * n};
  size_t at = l.table + 8 * l.chunks;
  for (int k = 0; k < kSectionCount; ++k) {
    if (!present(k, l.curves, l.cards)) continue;
    l.section[k] = align_up(at);
    at = l.section[k] + sizes[k];
  }
  l.total = at;
  return l;
}

struct Arrays {
  const uint32_t* vo;
  const uint32_t* to;
  const uint32_t* cpo;  // the four curve arrays: null without curves
  const uint32_t* cso;
  const float* colors;
  const uint32_t* groups;
  const uint8_t* scaling;
  const float* positions;
  const uint32_t* indices;
  const float* curve_points;
  const uint32_t* curve_indices;
  const float* texcoords;  // the three card arrays: each null when absent
  const float* coverage;
  const float* texture_means;
};

// The checksum of elements [e0, e1) over their slices of every section present, in file
// order, and the bytes covered.
uint64_t chunk_checksum(const Arrays& a, size_t e0, size_t e1, size_t* bytes) {
  const size_t v0 = a.vo[e0], v1 = a.vo[e1], t0 = a.to[e0], t1 = a.to[e1];
  const size_t m = e1 - e0;
  std::pair<const void*, size_t> slices[kSectionCount] = {{a.vo + e0, 4 * (m + 1)},
                                                          {a.to + e0, 4 * (m + 1)},
                                                          {nullptr, 0},
                                                          {nullptr, 0},
                                                          {a.colors + 3 * e0, 12 * m},
                                                          {a.groups + e0, 4 * m},
                                                          {a.scaling + e0, m},
                                                          {a.positions + 3 * v0, 12 * (v1 - v0)},
                                                          {a.indices + 3 * t0, 12 * (t1 - t0)},
                                                          {nullptr, 0},
                                                          {nullptr, 0},
                                                          {nullptr, 0},
                                                          {nullptr, 0},
                                                          {nullptr, 0}};
  const bool curves = a.cpo != nullptr;
  const uint32_t cards = (a.texcoords ? kCardTexcoords : 0) | (a.coverage ? kCardCoverage : 0) |
                         (a.texture_means ? kCardTextureMeans : 0);
  if (a.texcoords) slices[kTexcoords] = {a.texcoords + 2 * v0, 8 * (v1 - v0)};
  if (a.coverage) slices[kCoverage] = {a.coverage + e0, 4 * m};
  if (a.texture_means) slices[kTextureMeans] = {a.texture_means + 3 * e0, 12 * m};
  if (curves) {
    const size_t p0 = a.cpo[e0], p1 = a.cpo[e1], s0 = a.cso[e0], s1 = a.cso[e1];
    slices[kCurvePointOffsets] = {a.cpo + e0, 4 * (m + 1)};
    slices[kCurveSegmentOffsets] = {a.cso + e0, 4 * (m + 1)};
    slices[kCurvePoints] = {a.curve_points + 4 * p0, 16 * (p1 - p0)};
    slices[kCurveIndices] = {a.curve_indices + s0, 4 * (s1 - s0)};
  }
  uint64_t h = e0;
  size_t total = 0;
  for (int k = 0; k < kSectionCount; ++k) {
    if (!present(k, curves, cards)) continue;  // absent: not part of the chain
    h = checksum(slices[k].first, slices[k].second, h);
    total += slices[k].second;
  }
  if (bytes) *bytes = total;
  return h;
}

template <typename T>
void put(unsigned char* at, T value) {
  std::memcpy(at, &value, sizeof(T));
}
template <typename T>
T get(const unsigned char* at) {
  T value;
  std::memcpy(&value, at, sizeof(T));
  return value;
}

void put_level_table(unsigned char* out, const std::vector<float>& table) {
  put(out, static_cast<uint32_t>(table.size()));
  for (size_t k = 0; k < table.size(); ++k) put(out + 8 + 4 * k, table[k]);
}

// A level table, or `fail` (which throws) for one of another size or with values out of range:
// positive and at most `max`, or at most 1 and possibly 0 for max = 1 (the kept shares).
template <class Fail>
std::vector<float> read_level_table(const unsigned char* s, float max, const std::string& name,
                                    Fail fail, uint32_t second_word_max = 0) {
  const uint32_t levels = get<uint32_t>(s);
  if ((levels != 0 && levels != kCoverageLevels) || get<uint32_t>(s + 4) > second_word_max) {
    fail("invalid " + name + " (" + std::to_string(levels) + " levels)");
  }
  std::vector<float> table;
  for (uint32_t k = 0; k < levels; ++k) {
    const float f = get<float>(s + 8 + 4 * k);
    const bool positive_only = max > 1.f;  // factors must be positive, shares may be 0
    if (!(positive_only ? f > 0 : f >= 0) || !(f <= max)) {
      fail("invalid " + name + " (value " + std::to_string(f) + ")");
    }
    table.push_back(f);
  }
  return table;
}

// The escape weights: u32 levels, u32 bins, then the weights level by level.
void put_escape_table(unsigned char* out, const std::vector<float>& table) {
  const bool measured = !table.empty();
  put(out, static_cast<uint32_t>(measured ? kCoverageLevels : 0));
  put(out + 4, static_cast<uint32_t>(measured ? kElementFileEscapeBins : 0));
  for (size_t k = 0; k < table.size(); ++k) put(out + 8 + 4 * k, table[k]);
}

// The escape weights, or `fail` for a table of another shape or a weight that is not finite
// and in (0, kMaxEscapeWeight]: the renderer multiplies radiance by them.
template <class Fail>
std::vector<float> read_escape_table(const unsigned char* s, Fail fail) {
  const uint32_t levels = get<uint32_t>(s), bins = get<uint32_t>(s + 4);
  const bool none = levels == 0 && bins == 0;
  if (!none && !(levels == kCoverageLevels && bins == kElementFileEscapeBins)) {
    fail("invalid escape weights (" + std::to_string(levels) + " levels of " +
         std::to_string(bins) + " bins; the table holds 0, or " + std::to_string(kCoverageLevels) +
         " levels of " + std::to_string(kElementFileEscapeBins) + ")");
  }
  std::vector<float> table;
  if (none) return table;
  table.resize(kEscapeEntries);
  for (size_t k = 0; k < kEscapeEntries; ++k) {
    const float w = get<float>(s + 8 + 4 * k);
    if (!(w > 0.f && w <= kMaxEscapeWeight)) {  // NaN fails both
      fail("invalid escape weights (level " + std::to_string(k / kElementFileEscapeBins) +
           ", bin " + std::to_string(k % kElementFileEscapeBins) + ": " + std::to_string(w) +
           ", not in (0, " + std::to_string(static_cast<int>(kMaxEscapeWeight)) + "])");
    }
    table[k] = w;
  }
  return table;
}

void encode_statistics(const AggregateStatistics& st, unsigned char* out) {
  constexpr size_t fixed = statistics_fixed(kVersion);
  constexpr size_t record = group_bytes(kVersion);
  std::memset(out, 0, fixed + record * st.groups.size());
  put(out + 0, st.mean_element_area);
  put(out + 8, st.element_size);
  put(out + 16, st.r);
  put(out + 24, st.k1);
  for (int c = 0; c < 3; ++c) {
    put(out + 32 + 4 * c, st.bounds_min[c]);
    put(out + 44 + 4 * c, st.bounds_max[c]);
  }
  put(out + 56, st.element_length);
  put_level_table(out + 64, st.coverage_factors);
  put(out + 68, static_cast<uint32_t>(st.escape_weights_with_silhouette ? 1 : 0));  // version 6
  put_level_table(out + 64 + kLevelTableBytes, st.kept_shares);
  put_escape_table(out + 64 + 2 * kLevelTableBytes, st.escape_weights);
  for (size_t g = 0; g < st.groups.size(); ++g) {
    unsigned char* p = out + fixed + record * g;
    put(p, static_cast<uint64_t>(st.groups[g].count));
    for (int c = 0; c < 3; ++c) {
      put(p + 8 + 4 * c, st.groups[g].mean[c]);
      put(p + 20 + 4 * c, st.groups[g].variance[c]);
    }
    if (!st.group_coverage_factors.empty()) {  // every group's table, or none (checked)
      const auto first = st.group_coverage_factors.begin() + std::ptrdiff_t(g * kCoverageLevels);
      put_level_table(p + 32, std::vector<float>(first, first + kCoverageLevels));
    }
  }
}

// The statistics block at s, of n elements in g groups. Throws ElementFileError naming `path` for
// values out of range or group counts that do not add up to n.
void read_statistics(const std::string& path, const unsigned char* s, uint64_t n, uint32_t g,
                     uint32_t version, AggregateStatistics& st) {
  auto fail = [&](const std::string& what) { throw ElementFileError(path + ": " + what); };
  st.element_count = n;
  st.mean_element_area = get<double>(s);
  st.element_size = get<double>(s + 8);
  st.r = get<double>(s + 16);
  st.k1 = get<double>(s + 24);
  for (int k = 0; k < 3; ++k) {
    st.bounds_min[k] = get<float>(s + 32 + 4 * k);
    st.bounds_max[k] = get<float>(s + 44 + 4 * k);
  }
  // Before version 3 the length and the coverage table were not recorded (the length's bytes are
  // zero): 0 reads as unknown, and no table as none.
  st.element_length = version >= 3 ? get<double>(s + 56) : 0.0;
  st.coverage_factors.clear();
  st.kept_shares.clear();
  st.escape_weights.clear();
  st.escape_weights_with_silhouette = false;  // before version 6: measured without the factor
  if (version >= 3) {
    // Version 6's flag (0 or 1) in the table's second word, zero before.
    st.coverage_factors =
        read_level_table(s + 64, 16.f, "coverage table", fail, version >= 6 ? 1u : 0u);
    st.escape_weights_with_silhouette = version >= 6 && get<uint32_t>(s + 68) == 1;
    // A share of 0 is allowed: every secondary ray on the occluder set.
    st.kept_shares = read_level_table(s + 64 + kLevelTableBytes, 1.f, "occluder shares", fail);
  }
  if (version >= 4) st.escape_weights = read_escape_table(s + 64 + 2 * kLevelTableBytes, fail);
  if (!(st.mean_element_area >= 0 && std::isfinite(st.mean_element_area)) ||
      !(st.r >= 0 && st.r <= 1) || !(st.k1 > 0 && std::isfinite(st.k1)) ||
      !(st.element_length >= 0 && std::isfinite(st.element_length))) {
    fail("invalid statistics (a, r, k1 or the element length out of range)");
  }
  st.groups.resize(g);  // g group records are inside the file: ElementFile checked the layout
  st.group_coverage_factors.clear();
  uint64_t counted = 0;
  size_t tabled = 0;  // groups with their own coverage table
  for (size_t k = 0; k < g; ++k) {
    const unsigned char* p = s + statistics_fixed(version) + group_bytes(version) * k;
    st.groups[k].count = get<uint64_t>(p);
    counted += st.groups[k].count;
    for (int ch = 0; ch < 3; ++ch) {
      st.groups[k].mean[ch] = get<float>(p + 8 + 4 * ch);
      st.groups[k].variance[ch] = get<float>(p + 20 + 4 * ch);
    }
    if (version >= 5) {
      const std::vector<float> table = read_level_table(
          p + 32, 16.f, "coverage table of group " + std::to_string(k), fail);
      tabled += table.empty() ? 0 : 1;
      st.group_coverage_factors.insert(st.group_coverage_factors.end(), table.begin(), table.end());
    }
  }
  if (tabled != 0 && tabled != g) {
    fail(std::to_string(tabled) + " of " + std::to_string(g) +
         " groups have a coverage table: every group or none");
  }
  if (counted != n) {
    fail("group counts add up to " + std::to_string(counted) + ", not " + std::to_string(n));
  }
  // A checksum matches a crafted file too: values the contrast correction (Eq 13) and the
  // planner divide by or mix into colours must be what the writer could have produced.
  for (size_t k = 0; k < g; ++k) {
    for (int ch = 0; ch < 3; ++ch) {
      const float mean = st.groups[k].mean[ch], variance = st.groups[k].variance[ch];
      if (!valid_color_component(mean) ||
          !(variance >= 0.f && variance <= kMaxColor * kMaxColor)) {
        fail("group " + std::to_string(k) + " has a mean colour or variance that is negative, "
                                            "not finite or beyond " + std::to_string(kMaxColor));
      }
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(st.bounds_min[k]) || !std::isfinite(st.bounds_max[k]) ||
        !(st.bounds_min[k] <= st.bounds_max[k])) {
      fail("invalid statistics (the bounds are not finite or not ordered)");
    }
  }
  if (!(st.element_size >= 0 && std::isfinite(st.element_size))) {
    fail("invalid statistics (the element size is negative or not finite)");
  }
}

// A texture path as the file records it: relative to the element file's folder (both made
// canonical as far as they exist, so that a symbolic link in either resolves as the reader's
// folder / path will), absolute when no relative path exists.
std::string recorded_texture_path(const std::string& texture, const std::string& file) {
  namespace fs = std::filesystem;
  if (texture.empty()) return "";
  std::error_code folder_error, image_error;
  const fs::path folder =
      fs::weakly_canonical(fs::absolute(fs::path(file)).parent_path(), folder_error);
  const fs::path image = fs::weakly_canonical(fs::absolute(fs::path(texture)), image_error);
  if (folder_error || image_error)
    return fs::absolute(fs::path(texture)).lexically_normal().generic_string();
  const fs::path relative = image.lexically_relative(folder);
  return (relative.empty() ? image : relative).generic_string();
}

// The texture record's bytes (none for no texture).
std::vector<unsigned char> encode_texture(const ElementFileTexture& texture,
                                          const std::string& file) {
  std::vector<unsigned char> out;
  if (texture.empty()) return out;
  const std::string albedo = recorded_texture_path(texture.albedo, file);
  const std::string alpha = recorded_texture_path(texture.alpha, file);
  if (albedo.size() > kMaxTexturePath || alpha.size() > kMaxTexturePath) {
    throw std::invalid_argument("write_element_file: a texture path of more than " +
                                std::to_string(kMaxTexturePath) + " bytes");
  }
  out.resize(kTextureRecordFixed + albedo.size() + alpha.size(), 0);
  put(out.data(), texture.alpha_cutoff);
  put(out.data() + 4, static_cast<uint32_t>(albedo.size()));
  put(out.data() + 8, static_cast<uint32_t>(alpha.size()));
  std::memcpy(out.data() + kTextureRecordFixed, albedo.data(), albedo.size());
  std::memcpy(out.data() + kTextureRecordFixed + albedo.size(), alpha.data(), alpha.size());
  return out;
}

// The texture record at r, of `bytes` bytes (the header's R, within the file: the layout was
// checked), its paths resolved against the folder of `path`. Throws ElementFileError naming
// `path` for a record whose lengths do not add up to R, a path with a NUL byte, no path at all or
// a cutoff outside (0, 1].
ElementFileTexture read_texture(const std::string& path, const unsigned char* r, size_t bytes) {
  auto fail = [&](const std::string& what) {
    throw ElementFileError(path + ": invalid texture record (" + what + ")");
  };
  ElementFileTexture t;
  if (bytes == 0) return t;
  const float cutoff = get<float>(r);
  const uint32_t albedo = get<uint32_t>(r + 4), alpha = get<uint32_t>(r + 8);
  if (albedo > kMaxTexturePath || alpha > kMaxTexturePath ||
      kTextureRecordFixed + albedo + alpha != bytes || get<uint32_t>(r + 12) != 0) {
    fail("path lengths " + std::to_string(albedo) + " and " + std::to_string(alpha) +
         " in a record of " + std::to_string(bytes) + " bytes");
  }
  if (albedo == 0 && alpha == 0) fail("no path");
  if (!(cutoff > 0.f && cutoff <= 1.f)) fail("alpha cutoff " + std::to_string(cutoff));
  const std::string recorded[2] = {
      std::string(reinterpret_cast<const char*>(r + kTextureRecordFixed), albedo),
      std::string(reinterpret_cast<const char*>(r + kTextureRecordFixed + albedo), alpha)};
  std::string resolved[2];
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  for (int k = 0; k < 2; ++k) {
    if (recorded[k].find('\0') != std::string::npos) fail("a path with a NUL byte");
    if (recorded[k].empty()) continue;
    const std::filesystem::path p(recorded[k]);
    resolved[k] = (p.is_absolute() ? p : folder / p).lexically_normal().string();
  }
  t.albedo = resolved[0];
  t.alpha = resolved[1];
  t.alpha_cutoff = cutoff;
  return t;
}

// Header bytes 96 and 100 (version 4), or `fail`: known card bits only, and R either 0 or a
// record of bounded size (so that the layout cannot overflow) with texture coordinates to use it.
template <class Fail>
void check_card_fields(uint32_t cards, uint32_t texture_bytes, Fail fail) {
  if ((cards & ~kCardBits) != 0) fail("unknown card sections " + std::to_string(cards));
  if (texture_bytes != 0 &&
      (texture_bytes < kTextureRecordFixed || texture_bytes > kMaxTextureRecord)) {
    fail("texture record of " + std::to_string(texture_bytes) + " bytes (16 to " +
         std::to_string(kMaxTextureRecord) + ")");
  }
  if (texture_bytes != 0 && (cards & kCardTexcoords) == 0) {
    fail("a texture record but no texture coordinates section");
  }
}

// write_element_file's arguments, checked before anything is written: std::invalid_argument.
void check_writable(const Aggregate& a, const AggregateStatistics& st,
                    const ElementFileSettings& settings) {
  validate(a);
  const size_t n = a.element_count(), v = a.positions.size() / 3, t = a.triangle_count();
  const size_t p = a.has_curves() ? a.curve_point_count() : 0;
  const size_t segments = p > 0 ? a.curve_segment_count() : 0;
  if (st.element_count != n || st.groups.size() != a.group_count) {
    throw std::invalid_argument("write_element_file: statistics for " +
                                std::to_string(st.element_count) + " elements and " +
                                std::to_string(st.groups.size()) + " groups, the aggregate has " +
                                std::to_string(n) + " and " + std::to_string(a.group_count));
  }
  if (n >= kMaxCount || v > kMaxCount || t > kMaxCount || p > kMaxCount || segments > kMaxCount ||
      a.group_count > kMaxCount) {
    throw std::invalid_argument(
        "write_element_file: more than 2^32 - 1 elements, vertices, "
        "triangles, curve points, curve segments or groups");
  }
  if (settings.chunk_elements < 1) {
    throw std::invalid_argument("write_element_file: chunk_elements must be >= 1");
  }
  if (!st.group_coverage_factors.empty() &&
      st.group_coverage_factors.size() != a.group_count * size_t(kCoverageLevels)) {
    throw std::invalid_argument("write_element_file: group coverage tables of " +
                                std::to_string(st.group_coverage_factors.size()) +
                                " values for " + std::to_string(a.group_count) + " groups");
  }
  for (float f : st.group_coverage_factors) {
    if (!(f > 0.f && f <= 16.f)) {
      throw std::invalid_argument("write_element_file: a group coverage factor of " +
                                  std::to_string(f) + ", not in (0, 16]");
    }
  }
  for (const std::vector<float>* table : {&st.coverage_factors, &st.kept_shares}) {
    if (!table->empty() && table->size() != size_t(kCoverageLevels)) {
      throw std::invalid_argument("write_element_file: a table of " +
                                  std::to_string(table->size()) + " levels, not " +
                                  std::to_string(kCoverageLevels));
    }
  }
  if (!st.escape_weights.empty() && st.escape_weights.size() != kEscapeEntries) {
    throw std::invalid_argument("write_element_file: escape weights of " +
                                std::to_string(st.escape_weights.size()) + " entries, not " +
                                std::to_string(kEscapeEntries));
  }
  for (float w : st.escape_weights) {
    if (!(w > 0.f && w <= kMaxEscapeWeight)) {
      throw std::invalid_argument("write_element_file: an escape weight of " + std::to_string(w) +
                                  ", not in (0, 16]");
    }
  }
  if (!settings.texture.empty()) {
    if (a.texcoords.empty()) {
      throw std::invalid_argument("write_element_file: a texture without texture coordinates");
    }
    if (!(settings.texture.alpha_cutoff > 0.f && settings.texture.alpha_cutoff <= 1.f)) {
      throw std::invalid_argument("write_element_file: alpha cutoff " +
                                  std::to_string(settings.texture.alpha_cutoff) +
                                  " outside (0, 1]");
    }
  }
  for (const Color& c : a.texture_means) {
    for (float x : c) {
      if (!valid_color_component(x)) {
        throw std::invalid_argument(
            "write_element_file: a texture mean that is negative, not "
            "finite or beyond " +
            std::to_string(kMaxColor));
      }
    }
  }
}

}  // namespace

uint64_t element_file_checksum(const void* data, size_t bytes, uint64_t h) {
  return checksum(data, bytes, h);
}

void write_element_file(const std::string& path, const Aggregate& a,
                        const AggregateStatistics& st, const ElementFileSettings& settings) {
  check_writable(a, st, settings);
  const size_t n = a.element_count(), v = a.positions.size() / 3, t = a.triangle_count();
  const size_t p = a.has_curves() ? a.curve_point_count() : 0;
  const size_t segments = p > 0 ? a.curve_segment_count() : 0;
  const size_t c = settings.chunk_elements;
  const std::vector<unsigned char> texture = encode_texture(settings.texture, path);
  const uint32_t cards = (a.texcoords.empty() ? 0 : kCardTexcoords) |
                         (a.coverage.empty() ? 0 : kCardCoverage) |
                         (a.texture_means.empty() ? 0 : kCardTextureMeans);
  const Layout l =
      layout_of(kVersion, n, v, t, a.group_count, c, p, segments, cards, texture.size());

  // Without stored kinds: triangles scale in two dimensions, curves in width (validate() has
  // checked that stored kinds say width for every curve).
  std::vector<ElementScaling> defaults;
  if (a.scaling.empty()) {
    defaults.resize(n, ElementScaling::area);
    for (size_t e = 0; e < n; ++e) {
      if (a.is_curve(e)) defaults[e] = ElementScaling::width;
    }
  }
  const std::vector<ElementScaling>& scaling = a.scaling.empty() ? defaults : a.scaling;
  const Arrays arrays{
      a.vertex_offsets.data(),
      a.triangle_offsets.data(),
      l.curves ? a.curve_point_offsets.data() : nullptr,
      l.curves ? a.curve_segment_offsets.data() : nullptr,
      reinterpret_cast<const float*>(a.colors.data()),
      a.groups.data(),
      reinterpret_cast<const uint8_t*>(scaling.data()),
      a.positions.data(),
      a.indices.data(),
      a.curve_points.data(),
      a.curve_indices.data(),
      a.texcoords.empty() ? nullptr : a.texcoords.data(),
      a.coverage.empty() ? nullptr : a.coverage.data(),
      a.texture_means.empty() ? nullptr : reinterpret_cast<const float*>(a.texture_means.data())};

  // Statistics block and chunk table, then the header that checksums them.
  std::vector<unsigned char> metadata(l.section[0] - l.statistics, 0);
  encode_statistics(st, metadata.data());
  if (!texture.empty()) {
    std::memcpy(metadata.data() + (l.texture - l.statistics), texture.data(), texture.size());
  }
  for (size_t k = 0; k < l.chunks; ++k) {
    put(metadata.data() + (l.table - l.statistics) + 8 * k,
        chunk_checksum(arrays, k * c, std::min(n, (k + 1) * c), nullptr));
  }
  unsigned char header[kHeaderBytes] = {};
  std::memcpy(header, kMagic, 8);
  put(header + 8, kVersion);
  put(header + 12, static_cast<uint32_t>(kHeaderBytes));
  put(header + 16, static_cast<uint64_t>(n));
  put(header + 24, static_cast<uint64_t>(v));
  put(header + 32, static_cast<uint64_t>(t));
  put(header + 40, static_cast<uint32_t>(a.group_count));
  put(header + 44, static_cast<uint32_t>(c));
  put(header + 48, static_cast<uint32_t>(settings.order));
  put(header + 52, static_cast<uint32_t>(a.curve_basis));
  put(header + 56, settings.order_seed);
  put(header + 64, static_cast<uint64_t>(l.total));
  // The statistics only: a chunk's table entry is checked by that chunk's own verification
  // (a corrupted entry fails it), so opening never reads a table that grows with N.
  put(header + 72, checksum(metadata.data(), l.statistics_bytes, 0));
  put(header + 80, static_cast<uint64_t>(p));
  put(header + 88, static_cast<uint64_t>(segments));
  put(header + 96, cards);
  put(header + 100, static_cast<uint32_t>(texture.size()));
  put(header + kHeaderChecksummed, checksum(header, kHeaderChecksummed, 0));

  // files::AtomicFile: every write checked, fsynced, renamed into place; a failure (or an
  // exception on the way) leaves the earlier file as it was.
  try {
    files::AtomicFile out(path);
    out.write(header, kHeaderBytes);
    out.write(metadata.data(), metadata.size());
    const std::pair<const void*, size_t> sections[kSectionCount] = {
        {arrays.vo, 4 * (n + 1)},
        {arrays.to, 4 * (n + 1)},
        {arrays.cpo, 4 * (n + 1)},
        {arrays.cso, 4 * (n + 1)},
        {arrays.colors, 12 * n},
        {arrays.groups, 4 * n},
        {arrays.scaling, n},
        {arrays.positions, 12 * v},
        {arrays.indices, 12 * t},
        {arrays.curve_points, 16 * p},
        {arrays.curve_indices, 4 * segments},
        {arrays.texcoords, 8 * v},
        {arrays.coverage, 4 * n},
        {arrays.texture_means, 12 * n}};
    size_t at = l.section[0];
    const char zeros[kAlign] = {};
    for (int k = 0; k < kSectionCount; ++k) {
      if (!present(k, l.curves, l.cards)) continue;
      out.write(zeros, l.section[k] - at);  // alignment padding
      out.write(sections[k].first, sections[k].second);
      at = l.section[k] + sections[k].second;
    }
    out.commit();
  } catch (const std::runtime_error& e) {
    throw ElementFileError(e.what());  // names the path and the problem
  }
}

void ElementFile::fail(const std::string& what) const {
  throw ElementFileError(path_ + ": " + what);
}

ElementFile::ElementFile(const std::string& path) : path_(path) {
  // O_NONBLOCK: a FIFO (or a device) named as an element file must not block the open; it is
  // refused below, as anything but a regular file is.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) fail(std::string("cannot open: ") + std::strerror(errno));
  struct stat info;
  if (::fstat(fd, &info) != 0) {
    const int error = errno;
    ::close(fd);
    fail(std::string("cannot stat: ") + std::strerror(error));
  }
  if (!S_ISREG(info.st_mode)) {
    ::close(fd);
    fail("not a regular file");
  }
  size_ = static_cast<size_t>(info.st_size);
  if (size_ < kHeaderBytes) {
    ::close(fd);
    fail("truncated: " + std::to_string(size_) + " bytes, an element file starts with a " +
         std::to_string(kHeaderBytes) + "-byte header");
  }
  void* map = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
  const int map_error = errno;
  if (map == MAP_FAILED) {
    ::close(fd);
    fail(std::string("cannot map: ") + std::strerror(map_error));
  }
  fd_ = fd;
  data_ = static_cast<const unsigned char*>(map);
  // No read-ahead: pages are brought in only when a prefix asks for them (prefix() advises
  // the ranges it will read), so the excluded tail is not read from disk either.
  ::madvise(map, size_, MADV_RANDOM);
  // Guarded as every read of the mapping is: the file may shrink between fstat and the reads.
  try {
    read_guarded([&] { read_header_and_statistics(); });
  } catch (...) {
    release();
    throw;
  }
}

void ElementFile::read_header_and_statistics() {
  const unsigned char* h = data_;
  if (std::memcmp(h, kMagic, 8) != 0) fail("not a thicket element file (bad magic)");
  const uint32_t version = get<uint32_t>(h + 8);
  if (version < 1 || version > kVersion) {
    fail("format version " + std::to_string(version) + ", this reader reads versions 1 to " +
         std::to_string(kVersion));
  }
  const size_t checksummed = version == 1 ? kHeaderChecksummedV1 : kHeaderChecksummed;
  if (get<uint64_t>(h + checksummed) != checksum(h, checksummed, 0)) {
    fail("header checksum mismatch: the header is corrupted");
  }
  // Reserved: bytes 96-119 from version 2 on, 104-119 from version 4 (which uses 96-103).
  bool reserved_zero = true;
  for (size_t k = version >= 4 ? 104 : 96; k < kHeaderChecksummed && version >= 2; ++k) {
    reserved_zero &= h[k] == 0;
  }
  if (get<uint32_t>(h + 12) != kHeaderBytes || (version == 1 && get<uint32_t>(h + 52) != 0) ||
      !reserved_zero) {
    fail("malformed header (header size or reserved field)");
  }
  const uint64_t n = get<uint64_t>(h + 16), v = get<uint64_t>(h + 24), t = get<uint64_t>(h + 32);
  const uint32_t g = get<uint32_t>(h + 40), c = get<uint32_t>(h + 44);
  const uint32_t order = get<uint32_t>(h + 48);
  // Version 1 has no curves: its bytes 52 (reserved) and 80 (the header checksum) mean
  // something else.
  const uint32_t basis = version == 1 ? 0 : get<uint32_t>(h + 52);
  const uint64_t points = version == 1 ? 0 : get<uint64_t>(h + 80);
  const uint64_t segments = version == 1 ? 0 : get<uint64_t>(h + 88);
  // Version 4's card sections and texture record (none before).
  const uint32_t cards = version >= 4 ? get<uint32_t>(h + 96) : 0;
  const uint32_t texture_bytes = version >= 4 ? get<uint32_t>(h + 100) : 0;
  if (n >= kMaxCount || v > kMaxCount || t > kMaxCount || points > kMaxCount ||
      segments > kMaxCount) {
    fail("counts out of range: " + std::to_string(n) + " elements, " + std::to_string(v) +
         " vertices, " + std::to_string(t) + " triangles, " + std::to_string(points) +
         " curve points, " + std::to_string(segments) + " curve segments (at most 2^32 - 1)");
  }
  if (c < 1) fail("chunk size 0");
  if (order > static_cast<uint32_t>(PriorityOrderKind::other)) {
    fail("unknown priority order kind " + std::to_string(order));
  }
  if (basis > static_cast<uint32_t>(CurveBasis::bspline)) {
    fail("unknown curve basis " + std::to_string(basis));
  }
  if ((points == 0) != (segments == 0)) {
    fail(std::to_string(points) + " curve control points but " + std::to_string(segments) +
         " curve segments (both or neither are zero)");
  }
  check_card_fields(cards, texture_bytes, [this](const std::string& what) { fail(what); });
  // The layout follows from the counts alone: check it against the real size before any
  // count is used to allocate or index.
  const Layout l = layout_of(version, n, v, t, g, c, points, segments, cards, texture_bytes);
  const uint64_t recorded = get<uint64_t>(h + 64);
  if (recorded != l.total) {
    fail("header records " + std::to_string(recorded) + " bytes, its counts need " +
         std::to_string(l.total));
  }
  if (size_ < l.total) {
    fail("truncated: " + std::to_string(size_) + " bytes, the header's counts (" +
         std::to_string(n) + " elements, " + std::to_string(v) + " vertices, " + std::to_string(t) +
         " triangles, " + std::to_string(points) + " curve points, " + std::to_string(segments) +
         " curve segments) need " + std::to_string(l.total));
  }
  if (size_ > l.total) {
    fail(std::to_string(size_ - l.total) + " unexpected bytes past the end of the data");
  }
  if (get<uint64_t>(h + 72) != checksum(data_ + l.statistics, l.statistics_bytes, 0)) {
    fail("statistics checksum mismatch: the file is corrupted");
  }
  version_ = version;
  n_ = n, v_ = v, t_ = t, g_ = g, c_ = c, p_ = points, s_ = segments;
  order_ = static_cast<PriorityOrderKind>(order);
  basis_ = static_cast<CurveBasis>(basis);
  order_seed_ = get<uint64_t>(h + 56);
  table_offset_ = l.table;
  curves_ = l.curves;
  std::copy(std::begin(l.section), std::end(l.section), section_);

  read_statistics(path_, data_ + l.statistics, n, g, version, statistics_);
  texture_ = read_texture(path_, data_ + l.texture, texture_bytes);
  bytes_touched_ = kHeaderBytes + l.statistics_bytes;
}

ElementFile::~ElementFile() { release(); }

void ElementFile::release() noexcept {
  if (data_) ::munmap(const_cast<unsigned char*>(data_), size_);
  data_ = nullptr;
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void ElementFile::check_not_truncated() const {
  struct stat info;
  if (shrunk_ ||
      (fd_ >= 0 && ::fstat(fd_, &info) == 0 && static_cast<size_t>(info.st_size) < size_)) {
    fail_shrunk();
  }
}

void ElementFile::fail_shrunk() const {
  struct stat info;
  const std::string now = fd_ >= 0 && ::fstat(fd_, &info) == 0
                              ? std::to_string(info.st_size) + " of "
                              : std::string("less than ");
  fail("truncated while in use (" + now + std::to_string(size_) +
       " bytes): write a new file and rename it over the old one instead");
}

void ElementFile::read_guarded(void (*read)(void*), void* context) {
  // The file shrunk before the read is found without touching a page; the guard catches the
  // rest, a shrinking during the read. The whole mapping is declared: any page of it may be one
  // the file no longer backs.
  check_not_truncated();
  if (!files::guarded_mapped_read(data_, size_, read, context)) {
    shrunk_ = true;
    fail_shrunk();
  }
}

ElementFile::ElementFile(ElementFile&& o) noexcept
    : path_(std::move(o.path_)),
      fd_(std::exchange(o.fd_, -1)),
      data_(std::exchange(o.data_, nullptr)),
      size_(o.size_),
      version_(o.version_),
      n_(o.n_),
      v_(o.v_),
      t_(o.t_),
      g_(o.g_),
      p_(o.p_),
      s_(o.s_),
      c_(o.c_),
      curves_(o.curves_),
      order_(o.order_),
      basis_(o.basis_),
      order_seed_(o.order_seed_),
      statistics_(std::move(o.statistics_)),
      texture_(std::move(o.texture_)),
      table_offset_(o.table_offset_),
      chunk_verified_(std::move(o.chunk_verified_)),
      chunks_verified_(o.chunks_verified_),
      bytes_touched_(o.bytes_touched_),
      shrunk_(o.shrunk_) {
  std::copy(std::begin(o.section_), std::end(o.section_), section_);
}

ElementFile& ElementFile::operator=(ElementFile&& o) noexcept {
  if (this != &o) {
    release();
    path_ = std::move(o.path_);
    fd_ = std::exchange(o.fd_, -1);
    data_ = std::exchange(o.data_, nullptr);
    size_ = o.size_;
    version_ = o.version_;
    n_ = o.n_, v_ = o.v_, t_ = o.t_, g_ = o.g_, p_ = o.p_, s_ = o.s_, c_ = o.c_;
    curves_ = o.curves_;
    order_ = o.order_;
    basis_ = o.basis_;
    order_seed_ = o.order_seed_;
    statistics_ = std::move(o.statistics_);
    texture_ = std::move(o.texture_);
    std::copy(std::begin(o.section_), std::end(o.section_), section_);
    table_offset_ = o.table_offset_;
    chunk_verified_ = std::move(o.chunk_verified_);
    chunks_verified_ = o.chunks_verified_;
    bytes_touched_ = o.bytes_touched_;
    shrunk_ = o.shrunk_;
  }
  return *this;
}

const float* ElementFile::float_section(int section) const {
  return section_[section] != 0 ? reinterpret_cast<const float*>(data_ + section_[section])
                                : nullptr;
}

bool ElementFile::has_texcoords() const { return section_[kTexcoords] != 0; }
bool ElementFile::has_coverage() const { return section_[kCoverage] != 0; }
bool ElementFile::has_texture_means() const { return section_[kTextureMeans] != 0; }

const uint32_t* ElementFile::u32_section(int section) const {
  return curves_ || !is_curve_section(section)
             ? reinterpret_cast<const uint32_t*>(data_ + section_[section])
             : nullptr;
}

void ElementFile::verify_chunk(size_t chunk) {
  const uint32_t* vo = u32_section(kVertexOffsets);
  const uint32_t* to = u32_section(kTriangleOffsets);
  const uint32_t* cpo = u32_section(kCurvePointOffsets);  // null without curves
  const uint32_t* cso = u32_section(kCurveSegmentOffsets);
  const size_t e0 = chunk * c_, e1 = std::min(n_, e0 + c_);
  const std::string where = "chunk " + std::to_string(chunk) + " (elements " +
                            std::to_string(e0) + "-" + std::to_string(e1 - 1) + ")";
  // Offsets first, so that the slices the checksum reads are inside the file. vo[e0] was
  // checked as the end of the previous chunk.
  if (e0 == 0 && (vo[0] != 0 || to[0] != 0)) fail(where + ": offsets do not start at 0");
  for (size_t e = e0; e < e1; ++e) {
    if (vo[e + 1] < vo[e] || to[e + 1] < to[e] || vo[e + 1] > v_ || to[e + 1] > t_) {
      fail(where + ": element " + std::to_string(e) + " has invalid offsets");
    }
  }
  if (e1 == n_ && (vo[n_] != v_ || to[n_] != t_)) {
    fail(where + ": offsets do not end at the vertex and triangle counts");
  }
  if (curves_) {
    if (e0 == 0 && (cpo[0] != 0 || cso[0] != 0)) fail(where + ": curve offsets do not start at 0");
    for (size_t e = e0; e < e1; ++e) {
      if (cpo[e + 1] < cpo[e] || cso[e + 1] < cso[e] || cpo[e + 1] > p_ || cso[e + 1] > s_) {
        fail(where + ": element " + std::to_string(e) + " has invalid curve offsets");
      }
    }
    if (e1 == n_ && (cpo[n_] != p_ || cso[n_] != s_)) {
      fail(where + ": curve offsets do not end at the control point and segment counts");
    }
  }
  const Arrays arrays{
      vo,
      to,
      cpo,
      cso,
      reinterpret_cast<const float*>(data_ + section_[kColors]),
      u32_section(kGroups),
      data_ + section_[kScaling],
      reinterpret_cast<const float*>(data_ + section_[kPositions]),
      u32_section(kIndices),
      curves_ ? reinterpret_cast<const float*>(data_ + section_[kCurvePoints]) : nullptr,
      u32_section(kCurveIndices),
      float_section(kTexcoords),
      float_section(kCoverage),
      float_section(kTextureMeans)};
  size_t bytes = 0;
  const uint64_t expected = get<uint64_t>(data_ + table_offset_ + 8 * chunk);
  if (chunk_checksum(arrays, e0, e1, &bytes) != expected) {
    fail(where + ": checksum mismatch, the file is corrupted");
  }
  // A matching checksum can still come from a crafted file: check what simplify() relies on
  // to stay inside the mapping.
  const uint32_t k = curves_ ? points_per_segment(basis_) : 0;
  for (size_t e = e0; e < e1; ++e) {
    const std::string element = where + ": element " + std::to_string(e);
    if (arrays.groups[e] >= g_)
      fail(element + " has group " + std::to_string(arrays.groups[e]) + " of " +
           std::to_string(g_));
    if (arrays.scaling[e] > static_cast<uint8_t>(ElementScaling::width)) {
      fail(element + " has an unknown scaling kind");
    }
    for (int ch = 0; ch < 3; ++ch) {
      const float c = arrays.colors[3 * e + ch];
      if (!valid_color_component(c)) {
        fail(element + " has a colour that is negative, not finite or beyond 1e6");
      }
    }
    for (size_t i = 3 * size_t{vo[e]}; i < 3 * size_t{vo[e + 1]}; ++i) {
      if (!std::isfinite(arrays.positions[i])) fail(element + " has a non-finite position");
    }
    for (size_t i = 3 * size_t{to[e]}; i < 3 * size_t{to[e + 1]}; ++i) {
      if (arrays.indices[i] < vo[e] || arrays.indices[i] >= vo[e + 1]) {
        fail(element + " uses a vertex outside itself");
      }
    }
    // The card sections (the renderer samples its texture at the coordinates; the statistics
    // and grouping took the coverage and means as Aggregate::validate requires them).
    if (arrays.texcoords) {
      for (size_t i = 2 * size_t{vo[e]}; i < 2 * size_t{vo[e + 1]}; ++i) {
        if (!std::isfinite(arrays.texcoords[i])) {
          fail(element + " has a non-finite texture coordinate");
        }
      }
    }
    if (arrays.coverage && !(arrays.coverage[e] > 0.f && arrays.coverage[e] <= 1.f)) {
      fail(element + " has a coverage of " + std::to_string(arrays.coverage[e]) +
           ", not in (0, 1]");
    }
    if (arrays.texture_means) {
      for (int ch = 0; ch < 3; ++ch) {
        if (!valid_color_component(arrays.texture_means[3 * e + ch])) {
          fail(element + " has a texture mean that is negative, not finite or beyond 1e6");
        }
      }
    }
    if (!curves_ || (cpo[e + 1] == cpo[e] && cso[e + 1] == cso[e])) continue;
    if (vo[e + 1] > vo[e] || to[e + 1] > to[e]) fail(element + " has both triangles and a curve");
    if (cso[e + 1] == cso[e]) fail(element + " is a curve without segments");
    for (size_t i = cso[e]; i < cso[e + 1]; ++i) {
      if (arrays.curve_indices[i] < cpo[e] || size_t{arrays.curve_indices[i]} + k > cpo[e + 1]) {
        fail(element + " has a curve segment reading control points outside itself");
      }
    }
    if (arrays.scaling[e] != static_cast<uint8_t>(ElementScaling::width)) {
      fail(element + " is a curve whose scaling kind is not width");
    }
    for (size_t i = cpo[e]; i < cpo[e + 1]; ++i) {
      const float* q = arrays.curve_points + 4 * i;
      if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || !std::isfinite(q[2]) ||
          !(q[3] >= 0.f && std::isfinite(q[3]))) {
        fail(element + " has a control point that is not finite or a negative radius");
      }
    }
  }
  bytes_touched_ += bytes + 8;  // the chunk's slices and its table entry
  chunk_verified_[chunk] = true;
  ++chunks_verified_;
}

void ElementFile::verify_chunks(size_t first, size_t end) {
  const size_t chunk_count = (n_ + c_ - 1) / c_;
  chunk_verified_.resize(chunk_count, false);
  while (first < end && chunk_verified_[first]) ++first;
  while (end > first && chunk_verified_[end - 1]) --end;
  if (first >= end) return;
  // Ask for the new ranges at once (the mapping is MADV_RANDOM): one sequential read each.
  // Offsets are clamped to the counts: they are not verified yet.
  const uint32_t* vo = u32_section(kVertexOffsets);
  const uint32_t* to = u32_section(kTriangleOffsets);
  const size_t e0 = first * c_, e1 = std::min(n_, end * c_);
  auto range = [](const uint32_t* offsets, size_t a, size_t b, size_t limit) {
    const size_t lo = std::min<size_t>(offsets[a], limit),
                 hi = std::min<size_t>(offsets[b], limit);
    return std::pair<size_t, size_t>{lo, hi >= lo ? hi - lo : 0};
  };
  const auto [v0, vn] = range(vo, e0, e1, v_);
  const auto [t0, tn] = range(to, e0, e1, t_);
  std::pair<size_t, size_t> ranges[kSectionCount] = {
      {section_[kVertexOffsets] + 4 * e0, 4 * (e1 - e0 + 1)},
      {section_[kTriangleOffsets] + 4 * e0, 4 * (e1 - e0 + 1)},
      {0, 0},
      {0, 0},
      {section_[kColors] + 12 * e0, 12 * (e1 - e0)},
      {section_[kGroups] + 4 * e0, 4 * (e1 - e0)},
      {section_[kScaling] + e0, e1 - e0},
      {section_[kPositions] + 12 * v0, 12 * vn},
      {section_[kIndices] + 12 * t0, 12 * tn},
      {0, 0},
      {0, 0},
      {has_texcoords() ? section_[kTexcoords] + 8 * v0 : 0, has_texcoords() ? 8 * vn : 0},
      {has_coverage() ? section_[kCoverage] + 4 * e0 : 0, has_coverage() ? 4 * (e1 - e0) : 0},
      {has_texture_means() ? section_[kTextureMeans] + 12 * e0 : 0,
       has_texture_means() ? 12 * (e1 - e0) : 0}};
  if (curves_) {
    const auto [p0, pn] = range(u32_section(kCurvePointOffsets), e0, e1, p_);
    const auto [s0, sn] = range(u32_section(kCurveSegmentOffsets), e0, e1, s_);
    ranges[kCurvePointOffsets] = {section_[kCurvePointOffsets] + 4 * e0, 4 * (e1 - e0 + 1)};
    ranges[kCurveSegmentOffsets] = {section_[kCurveSegmentOffsets] + 4 * e0, 4 * (e1 - e0 + 1)};
    ranges[kCurvePoints] = {section_[kCurvePoints] + 16 * p0, 16 * pn};
    ranges[kCurveIndices] = {section_[kCurveIndices] + 4 * s0, 4 * sn};
  }
  const size_t page = static_cast<size_t>(::sysconf(_SC_PAGESIZE));
  for (const auto& [offset, bytes] : ranges) {
    if (bytes == 0) continue;
    const size_t start = offset / page * page;
    void* at = const_cast<unsigned char*>(data_) + start;
    const size_t length = offset + bytes - start;
#ifdef MADV_POPULATE_READ
    // Map the whole range in one call instead of one page fault per 4 KB (Linux 5.14+);
    // older kernels refuse it, and read-ahead is the fallback.
    if (::madvise(at, length, MADV_POPULATE_READ) == 0) continue;
#endif
    ::madvise(at, length, MADV_WILLNEED);
  }
  for (size_t k = first; k < end; ++k) {
    if (!chunk_verified_[k]) verify_chunk(k);
  }
}

AggregateView ElementFile::prefix(size_t count) {
  if (count > n_) {
    throw std::invalid_argument(path_ + ": prefix of " + std::to_string(count) +
                                " elements, the file has " + std::to_string(n_));
  }
  return range(0, count);
}

AggregateView ElementFile::range(size_t first, size_t count) {
  if (first > n_ || count > n_ - first) {
    throw std::invalid_argument(path_ + ": elements " + std::to_string(first) + " to " +
                                std::to_string(first + count) + ", the file has " +
                                std::to_string(n_));
  }
  read_guarded([&] { verify_chunks(first / c_, (first + count + c_ - 1) / c_); });
  AggregateView view;
  view.total_elements = n_;
  view.first = first;
  view.available = first + count;
  view.group_count = g_;
  view.vertex_offsets = u32_section(kVertexOffsets);
  view.triangle_offsets = u32_section(kTriangleOffsets);
  view.colors = reinterpret_cast<const Color*>(data_ + section_[kColors]);
  view.groups = u32_section(kGroups);
  view.scaling = reinterpret_cast<const ElementScaling*>(data_ + section_[kScaling]);
  view.positions = reinterpret_cast<const float*>(data_ + section_[kPositions]);
  view.indices = u32_section(kIndices);
  view.curve_basis = basis_;
  if (curves_) {
    view.curve_points = reinterpret_cast<const float*>(data_ + section_[kCurvePoints]);
    view.curve_indices = u32_section(kCurveIndices);
    view.curve_point_offsets = u32_section(kCurvePointOffsets);
    view.curve_segment_offsets = u32_section(kCurveSegmentOffsets);
  }
  view.texcoords = float_section(kTexcoords);
  view.coverage = float_section(kCoverage);
  view.texture_means = reinterpret_cast<const Color*>(float_section(kTextureMeans));
  return view;
}

AggregateView ElementFile::prefix_for(double lambda, double transition) {
  return prefix(TransitionBand(lambda, transition).elements_read(n_));
}

AggregateView ElementFile::occluders_for(double lambda, double transition, double kept_share) {
  const size_t count = occluder_elements_read(n_, lambda, transition, kept_share);
  return range(n_ - count, count);
}

ElementFileCounters ElementFile::counters() const {
  ElementFileCounters c;
  // Every verified chunk holds c_ elements but the last, which holds what is left.
  const bool last = !chunk_verified_.empty() && chunk_verified_.back();
  c.elements_verified = chunks_verified_ * size_t{c_} - (last ? chunk_verified_.size() * c_ - n_ : 0);
  c.bytes_touched = bytes_touched_;
  c.file_bytes = size_;
  return c;
}

}  // namespace thicket::stochastic
