// A small forest: many instances of a few prototypes spread from near to far. Every instance is
// planned as it would be alone, and the copies they share are one per prototype and level.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "hybrid/frame/frame_plan.h"
#include "hybrid/frame/scene.h"
#include "render/sampling.h"

namespace thicket::hybrid {
namespace {

double unit(uint64_t x) { return static_cast<double>(render::mix64(x) >> 11) * 0x1.0p-53; }

// Three small shrubs of their own seeds and sizes on the ground ahead of the camera, instances
// from 2 to 80 units away, turned and scaled by hashes of their index; some behind the camera.
SceneDescription small_forest(size_t instances) {
  SceneDescription s;
  s.source = "<small forest>";
  s.camera.width = 96;
  s.camera.height = 64;
  s.camera.vertical_fov_degrees = 45.f;
  s.camera.eye = {0.f, 2.f, 0.f};
  s.camera.look_at = {0.f, 0.f, -12.f};
  s.render.samples_per_axis = 2;
  for (int p = 0; p < 3; ++p) {
    ObjectDescription o;
    o.name = "shrub" + std::to_string(p);
    SagebrushSettings shrub;
    shrub.seed = 11 + static_cast<uint64_t>(p);
    shrub.leaves = 400 + 200 * static_cast<uint32_t>(p);
    shrub.height = 0.8f + 0.3f * static_cast<float>(p);
    o.source = shrub;
    s.objects.push_back(o);
  }
  for (size_t k = 0; k < instances; ++k) {
    InstanceDescription i;
    i.object = static_cast<size_t>(unit(3 * k) * 3.0);
    const double r = 2.0 + 78.0 * unit(3 * k + 1);
    const double angle = 1.4 * (unit(3 * k + 2) - 0.5) + (k % 10 == 0 ? 3.14159 : 0.0);
    const float scale = static_cast<float>(0.75 + 0.5 * unit(7 * k));
    i.transform = compose_transform(
        {static_cast<float>(r * std::sin(angle)), 0.f, static_cast<float>(-r * std::cos(angle))},
        {0.f, static_cast<float>(360.0 * unit(5 * k)), 0.f}, {scale, scale, scale});
    s.instances.push_back(i);
  }
  return s;
}

class SmallForest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new SceneDescription(small_forest(600));
    objects_ = new std::vector<PreparedObject>(prepare_scene(*scene_));
  }
  static void TearDownTestSuite() {
    delete objects_;
    delete scene_;
  }
  static SceneDescription* scene_;
  static std::vector<PreparedObject>* objects_;
};
SceneDescription* SmallForest::scene_ = nullptr;
std::vector<PreparedObject>* SmallForest::objects_ = nullptr;

// The copies one instance is drawn with: (level, share of the paths) per copy.
std::map<double, double> copies_of(const FramePlan& plan, size_t instance) {
  std::map<double, double> copies;
  for (const InstanceGroup& g : plan.groups) {
    for (size_t m = 0; m < g.members.size(); ++m) {
      if (g.members[m] != instance) continue;
      copies[g.plan.aggregate->lambda] +=
          double(g.member_paths[m].end) - double(g.member_paths[m].begin);
    }
  }
  return copies;
}

TEST_F(SmallForest, EveryInstanceIsPlannedAsItWouldBeAlone) {
  const FramePlan all = plan_frame(*objects_, *scene_, true);
  ASSERT_EQ(all.instances.size(), scene_->instances.size());
  size_t skipped = 0, blended = 0;
  for (size_t k = 0; k < scene_->instances.size(); ++k) {
    SceneDescription alone = *scene_;
    alone.instances = {scene_->instances[k]};
    const FramePlan one = plan_frame(*objects_, alone, true);
    const ObjectPlan& a = all.instances[k];
    const ObjectPlan& b = one.instances[0];
    EXPECT_EQ(a.id, objects_->size() + k);
    EXPECT_EQ(a.skipped, b.skipped) << k;
    EXPECT_EQ(a.on_screen, b.on_screen) << k;
    EXPECT_EQ(a.decision, b.decision) << k;
    skipped += a.skipped ? 1 : 0;
    if (a.skipped) continue;
    ASSERT_TRUE(a.aggregate && b.aggregate);
    EXPECT_EQ(a.aggregate->b, b.aggregate->b) << k;
    EXPECT_EQ(a.aggregate->lambda, b.aggregate->lambda) << k;
    EXPECT_EQ(a.aggregate->alpha, b.aggregate->alpha) << k;
    EXPECT_EQ(a.aggregate->elements_read, b.aggregate->elements_read) << k;
    EXPECT_EQ(a.aggregate->decision, b.aggregate->decision) << k;
    // The same shared levels, each for the same share of the paths.
    const std::map<double, double> copies = copies_of(all, k);
    EXPECT_EQ(copies, copies_of(one, 0)) << k;
    blended += copies.size() > 1 ? 1 : 0;
  }
  // The forest exercises what it should: instances skipped (behind the camera), blended, whole.
  EXPECT_GT(skipped, 0u);
  EXPECT_GT(blended, 0u);
  EXPECT_LT(skipped, scene_->instances.size() / 2);
}

TEST_F(SmallForest, CopiesAreOnePerPrototypeAndLevel) {
  const FramePlan plan = plan_frame(*objects_, *scene_, true);
  const int levels = scene_->simplification.instance_levels;
  std::set<std::pair<size_t, double>> seen;
  std::map<size_t, std::pair<double, double>> range;  // per prototype, the levels' j from/to
  size_t members = 0;
  for (const InstanceGroup& g : plan.groups) {
    ASSERT_TRUE(g.plan.aggregate);
    const double lambda = g.plan.aggregate->lambda;
    EXPECT_TRUE(seen.insert({g.object, lambda}).second)
        << "two copies of object " << g.object << " at lambda " << lambda;
    // Every copy on a shared level 2^(-j / levels).
    const double j = -std::log2(lambda) * levels;
    EXPECT_NEAR(j, std::round(j), 1e-9) << lambda;
    auto [it, inserted] = range.emplace(g.object, std::make_pair(j, j));
    it->second = {std::min(it->second.first, j), std::max(it->second.second, j)};
    members += g.members.size();
  }
  size_t bound = 0;
  for (const auto& [object, js] : range) {
    bound += static_cast<size_t>(std::llround(js.second - js.first)) + 1;
  }
  EXPECT_LE(plan.groups.size(), bound);  // distinct copies <= prototypes x levels spanned
  EXPECT_EQ(range.size(), 3u);
  EXPECT_LT(plan.groups.size(), scene_->instances.size() / 3);  // sharing happens
  EXPECT_GT(members, plan.groups.size());
}

}  // namespace
}  // namespace thicket::hybrid
