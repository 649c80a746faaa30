// Element-file objects (scene key `elements`) made by `thicket pack` against the same asset held
// in memory: card trees keep their texture (format version 4's card sections and texture
// record), and the escape weights pack measures correct them as an in-memory object's are.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "../run_thicket.h"
#include "../small_scene.h"
#include "hybrid/assets/generators.h"
#include "hybrid/diagnostics.h"
#include "hybrid/assets/pack.h"
#include "hybrid/frame/escape_calibration.h"
#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/frame/simplify_object.h"
#include "hybrid/frame/stats_json.h"
#include "hybrid/input_error.h"
#include "render/escape_weights.h"
#include "stochastic/coverage_table.h"
#include "stochastic/element_file.h"

namespace thicket::hybrid {
namespace {

namespace fs = std::filesystem;

// A folder of this test's own (CTest runs tests in parallel).
fs::path folder() {
  const fs::path f = fs::path(testing::TempDir()) /
                     ("element_file_objects_" +
                      std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  fs::create_directories(f);
  return f;
}

// The demo scene's plant (3,000 sagebrush leaves, as cards or not) alone on its terrain, far
// enough to be simplified (lambda about 0.6) and a few hundred pixels large.
SceneDescription plant_scene(bool cards) {
  SceneDescription s = thicket::test::small_demo_scene(4.0);
  s.objects[0].get<SagebrushSettings>()->leaves = 3000;
  s.objects[0].get<SagebrushSettings>()->cards = cards;
  s.objects = {s.objects[0], s.objects[2]};  // no rock
  s.camera.width = 160;
  s.camera.height = 120;
  s.render.samples_per_axis = 2;
  return s;
}

// `thicket pack` of the scene's plant, run as a user would.
std::string pack(const SceneDescription& s, const fs::path& out) {
  const SagebrushSettings& plant = *s.objects[0].get<SagebrushSettings>();
  const test::Outcome r =
      test::run_thicket("pack --generator sagebrush --leaves " + std::to_string(plant.leaves) +
                        (plant.cards ? " --cards" : "") + " -o " + out.string());
  EXPECT_EQ(r.code, 0) << r.output;
  return out.string();
}

// The plant's mean radiance over the pixels whose object id is the plant's, and their count.
struct PlantPixels {
  double rgb[3] = {0, 0, 0};
  size_t pixels = 0;
};
PlantPixels plant_pixels(const FrameResult& f) {
  PlantPixels m;
  for (size_t p = 0; p < f.image.object_id.size(); ++p) {
    if (f.image.object_id[p] != f.plans[0].id) continue;
    ++m.pixels;
    for (int c = 0; c < 3; ++c) m.rgb[c] += f.image.rgb[3 * p + c];
  }
  for (int c = 0; c < 3; ++c) m.rgb[c] /= std::max<size_t>(m.pixels, 1);
  return m;
}

TEST(ElementFileObjects, PackedCardTreeRendersAsTheInMemoryCardTree) {
  const SceneDescription in_memory = plant_scene(true);
  const fs::path dir = folder() / "packed";
  fs::create_directories(dir);
  const std::string file = pack(in_memory, dir / "cards.thk");
  {
    stochastic::ElementFile packed(file);
    EXPECT_EQ(packed.version(), 6u);
    EXPECT_TRUE(packed.has_texcoords() && packed.has_coverage() && packed.has_texture_means());
    // The leaf texture beside the file, recorded by its name alone.
    EXPECT_TRUE(fs::equivalent(packed.texture().albedo, dir / "thicket-leaf-card-v3.exr"))
        << packed.texture().albedo;
    EXPECT_EQ(packed.texture().alpha, packed.texture().albedo);
  }
  SceneDescription from_file = in_memory;
  from_file.objects[0].source = ElementsSource{file};

  std::vector<PreparedObject> memory_objects = prepare_scene(in_memory);
  std::vector<PreparedObject> file_objects = prepare_scene(from_file);
  ASSERT_TRUE(file_objects[0].element_file);
  EXPECT_FALSE(file_objects[0].aggregate_texture.empty());
  // pack imports as a scene does (cards measured, then grouped by appearance), in the same
  // priority order (seed 1 both): the same groups and statistics.
  ASSERT_EQ(file_objects[0].statistics.groups.size(), memory_objects[0].statistics.groups.size());
  EXPECT_EQ(file_objects[0].statistics.mean_element_area,
            memory_objects[0].statistics.mean_element_area);

  // Its escape weights probed through the cards' alpha mask, as a scene's import measures them.
  ASSERT_EQ(file_objects[0].statistics.escape_weights.size(),
            size_t(stochastic::kCoverageLevels * render::kEscapeBins));
  EXPECT_EQ(file_objects[0].statistics.escape_weights,
            measure_escape_weights(memory_objects[0].aggregate, memory_objects[0].statistics,
                                   frame_simplify_settings(SimplificationSettings{}, true), {},
                                   memory_objects[0].aggregate_texture));

  const FrameResult memory = render_frame(memory_objects, in_memory, true);
  const FrameResult packed = render_frame(file_objects, from_file, true);
  ASSERT_TRUE(memory.plans[0].aggregate && packed.plans[0].aggregate);
  const double lambda = memory.plans[0].aggregate->lambda;
  ASSERT_LT(lambda, 0.9);
  EXPECT_EQ(packed.plans[0].aggregate->lambda, lambda);
  // The same elements, texture coordinates, texture pull and texture: the same image, bit for
  // bit (the same arithmetic on the same floats; only where they are read from differs).
  EXPECT_EQ(packed.image.rgb, memory.image.rgb);
  EXPECT_EQ(packed.image.alpha, memory.image.alpha);
  const PlantPixels a = plant_pixels(memory), b = plant_pixels(packed);
  ASSERT_GT(a.pixels, 100u);
  EXPECT_EQ(b.pixels, a.pixels);
  for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(b.rgb[c], a.rgb[c]) << "channel " << c;

  // What the element file rendered before version 4 (no texture: solid quads): the cards'
  // whole rectangles, twice each leaf's area, so more plant pixels; fewer than twice as many,
  // as the plant's dense middle covers its pixels either way (measured: 361 against 279,
  // 1.29x). The texture is what made the image above match.
  file_objects[0].aggregate_texture = {};
  const PlantPixels solid = plant_pixels(render_frame(file_objects, from_file, true));
  EXPECT_GT(double(solid.pixels), 1.15 * double(a.pixels));
}

TEST(ElementFileObjects, AMissingTextureIsBadInputNamingTheFile) {
  const fs::path dir = folder();
  const std::string file = pack(plant_scene(true), dir / "cards.thk");
  fs::remove(dir / "thicket-leaf-card-v3.exr");
  SceneDescription s = plant_scene(true);
  s.objects[0].source = ElementsSource{file};
  try {
    prepare_scene(s);
    FAIL() << "a card file without its texture was prepared";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file + ": the texture '"), std::string::npos) << what;
    EXPECT_NE(what.find("thicket-leaf-card-v3.exr' it records does not exist"), std::string::npos)
        << what;
  }
}

// The escape weights thicket pack measures (for the default settings) are the ones a scene's
// import measures for the same plant: with simplification.visibility_correction the element
// file's object is corrected, renders as the in-memory one, and darker than uncorrected (the
// kept elements' larger gaps let in more sun and sky than the whole plant's, which the weights
// take back: render/escape_weights.h).
TEST(ElementFileObjects, PackedEscapeWeightsCorrectTheElementFileObject) {
  SceneDescription in_memory = plant_scene(false);
  in_memory.simplification.visibility_correction = true;
  const std::string file = pack(in_memory, folder() / "plant.thk");
  ASSERT_EQ(stochastic::ElementFile(file).statistics().escape_weights.size(),
            size_t(stochastic::kCoverageLevels * render::kEscapeBins));
  SceneDescription corrected = in_memory;
  corrected.objects[0].source = ElementsSource{file};
  SceneDescription uncorrected = corrected;
  uncorrected.simplification.visibility_correction = false;

  std::vector<PreparedObject> memory_objects = prepare_scene(in_memory);
  std::vector<PreparedObject> file_objects = prepare_scene(corrected);
  EXPECT_EQ(file_objects[0].statistics.escape_weights, memory_objects[0].statistics.escape_weights);

  const FrameResult with = render_frame(file_objects, corrected, true);
  const FrameResult without = render_frame(file_objects, uncorrected, true);
  const FrameResult memory = render_frame(memory_objects, in_memory, true);
  ASSERT_TRUE(with.plans[0].aggregate);
  ASSERT_LT(with.plans[0].aggregate->lambda, 0.9);
  EXPECT_TRUE(to_json(with)["objects"][0]["aggregate"]["visibility_corrected"].get<bool>())
      << to_json(with).dump();
  EXPECT_FALSE(to_json(without)["objects"][0]["aggregate"]["visibility_corrected"].get<bool>());
  EXPECT_EQ(with.image.rgb, memory.image.rgb);  // as the in-memory object, corrected
  // Darker on the plant in every channel; the rest of the image (the ground the camera sees
  // past the plant, its shadow) is what the weights leave alone.
  const PlantPixels w = plant_pixels(with), u = plant_pixels(without);
  ASSERT_EQ(w.pixels, u.pixels);
  ASSERT_GT(w.pixels, 100u);
  for (int c = 0; c < 3; ++c) EXPECT_LT(w.rgb[c], u.rgb[c]) << "channel " << c;
}

// Packing without the escape weights (PackSettings::escape_weights, for packs that do not need
// them): the file has none, and a scene asking for the correction renders it uncorrected.
TEST(ElementFileObjects, EscapeWeightsCanBeLeftOutOfAPack) {
  SagebrushSettings plant;
  plant.leaves = 3000;
  PackSettings settings;
  settings.escape_weights = false;
  const std::string file = (folder() / "plain.thk").string();
  pack_elements(generate_sagebrush(plant), "sagebrush", file, settings);
  EXPECT_TRUE(stochastic::ElementFile(file).statistics().escape_weights.empty());
  SceneDescription s = plant_scene(false);
  s.simplification.visibility_correction = true;
  s.objects[0].source = ElementsSource{file};
  std::vector<PreparedObject> objects = prepare_scene(s);
  const FrameResult f = render_frame(objects, s, true);
  ASSERT_TRUE(f.plans[0].aggregate);
  EXPECT_FALSE(f.plans[0].aggregate->visibility_corrected);
}

}  // namespace
}  // namespace thicket::hybrid

