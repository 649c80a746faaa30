// Colour kept exactly end to end (issue 15): face colours stay the face's through import,
// classification, decimation and export; vertex colours are read from PLY, OBJ and COFF and
// written per vertex, sRGB-encoded, in all three; thicket reads its own output back.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>

#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/frame/scene.h"
#include "hybrid/frame/simplify_object.h"
#include "hybrid/io/mesh_export.h"
#include "hybrid/io/mesh_import.h"
#include "hybrid/io/srgb.h"
#include "stochastic/simplify.h"
#include "stochastic/statistics.h"
#include "tests/hybrid/run_thicket.h"

namespace thicket::hybrid {
namespace {

std::string temp(const std::string& name) {
  const std::string dir = testing::TempDir() + "/colors_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

using Rgb = std::array<float, 3>;  // sRGB-encoded, in [0, 1]

// Every colour is compared in sRGB, where 8-bit files store it: one step of 1/255 is what a
// byte can resolve (the acceptance's tolerance); 1e-4 more covers float rounding in the decode
// and encode.
constexpr float kStep = 1.0f / 255.0f + 1e-4f;

Rgb encoded_vertex_color(const TriangleSoup& s, uint32_t v) {
  return {linear_to_srgb(s.vertex_colors[3 * v]), linear_to_srgb(s.vertex_colors[3 * v + 1]),
          linear_to_srgb(s.vertex_colors[3 * v + 2])};
}

// Reads `path` back with thicket's own reader and checks that every corner of every face has
// the colour expected_at(face centroid): no face carries a blend of two colours.
void expect_face_colors(const std::string& path,
                        const std::function<Rgb(const float*)>& expected_at,
                        size_t* faces = nullptr) {
  const TriangleSoup s = load_mesh(path);
  ASSERT_EQ(s.vertex_colors.size(), s.positions.size()) << path << ": no vertex colours";
  for (size_t f = 0; f < s.face_count(); ++f) {
    float centroid[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a) centroid[a] += s.positions[3 * s.indices[3 * f + k] + a] / 3;
    const Rgb want = expected_at(centroid);
    for (int k = 0; k < 3; ++k) {
      const Rgb got = encoded_vertex_color(s, s.indices[3 * f + k]);
      for (int a = 0; a < 3; ++a) {
        ASSERT_NEAR(got[a], want[a], kStep)
            << path << ": face " << f << " corner " << k << " channel " << a << " at ("
            << centroid[0] << ", " << centroid[1] << ", " << centroid[2] << ")";
      }
    }
  }
  if (faces) *faces = s.face_count();
}

// Two triangles sharing the edge (1,0,0)-(0,1,0): the lower left red, the upper right blue.
//   (0,1) +----+ (1,1)
//         | \ B|
//         |R \ |
//   (0,0) +----+ (1,0)
TEST(Colors, TwoTrianglesRedAndBlueLeaveSimplifyUnblended) {
  const std::string in = temp("two.ply");
  std::ofstream(in) << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                       "property float y\nproperty float z\nelement face 2\n"
                       "property list uchar int vertex_indices\nproperty uchar red\n"
                       "property uchar green\nproperty uchar blue\nend_header\n"
                       "0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2 255 0 0\n3 1 3 2 0 0 255\n";
  auto expected = [](const float* c) { return c[0] + c[1] < 1 ? Rgb{1, 0, 0} : Rgb{0, 0, 1}; };
  for (const char* ext : {".ply", ".obj", ".off"}) {
    const std::string out = temp(std::string("out") + ext);
    const test::Outcome r = test::run_thicket("simplify " + in + " -o " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    size_t faces = 0;
    expect_face_colors(out, expected, &faces);
    EXPECT_EQ(faces, 2u) << ext;
  }
}

// A flat 20 x 20 grid of quads in the xz plane, x and z in [0, 20]; the left half (x < 10) has
// colour `left`, the right half `right` (sRGB). As vertex colours, the seam's vertices are two
// copies, one of each colour, as exporters write them.
enum class Carrier { face_ply, vertex_off, vertex_obj };

void write_two_region_grid(const std::string& path, Carrier carrier, const Rgb& left,
                           const Rgb& right) {
  const int n = 20;
  std::vector<std::array<float, 3>> points;
  std::vector<Rgb> colors;
  std::vector<int> index((n + 1) * (n + 1), -1), right_index((n + 1) * (n + 1), -1);
  const bool per_vertex = carrier != Carrier::face_ply;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      index[j * (n + 1) + i] = static_cast<int>(points.size());
      points.push_back({float(i), 0.f, float(j)});
      colors.push_back(i <= n / 2 ? left : right);
      if (per_vertex && i == n / 2) {  // the seam: a second copy for the right half
        right_index[j * (n + 1) + i] = static_cast<int>(points.size());
        points.push_back({float(i), 0.f, float(j)});
        colors.push_back(right);
      }
    }
  }
  struct Face {
    int v[3];
    Rgb color;
  };
  std::vector<Face> faces;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const bool is_right = i >= n / 2;
      auto at = [&](int ii, int jj) {
        const int k = jj * (n + 1) + ii;
        return is_right && right_index[k] >= 0 ? right_index[k] : index[k];
      };
      const Rgb c = is_right ? right : left;
      faces.push_back({{at(i, j), at(i, j + 1), at(i + 1, j)}, c});
      faces.push_back({{at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)}, c});
    }
  }
  auto byte = [](float e) { return static_cast<int>(std::lround(e * 255)); };
  std::ofstream out(path);
  if (carrier == Carrier::face_ply) {
    out << "ply\nformat ascii 1.0\nelement vertex " << points.size()
        << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << faces.size()
        << "\nproperty list uchar int vertex_indices\nproperty uchar red\nproperty uchar green\n"
           "property uchar blue\nend_header\n";
    for (const auto& p : points) out << p[0] << " " << p[1] << " " << p[2] << "\n";
    for (const Face& f : faces) {
      out << "3 " << f.v[0] << " " << f.v[1] << " " << f.v[2];
      for (float c : f.color) out << " " << byte(c);
      out << "\n";
    }
  } else if (carrier == Carrier::vertex_off) {
    out << "COFF\n" << points.size() << " " << faces.size() << " 0\n";
    for (size_t v = 0; v < points.size(); ++v) {
      out << points[v][0] << " " << points[v][1] << " " << points[v][2];
      for (float c : colors[v]) out << " " << byte(c);
      out << " 255\n";
    }
    for (const Face& f : faces) out << "3 " << f.v[0] << " " << f.v[1] << " " << f.v[2] << "\n";
  } else {
    out.precision(9);
    for (size_t v = 0; v < points.size(); ++v) {
      out << "v " << points[v][0] << " " << points[v][1] << " " << points[v][2];
      for (float c : colors[v]) out << " " << c;
      out << "\n";
    }
    for (const Face& f : faces)
      out << "f " << f.v[0] + 1 << " " << f.v[1] + 1 << " " << f.v[2] + 1 << "\n";
  }
}

