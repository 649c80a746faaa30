// A JSON Schema validator for the subset of keywords data/scene.schema.json uses, so that the
// tests can check scene files against the schema without a new dependency. A keyword outside the
// subset is an error, not ignored: the schema cannot say more than these tests check.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

namespace thicket::test {

// The first way `value` breaks `schema`, with the JSON path where ("" when it is valid).
inline std::string schema_problem(const nlohmann::json& schema, const nlohmann::json& value,
                                  const std::string& path = "");

namespace detail {

using nlohmann::json;

inline bool has_type(const json& value, const std::string& type) {
  if (type == "object") return value.is_object();
  if (type == "array") return value.is_array();
  if (type == "boolean") return value.is_boolean();
  if (type == "string") return value.is_string();
  if (type == "number") return value.is_number();
  // JSON Schema: an integer is a number without a fractional part (1.0 is one).
  if (type == "integer") {
    return value.is_number_integer() ||
           (value.is_number_float() && std::floor(value.get<double>()) == value.get<double>());
  }
  throw std::logic_error("schema: unknown type " + type);
}

inline std::string check_object(const json& schema, const json& value, const std::string& path) {
  if (!value.is_object()) return "";
  for (const json& name : schema.value("required", json::array())) {
    if (!value.contains(name.get<std::string>())) {
      return path + ": '" + name.get<std::string>() + "' is required";
    }
  }
  const json properties = schema.value("properties", json::object());
  for (const auto& item : value.items()) {
    const std::string at = path.empty() ? item.key() : path + "." + item.key();
    if (properties.contains(item.key())) {
      const std::string problem = schema_problem(properties[item.key()], item.value(), at);
      if (!problem.empty()) return problem;
    } else if (schema.contains("additionalProperties") && !schema["additionalProperties"]) {
      return at + ": not allowed";
    }
  }
  return "";
}

inline std::string check_array(const json& schema, const json& value, const std::string& path) {
  if (!value.is_array()) return "";
  if (schema.contains("minItems") && value.size() < schema["minItems"].get<size_t>()) {
    return path + ": too few items";
  }
  if (schema.contains("maxItems") && value.size() > schema["maxItems"].get<size_t>()) {
    return path + ": too many items";
  }
  if (!schema.contains("items")) return "";
  for (size_t i = 0; i < value.size(); ++i) {
    const std::string problem =
        schema_problem(schema["items"], value[i], path + "[" + std::to_string(i) + "]");
    if (!problem.empty()) return problem;
  }
  return "";
}

inline std::string check_value(const json& schema, const json& value, const std::string& path) {
  if (schema.contains("type") && !has_type(value, schema["type"])) {
    return path + ": must be of type " + schema["type"].get<std::string>();
  }
  if (schema.contains("const") && value != schema["const"]) return path + ": must be the const";
  if (schema.contains("enum")) {
    const json& choices = schema["enum"];
    if (std::find(choices.begin(), choices.end(), value) == choices.end()) {
      return path + ": not one of the enum";
    }
  }
  if (value.is_number()) {
    const double x = value.get<double>();
    if (schema.contains("minimum") && x < schema["minimum"].get<double>()) {
      return path + ": below the minimum";
    }
    if (schema.contains("maximum") && x > schema["maximum"].get<double>()) {
      return path + ": above the maximum";
    }
  }
  return "";
}

inline std::string check_combinations(const json& schema, const json& value,
                                      const std::string& path) {
  for (const json& part : schema.value("allOf", json::array())) {
    const std::string problem = schema_problem(part, value, path);
    if (!problem.empty()) return problem;
  }
  if (schema.contains("anyOf")) {
    bool any = false;
    for (const json& part : schema["anyOf"]) any = any || schema_problem(part, value, path).empty();
    if (!any) return path + ": matches none of anyOf";
  }
  if (schema.contains("oneOf")) {
    int matches = 0;
    for (const json& part : schema["oneOf"]) matches += schema_problem(part, value, path).empty();
    if (matches != 1) return path + ": matches " + std::to_string(matches) + " of oneOf, not 1";
  }
  if (schema.contains("not") && schema_problem(schema["not"], value, path).empty()) {
    return path + ": matches what 'not' excludes";
  }
  if (schema.contains("if") && schema_problem(schema["if"], value, path).empty() &&
      schema.contains("then")) {
    return schema_problem(schema["then"], value, path);
  }
  return "";
}

}  // namespace detail

inline std::string schema_problem(const nlohmann::json& schema, const nlohmann::json& value,
                                  const std::string& path) {
  static const std::set<std::string> known = {
      "$schema", "title",      "description", "default",
      "type",    "properties", "required",    "additionalProperties",
      "items",   "minItems",   "maxItems",    "minimum",
      "maximum", "enum",       "const",       "allOf",
      "anyOf",   "oneOf",      "not",         "if",
      "then"};
  for (const auto& item : schema.items()) {
    if (!known.count(item.key())) throw std::logic_error("schema: unsupported " + item.key());
  }
  for (auto check : {detail::check_value, detail::check_object, detail::check_array,
                     detail::check_combinations}) {
    const std::string problem = check(schema, value, path);
    if (!problem.empty()) return problem;
  }
  return "";
}

}  // namespace thicket::test
