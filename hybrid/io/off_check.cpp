// The structure check that runs before CGAL's OFF reader (off_check in
// detail/mesh_import_formats.h). CGAL's reader answers a malformed file with `false` only, sizes
// its arrays from the header's counts and casts colour values to bytes unchecked; this pass finds
// the first problem with its line number first, so that CGAL only ever reads a well-formed file.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "hybrid/input_error.h"
#include "hybrid/io/detail/mesh_import_formats.h"

namespace thicket::hybrid {
namespace {

// CGAL::File_scanner_OFF's colour forms: 1 value (an index into its 149-entry colour map),
// 3 or 4 (RGB[A]: all integral means bytes 0..255, else floats 0..1, times 255).
bool valid_color(const std::vector<double>& values, size_t first, size_t count) {
  if (count == 0) return true;
  if (count == 2 || count > 4) return false;
  if (count == 1) return values[first] >= 0 && values[first] <= 148;
  bool integral = true;
  for (size_t k = first; k < first + 3; ++k)
    integral = integral && std::floor(values[k]) == values[k];
  for (size_t k = first; k < first + count; ++k) {
    if (!(values[k] >= 0 && values[k] <= (integral ? 255.0 : 1.0))) return false;
  }
  return true;
}

}  // namespace

OffLayout off_check(const std::string& path) {
  std::ifstream in(path, std::ios::binary);  // tellg() is the byte offset
  if (!in) throw InputError(path + ": cannot open the file");
  const auto file_size = std::filesystem::file_size(path);
  size_t line_number = 0;
  std::string line;
  std::streamoff line_start = 0;
  auto next_line = [&](std::istringstream& tokens) {
    while (line_start = in.tellg(), std::getline(in, line)) {
      ++line_number;
      const size_t hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      tokens.clear();
      tokens.str(line);
      return true;
    }
    return false;
  };
  auto fail = [&](const std::string& what) -> InputError {
    return InputError(path + ":" + std::to_string(line_number) + ": " + what);
  };
  // The numbers on the current line, up to the first token that is not one (as CGAL reads them).
  auto numbers = [](std::istringstream& tokens) {
    std::vector<double> values;
    double d;
    while (tokens >> d) values.push_back(d);
    return values;
  };
  std::istringstream tokens;
  if (!next_line(tokens)) throw InputError(path + ": empty file");
  std::string header;
  tokens >> header;
  if (header.size() < 3 || header.compare(header.size() - 3, 3, "OFF") != 0) {
    throw fail("expected an OFF header, found '" + header + "'");
  }
  OffLayout layout;
  layout.header_offset = static_cast<size_t>(line_start) + line.find(header);
  const std::string prefix = header.substr(0, header.size() - 3);
  size_t at = 0;
  if (prefix.compare(0, 2, "ST") == 0) layout.textures = true, at = 2;
  if (prefix.compare(at, 1, "C") == 0) layout.colors = true, ++at;
  if (prefix.compare(at, 1, "N") == 0) layout.normals = true, ++at;
  if (at != prefix.size()) {
    throw fail("unsupported OFF variant '" + header +
               "' (expected [ST][C][N]OFF: homogeneous and n-dimensional OFF are not read)");
  }
  {
    std::istringstream rest(line.substr(line.find(header) + header.size()));
    std::string word;
    if (rest >> word && word == "BINARY") throw fail("binary OFF is not supported");
  }
  long long nv = -1, nf = -1, ne = 0;
  if (!(tokens >> nv)) {  // counts may follow the header on the same line
    if (!next_line(tokens)) throw fail("missing vertex and face counts");
    tokens >> nv;
  }
  if (!(tokens >> nf)) throw fail("missing the face count");
  tokens >> ne;
  // Each vertex needs at least 6 bytes ("0 0 0\n") and each face 8: counts beyond what the file
  // can hold are rejected before CGAL allocates anything from them.
  if (nv < 0 || nf < 0 || static_cast<unsigned long long>(nv) * 6 > file_size ||
      static_cast<unsigned long long>(nf) * 8 > file_size) {
    throw fail("counts " + std::to_string(nv) + " vertices, " + std::to_string(nf) +
               " faces do not fit in a file of " + std::to_string(file_size) + " bytes");
  }
  const size_t attributes = (layout.normals ? 3 : 0) + (layout.textures ? 2 : 0);
  for (long long v = 0; v < nv; ++v) {
    if (!next_line(tokens))
      throw fail("file ends after " + std::to_string(v) + " of " + std::to_string(nv) +
                 " vertices");
    const std::vector<double> values = numbers(tokens);
    if (values.size() < 3) throw fail("expected three vertex coordinates");
    if (values.size() < 3 + attributes) {
      throw fail(std::string("expected ") + (layout.normals ? "a normal" : "") +
                 (layout.normals && layout.textures ? " and " : "") +
                 (layout.textures ? "texture coordinates" : "") + " after the coordinates");
    }
    for (double x : values) {
      if (!std::isfinite(x)) throw fail("a vertex value is not a finite number");
    }
    const size_t color_count = layout.colors ? values.size() - 3 - attributes : 0;
    layout.vertex_extras =
        layout.vertex_extras || (!layout.colors && values.size() > 3 + attributes);
    if (!valid_color(values, 3 + (layout.normals ? 3 : 0), color_count)) {
      throw fail("vertex colour must be 1 colour-map index, or 3 or 4 values in 0..255 or 0..1");
    }
    if (v == 0) layout.vertex_colors = color_count > 0;
    if (layout.vertex_colors != (color_count > 0)) {
      throw fail("some vertices have a colour and others not");
    }
  }
  for (long long f = 0; f < nf; ++f) {
    if (!next_line(tokens))
      throw fail("file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    const std::vector<double> values = numbers(tokens);
    if (values.empty() || values[0] != std::floor(values[0]) || values[0] < 3 ||
        values[0] > 1000000) {
      throw fail("expected a face with at least 3 vertices");
    }
    const auto count = static_cast<size_t>(values[0]);
    if (values.size() < count + 1) throw fail("face has fewer indices than its count");
    for (size_t k = 1; k <= count; ++k) {
      if (values[k] != std::floor(values[k]) || values[k] < 0 || values[k] >= double(nv)) {
        throw fail("vertex index " + std::to_string(static_cast<long long>(values[k])) +
                   " out of range");
      }
    }
    const size_t color_count = values.size() - count - 1;
    if (!valid_color(values, count + 1, color_count)) {
      throw fail("face colour must be 1 colour-map index, or 3 or 4 values in 0..255 or 0..1");
    }
    layout.face_colors = layout.face_colors || color_count > 0;
  }
  return layout;
}

}  // namespace thicket::hybrid