// Each carrier of colour, through simplify without and with decimation, into each format: every
// face keeps its region's colour on all three corners, so the seam at x = 10 stays sharp (a
// blended vertex would put a face of mixed corners next to it).
TEST(Colors, TwoColourRegionsKeepASharpSeamThroughDecimation) {
  // Colours off the primaries, so that a linear/sRGB mix-up would show (0.8 encodes 0.604).
  const Rgb left{0.8f, 0.3f, 0.1f}, right{0.2f, 0.5f, 0.9f};
  auto expected = [&](const float* c) { return c[0] < 10 ? left : right; };
  const std::pair<Carrier, const char*> inputs[] = {{Carrier::face_ply, "grid.ply"},
                                                    {Carrier::vertex_off, "grid.off"},
                                                    {Carrier::vertex_obj, "grid.obj"}};
  for (const auto& [carrier, name] : inputs) {
    const std::string in = temp(name);
    write_two_region_grid(in, carrier, left, right);
    for (const char* faces : {"", " --faces 200"}) {
      for (const char* ext : {".ply", ".obj", ".off"}) {
        const std::string out = temp(std::string("out") + ext);
        const test::Outcome r = test::run_thicket("simplify " + in + " -o " + out + faces);
        ASSERT_EQ(r.code, 0) << r.output;
        size_t written = 0;
        SCOPED_TRACE(std::string(name) + faces + " -> " + ext);
        expect_face_colors(out, expected, &written);
        if (*faces) {
          EXPECT_LE(written, 200u);  // decimated: the colour seam did not stop it
        } else {
          EXPECT_EQ(written, 800u);
        }
      }
    }
  }
}

