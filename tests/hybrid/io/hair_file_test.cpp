// Hair models in the HAIR format (hybrid/io/hair_file.h): read against the format's layout written
// here byte by byte, rejected with a clear message when broken, written back, split into
// patches, and used end to end (scene object, thicket pack, thicket simplify).
#include "hybrid/assets/hair_asset.h"
#include "hybrid/io/hair_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hybrid/input_error.h"
#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/prepared_object.h"
#include "../run_thicket.h"
#include "stochastic/curves.h"

namespace thicket::hybrid {
namespace {

std::string temp(const std::string& name) {
  return testing::TempDir() + "/hair_" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" + name;
}

// A HAIR file written field by field from the format's description (not by write_hair).
struct RawHair {
  std::vector<uint16_t> segments;  // empty: no segments array
  std::vector<float> points, thickness, transparency, colors;
  uint32_t hair_count = 0, point_count = 0, default_segments = 0;
  float default_thickness = 0.01f, default_color[3] = {0.5f, 0.4f, 0.3f};
  bool points_array = true;
  std::string signature = "HAIR";

  void write(const std::string& path) const {
    std::ofstream out(path, std::ios::binary);
    const auto u32 = [&](uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
    const auto f32 = [&](float v) { out.write(reinterpret_cast<const char*>(&v), 4); };
    out.write(signature.data(), 4);
    u32(hair_count);
    u32(point_count);
    u32((segments.empty() ? 0u : 1u) | (points_array ? 2u : 0u) | (thickness.empty() ? 0u : 4u) |
        (transparency.empty() ? 0u : 8u) | (colors.empty() ? 0u : 16u));
    u32(default_segments);
    f32(default_thickness);
    f32(0.f);
    for (float c : default_color) f32(c);
    const std::string info(88, '\0');
    out.write(info.data(), 88);
    out.write(reinterpret_cast<const char*>(segments.data()), 2 * segments.size());
    for (const auto* v : {&points, &thickness, &transparency, &colors}) {
      out.write(reinterpret_cast<const char*>(v->data()), 4 * v->size());
    }
  }
};

// Three hairs of 2, 0 and 3 segments (7 points), with every optional array.
RawHair three_hairs() {
  RawHair h;
  h.segments = {2, 0, 3};
  h.hair_count = 3;
  h.point_count = 3 + 1 + 4;
  for (uint32_t p = 0; p < h.point_count; ++p) {
    h.points.insert(h.points.end(), {float(p), 2.f * float(p), -1.f});
    h.thickness.push_back(0.1f * float(p + 1));
    h.transparency.push_back(0.f);
    h.colors.insert(h.colors.end(), {0.1f * float(p), 0.5f, 1.f});
  }
  return h;
}

TEST(HairFile, ReadsTheFormatsArrays) {
  const std::string path = temp("three.hair");
  three_hairs().write(path);
  EXPECT_TRUE(is_hair_file(path));
  const stochastic::Aggregate a = load_hair(path);
  ASSERT_EQ(a.element_count(), 2u);  // the hair of no segment is left out
  EXPECT_EQ(a.curve_basis, stochastic::CurveBasis::linear);
  EXPECT_EQ(a.curve_segment_count(), 2u + 3u);
  // Hair 0: points 0-2; hair 2: points 4-7 (point 3 is the empty hair's).
  const std::vector<std::vector<uint32_t>> source = {{0, 1, 2}, {4, 5, 6, 7}};
  for (size_t e = 0; e < 2; ++e) {
    ASSERT_EQ(a.curve_point_offsets[e + 1] - a.curve_point_offsets[e], source[e].size());
    double red = 0;
    for (size_t k = 0; k < source[e].size(); ++k) {
      const float* q = &a.curve_points[4 * (a.curve_point_offsets[e] + k)];
      const float p = float(source[e][k]);
      EXPECT_EQ(q[0], p);
      EXPECT_EQ(q[1], 2.f * p);
      EXPECT_EQ(q[2], -1.f);
      EXPECT_FLOAT_EQ(q[3], 0.5f * 0.1f * (p + 1));  // radius = thickness / 2
      red += 0.1 * p;
    }
    EXPECT_FLOAT_EQ(a.colors[e][0], float(red / double(source[e].size())));  // the points' mean
    EXPECT_FLOAT_EQ(a.colors[e][1], 0.5f);
  }
}

TEST(HairFile, DefaultsStandInForMissingArrays) {
  RawHair h;
  h.hair_count = 4;
  h.default_segments = 5;
  h.point_count = 4 * 6;
  for (uint32_t p = 0; p < h.point_count; ++p)
    h.points.insert(h.points.end(), {float(p), 0.f, 0.f});
  const std::string path = temp("defaults.hair");
  h.write(path);
  const stochastic::Aggregate a = load_hair(path);
  ASSERT_EQ(a.element_count(), 4u);
  EXPECT_EQ(a.curve_segment_count(), 20u);
  for (size_t k = 3; k < a.curve_points.size(); k += 4) EXPECT_FLOAT_EQ(a.curve_points[k], 0.005f);
  for (const auto& c : a.colors) EXPECT_FLOAT_EQ(c[2], 0.3f);
}

TEST(HairFile, BrokenFilesAreRejectedByName) {
  struct Case {
    std::string name, message;
    RawHair hair;
  };
  std::vector<Case> cases;
  RawHair h = three_hairs();
  h.signature = "HAIX";
  cases.push_back({"signature", "not a HAIR file", h});
  h = three_hairs();
  h.hair_count = 4000000000u;  // more than the file holds: refused before allocating
  h.point_count = 4000000000u;
  cases.push_back({"counts", "and point_count 4000000000 need", h});
  h = three_hairs();
  h.point_count = 9;
  h.points.resize(27, 0.f);
  h.thickness.resize(9, 0.1f);
  h.transparency.resize(9, 0.f);
  h.colors.resize(27, 0.f);
  cases.push_back({"sum", "segments need 8 points; the header's point_count is 9", h});
  h = three_hairs();
  h.points[3 * 5 + 1] = std::nanf("");
  cases.push_back({"nan", "point 5 has a non-finite coordinate", h});
  h = three_hairs();
  h.thickness[2] = -1.f;
  cases.push_back({"thickness", "point 2 has thickness -1", h});
  h = three_hairs();
  h.points_array = false;
  cases.push_back({"no points", "has no points array", h});
  h = three_hairs();
  h.thickness.assign(h.thickness.size(), 0.f);
  cases.push_back({"invisible", "every point has thickness 0", h});
  for (const Case& c : cases) {
    const std::string path = temp(c.name + ".hair");
    c.hair.write(path);
    try {
      load_hair(path);
      ADD_FAILURE() << c.name << ": accepted";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(c.message), std::string::npos) << c.name << ": " << what;
    }
  }
  // Cut short after the header: the arrays it names are missing.
  const std::string path = temp("short.hair");
  three_hairs().write(path);
  std::filesystem::resize_file(path, 140);
  EXPECT_THROW(load_hair(path), InputError);
  std::filesystem::resize_file(path, 60);
  EXPECT_THROW(load_hair(path), InputError);
}

// The aggregate's curves as a renderer-ready part, every segment in its element's colour.
SimplifiedPart part_of(const stochastic::Aggregate& a) {
  SimplifiedPart p;
  p.curve_basis = a.curve_basis;
  p.curve_points = a.curve_points;
  p.curve_indices = a.curve_indices;
  for (size_t e = 0; e < a.element_count(); ++e) {
    for (uint32_t s = a.curve_segment_offsets[e]; s < a.curve_segment_offsets[e + 1]; ++s) {
      p.curve_colors.insert(p.curve_colors.end(), a.colors[e].begin(), a.colors[e].end());
    }
  }
  return p;
}

TEST(HairFile, WrittenHairReadsBackAsItWas) {
  const std::string in = temp("three.hair"), out = temp("out.hair");
  three_hairs().write(in);
  const stochastic::Aggregate a = load_hair(in);
  write_hair(out, part_of(a));
  const stochastic::Aggregate b = load_hair(out);
  EXPECT_EQ(b.curve_points, a.curve_points);
  EXPECT_EQ(b.curve_point_offsets, a.curve_point_offsets);
  for (size_t e = 0; e < a.element_count(); ++e) {
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(b.colors[e][c], a.colors[e][c]);
  }

  // Cubic curves become polylines of 8 chords per segment through the curve.
  stochastic::Aggregate bezier;
  bezier.curve_basis = stochastic::CurveBasis::bezier;
  const std::vector<float> control = {0, 0,  0, 0.1f, 1, 1,  0, 0.1f, 2, 1, 0, 0.1f, 3, 0, 0, 0.1f,
                                      4, -1, 0, 0.2f, 5, -1, 0, 0.2f, 6, 0, 0, 0.3f};
  stochastic::append_curve_element(bezier, control.data(), 7, {0.2f, 0.3f, 0.4f}, 0);
  write_hair(out, part_of(bezier));
  const stochastic::Aggregate polyline = load_hair(out);
  ASSERT_EQ(polyline.curve_point_count(), 2u * 8u + 1u);
  for (int k = 0; k <= 16; ++k) {
    const double u = (k % 8) / 8.0;
    const int segment = std::min(k / 8, 1);
    const auto expected = stochastic::evaluate_segment(
        stochastic::CurveBasis::bezier, &control[12 * size_t(segment)], k == 16 ? 1.0 : u);
    for (int c = 0; c < 4; ++c) {
      EXPECT_NEAR(polyline.curve_points[4 * size_t(k) + c], expected[c], 1e-6) << k << " " << c;
    }
  }
}

// n hairs rooted at random over the square [0, 1] x [0, 1] at z = 0, each a straight hair up z.
void write_hair_field(const std::string& path, uint32_t n, float thickness = 0.002f) {
  RawHair h;
  h.hair_count = n;
  h.default_segments = 2;
  h.point_count = 3 * n;
  h.default_thickness = thickness;
  // Roots at random (a fixed LCG): hair grows at independent places, as Eq 6 assumes; a
  // regular grid would line hairs up behind one another in some views.
  uint64_t state = 12345;
  const auto uniform = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return float((state >> 40) & 0xffffff) / float(1 << 24);
  };
  for (uint32_t i = 0; i < n; ++i) {
    const float x = uniform(), y = uniform();
    for (int k = 0; k < 3; ++k) h.points.insert(h.points.end(), {x, y, 0.05f * float(k)});
  }
  h.write(path);
}

TEST(HairFile, RootPatchesAreGridCellsOfTheRoots) {
  const std::string path = temp("field.hair");
  write_hair_field(path, 10000);
  const stochastic::Aggregate a = load_hair(path);
  const RootPatches p = hair_root_patches(a, 64);
  ASSERT_EQ(p.patch_of_element.size(), a.element_count());
  EXPECT_LE(p.patch_count, 64u);
  EXPECT_GE(p.patch_count, 16u);  // a flat field fills a grid's cells in two of its three axes
  // Each patch is compact: its roots span at most its cell (the field's side over the cells
  // per side, here at least 4 of them).
  std::vector<float> lo(p.patch_count * 2, 2.f), hi(p.patch_count * 2, -1.f);
  std::set<uint32_t> used;
  for (size_t e = 0; e < a.element_count(); ++e) {
    const uint32_t q = p.patch_of_element[e];
    used.insert(q);
    const float* root = &a.curve_points[4 * size_t{a.curve_point_offsets[e]}];
    for (int k = 0; k < 2; ++k) {
      lo[2 * q + k] = std::min(lo[2 * q + k], root[k]);
      hi[2 * q + k] = std::max(hi[2 * q + k], root[k]);
    }
  }
  EXPECT_EQ(used.size(), p.patch_count);  // no empty patch
  for (uint32_t q = 0; q < p.patch_count; ++q) {
    for (int k = 0; k < 2; ++k) EXPECT_LE(hi[2 * q + k] - lo[2 * q + k], 0.25f) << q;
  }
  EXPECT_EQ(hair_root_patches(a, 64).patch_of_element, p.patch_of_element);  // deterministic
  EXPECT_EQ(hair_root_patches(a, 1).patch_count, 1u);
}

TEST(HairFile, SceneObjectRendersItsCoverageSimplified) {
  const std::string path = temp("field.hair");
  write_hair_field(path, 40000, 0.001f);
  SceneDescription s;
  s.source = "<test>";
  s.camera.width = 192;
  s.camera.height = 128;
  s.camera.vertical_fov_degrees = 20.f;
  s.camera.eye = {0.5f, -6.f, 7.f};  // far enough that the field is below full detail
  s.camera.look_at = {0.5f, 0.5f, 0.f};
  s.render.samples_per_axis = 2;
  ObjectDescription hair;
  hair.name = "hair";
  hair.source = CurvesSource{path};
  s.objects = {hair};
  std::vector<PreparedObject> objects = prepare_scene(s);
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_EQ(objects[0].element_count(), 40000u);
  EXPECT_GT(objects[0].patch_count(), 4u);  // planned per patch like a grown asset
  const FrameResult full = render_frame(objects, s, false);
  const FrameResult simple = render_frame(objects, s, true);
  EXPECT_LT(simple.curve_segments, full.curve_segments / 2);
  // Each kept hair is widened by Eq 3/6 within the band: the hair covers as many pixels. 5 %:
  // as for the grass field (CurvePatches), the renderer's sampling and the overlap Eq 6 models.
  double cover_full = 0, cover_simple = 0;
  for (float a : full.image.alpha) cover_full += a;
  for (float a : simple.image.alpha) cover_simple += a;
  EXPECT_GT(cover_full, 500.0);  // the field is in view (about 40 x 30 of its pixels)
  EXPECT_NEAR(cover_simple / cover_full, 1.0, 0.05);
}

TEST(HairFile, PackAndSimplifyFromTheCommandLine) {
  const std::string hair = temp("field.hair"), packed = temp("field.thke");
  write_hair_field(hair, 20000);
  const test::Outcome c = test::run_thicket("classify --json " + hair);
  ASSERT_EQ(c.code, 0) << c.output;
  const nlohmann::json report = nlohmann::json::parse(c.output);
  EXPECT_EQ(report["aggregate"]["elements"], 20000);
  EXPECT_TRUE(report["element_detail"].empty());
  EXPECT_GT(report["aggregate"]["patches"].get<int>(), 1);  // about 2,000 hairs each: 10 or fewer
  EXPECT_LE(report["aggregate"]["patches"].get<int>(), 10);
  const test::Outcome p = test::run_thicket("pack " + hair + " -o " + packed);
  ASSERT_EQ(p.code, 0) << p.output;
  for (const std::string& input : {hair, packed}) {
    const std::string out = temp("kept.hair");
    const test::Outcome r = test::run_thicket("simplify " + input + " --lambda 0.25 --transition 0.1 -o " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    const stochastic::Aggregate kept = load_hair(out);
    // Every element of the band's prefix, x < lambda + t, is kept (at a scale that fades to 0
    // at its end): (lambda + t) N = 0.35 N, each patch's rounding at most one hair (the hair
    // file is read patch by patch; the element file, one prefix).
    EXPECT_NEAR(double(kept.element_count()), 0.35 * 20000, 16) << input;
    // Spread over the whole field, not its first patches: roots in every quarter.
    int quarters[4] = {0, 0, 0, 0};
    for (size_t e = 0; e < kept.element_count(); ++e) {
      const float* root = &kept.curve_points[4 * size_t{kept.curve_point_offsets[e]}];
      ++quarters[(root[0] > 0.5f ? 1 : 0) + (root[1] > 0.5f ? 2 : 0)];
    }
    for (int q : quarters) EXPECT_GT(q, int(kept.element_count() / 5)) << input;
  }
  // A scene with the hair as an object: simplified for its camera, the kept curves written
  // beside the object's PLY.
  const std::string scene = temp("scene.json"), folder = temp("scene-out");
  std::ofstream(scene) << R"({"camera": {"eye": [0.5, -6, 7], "look_at": [0.5, 0.5, 0], "fov": 20},
    "render": {"width": 192, "height": 128, "spp": 4},
    "objects": [{"name": "lawn", "curves": ")"
                       << hair << R"("}]})";
  const test::Outcome sc = test::run_thicket("simplify " + scene + " -o " + folder);
  ASSERT_EQ(sc.code, 0) << sc.output;
  EXPECT_TRUE(std::filesystem::exists(folder + "/lawn.ply"));
  const stochastic::Aggregate from_scene = load_hair(folder + "/lawn.hair");
  EXPECT_GT(from_scene.element_count(), 1000u);
  EXPECT_LT(from_scene.element_count(), 20000u);  // fewer than the model's: simplified
  // A mesh output says the curves are not in it.
  const test::Outcome ply =
      test::run_thicket("simplify " + hair + " --lambda 0.25 -o " + temp("kept.ply"));
  EXPECT_NE(ply.output.find("write a .hair file for curves"), std::string::npos) << ply.output;
  // A broken hair file: exit 2, named.
  std::filesystem::resize_file(hair, 200);
  const test::Outcome bad = test::run_thicket("pack " + hair + " -o " + packed);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find(hair), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace thicket::hybrid
