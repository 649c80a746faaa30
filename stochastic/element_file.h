// The priority-ordered element file (section 3.2: "the elements are stored in the file in
// priority order ... so that only the first lambda*N elements need to be read"): an aggregate
// asset packed once, then memory-mapped for every frame, with only the prefix that frame needs
// ever touched, and the far end its occluder set reads (occluders.h). The per-asset statistics
// the method needs (section 3.3's r, section 3.4's k1 and group means) are computed at pack time
// and stored in the header, so a frame needs nothing else from the file: never its middle.
//
// Format, version 6 (versions 5, 4, 3, 2 and 1 are still read; see the end). Little-endian;
// every section starts at a multiple of 64 bytes (zero padding), and its offset follows from
// the counts alone, so a reader checks the layout against the file size before it trusts any
// count.
//
//   header (128 bytes)
//     0  char[8] magic "THKTELEM"        8  u32 version = 6        12 u32 header bytes = 128
//    16  u64 N elements                 24  u64 V vertices        32  u64 T triangles
//    40  u32 G groups                   44  u32 C elements per checksummed chunk (>= 1)
//    48  u32 order (0 random, 1 stratified, 2 other)
//    52  u32 curve basis (0 linear, 1 Bezier, 2 B-spline: curves.h)
//    56  u64 order seed                 64  u64 file bytes
//    72  u64 checksum of the statistics block (a chunk's table entry is checked by the chunk)
//    80  u64 P curve control points     88  u64 S curve segments (P and S both 0, or both > 0)
//    96  u32 card sections: bit 0 texture coordinates, bit 1 coverage, bit 2 texture means
//        (other bits 0)
//   100  u32 R texture record bytes (0: no texture; else 16 + the two paths' lengths, each path
//        at most kMaxTexturePath bytes)
//   104  zero to 120                   120  u64 checksum of header bytes [0, 120)
//   statistics block (2968 + 200 G + R bytes)
//     f64 a (mean element area), f64 element size sqrt(a), f64 r (measured), f64 k1,
//     f32[3] bounds min, f32[3] bounds max, f64 mean element length (statistics.h);
//     two level tables (coverage_table.h), each u32 levels (0 or 40), u32 zero, f32[40]: the
//     coverage factors, then the occluders' kept shares; the coverage factors' second word is
//     instead 1 if the escape weights were measured with the silhouette factor, else 0;
//     the escape weights (statistics.h): u32 levels (0 or 40), u32 bins (0, or 16 with 40
//     levels), f32[40 * 16] (level-major, each level's bins as render::escape_bin orders them;
//     zero when not measured);
//     then per group: u64 count, f32[3] mean colour, f32[3] colour variance (population), and
//     the group's own coverage factors (coverage_table.h measure_group_coverage_factors), a
//     level table as above (every group 40 levels, or every group 0);
//     then, when R > 0, the texture record: f32 alpha cutoff in (0, 1], u32 albedo path bytes,
//     u32 alpha path bytes, u32 zero, the albedo path, the alpha path (UTF-8, no terminator;
//     relative to the element file's folder unless absolute)
//   chunk table: u64 checksum per chunk of C elements, ceil(N / C) entries
//   sections, in priority order; the four marked * only when P > 0, the three marked + only when
//   their card bit is set (an absent section takes no space and no padding):
//     u32 vertex offsets [N + 1]        u32 triangle offsets [N + 1]
//   * u32 curve point offsets [N + 1] * u32 curve segment offsets [N + 1]
//     f32 colours [3N] (linear RGB)     u32 group ids [N]     u8 scaling kinds [N]
//     f32 positions [3V]                u32 triangle vertex indices [3T] (global, within the
//     element)
//   * f32 curve control points [4P] (x, y, z, radius: Embree's RTC_FORMAT_FLOAT4 vertex buffer)
//   * u32 curve segment first control points [S] (global: Embree's RTC_FORMAT_UINT index buffer)
//   + f32 texture coordinates [2V] (bit 0; finite)
//   + f32 coverage [N] (bit 1; in (0, 1]: the fraction of the element the alpha mask keeps)
//   + f32 texture means [3N] (bit 2; linear RGB, as colours)
//
// Element e owns vertices [vo[e], vo[e+1]), triangles [to[e], to[e+1]), control points
// [cpo[e], cpo[e+1]) and segments [cso[e], cso[e+1]), as in Aggregate: either triangles or a
// curve. A quad is an element of 4 vertices and 2 triangles; a hair is an element of 0
// vertices and 0 triangles, and some control points and segments. A curve element's scaling
// kind is 1 (width). Chunk c (elements [cC, min(N, cC + C))) is checksummed over its slices
// of every section present, in the order above, offsets entries [cC, end] included, so a
// reader verifies exactly the chunks it reads. The checksum is a 64-bit multiply-rotate hash
// over 8-byte words (detects corruption, not tampering).
//
// Version 5 differs only in the coverage factors' second word, always 0: its escape weights were
// measured without the silhouette factor. Version 4 differs from version 5 only in the group
// records: 32 bytes, without their coverage tables (read as none). Version 3 differs from version 4 only in the header (bytes 96-119 are zero: no card sections, no texture)
// and the statistics block (no escape weights: 400 + 32 G bytes). Version 2 differs from
// version 3 only in the statistics block: 64 + 32 G bytes, r and k1 the bounding-box
// estimates, zero where the element length is, no level tables (read as none). Version 1
// differs from version 2 only in the header: bytes 52-55 are reserved (0), the header checksum
// covers bytes [0, 80) and sits at 80, and there are no curve counts (P = S = 0): a version 1
// file lays out exactly like a version 2 file without curves.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "stochastic/aggregate.h"
#include "stochastic/statistics.h"