// A unit cube with one colour per face: rendered, each visible face is its own colour's shading
// and nothing between (a blend across the shared vertices shows as a pastel gradient).
TEST(Colors, SixColourCubeRendersSixFlatColours) {
  const std::string cube = temp("cube.ply");
  {
    const float v[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0},
                           {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
    // Quads, counter-clockwise from outside, with their colour: -z yellow, +z blue, -y magenta,
    // +y green, -x cyan, +x red.
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    const int colors[6][3] = {{255, 255, 0}, {0, 0, 255},   {255, 0, 255},
                              {0, 255, 0},   {0, 255, 255}, {255, 0, 0}};
    std::ofstream out(cube);
    out << "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
           "property float z\nelement face 6\nproperty list uchar int vertex_indices\n"
           "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
    for (const auto& p : v) out << p[0] << " " << p[1] << " " << p[2] << "\n";
    for (int f = 0; f < 6; ++f) {
      out << "4 " << quads[f][0] << " " << quads[f][1] << " " << quads[f][2] << " " << quads[f][3]
          << " " << colors[f][0] << " " << colors[f][1] << " " << colors[f][2] << "\n";
    }
  }
  // Seen from the (+x, +y, +z) corner: the red, green and blue faces. A white sun and sky, no
  // shadows: every pixel's colour is its face's albedo times a grey irradiance.
  const std::string scene = temp("cube.json");
  std::ofstream(scene)
      << R"({"camera": {"eye": [3, 2.6, 2.2], "look_at": [0.5, 0.5, 0.5], "fov": 35},
    "render": {"width": 64, "height": 64, "spp": 4, "shadows": false, "sky_samples": 0},
    "lights": {"sun": {"direction": [0.5, 0.8, 0.3], "irradiance": [2, 2, 2]},
               "sky": {"radiance": [0.3, 0.3, 0.3]}},
    "objects": [{"name": "cube", "mesh": "cube.ply", "smooth": false}]})";
  SceneDescription s = load_scene(scene);
  std::vector<PreparedObject> objects = prepare_scene(s);
  const FrameResult f = render_frame(objects, s, true);
  size_t covered = 0, mixed = 0, pure[3] = {0, 0, 0};
  for (size_t p = 0; p < f.image.alpha.size(); ++p) {
    if (f.image.alpha[p] < 1) continue;  // the cube's silhouette: mixed with the sky
    ++covered;
    const float* c = &f.image.rgb[3 * p];
    const float top = std::max({c[0], c[1], c[2]});
    int channels = 0, which = 0;
    for (int a = 0; a < 3; ++a) {
      // A face's other two channels are 0 exactly (albedo 0, no light bounces between faces);
      // 1 % of the brightest allows for nothing but float rounding.
      if (c[a] > 0.01f * top) ++channels, which = a;
    }
    if (channels == 1) {
      ++pure[which];
    } else {
      ++mixed;
    }
  }
  ASSERT_GT(covered, 400u);  // the cube fills a good part of the 64 x 64 frame
  // Only pixels on the three edges between faces, antialiased, mix two faces: with 4 samples
  // they are at most about 3 edges of ~30 pixels each, well under 15 % of ~1,500 covered pixels.
  // A colour blended across the shared vertices mixes every pixel of every face.
  EXPECT_LT(mixed, covered * 15 / 100) << covered << " covered, " << mixed << " mixed";
  for (int a = 0; a < 3; ++a) EXPECT_GT(pure[a], covered / 6) << "channel " << a;
}

