// glTF 2.0 out and in (hybrid/io/gltf_export.h, gltf_import.h): every file written passes
// Khronos' glTF-Validator, and write -> import -> write keeps vertex counts, colours and
// transforms. Hand-written files check the reader on what thicket never writes (normalized
// colours, hierarchies, EXT_mesh_gpu_instancing) and on broken input.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "../gltf_validator.h"
#include "hybrid/assets/generators.h"
#include "hybrid/frame/scene.h"
#include "hybrid/input_error.h"
#include "hybrid/io/gltf_export.h"
#include "hybrid/io/gltf_import.h"
#include "hybrid/io/mesh_import.h"

namespace thicket::hybrid {
namespace {

// A folder of the test's own, removed at the end.
class GltfIo : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string name = testing::TempDir() + "/gltf_io_XXXXXX";
    ASSERT_NE(::mkdtemp(name.data()), nullptr);
    dir_ = name;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  std::string dir_;
};

//  3 ---- 2      Two triangles sharing the edge 0-2, red (0, 1, 2) and blue (0, 2, 3), with
//  | blue/ |     normals and texture coordinates: glTF holds colours per vertex, so vertices
//  |  / red|     0 and 2 are split in two (one red, one blue): 6 vertices.
//  0 ---- 1
SimplifiedPart two_colour_square() {
  SimplifiedPart p;
  p.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  p.indices = {0, 1, 2, 0, 2, 3};
  p.face_colors = {1, 0, 0, 0, 0, 1};
  p.vertex_normals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  p.texcoords = {0, 0, 1, 0, 1, 1, 0, 1};
  return p;
}

// The imported soup as a part again (import keeps every attribute indexed like the positions).
SimplifiedPart as_part(const TriangleSoup& s) {
  SimplifiedPart p;
  p.positions = s.positions;
  p.indices = s.indices;
  p.vertex_colors = s.vertex_colors;
  p.face_colors = s.face_colors;
  if (s.normal_indices == s.indices) p.vertex_normals = s.normals;
  if (s.texcoord_indices == s.indices) p.texcoords = s.texcoords;
  return p;
}

TEST_F(GltfIo, FaceColoursStayTheFacesAndRoundTrip) {
  const SimplifiedPart square = two_colour_square();
  for (const char* ext : {".gltf", ".glb"}) {
    const std::string first = path(std::string("square") + ext);
    write_gltf(first, {&square}, {0.5f, 0.5f, 0.5f});
    test::expect_valid_gltf(first);
    const GltfAsset asset = read_gltf(first);
    ASSERT_EQ(asset.meshes.size(), 1u);
    ASSERT_EQ(asset.instances.size(), 1u);
    const TriangleSoup& s = asset.meshes[0];
    EXPECT_EQ(s.vertex_count(), 6u);  // 0 and 2 split at the colour seam
    ASSERT_EQ(s.face_count(), 2u);
    ASSERT_EQ(s.vertex_colors.size(), 3 * s.vertex_count());
    for (size_t f = 0; f < 2; ++f) {
      for (int k = 0; k < 3; ++k) {
        for (int c = 0; c < 3; ++c) {
          // Floats are written: exact; 1/255 is the requirement an 8-bit reader would meet.
          EXPECT_NEAR(s.vertex_colors[3 * s.indices[3 * f + k] + c], square.face_colors[3 * f + c],
                      1.0 / 255)
              << ext << " face " << f;
        }
      }
    }
    // Texture coordinates come back in OBJ's convention (glTF's v runs down; both flips undone).
    ASSERT_EQ(s.texcoord_indices, s.indices);
    for (size_t t = 0; t < s.indices.size(); ++t) {
      const uint32_t original = square.indices[t];
      EXPECT_FLOAT_EQ(s.texcoords[2 * s.indices[t] + 1], square.texcoords[2 * original + 1]);
      EXPECT_FLOAT_EQ(s.positions[3 * s.indices[t]], square.positions[3 * original]);
    }
    // Write the import again: the same counts, colours and positions.
    const SimplifiedPart again = as_part(s);
    const std::string second = path(std::string("again") + ext);
    write_gltf(second, {&again}, {0.5f, 0.5f, 0.5f});
    test::expect_valid_gltf(second);
    const TriangleSoup t = read_gltf(second).meshes[0];
    EXPECT_EQ(t.vertex_count(), s.vertex_count());
    EXPECT_EQ(t.indices, s.indices);
    EXPECT_EQ(t.positions, s.positions);
    ASSERT_EQ(t.vertex_colors.size(), s.vertex_colors.size());
    for (size_t i = 0; i < t.vertex_colors.size(); ++i) {
      EXPECT_NEAR(t.vertex_colors[i], s.vertex_colors[i], 1.0 / 255);
    }
  }
}

TEST_F(GltfIo, InstancesAreNodesAndTransformsRoundTrip) {
  const SimplifiedPart square = two_colour_square();
  std::vector<std::array<float, 12>> placements = {
      compose_transform({1, 2, 3}, {0, 0, 0}, {1, 1, 1}),
      compose_transform({-4, 0.5f, 7}, {10, 75, -30}, {2, 0.5f, 1.5f}),
      compose_transform({0, 0, -2}, {0, 180, 0}, {-1, 1, 1}),  // mirrored
      {1, 0.5f, 0, 1, 0, 1, 0.2f, 2, 0, 0, 1, 3},  // sheared: two nodes (T U S, then V^T)
  };
  GltfWriter writer;
  const size_t mesh = writer.add_mesh("square", {&square}, {0.5f, 0.5f, 0.5f}, {{"k", 1}});
  for (size_t i = 0; i < placements.size(); ++i) {
    writer.add_node("i" + std::to_string(i), mesh, placements[i]);
  }
  render::PinholeCamera camera;
  camera.eye = {3, 2, 8};
  camera.look_at = {0, 0.5f, 0};
  writer.set_camera(camera);
  const std::string first = path("placed.gltf");
  writer.write(first);
  test::expect_valid_gltf(first);
  auto check = [&](const GltfAsset& asset) {
    ASSERT_EQ(asset.meshes.size(), 1u);                    // written once, placed three times
    ASSERT_EQ(asset.instances.size(), placements.size());  // the camera's node shows no mesh
    for (size_t i = 0; i < placements.size(); ++i) {
      for (int e = 0; e < 12; ++e) {
        // 1e-6 relative: the matrix is written as the floats' shortest decimals (exact).
        EXPECT_NEAR(asset.instances[i].transform[e], placements[i][e],
                    1e-6 * std::max(1.0, std::abs(double(placements[i][e]))))
            << "instance " << i << " entry " << e;
      }
    }
  };
  const GltfAsset asset = read_gltf(first);
  check(asset);
  // Again from the import.
  GltfWriter again;
  const SimplifiedPart part = as_part(asset.meshes[0]);
  const size_t m2 = again.add_mesh("square", {&part}, {0.5f, 0.5f, 0.5f});
  for (const GltfInstance& inst : asset.instances) {
    std::array<float, 12> t;
    for (int e = 0; e < 12; ++e) t[e] = static_cast<float>(inst.transform[e]);
    again.add_node(inst.name, m2, t);
  }
  const std::string second = path("placed.glb");
  again.write(second);
  test::expect_valid_gltf(second);
  check(read_gltf(second));

  // Flattened for load_mesh: each instance in world space; the mirrored one's winding reversed,
  // so its faces' normals still agree with its (mirrored) vertex normals.
  const TriangleSoup flat = load_gltf(first);
  ASSERT_EQ(flat.face_count(), placements.size() * asset.meshes[0].face_count());
  const size_t per = asset.meshes[0].vertex_count();
  for (size_t i = 0; i < placements.size(); ++i) {
    const float* p = &asset.meshes[0].positions[0];
    const auto& m = placements[i];
    for (int r = 0; r < 3; ++r) {
      const double expected =
          m[4 * r] * p[0] + m[4 * r + 1] * p[1] + m[4 * r + 2] * p[2] + m[4 * r + 3];
      EXPECT_NEAR(flat.positions[3 * i * per + r], expected, 1e-5);  // float positions, |x| < 10
    }
  }
  for (size_t f = 0; f < flat.face_count(); ++f) {
    const float* a = &flat.positions[3 * flat.indices[3 * f]];
    const float* b = &flat.positions[3 * flat.indices[3 * f + 1]];
    const float* c = &flat.positions[3 * flat.indices[3 * f + 2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
                 v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                         u[0] * v[1] - u[1] * v[0]};
    const float* vn = &flat.normals[3 * flat.normal_indices[3 * f]];
    EXPECT_GT(n[0] * vn[0] + n[1] * vn[1] + n[2] * vn[2], 0) << "face " << f;
  }
}

// A thousand instances of one plant cost about one plant: the copy is written once, and a node
// is a name and a transform.
TEST_F(GltfIo, ThousandInstancesCostAboutOnePlant) {
  SagebrushSettings plant;
  plant.leaves = 3000;
  const TriangleSoup soup = generate_sagebrush(plant);
  SimplifiedPart part;
  part.positions = soup.positions;
  part.indices = soup.indices;
  part.face_colors = soup.face_colors;
  std::mt19937 random(7);
  std::uniform_real_distribution<float> u(-50.f, 50.f), angle(0.f, 360.f), size(0.5f, 1.5f);
  std::array<uintmax_t, 2> bytes{};
  for (int n : {1, 1000}) {
    GltfWriter writer;
    const size_t mesh = writer.add_mesh("plant", {&part}, {0.5f, 0.5f, 0.5f});
    for (int i = 0; i < n; ++i) {
      const float s = size(random);
      writer.add_node(
          "plant" + std::to_string(i), mesh,
          compose_transform({u(random), 0, u(random)}, {0, angle(random), 0}, {s, s, s}));
    }
    const std::string file = path("plants" + std::to_string(n) + ".glb");
    writer.write(file);
    test::expect_valid_gltf(file);
    bytes[n == 1 ? 0 : 1] = std::filesystem::file_size(file);
  }
  std::cout << "one plant: " << bytes[0] << " bytes, 1000 instances: " << bytes[1] << " bytes\n";
  // "About one plant's size": a node costs under 200 bytes (name and 16 numbers) against the
  // plant's ~6,000 triangles and their split vertices; 2x is the issue's bound.
  EXPECT_LT(bytes[1], 2 * bytes[0]);
}

// Hand-written files: a .gltf with an external .bin, accessors as other exporters write them.
struct HandMade {
  std::string bin;  // the buffer
  size_t put_floats(const std::vector<float>& v) { return put(v.data(), v.size() * 4); }
  size_t put(const void* p, size_t n) {
    while (bin.size() % 4) bin.push_back('\0');
    const size_t at = bin.size();
    bin.append(static_cast<const char*>(p), n);
    return at;
  }
};

// One triangle (0,0,0) (1,0,0) (0,1,0) with COLOR_0 as normalized unsigned bytes (RGBA) and
// unsigned byte indices; material 0's baseColorFactor halves red. Node 0 (TRS: translate x + 10,
// scale 2) has child node 1 (matrix: translate y + 1) showing mesh 0, and node 2 shows mesh 0
// again through EXT_mesh_gpu_instancing at z = 5 and z = 6.
std::string triangle_gltf(HandMade& h, const std::string& extra_accessor_fields = "") {
  const size_t positions = h.put_floats({0, 0, 0, 1, 0, 0, 0, 1, 0});
  const uint8_t colors[12] = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255};
  const size_t color_at = h.put(colors, sizeof colors);
  const uint8_t indices[3] = {0, 1, 2};
  const size_t index_at = h.put(indices, 3);
  const size_t translations = h.put_floats({0, 0, 5, 0, 0, 6});
  const auto view = [](size_t offset, size_t length) {
    return "{\"buffer\": 0, \"byteOffset\": " + std::to_string(offset) +
           ", \"byteLength\": " + std::to_string(length) + "}";
  };
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 2]}],
    "nodes": [{"translation": [10, 0, 0], "scale": [2, 2, 2], "children": [1]},
              {"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,1,0,1], "mesh": 0},
              {"mesh": 0, "extensions": {"EXT_mesh_gpu_instancing": {"attributes": {"TRANSLATION": 3}}}}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 1}, "indices": 2, "material": 0}]}],
    "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.5, 1, 1, 1]}}],
    "extensionsUsed": ["EXT_mesh_gpu_instancing"],
    "buffers": [{"uri": "t.bin", "byteLength": )" +
         std::to_string(h.bin.size()) + R"(}],
    "bufferViews": [)" +
         view(positions, 36) + "," + view(color_at, 12) + "," + view(index_at, 3) + "," +
         view(translations, 24) + R"(],
    "accessors": [
      {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0])" +
         extra_accessor_fields + R"(},
      {"bufferView": 1, "componentType": 5121, "normalized": true, "count": 3, "type": "VEC4"},
      {"bufferView": 2, "componentType": 5121, "count": 3, "type": "SCALAR"},
      {"bufferView": 3, "componentType": 5126, "count": 2, "type": "VEC3"}]})";
}

