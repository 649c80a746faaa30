// The structure check that runs before CGAL's OFF reader (off_check in
// detail/mesh_import_formats.h). CGAL's reader answers a malformed file with `false` only, sizes
// its arrays from the header's counts and casts colour values to bytes unchecked; this pass finds
// the first problem with its line number first, so that CGAL only ever reads a well-formed file.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "hybrid/input_error.h"
#include "hybrid/io/detail/mesh_import_formats.h"

namespace thicket::hybrid {
namespace {

// The colour forms read: 3 or 4 values (RGB[A]: all integral means bytes 0..255, else floats
// 0..1, times 255). CGAL::File_scanner_OFF's third form, 1 value indexing its colour map, is
// refused: its scanner overran a buffer reading it (found by fuzz_off).
bool valid_color(const std::vector<double>& values, size_t first, size_t count) {
  if (count == 0) return true;
  if (count < 3 || count > 4) return false;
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
  std::ifstream in(path, std::ios::binary);  // byte offsets are the bytes read
  if (!in) throw InputError(path + ": cannot open the file");
  const auto file_size = std::filesystem::file_size(path);
  size_t line_number = 0;
  std::string line;
  // The offset of the line just read, counted rather than asked of the stream: tellg() is a
  // system call (lseek) on every line, 78,000 of them and a third of the time of a one-off
  // `thicket simplify` on a 52,000-face mesh.
  size_t line_start = 0, next_start = 0;
  auto next_line = [&](std::istringstream& tokens) {
    while (std::getline(in, line)) {
      line_start = next_start;
      next_start += line.size() + (in.eof() ? 0 : 1);  // and its '\n', unless it ended the file
      ++line_number;
      if (line.find('\0') != std::string::npos) {
        throw InputError(path + ":" + std::to_string(line_number) +
                         ": a NUL byte in a text OFF file (binary OFF is not supported)");
      }
      const size_t hash = line.find('#');
      if (hash != std::string::npos) {
        // Whole-line comments only: CGAL's scanner reads a '#' after values differently from
        // this check (found by fuzz_off).
        if (line.find_first_not_of(" \t\r") < hash) {
          throw InputError(path + ":" + std::to_string(line_number) +
                           ": a comment after values (comments must start their line)");
        }
        line.resize(hash);
      }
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
  // The numbers on the current line. Anything else on it is refused: CGAL's scanner reads a
  // token that only starts with a number ("2\377") differently from this check, and overran a
  // buffer on one such face line (found by fuzz_off).
  auto numbers = [&](std::istringstream& tokens) {
    std::vector<double> values;
    std::string token;
    while (tokens >> token) {
      char* end = nullptr;
      const double d = std::strtod(token.c_str(), &end);
      if (end != token.c_str() + token.size() || token.empty()) {
        throw fail("'" + token.substr(0, 40) + "' is not a number");
      }
      values.push_back(d);
    }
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
  layout.header_offset = line_start + line.find(header);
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
    // Only counts may follow the header on its line: CGAL's header reader takes any word there
    // for a keyword, and one that starts with BINARY (as "BINARY\xcc...") switches it to binary
    // counts, read from the text's bytes (found by fuzz_off: a 4 GB allocation).
    std::istringstream rest(line.substr(line.find(header) + header.size()));
    std::string word;
    if (rest >> word) {
      if (word.compare(0, 6, "BINARY") == 0) throw fail("binary OFF is not supported");
      char* end = nullptr;
      std::strtoll(word.c_str(), &end, 10);
      if (end != word.c_str() + word.size()) {
        throw fail("unexpected '" + word.substr(0, 40) + "' after the " + header + " header");
      }
    }
  }
  long long nv = -1, nf = -1, ne = 0;
  if (!(tokens >> nv)) {  // counts may follow the header on the same line
    if (!next_line(tokens)) throw fail("missing vertex and face counts");
    tokens >> nv;
  }
  if (!(tokens >> nf)) throw fail("missing the face count");
  // The edge count is required: CGAL's header reader reads it with >>, across the line end, and a
  // file without one has its first coordinate taken for it and every vertex line shifted by one
  // value (found by fuzz_off: the shifted line overran the scanner's colour read).
  if (!(tokens >> ne)) throw fail("missing the edge count (the counts line is: vertices faces edges)");
  {
    // Nothing after the counts: CGAL and this check must agree on where the vertices start.
    std::string extra;
    if (tokens.clear(), tokens >> extra) {
      throw fail("unexpected '" + extra.substr(0, 40) + "' after the vertex, face and edge counts");
    }
  }
  // Each vertex needs at least 6 bytes ("0 0 0\n") and each face 8: counts beyond what the file
  // can hold are rejected before CGAL allocates anything from them.
  if (nv < 0 || nf < 0 || static_cast<unsigned long long>(nv) * 6 > file_size ||
      static_cast<unsigned long long>(nf) * 8 > file_size) {
    throw fail("counts " + std::to_string(nv) + " vertices, " + std::to_string(nf) +
               " faces do not fit in a file of " + std::to_string(file_size) + " bytes");
  }
  const size_t attributes = (layout.normals ? 3 : 0) + (layout.textures ? 2 : 0);
  size_t vertex_values = 0, face_color_values = 0;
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
    // Numbers past the header's layout are refused: CGAL's scanner reads them as it sees fit
    // (a colour under a header without C, among others) and overran buffers on such lines
    // (found by fuzz_off).
    if (!layout.colors && values.size() > 3 + attributes) {
      throw fail("a vertex line has more values than the header '" + header +
                 "' lays out (use COFF for vertex colours)");
    }
    if (!valid_color(values, 3 + (layout.normals ? 3 : 0), color_count)) {
      throw fail("vertex colour must be 3 or 4 values in 0..255 or 0..1");
    }
    if (layout.colors && color_count == 0) {
      // A C header promises a colour on every vertex line; CGAL's scanner reads one regardless
      // and overran a buffer on a line without (found by fuzz_off).
      throw fail("a vertex without the colour the header '" + header + "' promises");
    }
    if (v == 0) layout.vertex_colors = color_count > 0;
    if (layout.vertex_colors != (color_count > 0)) {
      throw fail("some vertices have a colour and others not");
    }
    // One layout for every vertex line: CGAL reads each vertex as the first one is laid out,
    // and overran a buffer on lines of other lengths (found by fuzz_off).
    if (v == 0) vertex_values = values.size();
    if (values.size() != vertex_values) {
      throw fail("a vertex line has " + std::to_string(values.size()) + " values, the first " +
                 std::to_string(vertex_values));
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
        std::ostringstream index;  // as read: it need not fit an integer
        index << values[k];
        throw fail("vertex index " + index.str() + " out of range");
      }
    }
    const size_t color_count = values.size() - count - 1;
    if (!valid_color(values, count + 1, color_count)) {
      throw fail("face colour must be 3 or 4 values in 0..255 or 0..1");
    }
    // All faces or none: CGAL decides from the first face whether faces carry colours, and
    // overran a buffer reading a face without one after a face with one (found by fuzz_off).
    if (color_count > 0 && !layout.colors) {
      // CGAL reads face colours only under a COFF header, and its scanner overran a buffer on a
      // plain OFF read as COFF (found by fuzz_off): such a file is refused, not guessed at.
      throw fail("a face colour under the header '" + header + "' (face colours need COFF)");
    }
    if (f == 0) layout.face_colors = color_count > 0, face_color_values = color_count;
    if (color_count != face_color_values) {
      throw fail("some faces have a colour of " + std::to_string(color_count) +
                 " values and the first of " + std::to_string(face_color_values));
    }
  }
  {
    // Nothing after the last face: CGAL's scanner misread such files (found by fuzz_off).
    std::istringstream rest;
    if (next_line(rest)) throw fail("content after the last of " + std::to_string(nf) + " faces");
  }
  return layout;
}

}  // namespace thicket::hybrid