// What thicket writes, thicket reads back: vertex colours (to 1/255 in sRGB), face colours as
// the corners' colours, and, from PLY, each face's group.
TEST(Colors, ThicketReadsItsOwnPlyObjAndOffWithColoursAndGroups) {
  SimplifiedPart element;  // vertex colours, a quad of two triangles
  element.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  element.indices = {0, 1, 2, 0, 2, 3};
  element.vertex_colors = {0.9f, 0.1f, 0.1f, 0.1f, 0.9f, 0.1f, 0.1f, 0.1f, 0.9f, 0.5f, 0.5f, 0.5f};
  SimplifiedPart aggregate;  // face colours and groups, two separate triangles
  aggregate.kind = SimplifiedPart::Kind::kAggregate;
  aggregate.positions = {3, 0, 0, 4, 0, 0, 3, 1, 0, 5, 0, 0, 6, 0, 0, 5, 1, 0};
  aggregate.indices = {0, 1, 2, 3, 4, 5};
  aggregate.face_colors = {0.05f, 0.2f, 0.7f, 0.6f, 0.4f, 0.02f};
  aggregate.face_groups = {3, 7};
  for (const char* ext : {".ply", ".obj", ".off"}) {
    const std::string path = temp(std::string("own") + ext);
    const std::vector<std::string> dropped = write_parts(path, {&element, &aggregate});
    EXPECT_EQ(dropped.size(), std::string(ext) == ".ply" ? 0u : 1u) << ext;  // the groups
    const TriangleSoup s = load_mesh(path);
    ASSERT_EQ(s.face_count(), 4u) << ext;
    ASSERT_EQ(s.vertex_colors.size(), s.positions.size()) << ext;
    auto expect_color = [&](uint32_t v, const float* linear) {
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(linear_to_srgb(s.vertex_colors[3 * v + a]), linear_to_srgb(linear[a]), kStep)
            << ext << " vertex " << v;
      }
    };
    for (size_t f = 0; f < 4; ++f) {
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = s.indices[3 * f + k];
        const float x = s.positions[3 * v];
        if (f < 2) {  // the element's quad: the vertex at this position
          for (uint32_t w = 0; w < 4; ++w) {
            if (element.positions[3 * w] == x &&
                element.positions[3 * w + 1] == s.positions[3 * v + 1])
              expect_color(v, &element.vertex_colors[3 * w]);
          }
        } else {
          expect_color(v, &aggregate.face_colors[3 * (f - 2)]);
        }
      }
    }
    if (std::string(ext) == ".ply") {
      ASSERT_EQ(s.face_groups.size(), 4u);
      const std::string names[4] = {"(no group)", "(no group)", "group 3", "group 7"};
      for (size_t f = 0; f < 4; ++f) EXPECT_EQ(s.group_names.at(s.face_groups[f]), names[f]);
    }
  }
}

// The contrast-corrected colours of a simplified aggregate (Eq 23), not the elements' own, are
// what reaches the file.
TEST(Colors, ContrastCorrectedAggregateColoursReachTheFile) {
  stochastic::Aggregate a;
  const size_t n = 200;
  for (size_t e = 0; e < n; ++e) {
    const float x = float(e % 20) * 2, z = float(e / 20) * 2;
    a.positions.insert(a.positions.end(), {x, 0, z, x + 1, 0, z, x, 0, z + 1});
    a.indices.insert(a.indices.end(), {uint32_t(3 * e), uint32_t(3 * e + 1), uint32_t(3 * e + 2)});
    a.vertex_offsets.push_back(uint32_t(3 * (e + 1)));
    a.triangle_offsets.push_back(uint32_t(e + 1));
    const float t = float(e % 7) / 6;
    a.colors.push_back({0.1f + 0.6f * t, 0.5f - 0.3f * t, 0.2f});
    a.groups.push_back(0);
  }
  a.group_count = 1;
  stochastic::SimplifySettings settings;
  settings.lambda = 0.25;
  settings.alpha = 0.25;  // strong contrast correction, so the corrected colours differ
  settings.transition = 0;
  const stochastic::AggregateView view = stochastic::view_of(a);
  const stochastic::AggregateStatistics statistics = stochastic::compute_statistics(a);
  const SimplifiedPart part =
      aggregate_part(stochastic::simplify(view, statistics, settings), view);
  ASSERT_EQ(part.face_colors.size(), 3 * (part.indices.size() / 3));
  float largest_change = 0;
  for (size_t f = 0; f < part.indices.size() / 3; ++f) {
    for (int k = 0; k < 3; ++k)
      largest_change = std::max(
          largest_change,
          std::abs(linear_to_srgb(part.face_colors[3 * f + k]) - linear_to_srgb(a.colors[f][k])));
  }
  EXPECT_GT(largest_change, 3 * kStep);  // the correction is visible in 8 bits
  for (const char* ext : {".ply", ".obj", ".off"}) {
    const std::string path = temp(std::string("kept") + ext);
    write_parts(path, {&part});
    const TriangleSoup s = load_mesh(path);
    ASSERT_EQ(s.face_count(), part.indices.size() / 3) << ext;
    for (size_t f = 0; f < s.face_count(); ++f) {
      for (int k = 0; k < 3; ++k) {
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(linear_to_srgb(s.vertex_colors[3 * s.indices[3 * f + k] + c]),
                      linear_to_srgb(part.face_colors[3 * f + c]), kStep)
              << ext << " face " << f;
        }
      }
    }
  }
}

}  // namespace
}  // namespace thicket::hybrid
