#include "hybrid/frame/scene_overrides.h"

#include <algorithm>
#include <cctype>
#include <iterator>
#include <filesystem>
#include <fstream>
#include <set>
#include <vector>

#include "hybrid/diagnostics.h"
#include "hybrid/frame/scene_json.h"
#include "hybrid/input_error.h"

namespace thicket::hybrid {
namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::string& assignment, const std::string& what) {
  throw InputError("--set " + assignment + ": " + what);
}

// Walks one step ("name" or "name[3]") down from `at`, creating an object for a missing name.
json* step(json* at, const std::string& part, const std::string& assignment) {
  const size_t bracket = part.find('[');
  const std::string key = part.substr(0, bracket);
  if (key.empty()) bad(assignment, "empty key in the path");
  if (!at->is_object()) bad(assignment, "'" + key + "' is inside something that is not an object");
  at = &(*at)[key];
  size_t open = bracket;
  while (open != std::string::npos) {
    const size_t close = part.find(']', open);
    const std::string index = part.substr(open + 1, close == std::string::npos ? 0 : close - open - 1);
    if (close == std::string::npos || index.empty() ||
        index.find_first_not_of("0123456789") != std::string::npos) {
      bad(assignment, "expected [index] after '" + key + "'");
    }
    const size_t i = std::stoul(index);
    if (!at->is_array() || i >= at->size()) {
      bad(assignment, key + "[" + index + "] is not an element of the scene's array");
    }
    at = &(*at)[i];
    open = part.find('[', close);
  }
  return at;
}

// Keys a scene may hold that change nothing, said once per run rather than silently ignored.
void note_ineffective_keys(const json& scene, const std::string& path) {
  if (!scene.is_object() || !scene.contains("objects") || !scene["objects"].is_array()) return;
  const json& objects = scene["objects"];
  for (size_t i = 0; i < objects.size(); ++i) {
    const json& o = objects[i];
    // The default grey is what a written scene (to_json) says for every object.
    if (o.is_object() && o.contains("color") && o.contains("generator") &&
        o["color"] != json::array({0.5, 0.5, 0.5})) {
      note(path + ": objects[" + std::to_string(i) +
           "].color has no effect: a generator colours what it generates");
    }
  }
}

}  // namespace

void apply_override(json& scene, const std::string& assignment) {
  const size_t equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) bad(assignment, "expected KEY.PATH=VALUE");
  const std::string path = assignment.substr(0, equals);
  const std::string text = assignment.substr(equals + 1);
  json value = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) value = text;  // a bare word is a string
  json* at = &scene;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    at = step(at, path.substr(start, dot == std::string::npos ? std::string::npos : dot - start),
              assignment);
    if (dot == std::string::npos) break;
    if (at->is_null()) *at = json::object();
    start = dot + 1;
  }
  *at = value;
}

json read_scene_json(const std::string& path) {
  std::error_code error;
  if (std::filesystem::exists(path, error) && !std::filesystem::is_regular_file(path, error)) {
    throw InputError(path + ": not a regular file (a FIFO or device would block the read)");
  }
  std::ifstream file(path);
  if (!file) throw InputError(path + ": cannot open the scene file");
  const std::string in((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  // Duplicate keys are refused (nlohmann keeps the last silently): each object's keys so far,
  // innermost last.
  std::vector<std::set<std::string>> keys;
  std::string duplicate;
  const json::parser_callback_t check = [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) keys.emplace_back();
    if (event == json::parse_event_t::object_end) keys.pop_back();
    if (event == json::parse_event_t::key && !keys.empty() &&
        !keys.back().insert(parsed.get<std::string>()).second && duplicate.empty()) {
      duplicate = parsed.get<std::string>();
    }
    return true;
  };
  json j;
  try {
    j = json::parse(in, check);
  } catch (const json::parse_error& e) {
    throw InputError(path + ": " + e.what());  // nlohmann's message has the line and column
  } catch (const json::exception& e) {
    // A number beyond a double (1e400): nlohmann names the text, not where it is.
    const std::string what = e.what();
    const size_t open = what.find('\''), close = what.rfind('\'');
    const std::string token = open < close ? what.substr(open + 1, close - open - 1) : "";
    const size_t at = token.empty() ? std::string::npos : in.find(token);
    const std::string line =
        at == std::string::npos ? "" : ":" + std::to_string(1 + std::count(in.begin(), in.begin() + at, '\n'));
    throw InputError(path + line + ": " + (token.empty() ? what : "the number " + token +
                                                              " is beyond a double's range"));
  }
  if (!duplicate.empty()) throw InputError(path + ": the key '" + duplicate + "' is given twice");
  return j;
}

SceneDescription load_scene(const std::string& path, const std::vector<std::string>& assignments,
                            bool* camera_given) {
  json j = read_scene_json(path);
  if (!j.is_object() && !assignments.empty()) throw InputError(path + ": the top level must be an object");
  for (const std::string& a : assignments) apply_override(j, a);
  if (camera_given) *camera_given = j.is_object() && j.contains("camera");
  note_ineffective_keys(j, path);
  const auto folder = std::filesystem::path(path).parent_path().string();
  return parse_scene(j, path, folder.empty() ? "." : folder);
}

}  // namespace thicket::hybrid
