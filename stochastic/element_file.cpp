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

#include "stochastic/transition.h"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the element file is little-endian");
static_assert(sizeof(thicket::stochastic::Color) == 12, "Color must be three packed floats");
static_assert(sizeof(thicket::stochastic::ElementScaling) == 1, "scaling kinds are bytes");

namespace thicket::stochastic {
namespace {

constexpr char kMagic[8] = {'T', 'H', 'K', 'T', 'E', 'L', 'E', 'M'};
constexpr uint32_t kVersion = 1;
constexpr size_t kHeaderBytes = 128;
constexpr size_t kHeaderChecksummed = 80;  // the header checksum covers bytes [0, 80)
constexpr size_t kStatisticsFixed = 64;
constexpr size_t kGroupBytes = 32;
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

struct Layout {
  size_t statistics = kHeaderBytes, statistics_bytes = 0;
  size_t table = 0, chunks = 0;
  size_t section[7] = {};
  size_t total = 0;
};

// Only called with N < 2^32, V, T <= 2^32 - 1, G < 2^32, C >= 1: every size below is < 2^40,
// so no sum overflows 64 bits.
Layout layout_of(uint64_t n, uint64_t v, uint64_t t, uint64_t g, uint64_t c) {
  Layout l;
  l.statistics_bytes = kStatisticsFixed + kGroupBytes * g;
  l.table = align_up(l.statistics + l.statistics_bytes);
  l.chunks = (n + c - 1) / c;
  const size_t sizes[7] = {4 * (n + 1), 4 * (n + 1), 12 * n, 4 * n, n, 12 * v, 12 * t};
  size_t at = l.table + 8 * l.chunks;
  for (int s = 0; s < 7; ++s) {
    l.section[s] = align_up(at);
    at = l.section[s] + sizes[s];
  }
  l.total = at;
  return l;
}

enum Section { kVertexOffsets, kTriangleOffsets, kColors, kGroups, kScaling, kPositions, kIndices };

struct Arrays {
  const uint32_t* vo;
  const uint32_t* to;
  const float* colors;
  const uint32_t* groups;
  const uint8_t* scaling;
  const float* positions;
  const uint32_t* indices;
};

// The checksum of elements [e0, e1) over their slices of every section, and the bytes covered.
uint64_t chunk_checksum(const Arrays& a, size_t e0, size_t e1, size_t* bytes) {
  const size_t v0 = a.vo[e0], v1 = a.vo[e1], t0 = a.to[e0], t1 = a.to[e1];
  const std::pair<const void*, size_t> slices[7] = {
      {a.vo + e0, 4 * (e1 - e0 + 1)},        {a.to + e0, 4 * (e1 - e0 + 1)},
      {a.colors + 3 * e0, 12 * (e1 - e0)},   {a.groups + e0, 4 * (e1 - e0)},
      {a.scaling + e0, e1 - e0},             {a.positions + 3 * v0, 12 * (v1 - v0)},
      {a.indices + 3 * t0, 12 * (t1 - t0)}};
  uint64_t h = e0;
  size_t total = 0;
  for (const auto& [data, size] : slices) {
    h = checksum(data, size, h);
    total += size;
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

void encode_statistics(const AggregateStatistics& st, unsigned char* out) {
  std::memset(out, 0, kStatisticsFixed + kGroupBytes * st.groups.size());
  put(out + 0, st.mean_element_area);
  put(out + 8, st.element_size);
  put(out + 16, st.r);
  put(out + 24, st.k1);
  for (int c = 0; c < 3; ++c) {
    put(out + 32 + 4 * c, st.bounds_min[c]);
    put(out + 44 + 4 * c, st.bounds_max[c]);
  }
  for (size_t g = 0; g < st.groups.size(); ++g) {
    unsigned char* p = out + kStatisticsFixed + kGroupBytes * g;
    put(p, static_cast<uint64_t>(st.groups[g].count));
    for (int c = 0; c < 3; ++c) {
      put(p + 8 + 4 * c, st.groups[g].mean[c]);
      put(p + 20 + 4 * c, st.groups[g].variance[c]);
    }
  }
}

}  // namespace

uint64_t element_file_checksum(const void* data, size_t bytes, uint64_t h) {
  return checksum(data, bytes, h);
}

void write_element_file(const std::string& path, const Aggregate& a,
                        const AggregateStatistics& st, const ElementFileSettings& settings) {
  validate(a);
  const size_t n = a.element_count(), v = a.positions.size() / 3, t = a.triangle_count();
  if (st.element_count != n || st.groups.size() != a.group_count) {
    throw std::invalid_argument("write_element_file: statistics for " +
                                std::to_string(st.element_count) + " elements and " +
                                std::to_string(st.groups.size()) + " groups, the aggregate has " +
                                std::to_string(n) + " and " + std::to_string(a.group_count));
  }
  if (n >= kMaxCount || v > kMaxCount || t > kMaxCount || a.group_count > kMaxCount) {
    throw std::invalid_argument("write_element_file: more than 2^32 - 1 elements, vertices, "
                                "triangles or groups");
  }
  if (settings.chunk_elements < 1) {
    throw std::invalid_argument("write_element_file: chunk_elements must be >= 1");
  }
  const size_t c = settings.chunk_elements;
  const Layout l = layout_of(n, v, t, a.group_count, c);

  const std::vector<ElementScaling> area_everywhere(a.scaling.empty() ? n : 0,
                                                    ElementScaling::area);
  const std::vector<ElementScaling>& scaling = a.scaling.empty() ? area_everywhere : a.scaling;
  const Arrays arrays{a.vertex_offsets.data(), a.triangle_offsets.data(),
                      reinterpret_cast<const float*>(a.colors.data()), a.groups.data(),
                      reinterpret_cast<const uint8_t*>(scaling.data()), a.positions.data(),
                      a.indices.data()};

  // Statistics block and chunk table, then the header that checksums them.
  std::vector<unsigned char> metadata(l.section[0] - l.statistics, 0);
  encode_statistics(st, metadata.data());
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
  put(header + 56, settings.order_seed);
  put(header + 64, static_cast<uint64_t>(l.total));
  // The statistics only: a chunk's table entry is checked by that chunk's own verification
  // (a corrupted entry fails it), so opening never reads a table that grows with N.
  put(header + 72, checksum(metadata.data(), l.statistics_bytes, 0));
  put(header + 80, checksum(header, kHeaderChecksummed, 0));

  const std::string temporary = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw ElementFileError(path + ": cannot write (cannot create " + temporary + ")");
    out.write(reinterpret_cast<const char*>(header), kHeaderBytes);
    out.write(reinterpret_cast<const char*>(metadata.data()),
              static_cast<std::streamsize>(metadata.size()));
    const std::pair<const void*, size_t> sections[7] = {
        {arrays.vo, 4 * (n + 1)},      {arrays.to, 4 * (n + 1)}, {arrays.colors, 12 * n},
        {arrays.groups, 4 * n},        {arrays.scaling, n},      {arrays.positions, 12 * v},
        {arrays.indices, 12 * t}};
    size_t at = l.section[0];
    const char zeros[kAlign] = {};
    for (int s = 0; s < 7; ++s) {
      out.write(zeros, static_cast<std::streamsize>(l.section[s] - at));  // alignment padding
      out.write(static_cast<const char*>(sections[s].first),
                static_cast<std::streamsize>(sections[s].second));
      at = l.section[s] + sections[s].second;
    }
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(temporary);
      throw ElementFileError(path + ": write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary);
    throw ElementFileError(path + ": cannot rename the finished file into place: " +
                           ec.message());
  }
}

void ElementFile::fail(const std::string& what) const {
  throw ElementFileError(path_ + ": " + what);
}

ElementFile::ElementFile(const std::string& path) : path_(path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(std::string("cannot open: ") + std::strerror(errno));
  struct stat info;
  if (::fstat(fd, &info) != 0) {
    const int error = errno;
    ::close(fd);
    fail(std::string("cannot stat: ") + std::strerror(error));
  }
  size_ = static_cast<size_t>(info.st_size);
  if (size_ < kHeaderBytes) {
    ::close(fd);
    fail("truncated: " + std::to_string(size_) + " bytes, an element file starts with a " +
         std::to_string(kHeaderBytes) + "-byte header");
  }
  void* map = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
  const int map_error = errno;
  ::close(fd);  // the mapping keeps the file open
  if (map == MAP_FAILED) fail(std::string("cannot map: ") + std::strerror(map_error));
  data_ = static_cast<const unsigned char*>(map);
  // No read-ahead: pages are brought in only when a prefix asks for them (prefix() advises
  // the ranges it will read), so the excluded tail is not read from disk either.
  ::madvise(map, size_, MADV_RANDOM);
  try {
    const unsigned char* h = data_;
    if (std::memcmp(h, kMagic, 8) != 0) fail("not a thicket element file (bad magic)");
    const uint32_t version = get<uint32_t>(h + 8);
    if (version != kVersion) {
      fail("format version " + std::to_string(version) + ", this reader reads version " +
           std::to_string(kVersion));
    }
    if (get<uint64_t>(h + 80) != checksum(h, kHeaderChecksummed, 0)) {
      fail("header checksum mismatch: the header is corrupted");
    }
    if (get<uint32_t>(h + 12) != kHeaderBytes || get<uint32_t>(h + 52) != 0) {
      fail("malformed header (header size or reserved field)");
    }
    const uint64_t n = get<uint64_t>(h + 16), v = get<uint64_t>(h + 24), t = get<uint64_t>(h + 32);
    const uint32_t g = get<uint32_t>(h + 40), c = get<uint32_t>(h + 44);
    const uint32_t order = get<uint32_t>(h + 48);
    if (n >= kMaxCount || v > kMaxCount || t > kMaxCount) {
      fail("counts out of range: " + std::to_string(n) + " elements, " + std::to_string(v) +
           " vertices, " + std::to_string(t) + " triangles (at most 2^32 - 1)");
    }
    if (c < 1) fail("chunk size 0");
    if (order > static_cast<uint32_t>(PriorityOrderKind::other)) {
      fail("unknown priority order kind " + std::to_string(order));
    }
    // The layout follows from the counts alone: check it against the real size before any
    // count is used to allocate or index.
    const Layout l = layout_of(n, v, t, g, c);
    const uint64_t recorded = get<uint64_t>(h + 64);
    if (recorded != l.total) {
      fail("header records " + std::to_string(recorded) + " bytes, its counts need " +
           std::to_string(l.total));
    }
    if (size_ < l.total) {
      fail("truncated: " + std::to_string(size_) + " bytes, the header's counts (" +
           std::to_string(n) + " elements, " + std::to_string(v) + " vertices, " +
           std::to_string(t) + " triangles) need " + std::to_string(l.total));
    }
    if (size_ > l.total) {
      fail(std::to_string(size_ - l.total) + " unexpected bytes past the end of the data");
    }
    if (get<uint64_t>(h + 72) != checksum(data_ + l.statistics, l.statistics_bytes, 0)) {
      fail("statistics checksum mismatch: the file is corrupted");
    }
    n_ = n, v_ = v, t_ = t, g_ = g, c_ = c;
    order_ = static_cast<PriorityOrderKind>(order);
    order_seed_ = get<uint64_t>(h + 56);
    table_offset_ = l.table;
    std::copy(std::begin(l.section), std::end(l.section), section_);

    const unsigned char* s = data_ + l.statistics;
    AggregateStatistics& st = statistics_;
    st.element_count = n;
    st.mean_element_area = get<double>(s);
    st.element_size = get<double>(s + 8);
    st.r = get<double>(s + 16);
    st.k1 = get<double>(s + 24);
    for (int k = 0; k < 3; ++k) {
      st.bounds_min[k] = get<float>(s + 32 + 4 * k);
      st.bounds_max[k] = get<float>(s + 44 + 4 * k);
    }
    if (!(st.mean_element_area >= 0 && std::isfinite(st.mean_element_area)) ||
        !(st.r >= 0 && st.r <= 1) || !(st.k1 > 0 && std::isfinite(st.k1))) {
      fail("invalid statistics (a, r or k1 out of range)");
    }
    st.groups.resize(g);  // g * 32 bytes are inside the file: checked by the layout above
    uint64_t counted = 0;
    for (size_t k = 0; k < g; ++k) {
      const unsigned char* p = s + kStatisticsFixed + kGroupBytes * k;
      st.groups[k].count = get<uint64_t>(p);
      counted += st.groups[k].count;
      for (int ch = 0; ch < 3; ++ch) {
        st.groups[k].mean[ch] = get<float>(p + 8 + 4 * ch);
        st.groups[k].variance[ch] = get<float>(p + 20 + 4 * ch);
      }
    }
    if (counted != n) {
      fail("group counts add up to " + std::to_string(counted) + ", not " + std::to_string(n));
    }
    bytes_touched_ = kHeaderBytes + l.statistics_bytes;
  } catch (...) {
    release();
    throw;
  }
}

ElementFile::~ElementFile() { release(); }

void ElementFile::release() noexcept {
  if (data_) ::munmap(const_cast<unsigned char*>(data_), size_);
  data_ = nullptr;
}

ElementFile::ElementFile(ElementFile&& o) noexcept
    : path_(std::move(o.path_)),
      data_(std::exchange(o.data_, nullptr)),
      size_(o.size_),
      n_(o.n_), v_(o.v_), t_(o.t_), g_(o.g_), c_(o.c_),
      order_(o.order_),
      order_seed_(o.order_seed_),
      statistics_(std::move(o.statistics_)),
      table_offset_(o.table_offset_),
      chunks_verified_(o.chunks_verified_),
      bytes_touched_(o.bytes_touched_) {
  std::copy(std::begin(o.section_), std::end(o.section_), section_);
}

ElementFile& ElementFile::operator=(ElementFile&& o) noexcept {
  if (this != &o) {
    release();
    path_ = std::move(o.path_);
    data_ = std::exchange(o.data_, nullptr);
    size_ = o.size_;
    n_ = o.n_, v_ = o.v_, t_ = o.t_, g_ = o.g_, c_ = o.c_;
    order_ = o.order_;
    order_seed_ = o.order_seed_;
    statistics_ = std::move(o.statistics_);
    std::copy(std::begin(o.section_), std::end(o.section_), section_);
    table_offset_ = o.table_offset_;
    chunks_verified_ = o.chunks_verified_;
    bytes_touched_ = o.bytes_touched_;
  }
  return *this;
}

void ElementFile::verify_chunk(size_t chunk) {
  const auto* vo = reinterpret_cast<const uint32_t*>(data_ + section_[kVertexOffsets]);
  const auto* to = reinterpret_cast<const uint32_t*>(data_ + section_[kTriangleOffsets]);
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
  const Arrays arrays{vo, to, reinterpret_cast<const float*>(data_ + section_[kColors]),
                      reinterpret_cast<const uint32_t*>(data_ + section_[kGroups]),
                      data_ + section_[kScaling],
                      reinterpret_cast<const float*>(data_ + section_[kPositions]),
                      reinterpret_cast<const uint32_t*>(data_ + section_[kIndices])};
  size_t bytes = 0;
  const uint64_t expected = get<uint64_t>(data_ + table_offset_ + 8 * chunk);
  if (chunk_checksum(arrays, e0, e1, &bytes) != expected) {
    fail(where + ": checksum mismatch, the file is corrupted");
  }
  // A matching checksum can still come from a crafted file: check what simplify() relies on
  // to stay inside the mapping.
  for (size_t e = e0; e < e1; ++e) {
    if (arrays.groups[e] >= g_) fail(where + ": element " + std::to_string(e) + " has group " +
                                     std::to_string(arrays.groups[e]) + " of " +
                                     std::to_string(g_));
    if (arrays.scaling[e] > static_cast<uint8_t>(ElementScaling::width)) {
      fail(where + ": element " + std::to_string(e) + " has an unknown scaling kind");
    }
    for (size_t i = 3 * size_t{to[e]}; i < 3 * size_t{to[e + 1]}; ++i) {
      if (arrays.indices[i] < vo[e] || arrays.indices[i] >= vo[e + 1]) {
        fail(where + ": element " + std::to_string(e) + " uses a vertex outside itself");
      }
    }
  }
  bytes_touched_ += bytes + 8;  // the chunk's slices and its table entry
  chunks_verified_ = chunk + 1;
}

AggregateView ElementFile::prefix(size_t count) {
  if (count > n_) {
    throw std::invalid_argument(path_ + ": prefix of " + std::to_string(count) +
                                " elements, the file has " + std::to_string(n_));
  }
  const size_t chunks = (count + c_ - 1) / c_;
  if (chunks > chunks_verified_) {
    // Ask for the new ranges at once (the mapping is MADV_RANDOM): one sequential read each.
    const auto* vo = reinterpret_cast<const uint32_t*>(data_ + section_[kVertexOffsets]);
    const auto* to = reinterpret_cast<const uint32_t*>(data_ + section_[kTriangleOffsets]);
    const size_t e0 = chunks_verified_ * c_, e1 = std::min(n_, chunks * c_);
    const size_t v0 = std::min<size_t>(vo[e0], v_), v1 = std::min<size_t>(vo[e1], v_);
    const size_t t0 = std::min<size_t>(to[e0], t_), t1 = std::min<size_t>(to[e1], t_);
    const std::pair<size_t, size_t> ranges[7] = {
        {section_[0] + 4 * e0, 4 * (e1 - e0 + 1)}, {section_[1] + 4 * e0, 4 * (e1 - e0 + 1)},
        {section_[2] + 12 * e0, 12 * (e1 - e0)},   {section_[3] + 4 * e0, 4 * (e1 - e0)},
        {section_[4] + e0, e1 - e0},               {section_[5] + 12 * v0, 12 * (v1 - v0)},
        {section_[6] + 12 * t0, 12 * (t1 >= t0 ? t1 - t0 : 0)}};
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
    for (size_t k = chunks_verified_; k < chunks; ++k) verify_chunk(k);
  }
  AggregateView view;
  view.total_elements = n_;
  view.available = count;
  view.group_count = g_;
  view.vertex_offsets = reinterpret_cast<const uint32_t*>(data_ + section_[kVertexOffsets]);
  view.triangle_offsets = reinterpret_cast<const uint32_t*>(data_ + section_[kTriangleOffsets]);
  view.colors = reinterpret_cast<const Color*>(data_ + section_[kColors]);
  view.groups = reinterpret_cast<const uint32_t*>(data_ + section_[kGroups]);
  view.scaling = reinterpret_cast<const ElementScaling*>(data_ + section_[kScaling]);
  view.positions = reinterpret_cast<const float*>(data_ + section_[kPositions]);
  view.indices = reinterpret_cast<const uint32_t*>(data_ + section_[kIndices]);
  return view;
}

AggregateView ElementFile::prefix_for(double lambda, double transition) {
  return prefix(TransitionBand(lambda, transition).elements_read(n_));
}

ElementFileCounters ElementFile::counters() const {
  ElementFileCounters c;
  c.elements_verified = std::min(n_, chunks_verified_ * size_t{c_});
  c.bytes_touched = bytes_touched_;
  c.file_bytes = size_;
  return c;
}

}  // namespace thicket::stochastic
