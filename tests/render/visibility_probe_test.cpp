// render::probe_visibility against geometry whose answer is known.
#include "render/visibility_probe.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace thicket::render {
namespace {

// A square in the plane z = h, half-width w, as two triangles appended to m.
void add_square(TriangleMesh& m, float h, float w) {
  const uint32_t b = static_cast<uint32_t>(m.positions.size() / 3);
  m.positions.insert(m.positions.end(), {-w, -w, h, w, -w, h, w, w, h, -w, w, h});
  m.indices.insert(m.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
}

TEST(VisibilityProbe, NothingAboveMeansLitAndARoofShadesTheUpperSide) {
  TriangleMesh leaf, roof;
  add_square(leaf, 0.f, 0.5f);
  roof = leaf;
  add_square(roof, 0.05f, 1000.f);  // a roof just above the leaf, wide enough to catch every ray
  VisibilityProbe probe;
  probe.radius = 1.f;
  probe.rays = 100000;
  // Alone, every point the probe sees is lit.
  const ProbeResult open = probe_visibility(leaf, leaf, probe);
  ASSERT_GT(open.hits, 10000u);
  EXPECT_EQ(open.visibility, 1.0);
  // Under the roof: the probe rays that came from above see the leaf's upper side, whose every
  // cosine ray meets the roof; those from below see its lower side, open to below. By symmetry
  // half came from each side: 0.5 within 4 standard errors of the sampling.
  const ProbeResult roofed = probe_visibility(leaf, roof, probe);
  EXPECT_EQ(roofed.hits, open.hits);  // the same probe rays see the same leaf
  EXPECT_NEAR(roofed.visibility, 0.5, 4 * roofed.standard_error + 1e-3);
  // The rays are a hash of their index: the same numbers every time and on any thread count.
  EXPECT_EQ(probe_visibility(leaf, roof, probe).visibility, roofed.visibility);
}

// The bins of cos(v, w) add up to the totals and do not change them. A wall at x = 0.6 blocks
// every cosine ray that heads towards +x: half of them, whatever the view.
TEST(VisibilityProbe, ViewBinsAddUpToTheTotals) {
  TriangleMesh leaf, walled;
  add_square(leaf, 0.f, 0.5f);
  walled = leaf;
  const uint32_t b = static_cast<uint32_t>(walled.positions.size() / 3);
  walled.positions.insert(walled.positions.end(),
                          {0.6f, -1000.f, -1000.f, 0.6f, 1000.f, -1000.f, 0.6f, 1000.f, 1000.f,
                           0.6f, -1000.f, 1000.f});
  walled.indices.insert(walled.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
  VisibilityProbe probe;
  probe.radius = 1.f;
  probe.rays = 100000;
  probe.view_bins = 4;
  const ProbeResult r = probe_visibility(leaf, walled, probe);
  ASSERT_GT(r.hits, 10000u);
  ASSERT_EQ(r.bin_hits.size(), 4u);
  size_t hits = 0, lit = 0;
  for (size_t k = 0; k < 4; ++k) hits += r.bin_hits[k], lit += r.bin_lit[k];
  EXPECT_EQ(hits, r.hits);
  EXPECT_NEAR(double(lit) / double(hits), r.visibility, 1e-12);
  probe.view_bins = 1;
  const ProbeResult one = probe_visibility(leaf, walled, probe);
  EXPECT_EQ(one.bin_hits[0], one.hits);
  EXPECT_EQ(one.visibility, r.visibility);  // the same rays, however they are binned
  EXPECT_NEAR(r.visibility, 0.5, 4 * r.standard_error + 1e-3);
  probe.view_bins = 0;
  EXPECT_THROW(probe_visibility(leaf, walled, probe), std::invalid_argument);
}

// A fixed view direction: every probe ray comes from one side. Seen from above (-z), every hit is
// on the leaf's upper side, which the roof shades completely; seen from below, the lower side,
// open to below; and edge-on, the probe meets no leaf at all. Rays over the probe's disk of
// radius 1 hit the unit square 1 / pi of the time.
TEST(VisibilityProbe, AViewDirectionShowsOneSide) {
  TriangleMesh leaf, roof;
  add_square(leaf, 0.f, 0.5f);
  roof = leaf;
  add_square(roof, 0.05f, 1000.f);
  VisibilityProbe probe;
  probe.radius = 1.f;
  probe.rays = 20000;
  probe.view_direction = {0, 0, -1};
  const ProbeResult above = probe_visibility(leaf, roof, probe);
  // The hit fraction's standard deviation over 20,000 rays is 0.0033: 0.02 is 6 of them, and
  // isotropic rays (the view direction ignored) would hit about half as often, 0.16.
  EXPECT_NEAR(double(above.hits) / double(probe.rays), 1.0 / 3.14159265, 0.02);
  EXPECT_EQ(above.visibility, 0.0);
  probe.view_direction = {0, 0, 1};
  EXPECT_EQ(probe_visibility(leaf, roof, probe).visibility, 1.0);
  probe.view_direction = {1, 0, 0};
  EXPECT_EQ(probe_visibility(leaf, roof, probe).hits, 0u);
}

}  // namespace
}  // namespace thicket::render