void save(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST_F(GltfIo, ReadsHierarchiesInstancingAndNormalizedColours) {
  HandMade h;
  const std::string json = triangle_gltf(h);
  save(path("t.bin"), h.bin);
  save(path("t.gltf"), json);
  test::expect_valid_gltf(path("t.gltf"));  // the hand-made file is itself valid glTF
  const GltfAsset asset = read_gltf(path("t.gltf"));
  ASSERT_EQ(asset.meshes.size(), 1u);     // one mesh, read once
  ASSERT_EQ(asset.instances.size(), 3u);  // node 1, and node 2's two GPU instances
  const TriangleSoup flat = load_mesh(path("t.gltf"));
  ASSERT_EQ(flat.face_count(), 3u);
  // Node 1: world = T(10,0,0) S(2) T(0,1,0): vertex (1,0,0) -> (12, 2, 0).
  const std::vector<std::array<float, 3>> expected = {{10, 2, 0}, {12, 2, 0}, {10, 4, 0},
                                                      {0, 0, 5},  {1, 0, 5},  {0, 1, 5},
                                                      {0, 0, 6},  {1, 0, 6},  {0, 1, 6}};
  // load_mesh welds nothing here (no two corners coincide): positions in instance order.
  ASSERT_EQ(flat.vertex_count(), expected.size());
  for (size_t v = 0; v < expected.size(); ++v) {
    for (int a = 0; a < 3; ++a) EXPECT_FLOAT_EQ(flat.positions[3 * v + a], expected[v][a]) << v;
  }
  // COLOR_0 (normalized bytes) times baseColorFactor, at the TriangleSoup level.
  const TriangleSoup& s = asset.meshes[0];
  ASSERT_EQ(s.vertex_colors.size(), 9u);
  EXPECT_FLOAT_EQ(s.vertex_colors[0], 0.5f);  // red 255/255 * 0.5
  EXPECT_FLOAT_EQ(s.vertex_colors[4], 1.f);   // green
  EXPECT_FLOAT_EQ(s.vertex_colors[8], 1.f);   // blue
  EXPECT_TRUE(s.face_colors.empty());
}

// Broken files: an InputError naming the file and what is wrong, never a read out of bounds.
TEST_F(GltfIo, BrokenFilesNameTheProblem) {
  auto expect_error = [&](const std::string& file, const std::string& text,
                          const std::string& what) {
    save(path(file), text);
    try {
      load_mesh(path(file));
      ADD_FAILURE() << file << " loaded";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(path(file)), std::string::npos) << m;
      EXPECT_NE(m.find(what), std::string::npos) << m;
    }
  };
  HandMade h;
  const std::string good = triangle_gltf(h);
  save(path("t.bin"), h.bin);
  expect_error("json.gltf", "{\"asset\": ", "JSON");
  std::string missing = good;
  missing.replace(missing.find("t.bin"), 5, "gone.bin");
  expect_error("missing.gltf", missing, "gone.bin");
  std::string out_of_range = good;
  out_of_range.replace(out_of_range.find("\"POSITION\": 0"), 13, "\"POSITION\": 9");
  expect_error("range.gltf", out_of_range, "accessor 9 out of range");
  std::string long_count = good;
  long_count.replace(long_count.find("\"count\": 3"), 10, "\"count\": 300");
  expect_error("count.gltf", long_count, "reaches past buffer view");
  std::string short_buffer = h.bin.substr(0, 20);
  save(path("short.bin"), short_buffer);
  std::string uses_short = good;
  uses_short.replace(uses_short.find("t.bin"), 5, "short.bin");
  expect_error("short.gltf", uses_short, "buffer");
  std::string points = good;
  points.replace(points.find("\"material\": 0"), 13, "\"material\": 0, \"mode\": 0");
  expect_error("points.gltf", points, "mode 0");
  std::string cycle = good;
  cycle.replace(cycle.find("\"mesh\": 0}"), 10, "\"mesh\": 0, \"children\": [0]}");
  expect_error("cycle.gltf", cycle, "reached twice");
  expect_error("truncated.glb", std::string("glTF\2\0\0\0\xff\0\0\0", 12), "GLB");
  // A GLB whose length (12) is less than its own header: refused before length - 20 wraps.
  expect_error("short_length.glb", std::string("glTF\2\0\0\0\x0c\0\0\0\0\0\0\0JSON", 20),
               "less than its own 20-byte header");
}

