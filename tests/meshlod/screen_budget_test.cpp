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
