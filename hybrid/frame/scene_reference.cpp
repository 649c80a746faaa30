// What is generated from the key table (scene_keys.h): defaults, the JSON Schema, the Markdown
// key reference.
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "hybrid/frame/scene.h"
#include "hybrid/frame/scene_json.h"
#include "hybrid/frame/scene_keys.h"

namespace thicket::hybrid {
namespace {

using nlohmann::json;

std::string parent_of(const std::string& path) {
  const size_t dot = path.rfind('.');
  return dot == std::string::npos ? "" : path.substr(0, dot);
}
std::string name_in_parent(const std::string& path) {
  const size_t dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

std::vector<std::string> split_names(const std::string& names) {
  std::vector<std::string> parts;
  std::stringstream in(names);
  for (std::string part; std::getline(in, part, '|');) parts.push_back(part);
  return parts;
}

std::vector<const SceneKey*> children_of(const std::string& prefix) {
  std::vector<const SceneKey*> children;
  for (const SceneKey& k : scene_keys()) {
    if (parent_of(k.path) == prefix) children.push_back(&k);
  }
  return children;
}

// A scene of default-constructed settings with one object of each kind, one camera key and one
// instance: serialised by resolved_json, every key's default is a value in it.
json defaults_document() {
  SceneDescription scene;
  const ObjectSource sources[] = {SagebrushSettings{}, TerrainSettings{}, RockSettings{},
                                  GrassSettings{}, FurballSettings{}};
  for (const ObjectSource& source : sources) {
    ObjectDescription object;
    object.source = source;
    scene.objects.push_back(object);
  }
  scene.camera_path.push_back(CameraKey{});
  scene.instances.push_back(InstanceDescription{});
  json document = resolved_json(scene);
  // The placement keys are composed into a transform when read: their defaults are the
  // placement's own, beside the transform's.
  const InstancePlacement placement;
  json& instance = document["instances"][0];
  instance["position"] = placement.position;
  instance["rotation"] = placement.rotation;
  instance["scale"] = placement.scale;
  return document;
}

// "generator(rock)" -> {"generator", "rock"}; "objects[]" -> {"objects[]", ""}.
std::pair<std::string, std::string> split_variant(const std::string& part) {
  const size_t open = part.find('(');
  if (open == std::string::npos) return {part, ""};
  return {part.substr(0, open), part.substr(open + 1, part.size() - open - 2)};
}

// The entry of a list that the next part of a pattern describes: the one whose generator is of
// the variant's type, or the first.
const json* entry_for(const json& list, const std::string& next_part) {
  if (!list.is_array() || list.empty()) return nullptr;
  const auto [name, variant] = split_variant(next_part);
  if (variant.empty()) return &list[0];
  for (const json& entry : list) {
    if (entry.contains(name) && entry[name].value("type", "") == variant) return &entry;
  }
  return nullptr;
}

const json* find_value(const json& document, const std::string& pattern) {
  std::vector<std::string> parts;
  std::stringstream in(pattern);
  for (std::string part; std::getline(in, part, '.');) parts.push_back(part);
  const json* at = &document;
  for (size_t i = 0; i < parts.size() && at != nullptr; ++i) {
    std::string name = split_variant(parts[i]).first;
    const bool list = name.size() > 2 && name.compare(name.size() - 2, 2, "[]") == 0;
    if (list) name.resize(name.size() - 2);
    if (!at->is_object() || !at->contains(name)) return nullptr;
    at = &(*at)[name];
    if (list) at = entry_for(*at, i + 1 < parts.size() ? parts[i + 1] : "");
  }
  return at;
}

// 1e+30 -> 1e30, 4e+08 -> 4e8.
std::string number_text(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  std::string s = text;
  const size_t e = s.find('e');
  if (e != std::string::npos) s = s.substr(0, e) + "e" + std::to_string(std::atoi(&s[e + 1]));
  return s;
}

json vector_schema(size_t size, const SceneKey& k) {
  json item = {{"type", "number"}};
  if (k.min > -std::numeric_limits<double>::infinity()) item["minimum"] = k.min;
  if (k.max < std::numeric_limits<double>::infinity()) item["maximum"] = k.max;
  return {{"type", "array"}, {"items", item}, {"minItems", size}, {"maxItems", size}};
}

json section_schema(const std::string& prefix);

json value_schema(const SceneKey& k) {
  json s;
  switch (k.type) {
    case KeyType::boolean:
      s = {{"type", "boolean"}};
      break;
    case KeyType::integer:
      s = {{"type", "integer"}};
      break;
    case KeyType::number:
      s = {{"type", "number"}};
      break;
    case KeyType::string:
      s = {{"type", "string"}};
      break;
    case KeyType::vec3:
      return vector_schema(3, k);
    case KeyType::shutter:
      return vector_schema(2, k);
    case KeyType::transform:
      return vector_schema(12, k);
    case KeyType::scale:
      return {{"anyOf", json::array({{{"type", "number"}}, vector_schema(3, k)})}};
    case KeyType::section:
      return section_schema(*k.same_as ? k.same_as : k.path);
    case KeyType::list:
      return {{"type", "array"},
              {"items", section_schema(std::string(k.path) + "[]")},
              {"minItems", k.min > 0 ? k.min : 0}};
  }
  if (k.min > -std::numeric_limits<double>::infinity()) s["minimum"] = k.min;
  if (k.max < std::numeric_limits<double>::infinity()) s["maximum"] = k.max;
  if (*k.choices) s["enum"] = k.choice_list();
  return s;
}

std::string description_of(const SceneKey& k) {
  std::string text = k.meaning;
  if (*k.unit) text += " (" + std::string(k.unit) + ")";
  if (*k.default_note) text += "; default: " + std::string(k.default_note);
  return text;
}

json key_schema(const SceneKey& k) {
  json s = value_schema(k);
  s["description"] = description_of(k);
  const json value = key_default(k);
  if (!value.is_null()) s["default"] = value;
  return s;
}

// The constraints between a section's keys: exactly one of a group, keys that exclude others.
void add_constraints(const std::vector<const SceneKey*>& children, json& s) {
  json all = json::array();
  for (const SceneKey* k : children) {
    if (*k->one_of) {
      json one_of = json::array();
      for (const std::string& name : split_names(k->one_of)) {
        one_of.push_back({{"required", json::array({name})}});
      }
      s["oneOf"] = one_of;
    }
    for (const std::string& other : split_names(k->excludes)) {
      all.push_back({{"not", {{"required", json::array({name_in_parent(k->path), other})}}}});
    }
  }
  if (!all.empty()) s["allOf"] = all;
}

json section_schema(const std::string& prefix) {
  const std::vector<const SceneKey*> children = children_of(prefix);
  json s = {{"type", "object"}, {"properties", json::object()}};
  json required = json::array();
  std::vector<std::string> variants;
  for (const SceneKey* k : children) {
    const std::string name = name_in_parent(k->path);
    s["properties"][name] = key_schema(*k);
    if (k->required) required.push_back(name);
    if (name == "type") variants = k->choice_list();
  }
  if (!required.empty()) s["required"] = required;
  add_constraints(children, s);
  if (variants.empty() || children_of(prefix + "(" + variants[0] + ")").empty()) {
    s["additionalProperties"] = false;
    return s;
  }
  // A section whose keys depend on its type: each type's keys in a closed schema of their own.
  json cases = json::array();
  for (const std::string& variant : variants) {
    json then = section_schema(prefix + "(" + variant + ")");
    then["properties"]["type"] = {{"const", variant}};
    cases.push_back({{"if", {{"properties", {{"type", {{"const", variant}}}}}}}, {"then", then}});
  }
  for (json& c : cases) s["allOf"].push_back(std::move(c));
  return s;
}

std::string type_text(KeyType type) {
  switch (type) {
    case KeyType::boolean:
      return "boolean";
    case KeyType::integer:
      return "integer";
    case KeyType::number:
      return "number";
    case KeyType::string:
      return "string";
    case KeyType::vec3:
      return "[x, y, z]";
    case KeyType::section:
      return "object";
    case KeyType::list:
      return "array of objects";
    case KeyType::shutter:
      return "[open, close]";
    case KeyType::transform:
      return "12 numbers";
    case KeyType::scale:
      return "number or [x, y, z]";
  }
  return "";
}

std::string range_text(const SceneKey& k) {
  if (*k.choices) {
    std::string text;
    for (const std::string& choice : k.choice_list()) {
      text += (text.empty() ? "`\"" : ", `\"") + choice + "\"`";
    }
    return text;
  }
  if (k.type == KeyType::list) return k.min > 0 ? "at least " + number_text(k.min) + " entry" : "";
  if (k.type == KeyType::boolean || k.type == KeyType::section) return "";
  const bool low = k.min > -std::numeric_limits<double>::infinity();
  const bool high = k.max < std::numeric_limits<double>::infinity();
  if (low && high) return "[" + number_text(k.min) + ", " + number_text(k.max) + "]";
  if (low) return "≥ " + number_text(k.min);
  if (high) return "≤ " + number_text(k.max);
  return "any";
}

// JSON as a reader would write it by hand: [0.0, 0.0, 5.0] rather than [0.0,0.0,5.0].
std::string value_text(const json& value) {
  if (!value.is_array()) return value.dump();
  std::string text = "[";
  for (size_t i = 0; i < value.size(); ++i) text += (i ? ", " : "") + value[i].dump();
  return text + "]";
}

// What the meaning column adds to a key's meaning: whether it must be given, and with what not.
std::string notes_text(const SceneKey& k) {
  std::string text;
  const auto names = [](const char* list) {
    std::string joined;
    for (const std::string& name : split_names(list)) {
      joined += (joined.empty() ? "`" : ", `") + name + "`";
    }
    return joined;
  };
  if (k.required) text += " (required)";
  if (*k.one_of) text += " (exactly one of " + names(k.one_of) + ")";
  if (*k.excludes) text += " (not with " + names(k.excludes) + ")";
  return text;
}

std::string default_text(const SceneKey& k) {
  if (*k.default_note) return k.default_note;
  if (k.required) return "none: required";
  const json value = key_default(k);
  return value.is_null() ? "" : "`" + value_text(value) + "`";
}

}  // namespace

json key_default(const SceneKey& key) {
  if (*key.default_note || key.required || key.type == KeyType::section ||
      key.type == KeyType::list) {
    return {};
  }
  static const json document = defaults_document();
  const json* value = find_value(document, key.path);
  return value == nullptr ? json() : *value;
}

json scene_schema() {
  json schema = section_schema("");
  schema["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  schema["title"] = "thicket scene file";
  schema["description"] =
      "Generated by `thicket scene --schema` from the key table the scene reader uses "
      "(hybrid/frame/scene_keys.cpp); hybrid/frame/scene_file.md describes the format.";
  return schema;
}

std::string scene_keys_markdown() {
  std::string text =
      "| key | type | unit | range | default | meaning |\n"
      "|---|---|---|---|---|---|\n";
  for (const SceneKey& k : scene_keys()) {
    text += "| `" + std::string(k.path) + "` | " + type_text(k.type) + " | " + k.unit + " | " +
            range_text(k) + " | " + default_text(k) + " | " + k.meaning + notes_text(k) + " |\n";
  }
  return text;
}

}  // namespace thicket::hybrid