namespace thicket::stochastic {

// Any problem with an element file: the message starts with the file's path and says what is
// wrong ("truncated: 1000 bytes, the header says 4096", "chunk 3 checksum mismatch").
class ElementFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class PriorityOrderKind : uint32_t { random = 0, stratified = 1, other = 2 };

// The escape weights' bins per coverage level (render::kEscapeBins: 4 cosines to the view times 4
// to the object's up axis, view-major; hybrid asserts they agree).
constexpr uint32_t kElementFileEscapeBins = 16;

// The longest texture path the texture record holds (bytes; Linux's PATH_MAX).
constexpr size_t kMaxTexturePath = 4096;

// The texture of textured elements (cards: Aggregate::texcoords), as render::SurfaceTexture
// names it: albedo and alpha mask images, and the alpha cutoff. The file stores the paths
// relative to its own folder (absolute only when there is no relative path, as across Windows
// drives), so that an element file and its textures move together; it records them, it does
// not copy the images.
struct ElementFileTexture {
  std::string albedo;         // empty: none
  std::string alpha;          // empty: opaque
  float alpha_cutoff = 0.5f;  // in (0, 1]
  bool empty() const { return albedo.empty() && alpha.empty(); }
};

struct ElementFileSettings {
  PriorityOrderKind order = PriorityOrderKind::other;  // recorded, not applied: the caller
  uint64_t order_seed = 0;                             // stores the aggregate already ordered
  // The read granularity: a prefix is rounded up to whole chunks. 1024 elements (about 100 KB
  // of leaves) keeps the smallest read small; the chunk table costs 8 bytes per chunk.
  uint32_t chunk_elements = 1024;
  // Written with the elements when not empty (it requires texture coordinates): paths as this
  // process opens them (absolute, or relative to the working folder), stored relative to the
  // element file's folder.
  ElementFileTexture texture;
};

// The format's checksum: a 64-bit multiply-rotate hash of `bytes` bytes chained from `h`
// (0 for the header and the metadata; a chunk chains its sections from its first element's
// index). Exposed because it is part of the format.
uint64_t element_file_checksum(const void* data, size_t bytes, uint64_t h);

// Writes `prioritized` (already in priority order) and its statistics to a temporary file
// beside `path`, then renames it into place: a failed write never leaves a partial file or
// destroys an earlier one. The aggregate's texcoords, coverage and texture_means are written
// when present (each its own section). Throws std::invalid_argument for an inconsistent
// aggregate, statistics that do not match it (a level or escape table of another size), a
// texture without texture coordinates or with a path longer than kMaxTexturePath,
// ElementFileError if the file cannot be written.
void write_element_file(const std::string& path, const Aggregate& prioritized,
                        const AggregateStatistics& statistics,
                        const ElementFileSettings& settings = {});

// What a reader has touched so far, to prove that excluded elements are never read.
struct ElementFileCounters {
  size_t elements_verified = 0;  // elements of the chunks read (whole chunks of C; the last
                                 // chunk holds what is left of N)
  size_t bytes_touched = 0;      // header, statistics, and the verified chunks with their
                                 // chunk table entries
  size_t file_bytes = 0;
};

// A memory-mapped element file. Opening reads and checks only the header and statistics
// (O(groups), not O(N)); prefix() then verifies (checksums, offsets, indices, group ids) and exposes the chunks
// holding the first elements, never anything past them. Move-only; not thread-safe.
class ElementFile {
 public:
  // Throws ElementFileError naming the path: missing, not an element file, a version other
  // than 1 to 4, truncated or padded, counts whose layout does not match the file size (checked
  // before anything is allocated from them), a corrupted header or statistics block, a table
  // or texture record out of range.
  explicit ElementFile(const std::string& path);
  ~ElementFile();
  ElementFile(ElementFile&& other) noexcept;
  ElementFile& operator=(ElementFile&& other) noexcept;
  ElementFile(const ElementFile&) = delete;
  ElementFile& operator=(const ElementFile&) = delete;

