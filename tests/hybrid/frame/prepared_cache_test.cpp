// The prepared-object cache: what is read back is exactly what import made (every array bit for
// bit, every statistic; an aggregate as its mapped element file, simplified to the same bytes),
// a file that is not whole or holds another key is a miss, an element file that is not the one
// written with its object file is a miss, and the key changes with anything import reads.
#include "hybrid/frame/prepared_cache.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "hybrid/diagnostics.h"
#include "hybrid/frame/simplify_object.h"
#include "hybrid/input_error.h"

namespace {

namespace fs = std::filesystem;
using namespace thicket::hybrid;

template <typename T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

template <typename T>
bool same_bytes(const std::vector<T>& a, const T* b, size_t n) {
  return a.size() == n && (n == 0 || std::memcmp(a.data(), b, n * sizeof(T)) == 0);
}

void expect_same_elements(const thicket::stochastic::Aggregate& x,
                          const thicket::stochastic::AggregateView& y) {
  const size_t n = x.element_count();
  ASSERT_EQ(y.total_elements, n);
  ASSERT_EQ(y.available, n);
  EXPECT_TRUE(same_bytes(x.vertex_offsets, y.vertex_offsets, n + 1));
  EXPECT_TRUE(same_bytes(x.triangle_offsets, y.triangle_offsets, n + 1));
  EXPECT_TRUE(same_bytes(x.positions, y.positions, x.positions.size()));
  EXPECT_TRUE(same_bytes(x.indices, y.indices, x.indices.size()));
  EXPECT_TRUE(same_bytes(x.colors, y.colors, n));
  EXPECT_TRUE(same_bytes(x.groups, y.groups, n));
  if (!x.scaling.empty()) {
    EXPECT_TRUE(same_bytes(x.scaling, y.scaling, n));
  }
  EXPECT_EQ(x.group_count, y.group_count);
  EXPECT_EQ(x.has_curves(), y.has_curves());
  if (x.has_curves()) {
    EXPECT_EQ(x.curve_basis, y.curve_basis);
    EXPECT_TRUE(same_bytes(x.curve_point_offsets, y.curve_point_offsets, n + 1));
    EXPECT_TRUE(same_bytes(x.curve_segment_offsets, y.curve_segment_offsets, n + 1));
    EXPECT_TRUE(same_bytes(x.curve_points, y.curve_points, x.curve_points.size()));
    EXPECT_TRUE(same_bytes(x.curve_indices, y.curve_indices, x.curve_indices.size()));
  }
}

void expect_same(const PreparedObject& a, const PreparedObject& b) {
  EXPECT_EQ(a.smooth, b.smooth);
  EXPECT_EQ(a.normals_computed, b.normals_computed);
  EXPECT_EQ(a.component_count, b.component_count);
  EXPECT_EQ(a.reasons, b.reasons);
  EXPECT_EQ(a.import_notes, b.import_notes);
  EXPECT_TRUE(same_bytes(a.mesh.positions, b.mesh.positions));
  EXPECT_TRUE(same_bytes(a.mesh.indices, b.mesh.indices));
  EXPECT_TRUE(same_bytes(a.mesh.vertex_normals, b.mesh.vertex_normals));
  EXPECT_TRUE(same_bytes(a.mesh.vertex_colors, b.mesh.vertex_colors));
  EXPECT_EQ(a.mesh_bounds.lo, b.mesh_bounds.lo);
  EXPECT_EQ(a.mesh_bounds.hi, b.mesh_bounds.hi);
  EXPECT_EQ(a.color, b.color);
  for (const auto& [x, y] : {std::pair{&a.texture, &b.texture},
                            std::pair{&a.aggregate_texture, &b.aggregate_texture}}) {
    EXPECT_EQ(x->albedo, y->albedo);
    EXPECT_EQ(x->alpha, y->alpha);
    EXPECT_EQ(x->alpha_cutoff, y->alpha_cutoff);
  }
  // The aggregate comes back as its element file, mapped: its elements are the imported ones.
  EXPECT_EQ(a.has_aggregate(), b.element_file != nullptr);
  EXPECT_EQ(b.aggregate.element_count(), 0u);  // never copied into memory
  if (b.element_file) expect_same_elements(a.aggregate, b.element_file->prefix(a.element_count()));
  EXPECT_EQ(b.position, (std::array<float, 3>{0, 0, 0}));  // placed at import: never twice
  EXPECT_EQ(b.scale, 1.0f);
  EXPECT_TRUE(same_bytes(a.patch_offsets, b.patch_offsets));
  EXPECT_TRUE(same_bytes(a.patch_bounds, b.patch_bounds));
  EXPECT_TRUE(same_bytes(a.patch_blend.lo, b.patch_blend.lo));
  EXPECT_TRUE(same_bytes(a.patch_blend.reach, b.patch_blend.reach));
  EXPECT_TRUE(same_bytes(a.patch_blend.neighbors, b.patch_blend.neighbors));
  EXPECT_EQ(a.group_names, b.group_names);
  const thicket::stochastic::AggregateStatistics &s = a.statistics, &t = b.statistics;
  EXPECT_EQ(s.element_count, t.element_count);
  // Doubles through the header's JSON: written shortest-round-trip, so read back exactly.
  EXPECT_EQ(s.mean_element_area, t.mean_element_area);
  EXPECT_EQ(s.element_size, t.element_size);
  EXPECT_EQ(s.element_length, t.element_length);
  EXPECT_EQ(s.r, t.r);
  EXPECT_EQ(s.r_estimate, t.r_estimate);
  EXPECT_EQ(s.k1, t.k1);
  EXPECT_EQ(s.bounds_min, t.bounds_min);
  EXPECT_EQ(s.bounds_max, t.bounds_max);
  EXPECT_EQ(s.coverage_factors, t.coverage_factors);
  EXPECT_EQ(s.kept_shares, t.kept_shares);
  ASSERT_EQ(s.groups.size(), t.groups.size());
  for (size_t g = 0; g < s.groups.size(); ++g) {
    EXPECT_EQ(s.groups[g].count, t.groups[g].count);
    EXPECT_EQ(s.groups[g].mean, t.groups[g].mean);
    EXPECT_EQ(s.groups[g].variance, t.groups[g].variance);
  }
}

class PreparedCache : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("thicket_prepared_cache_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

ObjectDescription generated(const std::string& name, ObjectSource source) {
  ObjectDescription d;
  d.name = name;
  d.source = std::move(source);
  d.position = {0.5f, 0, -0.25f};
  return d;
}

TEST_F(PreparedCache, ReadsBackExactlyWhatImportMade) {
  SagebrushSettings plant;
  plant.leaves = 2000;
  GrassSettings grass;
  grass.blades = 3000;
  grass.patches = 3;  // patches, their boxes and their blend go through the file too
  RockSettings rock;
  rock.segments = 40;
  rock.rings = 20;
  SimplificationSettings settings;
  PrepareOptions options;
  options.texcoords = false;
  for (const ObjectDescription& d :
       {generated("plant", plant), generated("grass", grass), generated("rock", rock)}) {
    const PreparedObject imported = prepare_object(d, 0, settings.classification, options);
    const std::string key = prepared_cache_key(d, settings, options);
    ASSERT_FALSE(key.empty());
    const std::string file = prepared_cache_file(dir_.string(), key);
    save_prepared_object(file, key, imported);
    const std::optional<PreparedObject> read = load_prepared_object(file, key);
    ASSERT_TRUE(read.has_value()) << d.name;
    SCOPED_TRACE(d.name);
    expect_same(imported, *read);
    // Another key under the same name (a fingerprint collision) is a miss.
    EXPECT_FALSE(load_prepared_object(file, key + " ").has_value());
  }
}

TEST_F(PreparedCache, AFileNotWholeIsAMiss) {
  SagebrushSettings plant;
  plant.leaves = 500;
  const ObjectDescription d = generated("plant", plant);
  const SimplificationSettings settings;
  const PreparedObject o = prepare_object(d, 0, settings.classification);
  const std::string key = prepared_cache_key(d, settings, {});
  const std::string file = prepared_cache_file(dir_.string(), key);
  save_prepared_object(file, key, o);
  ASSERT_TRUE(load_prepared_object(file, key).has_value());
  // One byte flipped in the middle: the checksum says so.
  std::string bytes;
  {
    std::ifstream in(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  std::ofstream(file, std::ios::binary | std::ios::trunc) << flipped;
  EXPECT_FALSE(load_prepared_object(file, key).has_value());
  // Cut short.
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() - 9);
  EXPECT_FALSE(load_prepared_object(file, key).has_value());
  EXPECT_FALSE(load_prepared_object((dir_ / "none.thkobj").string(), key).has_value());
}

void expect_same_parts(const std::vector<SimplifiedPart>& a, const std::vector<SimplifiedPart>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("part " + std::to_string(i));
    EXPECT_EQ(a[i].kind, b[i].kind);
    EXPECT_EQ(a[i].occluder_slots, b[i].occluder_slots);
    EXPECT_TRUE(same_bytes(a[i].positions, b[i].positions));
    EXPECT_TRUE(same_bytes(a[i].indices, b[i].indices));
    EXPECT_TRUE(same_bytes(a[i].face_colors, b[i].face_colors));
    EXPECT_TRUE(same_bytes(a[i].face_groups, b[i].face_groups));
    EXPECT_TRUE(same_bytes(a[i].curve_points, b[i].curve_points));
    EXPECT_TRUE(same_bytes(a[i].curve_indices, b[i].curve_indices));
    EXPECT_TRUE(same_bytes(a[i].curve_colors, b[i].curve_colors));
  }
}

// What a render task does with a cached object: simplify it for its frame. From the mapped
// element file it must give the imported object's parts byte for byte (the tiles of a frame are
// then the frame's), at a level that reads a prefix, with occluders (the far end of the order),
// patch by patch (grass: each patch's own prefix) and for curves (fur).
TEST_F(PreparedCache, AMappedAggregateSimplifiesToTheImportedBytes) {
  SagebrushSettings plant;
  plant.leaves = 6000;
  GrassSettings grass;
  grass.blades = 4000;
  grass.patches = 4;
  FurballSettings fur;
  fur.hairs = 3000;
  SimplificationSettings settings;
  settings.occluders = true;
  PrepareOptions options;
  options.texcoords = false;
  thicket::render::PinholeCamera camera;
  camera.eye = {0, 1, 12};  // far enough that every aggregate is simplified (lambda < 1)
  camera.look_at = {0, 0.5f, 0};
  camera.width = 160;
  camera.height = 120;
  for (const ObjectDescription& d :
       {generated("plant", plant), generated("grass", grass), generated("fur", fur)}) {
    SCOPED_TRACE(d.name);
    PreparedObject imported = prepare_object(d, 0, settings.classification, options);
    const std::string key = prepared_cache_key(d, settings, options);
    const std::string file = prepared_cache_file(dir_.string(), key);
    save_prepared_object(file, key, imported);
    std::optional<PreparedObject> read = load_prepared_object(file, key);
    ASSERT_TRUE(read.has_value());
    ASSERT_TRUE(read->element_file);
    const SimplifiedObject a = simplify_object(imported, camera, settings, 16);
    const SimplifiedObject b = simplify_object(*read, camera, settings, 16);
    ASSERT_TRUE(a.plan.aggregate);
    ASSERT_TRUE(b.plan.aggregate);
    EXPECT_LT(a.plan.aggregate->lambda, 1.0);
    EXPECT_EQ(a.plan.aggregate->lambda, b.plan.aggregate->lambda);
    EXPECT_EQ(a.plan.aggregate->elements_rendered, b.plan.aggregate->elements_rendered);
    EXPECT_GT(a.plan.aggregate->elements_rendered, 0u);
    expect_same_parts(a.parts, b.parts);
    expect_same_parts(a.occluders, b.occluders);
    if (d.name == "plant") {
      EXPECT_FALSE(a.occluders.empty());  // the far end was read too
    } else {
      EXPECT_FALSE(a.plan.aggregate->patches.empty());  // grass and fur grow in patches
    }
  }
}

// The element file is bound to the object file that names it: missing, cut short, damaged in
// its header, or another object's under this name (each written with its own key), it is a
// miss, so the object is imported again; damaged in the elements a frame reads, the frame
// fails naming the file. Never another object's elements, never damaged ones.
TEST_F(PreparedCache, AnElementFileNotItsObjectsIsNeverUsed) {
  SagebrushSettings plant;
  plant.leaves = 3000;
  SagebrushSettings other_plant = plant;
  other_plant.seed = 7;
  const SimplificationSettings settings;
  const ObjectDescription d = generated("plant", plant), e = generated("other", other_plant);
  const std::string key = prepared_cache_key(d, settings, {});
  const std::string other_key = prepared_cache_key(e, settings, {});
  const std::string file = prepared_cache_file(dir_.string(), key);
  const std::string other_file = prepared_cache_file((dir_ / "other").string(), other_key);
  fs::create_directories(dir_ / "other");
  save_prepared_object(file, key, prepare_object(d, 0, settings.classification));
  save_prepared_object(other_file, other_key, prepare_object(e, 0, settings.classification));
  const std::string elements = prepared_elements_file(file);
  ASSERT_TRUE(fs::is_regular_file(elements));
  ASSERT_EQ(fs::path(elements).extension(), ".thkelem");
  ASSERT_TRUE(load_prepared_object(file, key).has_value());
  std::string bytes;
  {
    std::ifstream in(elements, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const auto write = [&elements](const std::string& content) {
    std::ofstream(elements, std::ios::binary | std::ios::trunc) << content;
  };
  // Another object's element file under this one's name (the same size: 3000 leaves each).
  fs::copy_file(prepared_elements_file(other_file), elements, fs::copy_options::overwrite_existing);
  EXPECT_FALSE(load_prepared_object(file, key).has_value());
  // Missing.
  fs::remove(elements);
  EXPECT_FALSE(load_prepared_object(file, key).has_value());
  // Cut short.
  write(bytes.substr(0, bytes.size() / 2));
  EXPECT_FALSE(load_prepared_object(file, key).has_value());
  // Its header damaged (the element count).
  std::string damaged = bytes;
  damaged[16] ^= 0x01;
  write(damaged);
  EXPECT_FALSE(load_prepared_object(file, key).has_value());
  // Whole again: read.
  write(bytes);
  ASSERT_TRUE(load_prepared_object(file, key).has_value());
  // Damaged in its first elements' positions, which every frame reads: the frame fails, naming
  // the file (each chunk is verified when first read).
  damaged = bytes;
  damaged[damaged.size() / 2] ^= 0x40;
  write(damaged);
  std::optional<PreparedObject> read = load_prepared_object(file, key);
  ASSERT_TRUE(read.has_value());  // the header is whole; the elements are checked when read
  SimplificationSettings whole = settings;
  whole.enabled = false;  // every element read
  try {
    simplify_object(*read, thicket::render::PinholeCamera{}, whole, 16);
    ADD_FAILURE() << "a damaged element was read";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(elements), std::string::npos) << error.what();
  }
}

TEST_F(PreparedCache, KeyChangesWithWhatImportReads) {
  SagebrushSettings plant;
  plant.leaves = 500;
  ObjectDescription d = generated("plant", plant);
  const SimplificationSettings settings;
  const std::string key = prepared_cache_key(d, settings, {});
  // Not read by import: the name and the motion.
  ObjectDescription renamed = d;
  renamed.name = "other";
  EXPECT_EQ(prepared_cache_key(renamed, settings, {}), key);
  // Read by import: generator parameters, placement, the priority order's seed, classification.
  ObjectDescription more = d;
  more.get<SagebrushSettings>()->leaves = 501;
  ObjectDescription moved = d;
  moved.position[1] = 1;
  ObjectDescription reordered = d;
  reordered.order_seed = 9;
  SimplificationSettings occluding = settings;
  occluding.occluders = !settings.occluders;
  for (const std::string& other :
       {prepared_cache_key(more, settings, {}), prepared_cache_key(moved, settings, {}),
        prepared_cache_key(reordered, settings, {}), prepared_cache_key(d, occluding, {})}) {
    EXPECT_NE(other, key);
    EXPECT_NE(prepared_cache_file("c", other), prepared_cache_file("c", key));
  }
  // An element file is prepared by thicket pack already: not cached again.
  ObjectDescription elements = d;
  elements.source = ElementsSource{"plant.thkel"};
  EXPECT_EQ(prepared_cache_key(elements, settings, {}), "");
}

// A cache file that cannot be written (here its name is taken by a folder, which no rename
// replaces, whoever runs the test; a full disk or a folder made read-only do the same) costs the
// cache, not the run: the object is prepared and one note names the file and the reason.
TEST_F(PreparedCache, AFileThatCannotBeWrittenIsANoteNotAnError) {
  SagebrushSettings plant;
  plant.leaves = 300;
  SceneDescription scene;
  scene.source = "scene.json";
  scene.objects.push_back(generated("plant", plant));
  PrepareOptions options;
  options.cache_folder = dir_.string();
  options.write_prepared = true;
  options.read_prepared = true;
  const std::string key = prepared_cache_key(scene.objects[0], scene.simplification, options);
  const std::string file = prepared_cache_file(dir_.string(), key);
  fs::create_directories(file);
  std::vector<std::string> lines;
  set_diagnostics_sink([&lines](const std::string& line) { lines.push_back(line); });
  std::vector<PreparedObject> objects;
  EXPECT_NO_THROW(objects = prepare_scene(scene, options));
  set_diagnostics_sink(nullptr);
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_TRUE(objects[0].has_aggregate());
  size_t notes = 0;
  for (const std::string& line : lines) {
    if (line.find(file) != std::string::npos) {
      ++notes;
      EXPECT_NE(line.find("rename"), std::string::npos) << line;  // the reason
    }
  }
  EXPECT_EQ(notes, 1u);
}

// Names are bytes: a Latin-1 material name or file name (invalid UTF-8) goes into the key and
// the header and comes back as it was, and two such names are two keys.
TEST_F(PreparedCache, NamesThatAreNotUtf8GoThroughTheFile) {
  const std::string e_acute = "caf\xe9", e_grave = "caf\xe8";
  SagebrushSettings plant;
  plant.leaves = 300;
  const ObjectDescription d = generated("plant", plant);
  const SimplificationSettings settings;
  PreparedObject o = prepare_object(d, 0, settings.classification);
  o.group_names.push_back(e_acute);
  // Texture paths are names too (and round-trip with their cutoff).
  o.texture = {"/textures/" + e_acute + ".png", "/textures/" + e_grave + "-mask.png", 0.25f};
  o.aggregate_texture = {"/textures/leaf.png", "", 0.75f};
  o.import_notes.push_back("material '" + e_grave + "' has no texture; \xff\xfe end");
  const std::string key = prepared_cache_key(d, settings, {});
  const std::string file = prepared_cache_file(dir_.string(), key);
  ASSERT_NO_THROW(save_prepared_object(file, key, o));
  const std::optional<PreparedObject> read = load_prepared_object(file, key);
  ASSERT_TRUE(read.has_value());
  expect_same(o, *read);

  // Mesh files named in Latin-1, beside one another: the folder's stamps name both.
  for (const std::string& name : {e_acute, e_grave}) {
    std::ofstream(dir_ / (name + ".obj")) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  }
  ObjectDescription mesh_acute = d, mesh_grave = d;
  mesh_acute.source = MeshSource{(dir_ / (e_acute + ".obj")).string()};
  mesh_grave.source = MeshSource{(dir_ / (e_grave + ".obj")).string()};
  std::string key_acute, key_grave;
  ASSERT_NO_THROW(key_acute = prepared_cache_key(mesh_acute, settings, {}));
  ASSERT_NO_THROW(key_grave = prepared_cache_key(mesh_grave, settings, {}));
  EXPECT_FALSE(key_acute.empty());
  EXPECT_NE(key_acute, key_grave);
}

}  // namespace
