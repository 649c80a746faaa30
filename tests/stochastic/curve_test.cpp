// Curve elements (hair, grass blades): the basis, the aggregate's curve arrays and their
// validation, and simplify's one-dimensional enlargement (every radius times the area scale).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "stochastic/aggregate.h"
#include "stochastic/area.h"
#include "stochastic/curves.h"
#include "stochastic/patches.h"
#include "stochastic/priority_order.h"
#include "stochastic/simplify.h"
#include "stochastic/statistics.h"
#include "stochastic/transition.h"
#include "test_aggregates.h"

namespace thicket::stochastic {
namespace {

constexpr double kPi = 3.14159265358979323846;

using testing::curve_area;
using testing::make_hairs;
using testing::make_mixed;

// The message of validate(a), or "" if it accepts a.
std::string problem(const Aggregate& a) {
  try {
    validate(a);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// One straight hair along x from (0,0,0) to (3,0,0), radius 0.1 everywhere, as a linear chain
// of 4 points, a Bezier segment or a B-spline of 4 points with the same straight line
// (B-spline: points spaced evenly, so the curve covers the middle third, x in [1, 2]).
std::vector<float> straight(size_t points, float radius = 0.1f) {
  std::vector<float> p(4 * points, 0.0f);
  for (size_t i = 0; i < points; ++i) {
    p[4 * i] = 3.0f * static_cast<float>(i) / static_cast<float>(points - 1);
    p[4 * i + 3] = radius;
  }
  return p;
}

TEST(Curves, ChainsInEachBasis) {
  EXPECT_EQ(chain_segments(CurveBasis::linear, 4), (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(chain_segments(CurveBasis::bezier, 7), (std::vector<uint32_t>{0, 3}));
  EXPECT_EQ(chain_segments(CurveBasis::bspline, 6), (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_THROW(chain_segments(CurveBasis::bezier, 6), std::invalid_argument);  // not 3k + 1
  EXPECT_THROW(chain_segments(CurveBasis::bspline, 3), std::invalid_argument);
  EXPECT_THROW(chain_segments(CurveBasis::linear, 1), std::invalid_argument);
  EXPECT_EQ(points_per_segment(CurveBasis::linear), 2u);
  EXPECT_EQ(points_per_segment(CurveBasis::bspline), 4u);
}

TEST(Curves, EvaluationAndMeasureOfAStraightHair) {
  // Bezier interpolates its end points; the uniform B-spline starts at (P0 + 4 P1 + P2) / 6.
  const std::vector<float> p = straight(4);
  EXPECT_DOUBLE_EQ(evaluate_segment(CurveBasis::bezier, p.data(), 0.0)[0], 0.0);
  EXPECT_DOUBLE_EQ(evaluate_segment(CurveBasis::bezier, p.data(), 1.0)[0], 3.0);
  EXPECT_NEAR(evaluate_segment(CurveBasis::bspline, p.data(), 0.0)[0], (0 + 4 * 1.0 + 2) / 6,
              1e-12);
  EXPECT_NEAR(evaluate_segment(CurveBasis::bspline, p.data(), 1.0)[0], 2.0, 1e-12);
  EXPECT_NEAR(evaluate_segment(CurveBasis::bezier, p.data(), 0.5)[3], 0.1, 1e-7);
  // Length 3 (Bezier, linear) and 1 (B-spline), area = length x 2 x radius. Straight chords
  // measure a straight curve exactly, up to float coordinates (1e-7 relative).
  const uint32_t linear[] = {0, 1, 2}, one[] = {0};
  CurveMeasure m = measure_curve(CurveBasis::linear, p.data(), linear, 3);
  EXPECT_NEAR(m.length, 3.0, 1e-6);
  EXPECT_NEAR(m.area, 3.0 * 2 * 0.1, 1e-6);
  m = measure_curve(CurveBasis::bezier, p.data(), one, 1);
  EXPECT_NEAR(m.length, 3.0, 1e-6);
  EXPECT_NEAR(m.area, 0.6, 1e-6);
  m = measure_curve(CurveBasis::bspline, p.data(), one, 1);
  EXPECT_NEAR(m.length, 1.0, 1e-6);
  EXPECT_NEAR(m.area, 0.2, 1e-6);
  // A quarter circle of radius 1 as a Bezier segment (the usual 0.5523 handles): length pi/2
  // within the 16 chords' deficit (pi/2 x (1 - cos(pi/64))... about 1e-3 relative, plus the
  // Bezier's own 3e-4 radial error).
  const float c = 0.5522847f;
  const std::vector<float> arc = {1, 0, 0, 0.1f, 1, c, 0, 0.1f, c, 1, 0, 0.1f, 0, 1, 0, 0.1f};
  EXPECT_NEAR(measure_curve(CurveBasis::bezier, arc.data(), one, 1).length, kPi / 2, 2e-3);
}

TEST(Curves, ScaleCurveMultipliesRadiiOnly) {
  const std::vector<float> in = straight(7);
  std::vector<float> out(in.size());
  scale_curve(in.data(), 7, 2.5, out.data());
  const uint32_t first[] = {0, 3};
  const CurveMeasure a = measure_curve(CurveBasis::bezier, in.data(), first, 2);
  const CurveMeasure b = measure_curve(CurveBasis::bezier, out.data(), first, 2);
  EXPECT_DOUBLE_EQ(a.length, b.length);
  EXPECT_NEAR(b.area, 2.5 * a.area, 1e-7 * b.area);  // float radius 0.25 exactly; sums in double
  for (size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(out[4 * i], in[4 * i]);
    EXPECT_FLOAT_EQ(out[4 * i + 3], 0.25f);
  }
}

TEST(CurveAggregate, BuildersKeepEveryArrayInStep) {
  const Aggregate a = make_mixed(30, 4);
  ASSERT_EQ(problem(a), "");
  EXPECT_EQ(a.element_count(), 30u);
  EXPECT_EQ(a.curve_point_offsets.size(), 31u);
  size_t curves = 0;
  for (size_t e = 0; e < 30; ++e) {
    EXPECT_EQ(a.is_curve(e), e % 3 == 2) << e;
    curves += a.is_curve(e);
  }
  EXPECT_EQ(a.curve_point_count(), 7 * curves);  // Bezier hairs: 7 points, 2 segments
  EXPECT_EQ(a.curve_segment_count(), 2 * curves);
  EXPECT_EQ(a.triangle_count(), 2 * (30 - curves));
  EXPECT_EQ(choose_scaling(a)[2], ElementScaling::width);
}

TEST(CurveAggregate, ValidateNamesEveryMalformation) {
  const Aggregate good = make_mixed(9, 5);
  ASSERT_EQ(problem(good), "");
  // Element 2 is the first hair: control points 0-6, segments 0 and 1 (first points 0 and 3).
  Aggregate a = good;
  a.curve_segment_offsets.pop_back();
  EXPECT_NE(problem(a).find("curve offset arrays must both be empty or have element count + 1"),
            std::string::npos)
      << problem(a);
  a = good;
  a.curve_indices[1] = 4;  // reads points 4-7, the next hair's first point
  EXPECT_NE(problem(a).find("segment 1 of curve element 2 reads control points 4-7, the element "
                            "owns 0-6"),
            std::string::npos)
      << problem(a);
  a = good;
  a.curve_points[4 * 3 + 3] = -0.01f;
  EXPECT_NE(problem(a).find("curve control point 3 has radius -0.01"), std::string::npos)
      << problem(a);
  a = good;
  a.curve_points[4 * 3 + 3] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(problem(a).find("radii must be finite"), std::string::npos) << problem(a);
  a = good;
  a.curve_points[4 * 5 + 1] = std::numeric_limits<float>::infinity();
  EXPECT_NE(problem(a).find("non-finite curve control point"), std::string::npos);
  {
    // One hair that also owns a triangle.
    Aggregate both;
    const std::vector<float> p = straight(4);
    append_curve_element(both, p.data(), 4, {1, 1, 1}, 0);
    both.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    both.indices = {0, 1, 2};
    both.vertex_offsets = {0, 3};
    both.triangle_offsets = {0, 1};
    EXPECT_NE(problem(both).find("element 0 has both triangles and a curve"), std::string::npos)
        << problem(both);
  }
  a = good;
  a.curve_segment_offsets[3] = a.curve_segment_offsets[2];  // hair 2 loses its segments to 5
  EXPECT_NE(problem(a).find("curve element 2 has control points but no segment"), std::string::npos)
      << problem(a);
  a = good;
  a.scaling = choose_scaling(a);
  ASSERT_EQ(problem(a), "");
  a.scaling[2] = ElementScaling::area;
  EXPECT_NE(problem(a).find("curve element 2 has scaling kind area"), std::string::npos);
  a = good;
  a.curve_basis = static_cast<CurveBasis>(7);
  EXPECT_NE(problem(a).find("unknown curve basis 7"), std::string::npos);
  a = good;
  a.curve_points.pop_back();
  EXPECT_NE(problem(a).find("not a multiple of 4"), std::string::npos);
  a = good;
  a.curve_point_offsets.back() += 1;
  EXPECT_NE(problem(a).find("curve offsets do not span"), std::string::npos);
  a = good;
  a.curve_point_offsets[3] = 20;  // element 3 (a leaf) would run from point 20 back to 7
  EXPECT_NE(problem(a).find("curve offsets decrease at element 3"), std::string::npos)
      << problem(a);
  Aggregate no_offsets = testing::make_square_leaves(3, 1);
  no_offsets.curve_points = {0, 0, 0, 1};
  EXPECT_NE(problem(no_offsets).find("curve points or segments but no curve offsets"),
            std::string::npos);
}

TEST(CurveAggregate, ReorderMovesCurvesWithTheirElements) {
  const Aggregate a = make_mixed(60, 6);
  const std::vector<uint32_t> order = random_priority_order(60, 2);
  const Aggregate r = reorder(a, order);
  ASSERT_EQ(problem(r), "");
  for (size_t i = 0; i < 60; ++i) {
    const uint32_t e = order[i];
    ASSERT_EQ(r.is_curve(i), a.is_curve(e));
    EXPECT_EQ(r.colors[i], a.colors[e]);
    if (!a.is_curve(e)) continue;
    const size_t count = a.curve_point_offsets[e + 1] - a.curve_point_offsets[e];
    ASSERT_EQ(r.curve_point_offsets[i + 1] - r.curve_point_offsets[i], count);
    for (size_t k = 0; k < 4 * count; ++k) {
      ASSERT_EQ(r.curve_points[4 * r.curve_point_offsets[i] + k],
                a.curve_points[4 * a.curve_point_offsets[e] + k]);
    }
    // Segments still start at the same point of their own element.
    for (uint32_t s = 0; s < r.curve_segment_offsets[i + 1] - r.curve_segment_offsets[i]; ++s) {
      EXPECT_EQ(r.curve_indices[r.curve_segment_offsets[i] + s] - r.curve_point_offsets[i],
                a.curve_indices[a.curve_segment_offsets[e] + s] - a.curve_point_offsets[e]);
    }
  }
  // Reordering back by the inverse permutation gives the original arrays.
  std::vector<uint32_t> inverse(60);
  for (uint32_t i = 0; i < 60; ++i) inverse[order[i]] = i;
  const Aggregate back = reorder(r, inverse);
  EXPECT_EQ(back.curve_points, a.curve_points);
  EXPECT_EQ(back.curve_indices, a.curve_indices);
  EXPECT_EQ(back.curve_point_offsets, a.curve_point_offsets);
  EXPECT_EQ(back.positions, a.positions);
}

TEST(CurveSimplify, WidthScalesByTheEq3Factor) {
  // Without the band (trans = 0) and with Eq 3 only, every kept hair is the first lambda N and
  // its radii are exactly 1/lambda times the originals; the control points do not move.
  const Aggregate hairs = reorder(make_hairs(1000, 7), random_priority_order(1000, 1));
  const AggregateStatistics st = compute_statistics(hairs);
  SimplifySettings settings;
  settings.transition = 0.0;
  settings.depth_correction = false;
  settings.contrast_correction = false;
  for (double lambda : {0.5, 0.25, 0.1, 0.01}) {
    settings.lambda = lambda;
    const SimplifiedAggregate out = simplify(hairs, st, settings);
    const size_t kept = static_cast<size_t>(std::lround(lambda * 1000));
    ASSERT_EQ(out.elements_rendered, kept);
    ASSERT_EQ(out.curve_points.size(), 4 * 7 * kept);
    ASSERT_EQ(out.curve_indices.size(), 2 * kept);
    EXPECT_TRUE(out.positions.empty());
    EXPECT_EQ(out.curve_basis, CurveBasis::bezier);
    const float s = static_cast<float>(area_scale_eq3(lambda));
    for (size_t i = 0; i < out.curve_points.size(); ++i) {
      const float in = hairs.curve_points[i];
      ASSERT_EQ(out.curve_points[i], i % 4 == 3 ? static_cast<float>((1.0 / lambda) * in) : in)
          << "lambda " << lambda << " float " << i;
      if (i % 4 == 3) {
        ASSERT_NEAR(out.curve_points[i], s * in, 1e-6f * s * in);
      }
    }
    EXPECT_EQ(out.curve_indices,
              std::vector<uint32_t>(hairs.curve_indices.begin(),
                                    hairs.curve_indices.begin() + static_cast<long>(2 * kept)));
  }
  // With Eq 6 the radius factor is Eq 6's s (the band's 1/lambda times s_hat, Eq 7).
  settings.depth_correction = true;
  settings.lambda = 0.1;
  const SimplifiedAggregate out = simplify(hairs, st, settings);
  const double s6 = area_scale_eq6(0.1, st.r);
  EXPECT_NEAR(out.curve_points[3] / hairs.curve_points[3], s6, 1e-6 * s6);
  EXPECT_LT(s6, 10.0);  // r > 0: less than Eq 3's 1/lambda
}

TEST(CurveSimplify, InTheBandEachRadiusFollowsTheBand) {
  const Aggregate hairs = reorder(make_hairs(500, 8), random_priority_order(500, 3));
  const AggregateStatistics st = compute_statistics(hairs);
  SimplifySettings settings;
  settings.lambda = 0.3;
  settings.depth_correction = false;
  const SimplifiedAggregate out = simplify(hairs, st, settings);
  const TransitionBand band(0.3, 0.1);
  ASSERT_EQ(out.elements_read, band.elements_read(500));  // x < 0.4: 200 hairs
  ASSERT_EQ(out.curve_points.size(), 4 * 7 * out.elements_read);
  for (size_t e = 0; e < out.elements_read; ++e) {
    const double s = band.scale_at(TransitionBand::position(e, 500));
    const float root = hairs.curve_points[4 * 7 * e + 3];
    ASSERT_NEAR(out.curve_points[4 * 7 * e + 3], s * root, 1e-6 * s * root) << e;
  }
}

// Sum of the side-on areas of an aggregate's triangles and curves: the input of the statistics.
double total_area(const Aggregate& a) {
  return compute_statistics(a).mean_element_area * static_cast<double>(a.element_count());
}

TEST(CurveSimplify, AreaPreservedInExpectationAcrossLambda) {
  // Hairs of random length (0.5 to 1.5 times the mean): sum over kept hairs of (scaled radius x
  // length) against the unsimplified sum, with Eq 3 and the band. For one order the kept hairs
  // are a random sample, so the ratio is 1 in expectation: averaged over 8 orders its standard
  // error is cv / sqrt(8 lambda N) with cv the hairs' coefficient of variation of area (about
  // 0.3); allow 4 standard errors plus the band's midpoint-sum error 2 / (lambda N).
  const size_t n = 20000;
  const Aggregate hairs = make_hairs(n, 9, CurveBasis::bspline);
  const double full = total_area(hairs);
  double mean = 0, m2 = 0;
  for (size_t e = 0; e < n; ++e) {
    const uint32_t s0 = hairs.curve_segment_offsets[e], s1 = hairs.curve_segment_offsets[e + 1];
    const double a = measure_curve(hairs.curve_basis, hairs.curve_points.data(),
                                   &hairs.curve_indices[s0], s1 - s0)
                         .area;
    const double delta = a - mean;
    mean += delta / static_cast<double>(e + 1);
    m2 += delta * (a - mean);
  }
  const double cv = std::sqrt(m2 / static_cast<double>(n)) / mean;
  ASSERT_GT(cv, 0.1);
  SimplifySettings settings;
  settings.depth_correction = false;
  for (double lambda : {0.002, 0.01, 0.1, 0.3, 0.7, 0.95, 1.0}) {
    settings.lambda = lambda;
    double ratio = 0;
    const int orders = 8;
    for (int seed = 0; seed < orders; ++seed) {
      const Aggregate ordered = reorder(hairs, random_priority_order(n, 100 + seed));
      const SimplifiedAggregate out = simplify(ordered, compute_statistics(ordered), settings);
      ratio += curve_area(out.curve_basis, out.curve_points, out.curve_indices) / full / orders;
    }
    const double tolerance =
        4 * cv / std::sqrt(orders * lambda * static_cast<double>(n)) + 2 / (lambda * double(n));
    EXPECT_NEAR(ratio, 1.0, tolerance) << "lambda " << lambda;
  }
  // At lambda = 1 nothing changes: every radius and point as it was.
  settings.lambda = 1.0;
  EXPECT_EQ(simplify(hairs, compute_statistics(hairs), settings).curve_points, hairs.curve_points);
}

TEST(CurveSimplify, MixedAggregateKeepsTrianglesAndCurvesApart) {
  const Aggregate mixed = reorder(make_mixed(3000, 10), random_priority_order(3000, 4));
  const AggregateStatistics st = compute_statistics(mixed);
  SimplifySettings settings;
  settings.lambda = 0.2;
  settings.alpha = 0.0;  // every colour collapses onto its group's mean
  const SimplifiedAggregate out = simplify(mixed, st, settings);
  size_t curves = 0, triangles = 0;
  for (size_t e = 0; e < out.elements_read; ++e) {
    curves +=
        mixed.is_curve(e) ? mixed.curve_segment_offsets[e + 1] - mixed.curve_segment_offsets[e] : 0;
    triangles += mixed.triangle_offsets[e + 1] - mixed.triangle_offsets[e];
  }
  EXPECT_EQ(out.curve_indices.size(), curves);
  EXPECT_EQ(out.indices.size(), 3 * triangles);
  EXPECT_GT(curves, 0u);
  for (uint32_t first : out.curve_indices)
    ASSERT_LE(size_t{first} + 4, out.curve_points.size() / 4);
  // Contrast per group, curves and triangles alike: exactly the two group means.
  std::set<std::array<float, 3>> colors;
  for (size_t i = 0; i < out.curve_segment_colors.size(); i += 3) {
    colors.insert({out.curve_segment_colors[i], out.curve_segment_colors[i + 1],
                   out.curve_segment_colors[i + 2]});
  }
  ASSERT_EQ(colors.size(), 2u);
  EXPECT_TRUE(colors.count(st.groups[0].mean));
  EXPECT_TRUE(colors.count(st.groups[1].mean));
  EXPECT_EQ(out.curve_segment_colors.size(), 3 * out.curve_indices.size());
}

TEST(CurveSimplify, ReadsOnlyThePrefixAndReusesBuffers) {
  Aggregate hairs = make_hairs(1000, 11);
  const AggregateStatistics st = compute_statistics(hairs);
  SimplifySettings settings;
  settings.lambda = 0.2;
  const size_t read = TransitionBand(0.2, 0.1).elements_read(1000);
  for (size_t i = 4 * size_t{hairs.curve_point_offsets[read]}; i < hairs.curve_points.size(); ++i) {
    hairs.curve_points[i] = std::nanf("");
  }
  hairs.curve_indices.back() = 0xFFFFFFFFu;  // past the prefix: would read out of bounds
  SimplifiedAggregate out = simplify(make_hairs(1000, 11), st, SimplifySettings{});  // larger
  simplify_into(view_of(hairs), st, settings, out);
  EXPECT_EQ(out.elements_read, 300u);
  EXPECT_EQ(out.curve_indices.size(), 600u);
  for (float p : out.curve_points) ASSERT_TRUE(std::isfinite(p));
}

TEST(CurveStatistics, AreaBoundsAndR) {
  // 10 straight linear hairs along x, length 10, radius 0.5, at y = 0.5, 1.5, ..., 9.5 in the
  // plane z = 0: they tile [0, 10] x [0, 10] seen along z. Area each 10 x 2 x 0.5 = 10.
  Aggregate a;
  a.curve_basis = CurveBasis::linear;
  for (int i = 0; i < 10; ++i) {
    const float y = 0.5f + static_cast<float>(i);
    const float p[] = {0, y, 0, 0.5f, 5, y, 0, 0.5f, 10, y, 0, 0.5f};
    append_curve_element(a, p, 3, {1, 1, 1}, 0);
  }
  ASSERT_EQ(problem(a), "");
  const AggregateStatistics st = compute_statistics(a);
  EXPECT_NEAR(st.mean_element_area, 10.0, 1e-9);
  EXPECT_NEAR(st.element_size, std::sqrt(10.0), 1e-9);
  // Bounds: control points widened by the radius.
  EXPECT_EQ(st.bounds_min, (std::array<float, 3>{-0.5f, 0.0f, -0.5f}));
  EXPECT_EQ(st.bounds_max, (std::array<float, 3>{10.5f, 10.0f, 0.5f}));
  // r: a curve's mean projection is pi/4 of its side-on area; the box is 11 x 10 x sqrt(10)
  // (a side thinner than the element size, here 1, counts as the element size), which
  // projects 2 (11 x 10 + (10 + 11) sqrt(10)) / 4 on average.
  EXPECT_NEAR(st.r_estimate, (kPi / 4 * 10.0) / ((110 + 21 * std::sqrt(10.0)) / 2), 1e-9);
  // Rendered along z: the hairs' quads tile the plane, D = 1, r = 1/N = 0.1. The sample grid
  // (11 x 10 units over 440 samples) puts 400 of 440 columns under the hairs exactly.
  EXPECT_NEAR(coverage_r(a, 2, 440), 0.1, 1e-9);
  // Along y every hair is a 10 x 1 rectangle, all on top of each other: D = 10, r = 1.
  EXPECT_NEAR(coverage_r(a, 1, 440), 1.0, 1e-9);
  // The r Eq 6 uses is that measurement, averaged over the axes that see any coverage: along x
  // every chord is end-on and covers nothing, so r = (0.1 + 1) / 2 (the 512-sample grid puts
  // the hairs' edges within a sample of their place: 1 %).
  EXPECT_NEAR(st.r, 0.55, 0.01 * 0.55);
  EXPECT_DOUBLE_EQ(st.r, (coverage_r(a, 2, kCoverageResolution) +
                          coverage_r(a, 1, kCoverageResolution)) / 2);
  // Each hair is 10 long, sqrt(10) times its size; k1 = N max(1, length / sqrt(a)) / (V / a),
  // V the covered area averaged over the same two axes: 100 along z, 10 x 1 along y.
  EXPECT_NEAR(st.element_length, 10.0, 1e-9);
  EXPECT_NEAR(st.k1, 10 * std::sqrt(10.0) / (55.0 / 10.0), 0.01 * st.k1);
}

TEST(CurveOrder, StratifiedOrderUsesTheControlPointMean) {
  // One hair per cell of a 16 x 16 x 16 grid, its control points centred in the cell, in
  // scrambled order; a B-spline hair's curve does not pass through its points, the mean does
  // not care. The first 512 priorities take one hair from each 2 x 2 x 2 block, as for points.
  Aggregate a;
  a.curve_basis = CurveBasis::bspline;
  Random random(12);
  const std::vector<uint32_t> cell_of = random_priority_order(4096, 13);
  for (uint32_t cell : cell_of) {
    const double c[3] = {(cell % 16 + random.uniform(0.3, 0.7)) / 16,
                         ((cell / 16) % 16 + random.uniform(0.3, 0.7)) / 16,
                         (cell / 256 + random.uniform(0.3, 0.7)) / 16};
    float p[20];
    for (int i = 0; i < 5; ++i) {
      const double u = (i - 2) * 0.005;  // a short hair along (1, 1, 0), centred on c
      p[4 * i] = static_cast<float>(c[0] + u);
      p[4 * i + 1] = static_cast<float>(c[1] + u);
      p[4 * i + 2] = static_cast<float>(c[2]);
      p[4 * i + 3] = 0.001f;
    }
    append_curve_element(a, p, 5, {0.5f, 0.5f, 0.5f}, 0);
  }
  const std::vector<StratificationFeatures> f = stratification_features(a);
  // The direction feature: (1, 1, 0)/sqrt 2, so n_x feature (1/sqrt 2 + 1)/2, n_z feature 1/2.
  // Float control points near 0.5 differ by 0.02: the direction is good to about 1e-5.
  EXPECT_NEAR(f[0][3], (1 / std::sqrt(2.0) + 1) / 2, 1e-4);
  EXPECT_NEAR(f[0][4], 0.5, 1e-4);
  for (uint64_t seed : {1, 2}) {
    const std::vector<uint32_t> order = stratified_priority_order(a, seed);
    ASSERT_EQ(std::set<uint32_t>(order.begin(), order.end()).size(), 4096u);
    std::set<int> blocks;
    for (size_t i = 0; i < 512; ++i) {
      const uint32_t cell = cell_of[order[i]];
      blocks.insert(static_cast<int>((cell % 16) / 2 + 8 * (((cell / 16) % 16) / 2) +
                                     64 * ((cell / 256) / 2)));
    }
    EXPECT_EQ(blocks.size(), 512u) << "seed " << seed;
  }
}

TEST(CurvePatches, EachPatchSimplifiesItsOwnCurves) {
  const Aggregate mixed = make_mixed(600, 14);
  std::vector<uint32_t> patch_of(600);
  for (size_t e = 0; e < 600; ++e) patch_of[e] = e < 300 ? 0 : 1;
  std::vector<uint32_t> offsets;
  const Aggregate ordered = reorder(mixed, patch_priority_order(mixed, patch_of, 2, 3, &offsets));
  const AggregateStatistics st = compute_statistics(ordered);
  SimplifySettings settings;
  settings.transition = 0.0;
  settings.depth_correction = false;  // lambda = 1 then leaves every radius exactly as it was
  const SimplifiedAggregate out =
      simplify_patches(view_of(ordered), offsets, {{1.0, 1.0}, {0.1, 1.0}}, st, settings);
  size_t segments = 0;  // all of patch 0, the first 30 of patch 1
  for (size_t e = 0; e < 330; ++e) {
    segments += ordered.curve_segment_offsets[e + 1] - ordered.curve_segment_offsets[e];
  }
  EXPECT_EQ(out.elements_read, 330u);
  EXPECT_EQ(out.curve_indices.size(), segments);
  for (uint32_t first : out.curve_indices)
    ASSERT_LE(size_t{first} + 4, out.curve_points.size() / 4);
  // Patch 0 at lambda 1 is unchanged: its curve points come first, as they were.
  const size_t patch0 = 4 * size_t{ordered.curve_point_offsets[300]};
  EXPECT_EQ(std::vector<float>(out.curve_points.begin(), out.curve_points.begin() + long(patch0)),
            std::vector<float>(ordered.curve_points.begin(),
                               ordered.curve_points.begin() + long(patch0)));
}

}  // namespace
}  // namespace thicket::stochastic
