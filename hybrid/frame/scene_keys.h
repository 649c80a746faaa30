// The table of every scene-file key: its type, unit, allowed range and meaning. The scene reader
// (hybrid/frame/scene.cpp) looks every key it reads up here and applies the range checked here,
// so the table cannot drift from the reader; the JSON Schema (data/scene.schema.json), the key
// reference in hybrid/frame/scene_file.md and `thicket scene` are all generated from it.
//
// A key's path pattern is its JSON path with array indices left out (`objects[].scale`); keys of
// one generator type carry the type in brackets (`objects[].generator(rock).radius`). An object's
// own "simplification" section has the scene section's keys and is read through them.
#pragma once

#include <array>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace thicket::hybrid {

enum class KeyType {
  boolean,
  integer,
  number,
  string,
  vec3,       // [x, y, z]
  section,    // an object of further keys
  list,       // an array of objects of further keys (the pattern's children end in "[]")
  shutter,    // [open, close]
  transform,  // 12 numbers, a row-major 3x4 matrix
  scale,      // a number or [x, y, z]
};

struct SceneKey {
  const char* path = "";
  KeyType type = KeyType::number;
  const char* unit = "";
  const char* meaning = "";
  // Inclusive bounds, checked by the reader on every number given (each of a vec3's); infinite
  // for none. range_error is the reader's message when a value is outside them.
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  const char* range_error = "";
  const char* choices = "";       // a string's allowed values, "|"-separated ("" for any)
  const char* default_note = "";  // the default in words when no value of the default scene is it
  // The rules between keys below are the reader's own code (its messages say more than a
  // table could); the schema and the reference state them from here, and a test checks that
  // the reader and the schema reject the same scenes.
  bool required = false;
  const char* one_of = "";    // the siblings of which exactly one is given ("mesh|elements|...")
  const char* excludes = "";  // siblings that cannot be given with it ("position|rotation|scale")
  const char* same_as = "";   // a section with another section's keys ("simplification")

  constexpr SceneKey in(double lo, double hi, const char* error) const {
    SceneKey k = *this;
    k.min = lo, k.max = hi, k.range_error = error;
    return k;
  }
  constexpr SceneKey one_of_values(const char* values) const {
    SceneKey k = *this;
    k.choices = values;
    return k;
  }
  constexpr SceneKey by_default(const char* note) const {
    SceneKey k = *this;
    k.default_note = note;
    return k;
  }
  constexpr SceneKey must_be_given() const {
    SceneKey k = *this;
    k.required = true;
    return k;
  }
  constexpr SceneKey exactly_one_of(const char* siblings) const {
    SceneKey k = *this;
    k.one_of = siblings;
    return k;
  }
  constexpr SceneKey not_with(const char* siblings) const {
    SceneKey k = *this;
    k.excludes = siblings;
    return k;
  }
  constexpr SceneKey keys_of(const char* section) const {
    SceneKey k = *this;
    k.same_as = section;
    return k;
  }
  bool has_range() const {
    return min > -std::numeric_limits<double>::infinity() ||
           max < std::numeric_limits<double>::infinity();
  }
  std::vector<std::string> choice_list() const;
};

// Every key, sections before their keys, in the order of the reference.
const std::vector<SceneKey>& scene_keys();

// The key at a path pattern. A pattern that is not in the table is a programming error (the
// reader asked for a key the table does not document): throws std::logic_error.
const SceneKey& scene_key(const std::string& pattern);

// "must be \"a\", \"b\" or \"c\" (got \"x\")": the reader's message for a string not among a
// key's choices.
std::string choice_error(const SceneKey& key, const std::string& got);

// A key's default: its value in a default-constructed scene (one object of each kind, serialised
// by the code that writes scene files); null for sections, lists, keys that must be given and
// keys whose default the table states in words (default_note).
nlohmann::json key_default(const SceneKey& key);

// An instance's placement keys before they are composed into its transform.
struct InstancePlacement {
  std::array<float, 3> position{0, 0, 0};
  std::array<float, 3> rotation{0, 0, 0};  // degrees about x, then y, then z
  std::array<float, 3> scale{1, 1, 1};
};

// The JSON Schema (draft 2020-12) of scene files (data/scene.schema.json).
nlohmann::json scene_schema();

// The key reference: a Markdown table of every key with its type, unit, range, default and
// meaning (the generated section of hybrid/frame/scene_file.md).
std::string scene_keys_markdown();

}  // namespace thicket::hybrid
