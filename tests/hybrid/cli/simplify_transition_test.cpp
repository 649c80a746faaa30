// thicket simplify --lambda L writes a static asset: exactly the first L N elements, all at full
// size; --transition T adds the fade band an animation needs (section 3.5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "hybrid/io/mesh_import.h"
#include "stochastic/transition.h"
#include "tests/hybrid/run_thicket.h"

namespace thicket::hybrid {
namespace {

std::string temp(const std::string& name) {
  const std::string dir = testing::TempDir() + "/transition_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

std::vector<double> triangle_areas(const TriangleSoup& s) {
  std::vector<double> areas;
  for (size_t f = 0; f < s.face_count(); ++f) {
    const float* p[3];
    for (int k = 0; k < 3; ++k) p[k] = &s.positions[3 * size_t{s.indices[3 * f + k]}];
    const double u[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    const double v[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    const double c[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                         u[0] * v[1] - u[1] * v[0]};
    areas.push_back(0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]));
  }
  return areas;
}

TEST(SimplifyTransition, LambdaKeepsExactlyLambdaNFullSizeElementsAndTheFlagAddsTheBand) {
  // 400 equal loose triangles, far apart: an aggregate of 400 one-triangle elements.
  const size_t n = 400;
  const std::string in = temp("soup.obj");
  {
    std::ofstream obj(in);
    for (size_t e = 0; e < n; ++e) {
      const double x = double(e % 20), z = double(e / 20);
      obj << "v " << x << " 0 " << z << "\nv " << x + 0.1 << " 0 " << z << "\nv " << x << " 0.1 "
          << z << "\n";
    }
    for (size_t e = 0; e < n; ++e)
      obj << "f " << 3 * e + 1 << " " << 3 * e + 2 << " " << 3 * e + 3 << "\n";
  }
  const double lambda = 0.25, t = 0.1;

  const test::Outcome still =
      test::run_thicket("simplify " + in + " -o " + temp("still.ply") + " --lambda 0.25");
  ASSERT_EQ(still.code, 0) << still.output;
  const std::vector<double> kept = triangle_areas(load_mesh(temp("still.ply")));
  // The elements with x_i = (i + 1/2) / N < lambda: i < lambda N - 1/2, ceil(lambda N - 1/2) of
  // them, which TransitionBand computes the same way with t = 0.
  EXPECT_EQ(kept.size(), size_t(std::ceil(lambda * n - 0.5)));
  EXPECT_EQ(kept.size(), stochastic::TransitionBand(lambda, 0).elements_read(n));
  // All at full size: one area scale for every kept element (float coordinates: 1e-4 relative).
  const auto [small, large] = std::minmax_element(kept.begin(), kept.end());
  EXPECT_NEAR(*small / *large, 1.0, 1e-4);

  const test::Outcome band = test::run_thicket("simplify " + in + " -o " + temp("band.ply") +
                                               " --lambda 0.25 --transition 0.1");
  ASSERT_EQ(band.code, 0) << band.output;
  const std::vector<double> faded = triangle_areas(load_mesh(temp("band.ply")));
  EXPECT_EQ(faded.size(), size_t(std::ceil((lambda + t) * n - 0.5)));
  EXPECT_EQ(faded.size(), stochastic::TransitionBand(lambda, t).elements_read(n));
  // The band's last elements shrink towards zero area (scale (lambda + t - x) / 2t at x near
  // lambda + t: the last of 140 is at x = 0.34875, scale 1/160 of the full one).
  const auto [least, most] = std::minmax_element(faded.begin(), faded.end());
  EXPECT_LT(*least / *most, 0.05);
  // The band's first elements are at full size, the scale the still asset has.
  EXPECT_NEAR(*most / *large, 1.0, 1e-4);

  // Scenes are written as render draws them: their simplification.transition decides.
  const test::Outcome scene =
      test::run_thicket("simplify " + std::string(THICKET_SOURCE_DIR) + "/data/demo.json -o " +
                        temp("frame") + " --transition 0.1");
  EXPECT_EQ(scene.code, 2) << scene.output;
  EXPECT_NE(scene.output.find("--transition apply to a mesh"), std::string::npos) << scene.output;
}

}  // namespace
}  // namespace thicket::hybrid
