#include "hybrid/io/hair_file.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "files/atomic_file.h"
#include "hybrid/input_error.h"
#include "stochastic/curves.h"

namespace thicket::hybrid {
namespace {

constexpr size_t kHeaderBytes = 128;
constexpr uint32_t kSegmentsArray = 1u << 0, kPointsArray = 1u << 1, kThicknessArray = 1u << 2,
                   kTransparencyArray = 1u << 3, kColorsArray = 1u << 4;
constexpr size_t kInfoBytes = 88;
constexpr uint32_t kMaxSegmentsPerHair = 65535;  // uint16 in the segments array

struct Header {
  char signature[4];
  uint32_t hair_count, point_count, arrays, default_segments;
  float default_thickness, default_transparency, default_color[3];
  char info[kInfoBytes];
};
static_assert(sizeof(Header) == kHeaderBytes, "the HAIR header is 128 bytes");
// The format is little-endian and is read and written here as the machine's own bytes.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "HAIR files are little-endian");
// Coordinates and thicknesses beyond this are refused: their sums (a root grid's extent, a
// point widened by its radius) must stay finite in float.
constexpr float kLargestCoordinate = 1e30f;

template <class T>
void read_array(std::ifstream& in, std::vector<T>& v, size_t count, const std::string& path,
                const char* what) {
  v.resize(count);
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(count * sizeof(T)));
  if (!in) throw InputError(path + ": the " + std::string(what) + " array is cut short");
}

}  // namespace

bool is_hair_file(const std::string& path) {
  char signature[4] = {};
  std::ifstream(path, std::ios::binary).read(signature, sizeof signature);
  return std::memcmp(signature, "HAIR", 4) == 0;
}

stochastic::Aggregate load_hair(const std::string& path) {
  std::error_code error;
  const auto file_bytes = std::filesystem::file_size(path, error);
  if (error) throw InputError(path + ": cannot read the file (" + error.message() + ")");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  Header h;
  if (file_bytes < kHeaderBytes || !in.read(reinterpret_cast<char*>(&h), kHeaderBytes)) {
    throw InputError(path + ": " + std::to_string(file_bytes) +
                     " bytes, shorter than a HAIR header (128 bytes)");
  }
  if (std::memcmp(h.signature, "HAIR", 4) != 0) {
    throw InputError(path + ": not a HAIR file (its first 4 bytes are not \"HAIR\")");
  }
  if (!(h.arrays & kPointsArray)) {
    throw InputError(path + ": header field 'arrays' (" + std::to_string(h.arrays) +
                     ") has no points array (bit 1)");
  }
  // What the arrays the header names take, in 64 bits: checked before anything is allocated.
  const uint64_t hairs = h.hair_count, points = h.point_count;
  uint64_t needed = kHeaderBytes + 12 * points;
  if (h.arrays & kSegmentsArray) needed += 2 * hairs;
  if (h.arrays & kThicknessArray) needed += 4 * points;
  if (h.arrays & kTransparencyArray) needed += 4 * points;
  if (h.arrays & kColorsArray) needed += 12 * points;
  if (needed > file_bytes) {
    throw InputError(path + ": the header's hair_count " + std::to_string(hairs) +
                     " and point_count " + std::to_string(points) + " need " +
                     std::to_string(needed) + " bytes; the file has " + std::to_string(file_bytes));
  }
  if (hairs == 0 || points == 0) throw InputError(path + ": the file holds no hair");
  // Each hair's point count, and their sum against the header's point count.
  std::vector<uint16_t> segments;
  if (h.arrays & kSegmentsArray) {
    read_array(in, segments, hairs, path, "segments");
  } else if (h.default_segments > kMaxSegmentsPerHair) {
    throw InputError(path + ": header field 'default_segments' is " +
                     std::to_string(h.default_segments) + ", more than 65,535");
  }
  // Without a segments array the count is one product (hair_count is then not bounded by the
  // file's length, so it is not looped over).
  uint64_t total = segments.empty() ? hairs * (1 + uint64_t{h.default_segments}) : 0;
  for (uint16_t s : segments) total += 1 + uint64_t{s};
  if (total != points) {
    throw InputError(path + ": the hairs' segments need " + std::to_string(total) +
                     " points; the header's point_count is " + std::to_string(points));
  }
  std::vector<float> positions, thickness, transparency, colors;
  read_array(in, positions, 3 * points, path, "points");
  if (h.arrays & kThicknessArray) read_array(in, thickness, points, path, "thickness");
  if (h.arrays & kTransparencyArray) read_array(in, transparency, points, path, "transparency");
  if (h.arrays & kColorsArray) read_array(in, colors, 3 * points, path, "colors");
  for (uint64_t p = 0; p < points; ++p) {
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(positions[3 * p + a])) {
        throw InputError(path + ": point " + std::to_string(p) + " has a non-finite coordinate");
      }
      if (std::abs(positions[3 * p + a]) > kLargestCoordinate) {
        throw InputError(path + ": point " + std::to_string(p) + " has a coordinate beyond 1e30");
      }
      if (!colors.empty() && !std::isfinite(colors[3 * p + a])) {
        throw InputError(path + ": point " + std::to_string(p) + " has a non-finite colour");
      }
    }
    const float t = thickness.empty() ? h.default_thickness : thickness[p];
    if (!(t >= 0.f) || !(t <= kLargestCoordinate)) {
      throw InputError(path + ": point " + std::to_string(p) + " has thickness " +
                       std::to_string(t) + "; it must be in [0, 1e30]");
    }
  }
  for (float c : h.default_color) {
    if (!std::isfinite(c)) throw InputError(path + ": header field 'default_color' is not finite");
  }

  stochastic::Aggregate a;
  a.group_count = 1;
  a.curve_basis = stochastic::CurveBasis::linear;
  std::vector<float> chain;
  uint64_t first = 0;
  for (uint64_t k = 0; k < hairs; ++k) {
    const uint64_t count = 1 + uint64_t{segments.empty() ? h.default_segments : segments[k]};
    if (count >= 2) {
      chain.clear();
      double mean[3] = {0, 0, 0};
      for (uint64_t p = first; p < first + count; ++p) {
        const float t = thickness.empty() ? h.default_thickness : thickness[p];
        chain.insert(chain.end(),
                     {positions[3 * p], positions[3 * p + 1], positions[3 * p + 2], 0.5f * t});
        for (int c = 0; c < 3; ++c)
          mean[c] += colors.empty() ? h.default_color[c] : colors[3 * p + c];
      }
      stochastic::Color color;
      for (int c = 0; c < 3; ++c) {
        color[c] = static_cast<float>(std::max(0.0, mean[c] / static_cast<double>(count)));
      }
      stochastic::append_curve_element(a, chain.data(), count, color, 0);
    }
    first += count;
  }
  if (a.element_count() == 0) throw InputError(path + ": no hair has a segment");
  bool visible = false;
  for (size_t k = 3; k < a.curve_points.size() && !visible; k += 4)
    visible = a.curve_points[k] > 0.f;
  if (!visible) throw InputError(path + ": every point has thickness 0: nothing would be seen");
  try {
    stochastic::validate(a);
  } catch (const std::invalid_argument& e) {
    throw InputError(path + ": " + e.what());
  }
  return a;
}

