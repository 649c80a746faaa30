// thicket pack, run as a user would: the element file it writes opens and holds the asset in
// the requested order; bad input exits with 2 and names the problem.
#include <gtest/gtest.h>

#include "../run_thicket.h"
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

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
    EXPECT_EQ(file.group_count(), 2u);  // leaf and flower
    EXPECT_GT(file.statistics().r, 0.0);
    EXPECT_EQ(file.prefix(3000).available, 3000u);  // every chunk verifies
  }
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
