#include "meshlod/screen_budget.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace thicket::meshlod {
namespace {

constexpr size_t kFaces = 100000;

TEST(FaceBudgetForScreen, TinyOnScreenGivesMinFaces) {
  EXPECT_EQ(face_budget_for_screen(kFaces, 0.0), 64u);  // defaults: 0.5 faces/pixel, min 64
  EXPECT_EQ(face_budget_for_screen(kFaces, 1.0), 64u);
  EXPECT_EQ(face_budget_for_screen(kFaces, 127.0), 64u);  // ceil(63.5) = 64
  EXPECT_EQ(face_budget_for_screen(kFaces, 130.0), 65u);  // first value above the floor
}

TEST(FaceBudgetForScreen, HugeOnScreenMeansNoDecimation) {
  EXPECT_EQ(face_budget_for_screen(kFaces, 2.0 * kFaces), kFaces);  // exactly one face / 2 px
  EXPECT_EQ(face_budget_for_screen(kFaces, 1e7), kFaces);
  EXPECT_EQ(face_budget_for_screen(kFaces, 1e300), kFaces);  // no size_t overflow
  EXPECT_EQ(face_budget_for_screen(kFaces, std::numeric_limits<double>::infinity()), kFaces);
}

TEST(FaceBudgetForScreen, InBetweenIsProportional) {
  EXPECT_EQ(face_budget_for_screen(kFaces, 10000.0), 5000u);
  EXPECT_EQ(face_budget_for_screen(kFaces, 20000.0), 10000u);
  EXPECT_EQ(face_budget_for_screen(kFaces, 20001.0), 10001u);  // ceil(10000.5)
  ScreenBudgetSettings s;
  s.faces_per_pixel = 2.0;
  s.min_faces = 0;
  EXPECT_EQ(face_budget_for_screen(kFaces, 1000.0, s), 2000u);
  EXPECT_EQ(face_budget_for_screen(kFaces, 0.25, s), 1u);
}

TEST(FaceBudgetForScreen, SmallMeshesAreNeverDecimated) {
  // min_faces above the mesh's own count: the mesh is already below the floor.
  EXPECT_EQ(face_budget_for_screen(10, 1.0), 10u);
  EXPECT_EQ(face_budget_for_screen(0, 1000.0), 0u);
}

TEST(FaceBudgetForScreen, ZeroFacesPerPixelGivesTheFloorEvenAtInfiniteArea) {
  ScreenBudgetSettings s;
  s.faces_per_pixel = 0.0;
  EXPECT_EQ(face_budget_for_screen(kFaces, std::numeric_limits<double>::infinity(), s), 64u);
}

TEST(FaceBudgetForScreen, RejectsInvalidInput) {
  EXPECT_THROW(face_budget_for_screen(kFaces, -1.0), std::invalid_argument);
  EXPECT_THROW(face_budget_for_screen(kFaces, std::nan("")), std::invalid_argument);
  ScreenBudgetSettings s;
  s.faces_per_pixel = -0.5;
  EXPECT_THROW(face_budget_for_screen(kFaces, 10.0, s), std::invalid_argument);
  s.faces_per_pixel = std::numeric_limits<double>::infinity();
  EXPECT_THROW(face_budget_for_screen(kFaces, 10.0, s), std::invalid_argument);
}

}  // namespace
}  // namespace thicket::meshlod

namespace thicket::meshlod {
namespace {

TEST(ObjectSpaceTolerance, OnePixelAtTheImagePlane) {
  // 90 degree vertical fov: at distance 10 the image plane is 2 * 10 * tan(45) = 20 units tall;
  // 1000 rows make a pixel 0.02 units.
  const double fov = 3.14159265358979323846 / 2;
  EXPECT_NEAR(object_space_tolerance(1.0, 10.0, fov, 1000), 0.02, 1e-15);
  // Linear in pixels and distance, inverse in the image height.
  EXPECT_NEAR(object_space_tolerance(2.5, 10.0, fov, 1000), 0.05, 1e-15);
  EXPECT_NEAR(object_space_tolerance(1.0, 40.0, fov, 1000), 0.08, 1e-15);
  EXPECT_NEAR(object_space_tolerance(1.0, 10.0, fov, 500), 0.04, 1e-15);
  // 60 degrees: tan(30) = 1/sqrt(3).
  EXPECT_NEAR(object_space_tolerance(1.0, 10.0, fov / 1.5, 1000), 0.02 / std::sqrt(3.0), 1e-15);
  EXPECT_EQ(object_space_tolerance(0.0, 10.0, fov, 1000), 0.0);
  EXPECT_EQ(object_space_tolerance(1.0, 0.0, fov, 1000), 0.0);  // camera on the surface
}

TEST(ObjectSpaceTolerance, RejectsInvalidInput) {
  const double fov = 1.0;
  EXPECT_THROW(object_space_tolerance(-1.0, 10.0, fov, 1000), std::invalid_argument);
  EXPECT_THROW(object_space_tolerance(std::nan(""), 10.0, fov, 1000), std::invalid_argument);
  EXPECT_THROW(object_space_tolerance(1.0, -1.0, fov, 1000), std::invalid_argument);
  EXPECT_THROW(object_space_tolerance(1.0, std::numeric_limits<double>::infinity(), fov, 1000),
               std::invalid_argument);
  EXPECT_THROW(object_space_tolerance(1.0, 10.0, 0.0, 1000), std::invalid_argument);
  EXPECT_THROW(object_space_tolerance(1.0, 10.0, 3.2, 1000), std::invalid_argument);
  EXPECT_THROW(object_space_tolerance(1.0, 10.0, fov, 0), std::invalid_argument);
}

}  // namespace
}  // namespace thicket::meshlod
