// Determinism and numerical stability of the whole pipeline.
#include <gtest/gtest.h>

#include "../small_scene.h"

#include <cmath>

#include "bench/demo.h"
#include "hybrid/frame/pipeline.h"

namespace thicket::hybrid {
namespace {

SceneDescription small_scene(double distance) {
  return thicket::test::small_demo_scene(distance);
}

// No NaN, no infinity, no negative radiance anywhere in the image.
void expect_finite(const render::Image& image, const std::string& what) {
  size_t bad = 0;
  for (float v : image.rgb) bad += !(std::isfinite(v) && v >= 0.f);
  for (float a : image.alpha) bad += !(a >= 0.f && a <= 1.f);
  EXPECT_EQ(bad, 0u) << what;
}

TEST(Determinism, SameImageOnOneAndTwoThreadsAndAcrossRuns) {
  SceneDescription s = small_scene(20.0);
  std::vector<PreparedObject> objects = prepare_scene(s);
  s.render.threads = 1;
  const FrameResult one = render_frame(objects, s, true);
  s.render.threads = 2;
  const FrameResult two = render_frame(objects, s, true);
  const FrameResult again = render_frame(objects, s, true);
  EXPECT_EQ(one.image.rgb, two.image.rgb);  // bit-identical, not merely close
  EXPECT_EQ(one.image.object_id, two.image.object_id);
  EXPECT_EQ(two.image.rgb, again.image.rgb);
  // And a fresh import of the same scene gives the same priority order, hence the same image.
  std::vector<PreparedObject> reimported = prepare_scene(s);
  EXPECT_EQ(render_frame(reimported, s, true).image.rgb, one.image.rgb);
}

TEST(NumericalStability, ExtremeParametersGiveFiniteImages) {
  struct Case {
    const char* what;
    double distance;
    double h;
    int samples_per_axis;
    float scale;
  };
  const Case cases[] = {
      {"lambda near 1/N: the plant a fraction of a pixel", 1e5, 0.5, 2, 1.f},
      {"h near 0", 60.0, 1e-9, 2, 1.f},
      {"h = 1/2", 60.0, 0.5, 2, 1.f},
      {"k_max = 1", 60.0, 0.3, 1, 1.f},
      {"camera inside the plant", 0.0, 0.5, 2, 1.f},
      {"tiny scene (1e-6 units)", 20.0, 0.5, 2, 1e-6f},
      {"huge scene (1e6 units)", 20.0, 0.5, 2, 1e6f},
  };
  for (const Case& c : cases) {
    SceneDescription s = small_scene(c.distance);
    s.simplification.h = c.h;
    s.render.samples_per_axis = c.samples_per_axis;
    if (c.distance == 0.0) {
      s.camera.eye = {0.05f, 0.5f, 0.05f};
      s.camera.look_at = {1.f, 0.5f, 1.f};
    }
    for (auto& o : s.objects) o.scale = c.scale;
    for (int a = 0; a < 3; ++a) {
      s.camera.eye[a] *= c.scale;
      s.camera.look_at[a] *= c.scale;
    }
    s.objects[1].position = {-1.2f * c.scale, 0.f, -0.3f * c.scale};
    std::vector<PreparedObject> objects = prepare_scene(s);
    const FrameResult f = render_frame(objects, s, true);
    expect_finite(f.image, c.what);
    const AggregatePlan& a = *f.plans[0].aggregate;
    EXPECT_TRUE(std::isfinite(a.lambda) && a.lambda > 0 && a.lambda <= 1) << c.what;
    EXPECT_TRUE(std::isfinite(a.alpha) && a.alpha > 0 && a.alpha <= 1) << c.what;
    EXPECT_GE(a.elements_rendered, 1u) << c.what;  // never simplified to nothing
  }
}

}  // namespace
}  // namespace thicket::hybrid