namespace thicket::hybrid {
namespace {

// pack measures the escape weights with the silhouette factor on, as frames of the default
// settings build the kept elements, and says so in the file (format version 6); a scene that
// turns the factor off is told its weights will over-correct, and one that keeps it is not.
TEST(ElementFileObjects, AMismatchedSilhouetteSettingIsNamed) {
  const SceneDescription in_memory = plant_scene(false);
  const fs::path dir = folder() / "packed";
  fs::create_directories(dir);
  const std::string file = pack(in_memory, dir / "leaves.thk");
  ASSERT_TRUE(stochastic::ElementFile(file).statistics().escape_weights_with_silhouette);
  auto notes_of = [&](bool coverage) {
    SceneDescription s = in_memory;
    s.objects[0].source = ElementsSource{file};
    s.simplification.coverage = coverage;
    std::vector<std::string> lines;
    set_diagnostics_sink([&lines](const std::string& line) { lines.push_back(line); });
    std::vector<PreparedObject> objects = prepare_scene(s);
    set_diagnostics_sink(nullptr);
    size_t named = 0;
    for (const std::string& line : lines) {
      named += line.find(file) != std::string::npos &&
               line.find("measured with the silhouette factor") != std::string::npos &&
               line.find("over-correct") != std::string::npos;
    }
    return named;
  };
  EXPECT_EQ(notes_of(false), 1u);
  EXPECT_EQ(notes_of(true), 0u);
}

}  // namespace
}  // namespace thicket::hybrid