// A .glb holds at most 2^32 - 1 bytes (uint32 lengths): the size is computed as tinygltf writes
// the file, and one over the limit is refused naming the path.
TEST_F(GltfIo, GlbOverFourGigabytesIsRefusedBeforeWriting) {
  const SimplifiedPart square = two_colour_square();
  const std::string file = path("square.glb");
  write_gltf(file, {&square}, {0.5f, 0.5f, 0.5f});
  std::string bytes;
  {
    std::ifstream in(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ASSERT_GT(bytes.size(), 28u);
  uint32_t json = 0, bin = 0;
  std::memcpy(&json, bytes.data() + 12, 4);
  std::memcpy(&bin, bytes.data() + 20 + json, 4);
  EXPECT_EQ(glb_bytes(json, bin), bytes.size());
  // Totals are multiples of 4: 2^32 - 4 is the largest that fits, 2^32 the next.
  EXPECT_NO_THROW(check_glb_size(file, json, kGlbMaxBytes + 1 - 32 - json));
  try {
    check_glb_size(file, json, kGlbMaxBytes + 1 - 28 - json);
    FAIL() << "a .glb over 2^32 - 1 bytes was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
}

// A small file that asks for a huge scene: one buffer view of zeros read as a mesh of 3 vertices
// and `triangles` degenerate triangles (unsigned byte indices, all 0) and, with `gpu_count`, as
// EXT_mesh_gpu_instancing translations; `nodes` nodes show the mesh.
std::string huge_scene_gltf(size_t bytes, size_t triangles, size_t gpu_count, size_t nodes) {
  std::string node_list, scene_nodes;
  for (size_t k = 0; k < nodes; ++k) {
    node_list += std::string(k ? "," : "") + "{\"mesh\": 0" +
                 (gpu_count ? ", \"extensions\": {\"EXT_mesh_gpu_instancing\": "
                              "{\"attributes\": {\"TRANSLATION\": 2}}}"
                            : "") +
                 "}";
    scene_nodes += (k ? "," : "") + std::to_string(k);
  }
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [)" + scene_nodes +
         R"(]}], "nodes": [)" + node_list + R"(],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
    "extensionsUsed": ["EXT_mesh_gpu_instancing"],
    "buffers": [{"uri": "zeros.bin", "byteLength": )" +
         std::to_string(bytes) + R"(}],
    "bufferViews": [{"buffer": 0, "byteLength": )" +
         std::to_string(bytes) + R"(}],
    "accessors": [
      {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [0,0,0]},
      {"bufferView": 0, "componentType": 5121, "count": )" +
         std::to_string(3 * triangles) + R"(, "type": "SCALAR"},
      {"bufferView": 0, "componentType": 5126, "count": )" +
         std::to_string(std::max<size_t>(gpu_count, 1)) + R"(, "type": "VEC3"}]})";
}

// Runs `load` in a child process whose address space may grow by only `headroom` bytes: 0 when
// it threw an InputError naming `path` and containing every one of `words`, else why not.
int exit_code_of_bounded_load(const std::string& path, const std::vector<std::string>& words,
                              size_t headroom) {
  std::fflush(nullptr);
  const pid_t child = ::fork();
  if (child == 0) {
    long pages = 0;
    std::ifstream("/proc/self/statm") >> pages;  // the address space's size now, in pages
    const rlim_t limit = static_cast<rlim_t>(pages) * ::sysconf(_SC_PAGESIZE) + headroom;
    const rlimit r{limit, limit};
    ::setrlimit(RLIMIT_AS, &r);
    try {
      load_mesh(path);
      ::_exit(3);  // loaded
    } catch (const InputError& e) {
      const std::string m = e.what();
      std::fprintf(stderr, "%s\n", m.c_str());
      if (m.find(path) == std::string::npos) ::_exit(4);
      for (const std::string& w : words) {
        if (m.find(w) == std::string::npos) ::_exit(5);
      }
      ::_exit(0);
    } catch (const std::bad_alloc&) {
      ::_exit(6);  // the huge allocation was tried
    } catch (...) {
      ::_exit(7);
    }
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// 1.2 MB of zeros and a little JSON: 400,000 triangles shown by 100,000 GPU instances (4e10
// triangles), or by 11,000 nodes (4.4e9). Both are refused by name and totals before anything of
// their size is allocated: the load runs with 256 MB of address space to spare (the file's
// buffer and one copy of the mesh need under 40 MB; the scenes would need 500 GB and 50 GB).
TEST_F(GltfIo, InstancesBeyondTheLimitsAreRefusedBeforeAllocating) {
  const size_t bytes = 1200000, triangles = 400000;
  save(path("zeros.bin"), std::string(bytes, '\0'));
  save(path("gpu.gltf"), huge_scene_gltf(bytes, triangles, bytes / 12, 1));
  save(path("nodes.gltf"), huge_scene_gltf(bytes, triangles, 0, 11000));
  const size_t headroom = size_t{256} << 20;
  EXPECT_EQ(exit_code_of_bounded_load(path("gpu.gltf"),
                                      {"100000 instances", "40000000000 triangles"}, headroom),
            0);
  EXPECT_EQ(exit_code_of_bounded_load(path("nodes.gltf"), {"node 10737", "triangles"}, headroom),
            0);
  // Within the limits the same file loads (the check counts what is asked, not the file's size).
  save(path("few.gltf"), huge_scene_gltf(bytes, triangles, 0, 3));
  EXPECT_EQ(flatten_gltf(read_gltf(path("few.gltf")), path("few.gltf")).face_count(),
            3 * triangles);
}

// The file's materials are one list for the asset, not one per mesh (a file of many meshes and
// many materials would hold meshes x materials names).
TEST_F(GltfIo, MaterialNamesAreOneListPerFile) {
  HandMade h;
  std::string json = triangle_gltf(h);
  save(path("t.bin"), h.bin);
  json.replace(json.find(R"("materials": [)"), 14,
               R"("materials": [{"name": "bark"}, {"name": "leaf"}, )");
  json.replace(json.find(R"("material": 0)"), 13, R"("material": 2)");
  save(path("m.gltf"), json);
  const GltfAsset asset = read_gltf(path("m.gltf"));
  EXPECT_EQ(asset.group_names,
            (std::vector<std::string>{"bark", "leaf", "material 2", "(no material)"}));
  for (const TriangleSoup& mesh : asset.meshes) EXPECT_TRUE(mesh.group_names.empty());
  const TriangleSoup flat = flatten_gltf(asset, path("m.gltf"));
  EXPECT_EQ(flat.group_names, asset.group_names);
  for (uint32_t g : flat.face_groups) EXPECT_EQ(g, 2u);  // the third material's group
}

}  // namespace
}  // namespace thicket::hybrid
