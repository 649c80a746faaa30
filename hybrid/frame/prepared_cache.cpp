// The prepared-object file (.thkobj), little-endian as the machine is (a cache is read by the
// machines of one cluster; another byte order would be another build, hence another key):
//   char[8] "THKPOBJ2", u64 key bytes, key, u64 header bytes, header (JSON: names, reasons,
//   counts and scalars; strings as their bytes read as Latin-1), then each array as u64 bytes and
//   its bytes, in the order of put_arrays, then u64 checksum (stochastic::element_file_checksum) of
//   everything before it.
// An aggregate's elements are not in it: they go to an element file beside it (the same name,
// .thkelem; stochastic/element_file.h), which a render task maps and of which it reads only the
// prefix its plan keeps, as it reads a packed asset. Read into memory, the elements cost every
// task a copy of the whole aggregate in fresh pages, and its checksum, before the first ray
// (bench/tiles.md). The header names that file and what binds it to this one.
#include "hybrid/frame/prepared_cache.h"

#include <sys/stat.h>

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <type_traits>

#include "files/atomic_file.h"
#include "hybrid/frame/scene_json.h"
#include "hybrid/launcher/own_folder.h"
#include "stochastic/element_file.h"

namespace thicket::hybrid {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr char kMagic[8] = {'T', 'H', 'K', 'P', 'O', 'B', 'J', '2'};
// A mesh's folder is stamped file by file (a .mtl, textures); one larger than this is not
// worth stamping on every render and the object is imported as before.
constexpr size_t kMaxStampedFiles = 256;

// Size and modification time (ns) of a file: what changes when it is rewritten.
json stamp_of(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return nullptr;
  return json::array({static_cast<uint64_t>(st.st_size),
                      static_cast<int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec});
}

// The build of thicket that imports: thicket-engine's stamp, which thicket-render and
// thicket-simplify, built with it from the same sources and installed beside it, share (a render
// task in thicket-render reads what thicket prepare, in the engine, stored); a program of a
// library user, with no engine beside it, stamps itself.
json build_stamp() {
  const json engine = stamp_of(own_folder() + "/thicket-engine");
  return engine.is_null() ? stamp_of("/proc/self/exe") : engine;
}

// Every regular file beside `path`, stamped; null when there are too many to stamp.
json folder_stamps(const std::string& path) {
  json stamps = json::object();
  std::error_code error;
  const fs::path folder = fs::absolute(path).parent_path();
  for (const auto& entry : fs::directory_iterator(folder, error)) {
    if (!entry.is_regular_file(error)) continue;
    if (stamps.size() >= kMaxStampedFiles) return nullptr;
    stamps[entry.path().filename().string()] = stamp_of(entry.path().string());
  }
  return error ? json(nullptr) : stamps;
}

// JSON text holds only UTF-8, and json::dump() throws on anything else, but a path, a file name
// or a material name is bytes (a Latin-1 name from an old exporter). Every string of the key and
// the header goes through the file as its bytes read as Latin-1 (each byte one code point): valid
// UTF-8 always, one to one, so two names never meet in one key, and undone on reading.
std::string latin1_to_utf8(const std::string& bytes) {
  std::string out;
  out.reserve(bytes.size());
  for (const char c : bytes) {
    const auto b = static_cast<unsigned char>(c);
    if (b < 0x80) {
      out += c;
    } else {
      out += static_cast<char>(0xC0 | (b >> 6));
      out += static_cast<char>(0x80 | (b & 0x3F));
    }
  }
  return out;
}

// The inverse; false when `text` holds a code point above U+00FF (not written by the above).
bool utf8_to_latin1(const std::string& text, std::string& bytes) {
  bytes.clear();
  for (size_t i = 0; i < text.size(); ++i) {
    const auto b = static_cast<unsigned char>(text[i]);
    if (b < 0x80) {
      bytes += text[i];
    } else if ((b == 0xC2 || b == 0xC3) && i + 1 < text.size()) {
      bytes +=
          static_cast<char>(((b & 0x03) << 6) | (static_cast<unsigned char>(text[++i]) & 0x3F));
    } else {
      return false;
    }
  }
  return true;
}

// `j` with every string and every object key mapped by `map`.
template <typename Map>
json map_strings(const json& j, Map&& map) {
  if (j.is_string()) return map(j.get<std::string>());
  if (j.is_array()) {
    json out = json::array();
    for (const json& e : j) out.push_back(map_strings(e, map));
    return out;
  }
  if (j.is_object()) {
    json out = json::object();
    for (auto it = j.begin(); it != j.end(); ++it)
      out[map(it.key())] = map_strings(it.value(), map);
    return out;
  }
  return j;
}

json as_latin1_text(const json& j) { return map_strings(j, latin1_to_utf8); }

json from_latin1_text(const json& j) {
  return map_strings(j, [](const std::string& text) {
    std::string bytes;
    if (!utf8_to_latin1(text, bytes)) throw std::invalid_argument("not a Latin-1 text");
    return bytes;
  });
}

template <typename T>
void put(std::string& out, const T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

template <typename T>
void put_array(std::string& out, const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  put(out, static_cast<uint64_t>(v.size() * sizeof(T)));
  if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

// Reads what put() and put_array() wrote; false at the first thing that does not fit.
class Reader {
 public:
  Reader(const std::string& bytes, size_t begin, size_t end) : b_(bytes), at_(begin), end_(end) {}
  template <typename T>
  bool get(T& value) {
    if (end_ - at_ < sizeof value) return false;
    std::memcpy(&value, b_.data() + at_, sizeof value);
    at_ += sizeof value;
    return true;
  }
  bool get_bytes(std::string& s) {
    uint64_t n = 0;
    if (!get(n) || end_ - at_ < n) return false;
    s.assign(b_.data() + at_, n);
    at_ += n;
    return true;
  }
  template <typename T>
  bool get_array(std::vector<T>& v) {
    uint64_t n = 0;
    if (!get(n) || end_ - at_ < n || n % sizeof(T) != 0) return false;
    v.resize(n / sizeof(T));
    if (n > 0) std::memcpy(v.data(), b_.data() + at_, n);
    at_ += n;
    return true;
  }
  bool done() const { return at_ == end_; }

 private:
  const std::string& b_;
  size_t at_, end_;
};

// The arrays of an object, in the file's order; one function for both ways, so they agree. The
// aggregate's own arrays are in its element file.
template <typename Visit>
bool arrays(Visit&& visit, PreparedObject& o) {
  meshlod::Mesh& m = o.mesh;
  stochastic::PatchBlend& p = o.patch_blend;
  return visit(m.positions) && visit(m.indices) && visit(m.vertex_colors) &&
         visit(m.vertex_normals) && visit(m.texcoords) && visit(o.patch_offsets) &&
         visit(o.patch_bounds) && visit(p.lo) && visit(p.hi) && visit(p.reach) &&
         visit(p.neighbor_offsets) && visit(p.neighbors) && visit(o.statistics.coverage_factors) &&
         visit(o.statistics.group_coverage_factors) && visit(o.statistics.kept_shares) &&
         visit(o.statistics.escape_weights);
}

json header_of(const PreparedObject& o) {
  const stochastic::AggregateStatistics& s = o.statistics;
  json groups = json::array();
  for (const stochastic::GroupColorStatistics& g : s.groups) {
    groups.push_back({{"count", g.count}, {"mean", g.mean}, {"variance", g.variance}});
  }
  const auto texture = [](const render::SurfaceTexture& t) {
    return json{{"albedo", t.albedo}, {"alpha", t.alpha}, {"alpha_cutoff", t.alpha_cutoff}};
  };
  return {{"smooth", o.smooth},
          {"texture", texture(o.texture)},
          {"aggregate_texture", texture(o.aggregate_texture)},
          {"normals_computed", o.normals_computed},
          {"component_count", o.component_count},
          {"reasons", o.reasons},
          {"import_notes", o.import_notes},
          {"mesh_bounds", {o.mesh_bounds.lo, o.mesh_bounds.hi}},
          {"color", o.color},
          {"position", o.position},
          {"scale", o.scale},
          {"group_names", o.group_names},
          {"group_count", o.aggregate.group_count},
          {"curve_basis", static_cast<int>(o.aggregate.curve_basis)},
          {"statistics",
           {{"element_count", s.element_count},
            {"groups", groups},
            {"mean_element_area", s.mean_element_area},
            {"element_size", s.element_size},
            {"element_length", s.element_length},
            {"bounds", {s.bounds_min, s.bounds_max}},
            {"r", s.r},
            {"r_estimate", s.r_estimate},
            {"k1", s.k1}}}};
}

void read_header(const json& h, PreparedObject& o) {
  stochastic::AggregateStatistics& s = o.statistics;
  const auto texture = [](const json& t, render::SurfaceTexture& out) {
    t.at("albedo").get_to(out.albedo);
    t.at("alpha").get_to(out.alpha);
    t.at("alpha_cutoff").get_to(out.alpha_cutoff);
  };
  h.at("smooth").get_to(o.smooth);
  // The textures' paths (render::SurfaceTexture): the images are read where they are, when the
  // frame is rendered; their size and time are in the key (a mesh's folder, folder_stamps).
  texture(h.at("texture"), o.texture);
  texture(h.at("aggregate_texture"), o.aggregate_texture);
  h.at("normals_computed").get_to(o.normals_computed);
  h.at("component_count").get_to(o.component_count);
  h.at("reasons").get_to(o.reasons);
  h.at("import_notes").get_to(o.import_notes);
  h.at("mesh_bounds").at(0).get_to(o.mesh_bounds.lo);
  h.at("mesh_bounds").at(1).get_to(o.mesh_bounds.hi);
  h.at("color").get_to(o.color);
  h.at("position").get_to(o.position);
  h.at("scale").get_to(o.scale);
  h.at("group_names").get_to(o.group_names);
  h.at("group_count").get_to(o.aggregate.group_count);
  o.aggregate.curve_basis = static_cast<stochastic::CurveBasis>(h.at("curve_basis").get<int>());
  const json& j = h.at("statistics");
  j.at("element_count").get_to(s.element_count);
  for (const json& g : j.at("groups")) {
    stochastic::GroupColorStatistics group;
    g.at("count").get_to(group.count);
    g.at("mean").get_to(group.mean);
    g.at("variance").get_to(group.variance);
    s.groups.push_back(group);
  }
  j.at("mean_element_area").get_to(s.mean_element_area);
  j.at("element_size").get_to(s.element_size);
  j.at("element_length").get_to(s.element_length);
  j.at("bounds").at(0).get_to(s.bounds_min);
  j.at("bounds").at(1).get_to(s.bounds_max);
  j.at("r").get_to(s.r);
  j.at("r_estimate").get_to(s.r_estimate);
  j.at("k1").get_to(s.k1);
}

// What binds an element file to the object file naming it: the fingerprint of the object's key,
// recorded as the file's order seed (recorded, never applied: stochastic/element_file.h) and so
// covered by its header checksum, and its size. The key holds the build of thicket, so an
// element file left by another build, another object's, or one rewritten since is refused.
uint64_t key_fingerprint(const std::string& key) {
  return stochastic::element_file_checksum(key.data(), key.size(), 0);
}

// Writes the in-memory aggregate of `o` as the element file of `file` (atomically); returns
// the header entry that names it.
json write_elements(const std::string& file, const std::string& key, const PreparedObject& o) {
  const std::string path = prepared_elements_file(file);
  stochastic::ElementFileSettings settings;
  settings.order_seed = key_fingerprint(key);
  // (A card aggregate's texture is in the object file's header, with the mesh's.)
  stochastic::write_element_file(path, o.aggregate, o.statistics, settings);
  return {{"file", fs::path(path).filename().string()},
          {"bytes", static_cast<uint64_t>(fs::file_size(path))}};
}

// Maps the element file the header entry `elements` names into `o`; false when it is missing,
// not whole (its header; each chunk is checked when first read) or not this object's.
bool map_elements(const std::string& file, const std::string& key, const json& elements,
                  PreparedObject& o) {
  std::shared_ptr<stochastic::ElementFile> mapped;
  try {
    const std::string name = elements.at("file").get<std::string>();
    if (name != fs::path(prepared_elements_file(file)).filename().string()) return false;
    mapped = std::make_shared<stochastic::ElementFile>(prepared_elements_file(file));
    if (mapped->order_seed() != key_fingerprint(key) ||
        mapped->counters().file_bytes != elements.at("bytes").get<uint64_t>() ||
        mapped->element_count() != o.statistics.element_count) {
      return false;
    }
  } catch (const std::exception&) {  // stochastic::ElementFileError, json::exception
    return false;
  }
  // Its elements are in world space already (placed at import): position and scale stay the
  // identity, so nothing is placed twice.
  o.element_file = std::move(mapped);
  return true;
}

}  // namespace

std::string prepared_cache_key(const ObjectDescription& d, const SimplificationSettings& settings,
                               const PrepareOptions& options) {
  if (d.get<ElementsSource>() != nullptr) return "";
  // The object as the scene reader resolves it (defaults written out, paths absolute), without
  // what import does not read: its name, whether it is simplified and its motion.
  SceneDescription alone;
  alone.objects.push_back(d);
  alone.simplification = settings;
  json resolved = resolved_json(alone);
  json object = resolved.at("objects").at(0);
  for (const char* outside : {"name", "simplify", "motion"}) object.erase(outside);
  json key = {{"format", 4},
              {"build", build_stamp()},
              {"object", object},
              {"simplification", resolved.at("simplification")},
              {"texcoords", options.texcoords}};
  std::string file;
  if (const MeshSource* mesh = d.get<MeshSource>()) file = mesh->path;
  if (const CurvesSource* curves = d.get<CurvesSource>()) file = curves->path;
  if (!file.empty()) {
    key["files"] = folder_stamps(file);
    if (key["files"].is_null()) return "";
  }
  return as_latin1_text(key).dump();
}

std::string prepared_cache_file(const std::string& folder, const std::string& key) {
  char name[40];
  std::snprintf(name, sizeof name, "%016" PRIx64 ".thkobj",
                stochastic::element_file_checksum(key.data(), key.size(), 0));
  return (fs::path(folder) / name).string();
}

std::optional<PreparedObject> load_prepared_object(const std::string& file,
                                                   const std::string& key) {
  // Only a regular file (a folder opens too, and its "size" may be anything).
  std::error_code error;
  if (!fs::is_regular_file(file, error)) return std::nullopt;
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) return std::nullopt;
  // One read of the whole file: the mesh and the small arrays (the elements are mapped).
  std::string bytes(static_cast<size_t>(std::max<std::streamoff>(0, in.tellg())), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()))) return std::nullopt;
  if (bytes.size() < sizeof kMagic + sizeof(uint64_t) ||
      std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    return std::nullopt;
  }
  const size_t body = bytes.size() - sizeof(uint64_t);
  uint64_t checksum = 0;
  std::memcpy(&checksum, bytes.data() + body, sizeof checksum);
  if (checksum != stochastic::element_file_checksum(bytes.data(), body, 0)) return std::nullopt;
  Reader r(bytes, sizeof kMagic, body);
  std::string stored_key, header;
  if (!r.get_bytes(stored_key) || stored_key != key || !r.get_bytes(header)) return std::nullopt;
  PreparedObject o;
  json elements;
  try {
    const json h = from_latin1_text(json::parse(header));
    read_header(h, o);
    if (h.contains("elements")) elements = h.at("elements");
  } catch (const std::exception&) {  // json::exception, or a string not written by save
    return std::nullopt;
  }
  auto visit = [&r](auto& v) { return r.get_array(v); };
  if (!arrays(visit, o) || !r.done()) return std::nullopt;
  if (!elements.is_null() && !map_elements(file, key, elements, o)) return std::nullopt;
  return o;
}

void save_prepared_object(const std::string& file, const std::string& key,
                          const PreparedObject& o) {
  json h = header_of(o);
  // The elements first: an object file is never seen before the element file it names.
  if (o.aggregate.element_count() > 0) h["elements"] = write_elements(file, key, o);
  std::string bytes(kMagic, sizeof kMagic);
  put(bytes, static_cast<uint64_t>(key.size()));
  bytes += key;
  const std::string header = as_latin1_text(h).dump();
  put(bytes, static_cast<uint64_t>(header.size()));
  bytes += header;
  auto visit = [&bytes](const auto& v) {
    put_array(bytes, v);
    return true;
  };
  arrays(visit, const_cast<PreparedObject&>(o));  // visit only reads
  put(bytes, stochastic::element_file_checksum(bytes.data(), bytes.size(), 0));
  files::write_file_atomically(file, bytes);
}

std::string prepared_elements_file(const std::string& file) {
  return fs::path(file).replace_extension(".thkelem").string();
}

}  // namespace thicket::hybrid