void write_hair(const std::string& path, const SimplifiedPart& part) {
  using stochastic::CurveBasis;
  const CurveBasis basis = part.curve_basis;
  const bool cubic = basis != CurveBasis::linear;
  const uint32_t step =
      basis == CurveBasis::bezier ? 3 : 1;  // from one segment's start to the next
  constexpr int kChords = 8;                // per cubic segment
  std::vector<uint16_t> segments;
  std::vector<float> points, thickness, colors;
  const auto add_point = [&](const std::array<double, 4>& p, const float* color) {
    for (int a = 0; a < 3; ++a) points.push_back(static_cast<float>(p[a]));
    thickness.push_back(static_cast<float>(2.0 * p[3]));
    colors.insert(colors.end(), color, color + 3);
  };
  const size_t count = part.curve_indices.size();
  if (part.curve_colors.size() != 3 * count) {
    throw std::invalid_argument("write_hair: " + std::to_string(part.curve_colors.size()) +
                                " colour floats for " + std::to_string(count) + " segments");
  }
  for (size_t s = 0; s < count;) {
    // A chain: segments whose starts follow one another by the basis's step. Every element's
    // control points are its own and consecutive (stochastic/curves.h), so two elements'
    // chains never run on into each other.
    size_t end = s + 1;
    while (end < count && part.curve_indices[end] == part.curve_indices[end - 1] + step) ++end;
    const size_t chords = (end - s) * (cubic ? kChords : 1);
    if (chords > kMaxSegmentsPerHair) {
      throw InputError(path + ": a kept hair has " + std::to_string(chords) +
                       " segments, more than a HAIR file holds (65,535)");
    }
    segments.push_back(static_cast<uint16_t>(chords));
    for (size_t g = s; g < end; ++g) {
      const float* control = &part.curve_points[4 * size_t{part.curve_indices[g]}];
      const float* color = &part.curve_colors[3 * g];
      const int first = g == s ? 0 : 1;  // a chain's segments share their end points
      for (int k = first; k <= (cubic ? kChords : 1); ++k) {
        add_point(stochastic::evaluate_segment(basis, control, double(k) / (cubic ? kChords : 1)),
                  color);
      }
    }
    s = end;
  }
  if (segments.size() > UINT32_MAX || thickness.size() > UINT32_MAX) {
    throw InputError(path + ": " + std::to_string(thickness.size()) +
                     " points, more than a HAIR file's 32-bit counts hold");
  }
  Header h{};
  std::memcpy(h.signature, "HAIR", 4);
  h.hair_count = static_cast<uint32_t>(segments.size());
  h.point_count = static_cast<uint32_t>(thickness.size());
  h.arrays = kSegmentsArray | kPointsArray | kThicknessArray | kColorsArray;
  h.default_thickness = 1.f;
  h.default_color[0] = h.default_color[1] = h.default_color[2] = 1.f;
  std::snprintf(h.info, kInfoBytes, "thicket: stochastically simplified hair");
  std::string bytes(reinterpret_cast<const char*>(&h), kHeaderBytes);
  const auto append = [&](const auto& v) {
    bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(v[0]));
  };
  append(segments);
  append(points);
  append(thickness);
  append(colors);
  files::write_file_atomically(path, bytes);
}

}  // namespace thicket::hybrid
