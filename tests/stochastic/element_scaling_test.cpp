#include "stochastic/element_scaling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "stochastic/aggregate.h"
#include "stochastic/simplify.h"
#include "stochastic/statistics.h"

namespace thicket::stochastic {
namespace {

// Area of a planar polygon given as a triangle fan over its vertices, in 3D.
double fan_area(const std::vector<float>& p) {
  double area = 0;
  for (size_t i = 1; i + 1 < p.size() / 3; ++i) {
    double u[3], v[3];
    for (int c = 0; c < 3; ++c) u[c] = p[3 * i + c] - p[c], v[c] = p[3 * (i + 1) + c] - p[c];
    const double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2],
                 z = u[0] * v[1] - u[1] * v[0];
    area += 0.5 * std::sqrt(x * x + y * y + z * z);
  }
  return area;
}

double distance(const std::vector<float>& p, int a, int b) {
  double d2 = 0;
  for (int c = 0; c < 3; ++c) d2 += (p[3 * a + c] - p[3 * b + c]) * (p[3 * a + c] - p[3 * b + c]);
  return std::sqrt(d2);
}

//  A grass blade, 10 long and 1 wide, tilted out of every axis plane:
//    3 -------------------- 2
//    |                      |      length along (1, 1, 1)/sqrt 3, width along (1, -1, 0)/sqrt 2
//    0 -------------------- 1
std::vector<float> blade() {
  const double l[3] = {1 / std::sqrt(3.0), 1 / std::sqrt(3.0), 1 / std::sqrt(3.0)};
  const double w[3] = {1 / std::sqrt(2.0), -1 / std::sqrt(2.0), 0};
  std::vector<float> p;
  for (auto [a, b] : {std::pair{0.0, 0.0}, {10.0, 0.0}, {10.0, 1.0}, {0.0, 1.0}}) {
    for (int c = 0; c < 3; ++c) p.push_back(static_cast<float>(5 + a * l[c] + b * w[c]));
  }
  return p;
}

TEST(ElementScaling, WidthScalingMultipliesAreaAndKeepsLength) {
  const std::vector<float> in = blade();
  // Up to s = 5 the blade is no wider than long (WidthScalingStopsWhereTheElementIsSquare).
  for (double s : {0.25, 2.0, 4.9}) {
    std::vector<float> out(in.size());
    scale_element(in.data(), 4, s, ElementScaling::width, out.data());
    // The vertex-pair diameter of a 10 x 1 rectangle is its diagonal, 5.7 degrees off the
    // length: the map keeps the diagonal's component and scales the rest, which keeps the area
    // factor s exactly (an affine map of determinant s) but mixes a little length into width.
    // Float coordinates near 5..15: 1e-5 relative.
    EXPECT_NEAR(fan_area(out), s * fan_area(in), 1e-5 * s * fan_area(in)) << s;
    // The diagonal itself, the length axis, is unchanged.
    EXPECT_NEAR(distance(out, 0, 2), distance(in, 0, 2), 1e-4) << s;
  }
}

// Widest extent across the length axis, measured as scale_element defines it: twice the largest
// distance of a vertex from the axis through the centroid.
double width_across(const std::vector<float>& p, int a, int b) {
  double axis[3], centroid[3] = {0, 0, 0}, length = distance(p, a, b), widest = 0;
  for (int c = 0; c < 3; ++c) axis[c] = (p[3 * b + c] - p[3 * a + c]) / length;
  const size_t n = p.size() / 3;
  for (size_t v = 0; v < n; ++v) {
    for (int c = 0; c < 3; ++c) centroid[c] += p[3 * v + c] / double(n);
  }
  for (size_t v = 0; v < n; ++v) {
    double d[3], along = 0, across2 = 0;
    for (int c = 0; c < 3; ++c) d[c] = p[3 * v + c] - centroid[c], along += d[c] * axis[c];
    for (int c = 0; c < 3; ++c) across2 += std::pow(d[c] - along * axis[c], 2);
    widest = std::max(widest, 2 * std::sqrt(across2));
  }
  return widest;
}

// Width scaling never makes an element wider than it is long: the sagebrush leaf, a 20 x 8
// diamond (widest 8 across its 20 length), takes s = 20 / 8 = 2.5 in width alone; past that the
// rest of s goes both ways, so at s = 100 it is a square-proportioned diamond of sqrt(40) times
// its length, whose area is still 100 times the leaf's.
TEST(ElementScaling, WidthScalingStopsWhereTheElementIsSquare) {
  const std::vector<float> diamond = {0, 0, 0, 10, 4, 0, 20, 0, 0, 10, -4, 0};
  for (double s : {2.0, 2.5, 3.0, 100.0, 1e4}) {
    std::vector<float> out(diamond.size());
    scale_element(diamond.data(), 4, s, ElementScaling::width, out.data());
    const double length = distance(out, 0, 2), across = width_across(out, 0, 2);
    EXPECT_NEAR(fan_area(out), s * 80.0, 1e-5 * s * 80.0) << s;  // Eq 3's area, always
    if (s <= 2.5) {
      EXPECT_NEAR(length, 20.0, 1e-5) << s;  // the length is kept
      EXPECT_NEAR(across, 8.0 * s, 1e-5 * s) << s;
    } else {
      const double both = std::sqrt(s / 2.5);
      EXPECT_NEAR(length, 20.0 * both, 1e-5 * both * 20) << s;
      EXPECT_NEAR(across, length, 1e-5 * length) << s;  // as wide as long, never wider
    }
  }
  // The 10 x 1 blade at s = 1000 (it would be 1000 wide and 10 long): no wider than long.
  const std::vector<float> in = blade();
  std::vector<float> out(in.size());
  scale_element(in.data(), 4, 1000.0, ElementScaling::width, out.data());
  EXPECT_NEAR(fan_area(out), 1000.0 * fan_area(in), 1e-4 * 1000.0 * fan_area(in));
  EXPECT_LE(width_across(out, 0, 2), distance(out, 0, 2) * (1 + 1e-5));
}

TEST(ElementScaling, AreaScalingIsUniform) {
  const std::vector<float> in = blade();
  std::vector<float> out(in.size());
  scale_element(in.data(), 4, 9.0, ElementScaling::area, out.data());
  EXPECT_NEAR(fan_area(out), 90.0, 1e-3);       // 10 x 1 times 9 (float rounding near 15)
  EXPECT_NEAR(distance(out, 0, 1), 30.0, 1e-4);  // both sides by sqrt(9) = 3
  EXPECT_NEAR(distance(out, 1, 2), 3.0, 1e-4);
}

TEST(ElementScaling, ChosenByElongation) {
  // Blade: length = diagonal sqrt(101), area 10, width = area/length ~ 1: elongation ~ 10.
  EXPECT_EQ(choose_scaling(blade().data(), 4, 10.0), ElementScaling::width);
  // Square of side 1: diagonal sqrt 2, width 1/sqrt 2, elongation 2.
  const std::vector<float> square = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  EXPECT_EQ(choose_scaling(square.data(), 4, 1.0), ElementScaling::area);
  // The sagebrush leaf, a 20 x 8 diamond: length 20, area 80, width 4: elongation 5.
  const std::vector<float> diamond = {0, 0, 0, 10, 4, 0, 20, 0, 0, 10, -4, 0};
  EXPECT_EQ(choose_scaling(diamond.data(), 4, 80.0), ElementScaling::width);
  EXPECT_EQ(choose_scaling(diamond.data(), 4, 80.0, 6.0), ElementScaling::area);
  // Degenerate: no length or no area is left alone (area scaling of a point is a point).
  EXPECT_EQ(choose_scaling(square.data(), 1, 1.0), ElementScaling::area);
  EXPECT_EQ(choose_scaling(square.data(), 4, 0.0), ElementScaling::area);
}

TEST(ElementScaling, SimplifyUsesEachElementsKind) {
  // Four elements: blade, square, blade, square. At lambda = 1/2 with no band (trans = 0) and
  // Eq 3 only, the first two are read and enlarged by s = 2: the blade keeps its length axis,
  // the square grows by sqrt 2 on each side.
  Aggregate a;
  a.group_count = 1;
  const std::vector<float> square = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  for (int copy = 0; copy < 2; ++copy) {
    const uint32_t base = static_cast<uint32_t>(a.positions.size() / 3);
    const std::vector<float> b = blade();
    a.positions.insert(a.positions.end(), b.begin(), b.end());
    a.positions.insert(a.positions.end(), square.begin(), square.end());
    for (uint32_t e = 0; e < 2; ++e) {
      const uint32_t v = base + 4 * e;
      a.indices.insert(a.indices.end(), {v, v + 1, v + 2, v, v + 2, v + 3});
      a.vertex_offsets.push_back(v + 4);
      a.triangle_offsets.push_back(static_cast<uint32_t>(a.indices.size() / 3));
      a.colors.push_back({1, 1, 1});
      a.groups.push_back(0);
    }
  }
  a.scaling = choose_scaling(a);
  ASSERT_EQ(a.scaling, (std::vector<ElementScaling>{ElementScaling::width, ElementScaling::area,
                                                    ElementScaling::width, ElementScaling::area}));
  SimplifySettings settings;
  settings.lambda = 0.5;
  settings.transition = 0.0;
  settings.depth_correction = false;
  const SimplifiedAggregate out = simplify(a, compute_statistics(a), settings);
  ASSERT_EQ(out.elements_read, 2u);
  const std::vector<float> blade_out(out.positions.begin(), out.positions.begin() + 12);
  const std::vector<float> square_out(out.positions.begin() + 12, out.positions.begin() + 24);
  EXPECT_NEAR(fan_area(blade_out), 20.0, 1e-4);  // 10 x 1, doubled (float rounding near 15)
  EXPECT_NEAR(distance(blade_out, 0, 2), distance(blade(), 0, 2), 1e-4);
  EXPECT_NEAR(fan_area(square_out), 2.0, 1e-5);
  EXPECT_NEAR(distance(square_out, 0, 1), std::sqrt(2.0), 1e-5);
}

}  // namespace
}  // namespace thicket::stochastic