  const std::string& path() const { return path_; }
  size_t element_count() const { return n_; }
  size_t vertex_count() const { return v_; }
  size_t triangle_count() const { return t_; }
  size_t group_count() const { return g_; }
  size_t curve_point_count() const { return p_; }    // P
  size_t curve_segment_count() const { return s_; }  // S
  CurveBasis curve_basis() const { return basis_; }
  uint32_t version() const { return version_; }  // of the file read: 1 to 6
  PriorityOrderKind order() const { return order_; }
  uint64_t order_seed() const { return order_seed_; }
  uint32_t chunk_elements() const { return c_; }
  const AggregateStatistics& statistics() const { return statistics_; }
  // The card sections present (version 4; none before): views carry them as texcoords,
  // coverage and texture_means.
  bool has_texcoords() const;
  bool has_coverage() const;
  bool has_texture_means() const;
  // The recorded texture, its paths resolved against the file's folder (empty: none).
  const ElementFileTexture& texture() const { return texture_; }

  // A view of the first `count` elements (count <= N; total_elements = N), valid while this
  // object lives, its curve arrays set when the file has curves (P > 0), its card arrays when
  // the file has them. Verifies the chunks
  // not verified before; throws ElementFileError if one is corrupted.
  AggregateView prefix(size_t count);
  // The prefix simplify() needs for this lambda and band: TransitionBand(lambda, transition)
  // .elements_read(N) elements, i.e. (lambda + t) N.
  AggregateView prefix_for(double lambda, double transition);
  // A view of elements [first, first + count) (view.first = first), verified like a prefix:
  // only the chunks holding them are read.
  AggregateView range(size_t first, size_t count);
  // The elements an occluder set needs for this lambda and band (occluders.h): the last
  // occluder_elements_read(N, lambda, transition) elements, none of the middle.
  AggregateView occluders_for(double lambda, double transition, double kept_share = -1.0);

  ElementFileCounters counters() const;

  // Runs read(), which reads views of this file, so that the file shrinking under its mapping
  // meanwhile (truncated in place by another program: the kernel's SIGBUS on the pages past the
  // new end) throws ElementFileError naming the file instead of killing the process
  // (files/mapped_read.h). read() must not hold locks or start parallel work that reads the
  // views, since the fault leaves it without running its destructors (what it allocated is
  // lost); a file found shrunk stays an error for every later read. prefix(), range() and the
  // constructor guard their own reads; this is for the reads of the views they return.
  template <class Read>
  void read_guarded(Read&& read) {
    read_guarded([](void* r) { (*static_cast<std::remove_reference_t<Read>*>(r))(); },
                 const_cast<void*>(static_cast<const void*>(&read)));
  }

 private:
  void verify_chunk(size_t chunk);
  void verify_chunks(size_t first, size_t end);  // chunks [first, end) not verified yet
  const uint32_t* u32_section(int section) const;  // null for an absent curve section
  const float* float_section(int section) const;   // null for an absent section
  [[noreturn]] void fail(const std::string& what) const;
  void release() noexcept;
  // Throws ElementFileError when the file shrank since it was opened (or a guarded read found
  // it shrunk): the mapping's pages past the new end would raise SIGBUS when read. Checked
  // before each read, so a file truncated between the frames of a render is an error before
  // any page is touched; one truncated during a read is caught by the guard (read_guarded).
  void check_not_truncated() const;
  void read_guarded(void (*read)(void*), void* context);
  void read_header_and_statistics();  // the constructor's checks, guarded
  [[noreturn]] void fail_shrunk() const;

  std::string path_;
  int fd_ = -1;  // kept open to see whether the file shrinks under the mapping
  const unsigned char* data_ = nullptr;
  size_t size_ = 0;
  uint32_t version_ = 0;
  size_t n_ = 0, v_ = 0, t_ = 0, g_ = 0, p_ = 0, s_ = 0;
  uint32_t c_ = 1;
  bool curves_ = false;  // P > 0: the four curve sections are present
  PriorityOrderKind order_ = PriorityOrderKind::other;
  CurveBasis basis_ = CurveBasis::bezier;
  uint64_t order_seed_ = 0;
  AggregateStatistics statistics_;
  ElementFileTexture texture_;
  size_t section_[14] = {};     // byte offsets of the fourteen sections (0: absent)
  size_t table_offset_ = 0;     // chunk table
  std::vector<bool> chunk_verified_;  // one per chunk, sized on the first read
  size_t chunks_verified_ = 0;        // how many are true
  size_t bytes_touched_ = 0;
  bool shrunk_ = false;  // a guarded read faulted: the mapping is no longer whole
};

}  // namespace thicket::stochastic
