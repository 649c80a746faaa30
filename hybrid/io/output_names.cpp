#include "hybrid/io/output_names.h"

#include <algorithm>
#include <cctype>

namespace thicket::hybrid {
namespace {

constexpr size_t kMaxStemBytes = 200;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string sanitised(const std::string& name) {
  std::string stem;
  for (unsigned char c : name) {
    const bool kept = std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == ' ';
    stem.push_back(kept ? static_cast<char>(c) : '_');
  }
  if (stem.size() > kMaxStemBytes) stem.resize(kMaxStemBytes);
  if (stem.empty()) stem = "object";
  if (stem[0] == '.') stem[0] = '_';
  return stem;
}

}  // namespace

std::string OutputNames::stem_for(const std::string& name) {
  const std::string base = sanitised(name);
  std::string stem = base;
  for (int k = 2; given_.count(lower(stem)) > 0; ++k) stem = base + "-" + std::to_string(k);
  given_.insert(lower(stem));
  return stem;
}

}  // namespace thicket::hybrid
