// thicket pack, run as a user would: the element file it writes opens and holds the asset in
// the requested order; bad input exits with 2 and names the problem.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "../run_thicket.h"
#include "hybrid/assets/card_texture.h"
#include "hybrid/frame/prepared_object.h"
#include "stochastic/element_file.h"

namespace {

using thicket::test::Outcome;
using thicket::test::run_thicket;

// Per test, so that tests CTest runs in parallel never share a file.
std::string temp(const std::string& name) {
  return testing::TempDir() + "/pack_" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" + name;
}

TEST(PackCommand, GeneratorToElementFile) {
  // Grouped by appearance as a scene's import groups the same shrub (leaf and flower, each
  // split further by colour and size), so that an element-file object renders as it would.
  thicket::hybrid::ObjectDescription shrub;
  thicket::hybrid::SagebrushSettings settings;
  settings.leaves = 3000;
  shrub.source = settings;
  const size_t groups = thicket::hybrid::prepare_object(shrub, 0, {}).statistics.groups.size();
  ASSERT_GE(groups, 2u);
  for (const std::string order : {"random", "stratified"}) {
    const std::string out = temp(order + ".thk");
    const Outcome r = run_thicket("pack --generator sagebrush --leaves 3000 --order " + order +
                                  " --seed 9 --chunk 256 -o " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    thicket::stochastic::ElementFile file(out);
    EXPECT_EQ(file.element_count(), 3000u);  // every leaf is one element
    EXPECT_EQ(file.order(), order == "random" ? thicket::stochastic::PriorityOrderKind::random
                                              : thicket::stochastic::PriorityOrderKind::stratified);
    EXPECT_EQ(file.order_seed(), 9u);
    EXPECT_EQ(file.chunk_elements(), 256u);
    EXPECT_EQ(file.group_count(), groups);
    EXPECT_GT(file.statistics().r, 0.0);
    // The escape weights, for scenes with simplification.visibility_correction.
    EXPECT_EQ(file.statistics().escape_weights.size(), 40u * 16);  // levels x bins
    EXPECT_EQ(file.prefix(3000).available, 3000u);  // every chunk verifies
  }
  // --escape-weights off: the same file without the table (scenes then render it uncorrected).
  const std::string out = temp("no-escape.thk");
  const Outcome r = run_thicket("pack --generator sagebrush --leaves 3000 --escape-weights off -o " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(thicket::stochastic::ElementFile(out).statistics().escape_weights.empty());
  EXPECT_EQ(run_thicket("pack --generator sagebrush --escape-weights maybe -o " + out).code, 2);
}

// Curves from the curve generators: one element per blade or hair, and a prefix for a lambda
// that maps only its first chunk.
TEST(PackCommand, CurveGeneratorsToElementFiles) {
  const std::string grass = temp("grass.thk"), fur = temp("fur.thk");
  ASSERT_EQ(run_thicket("pack --generator grass --leaves 2000 -o " + grass).code, 0);
  ASSERT_EQ(run_thicket("pack --generator furball --leaves 1500 -o " + fur).code, 0);
  thicket::stochastic::ElementFile g(grass), f(fur);
  EXPECT_EQ(g.element_count(), 2000u);
  EXPECT_EQ(g.curve_segment_count(), 2000u);  // one Bezier segment per blade
  EXPECT_EQ(g.triangle_count(), 0u);
  EXPECT_EQ(f.element_count(), 1500u);
  EXPECT_EQ(f.curve_segment_count(), 3000u);  // two per hair; the body (a mesh) is not packed
  EXPECT_EQ(f.group_count(), 2u);
  const auto view = g.prefix_for(0.25, 0.1);
  EXPECT_EQ(view.total_elements, 2000u);
  EXPECT_LT(view.available, 2000u);  // (0.25 + 0.1) N = 700, one chunk of 1,024: not the tail
}

TEST(PackCommand, SoupFileToElementFile) {
  // 200 separate unit triangles in a row: an OFF element soup.
  std::ofstream off(temp("soup.off"));
  off << "OFF\n600 200 0\n";
  for (int i = 0; i < 200; ++i) off << i * 2 << " 0 0\n" << i * 2 + 1 << " 0 0\n" << i * 2 << " 1 0\n";
  for (int i = 0; i < 200; ++i) off << "3 " << 3 * i << " " << 3 * i + 1 << " " << 3 * i + 2 << "\n";
  off.close();
  const Outcome r = run_thicket("pack " + temp("soup.off") + " -o " + temp("soup.thk"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(thicket::stochastic::ElementFile(temp("soup.thk")).element_count(), 200u);
}

// Cards from the generator: the leaf texture written beside the element file, recorded by its
// name, and the card sections (coverage: the leaf's diamond, half the card).
TEST(PackCommand, CardGeneratorWritesItsTextureBesideTheFile) {
  const std::filesystem::path dir = temp("cards");
  std::filesystem::create_directories(dir);
  const Outcome r = run_thicket("pack --generator sagebrush --cards --leaves 500 -o " +
                                (dir / "cards.thk").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "thicket-leaf-card-v3.exr"));
  thicket::stochastic::ElementFile file((dir / "cards.thk").string());
  ASSERT_TRUE(file.has_texcoords() && file.has_coverage() && file.has_texture_means());
  EXPECT_TRUE(std::filesystem::equivalent(file.texture().albedo, dir / "thicket-leaf-card-v3.exr"));
  const auto view = file.prefix(500);
  EXPECT_NEAR(view.coverage[0], 0.5, 0.01);  // as Cards.ImportMeasuresHalfTheCard...
  EXPECT_NE(r.output.find("cards: texture"), std::string::npos) << r.output;
  EXPECT_EQ(run_thicket("pack --generator grass --cards -o " + (dir / "x.thk").string()).code, 2);
}

// An OBJ of cards (map_Kd and map_d on their material) packed into another folder: the file
// records the texture relative to its own folder, and holds the cards as a scene's import of the
// OBJ measures them.
TEST(PackCommand, ObjCardsRecordTheirTextureRelativeToTheElementFile) {
  namespace fs = std::filesystem;
  const fs::path dir = temp("obj-cards");
  fs::create_directories(dir / "asset" / "textures");
  fs::create_directories(dir / "packed");
  const std::string texture =
      thicket::hybrid::write_leaf_card_texture((dir / "asset" / "textures").string());
  {
    std::ofstream mtl(dir / "asset" / "cards.mtl");
    mtl << "newmtl leaf\nKd 0.3 0.6 0.2\nmap_Kd textures/thicket-leaf-card-v3.exr\n"
           "map_d textures/thicket-leaf-card-v3.exr\n";
    std::ofstream obj(dir / "asset" / "cards.obj");
    obj << "mtllib cards.mtl\nusemtl leaf\n";
    // 300 separate unit-texture cards, 0.2 across, on a 20 x 15 grid.
    for (int i = 0; i < 300; ++i) {
      const float x = float(i % 20), y = float(i / 20), z = 0.1f * float(i % 7);
      obj << "v " << x << " " << y << " " << z << "\nv " << x + 0.2f << " " << y << " " << z
          << "\nv " << x + 0.2f << " " << y + 0.2f << " " << z << "\nv " << x << " " << y + 0.2f
          << " " << z << "\n";
    }
    obj << "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";
    for (int i = 0; i < 300; ++i) {
      const int v = 4 * i + 1;
      obj << "f " << v << "/1 " << v + 1 << "/2 " << v + 2 << "/3 " << v + 3 << "/4\n";
    }
  }
  const std::string out = (dir / "packed" / "cards.thk").string();
  const Outcome r = run_thicket("pack " + (dir / "asset" / "cards.obj").string() + " -o " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  thicket::stochastic::ElementFile file(out);
  ASSERT_EQ(file.element_count(), 300u);
  ASSERT_TRUE(file.has_texcoords() && file.has_coverage() && file.has_texture_means());
  EXPECT_TRUE(fs::equivalent(file.texture().albedo, texture)) << file.texture().albedo;
  EXPECT_TRUE(fs::equivalent(file.texture().alpha, texture));
  EXPECT_EQ(
      file.texture().albedo,
      (dir / "packed" / "../asset/textures/thicket-leaf-card-v3.exr").lexically_normal().string());
  // The same cards as the OBJ imported into a scene (the same priority order, seed 1): coverage,
  // texture means and colours (the multiplier times the mean) bit for bit.
  thicket::hybrid::ObjectDescription d;
  d.source = thicket::hybrid::MeshSource{(dir / "asset" / "cards.obj").string()};
  const thicket::hybrid::PreparedObject o = thicket::hybrid::prepare_object(d, 0, {});
  ASSERT_EQ(o.aggregate.coverage.size(), 300u);
  const auto view = file.prefix(300);
  EXPECT_NEAR(view.coverage[0], 0.5, 0.01);
  EXPECT_EQ(std::vector<float>(view.coverage, view.coverage + 300), o.aggregate.coverage);
  for (size_t e = 0; e < 300; ++e) {
    ASSERT_EQ(view.texture_means[e], o.aggregate.texture_means[e]) << e;
    ASSERT_EQ(view.colors[e], o.aggregate.colors[e]) << e;
  }
  EXPECT_EQ(std::vector<float>(view.texcoords, view.texcoords + 2400), o.aggregate.texcoords);
}

TEST(PackCommand, BadInputExitsWithTwo) {
  Outcome r = run_thicket("pack -o " + temp("x.thk"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("give either an input file or --generator"), std::string::npos);
  r = run_thicket("pack --generator sagebrush --order zigzag -o " + temp("x.thk"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--order must be random or stratified (got 'zigzag')"),
            std::string::npos);
  r = run_thicket("pack " + temp("missing.obj") + " -o " + temp("x.thk"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(temp("missing.obj")), std::string::npos);
  r = run_thicket("pack --generator sagebrush --leaves 10 -o /no/such/folder/x.thk");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("the output folder /no/such/folder does not exist"), std::string::npos);
  r = run_thicket("pack --generator trees -o " + temp("x.thk"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("unknown --generator 'trees'"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(temp("x.thk")));
}

}  // namespace
