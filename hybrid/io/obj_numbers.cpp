#include "hybrid/io/obj_numbers.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "hybrid/input_error.h"

namespace thicket::hybrid {
namespace {

// A material library larger than this is not one: refused before it is read.
constexpr std::uintmax_t kMaxMaterialLibraryBytes = 256ull << 20;

bool finite_number(const std::string& token) {
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(token.c_str(), &end);
  return end != token.c_str() && *end == '\0' && errno != ERANGE && std::isfinite(x);
}

struct Counts {
  long long v = 0, vt = 0, vn = 0;
};

// "7", "7/3", "7//2", "-1/-1/-1": each present index a non-zero integer within its counts.
std::string bad_face_corner(const std::string& corner, const Counts& counts) {
  const long long limits[3] = {counts.v, counts.vt, counts.vn};
  const char* names[3] = {"vertex", "texture coordinate", "normal"};
  size_t start = 0;
  for (int part = 0; part < 3 && start <= corner.size(); ++part) {
    const size_t slash = corner.find('/', start);
    const std::string text = corner.substr(start, slash == std::string::npos ? slash : slash - start);
    start = slash == std::string::npos ? corner.size() + 1 : slash + 1;
    if (text.empty() && part > 0) continue;
    errno = 0;
    char* end = nullptr;
    const long long i = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || errno == ERANGE) {
      return "face index '" + text + "' is not an integer";
    }
    const long long count = limits[part];
    if (i == 0 || i > count || i < -count) {
      return std::string(names[part]) + " index " + text + " is outside the " +
             std::to_string(count) + " defined";
    }
  }
  return "";
}

void check_material_library(const std::string& obj, const std::string& name, size_t line) {
  const std::filesystem::path file = std::filesystem::path(obj).parent_path() / name;
  std::error_code error;
  if (!std::filesystem::exists(file, error)) return;  // tinyobjloader warns; materials default
  if (!std::filesystem::is_regular_file(file, error)) {
    throw InputError(obj + ":" + std::to_string(line) + ": mtllib " + name +
                     " is not a regular file");
  }
  if (std::filesystem::file_size(file, error) > kMaxMaterialLibraryBytes) {
    throw InputError(obj + ":" + std::to_string(line) + ": mtllib " + name +
                     " is larger than 256 MiB");
  }
}

}  // namespace

bool check_obj_numbers(const std::string& path, std::vector<uint32_t>* face_corners) {
  std::ifstream in(path);
  bool all_colored = true;
  std::string text, keyword, token;
  Counts counts;
  std::vector<std::pair<size_t, std::string>> faces;  // checked once every count is known
  for (size_t line = 1; std::getline(in, text); ++line) {
    std::istringstream tokens(text);
    if (!(tokens >> keyword)) continue;
    if (keyword == "v" || keyword == "vn" || keyword == "vt") {
      int numbers = 0;
      while (tokens >> token) {
        if (!finite_number(token)) {
          throw InputError(path + ":" + std::to_string(line) + ": '" + token +
                           "' is not a finite number");
        }
        ++numbers;
      }
      if (keyword == "v") all_colored = all_colored && numbers >= 6;
      (keyword == "v" ? counts.v : keyword == "vn" ? counts.vn : counts.vt) += 1;
    } else if (keyword == "f" || keyword == "l" || keyword == "p") {
      faces.emplace_back(line, text);
    } else if (keyword == "mtllib") {
      while (tokens >> token) check_material_library(path, token, line);
    }
  }
  if (face_corners) face_corners->clear();
  for (const auto& [line, face] : faces) {
    std::istringstream tokens(face);
    tokens >> keyword;
    uint32_t corners = 0;
    while (tokens >> token) {
      const std::string problem = bad_face_corner(token, counts);
      if (!problem.empty()) throw InputError(path + ":" + std::to_string(line) + ": " + problem);
      ++corners;
    }
    if (face_corners && keyword == "f" && corners >= 3) face_corners->push_back(corners);
  }
  return all_colored && counts.v > 0;
}

}  // namespace thicket::hybrid
