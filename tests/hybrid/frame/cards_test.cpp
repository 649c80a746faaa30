// Leaf cards through the stochastic path: the sagebrush generator's card option (each leaf its
// bounding rectangle with a leaf-shaped alpha mask) against the same shrub of modelled leaves,
// and the card tree simplified at b = 0.1 against itself unsimplified.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "bench/suites/fidelity.h"
#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/prepared_object.h"

namespace thicket::hybrid {
namespace {

// The fidelity suite's shrub (its leaf size, 40,000 leaves), as cards or modelled leaves, alone,
// lit by the sun only (no shadows, no sky rays): the image is then albedo times one light, so its
// mean colour measures Eq 13/22/23's colour preservation and nothing of the secondary rays'
// known brightening (README, "Where the paper stops").
bench::FidelityConfig config(bool cards, bool coverage = false) {
  bench::FidelityConfig c = bench::fidelity_config(40000);
  c.coverage = coverage;  // simplification.coverage: the measured silhouette, group by group
  c.assets.resize(1);
  c.assets[0].object.get<SagebrushSettings>()->cards = cards;
  c.samples_per_axis = 4;
  c.equal_samples = true;
  return c;
}

SceneDescription scene_of(const bench::FidelityConfig& c, uint64_t order_seed) {
  SceneDescription s = bench::fidelity_scene(c.assets[0], c, order_seed);
  s.objects.resize(1);  // no ground
  s.render.shadows = false;
  s.render.sky_samples = 0;
  return s;
}

struct Measured {
  double rgb[3] = {0, 0, 0};  // the object's mean radiance over its covered area
  double covered = 0;         // pixels
  double lambda = 1;
};

Measured measure(const render::Image& im, const SceneDescription& s) {
  Measured m;
  double sum[3] = {0, 0, 0};
  for (size_t p = 0; p < im.alpha.size(); ++p) {
    m.covered += im.alpha[p];
    for (int c = 0; c < 3; ++c) {
      sum[c] += im.rgb[3 * p + c] - (1.0 - im.alpha[p]) * s.lighting.sky_radiance[c];
    }
  }
  for (int c = 0; c < 3; ++c) m.rgb[c] = m.covered > 0 ? sum[c] / m.covered : 0;
  return m;
}

// Renders the object at b (its own camera) simplified or not.
Measured render_at(const bench::FidelityConfig& c, uint64_t order_seed, double b, bool simplify) {
  SceneDescription s = scene_of(c, order_seed);
  std::vector<PreparedObject> objects = prepare_scene(s);
  const bench::FidelityFraming f = bench::fidelity_frame(objects, s, b, c);
  FrameResult frame = render_frame(objects, f.scene, simplify);
  Measured m = measure(frame.image, f.scene);
  if (frame.plans[0].aggregate) m.lambda = frame.plans[0].aggregate->lambda;
  return m;
}

TEST(Cards, ImportMeasuresHalfTheCardAndTheLeafColour) {
  const bench::FidelityConfig cards = config(true), leaves = config(false);
  std::vector<PreparedObject> a = prepare_scene(scene_of(cards, 1));
  std::vector<PreparedObject> b = prepare_scene(scene_of(leaves, 1));
  const stochastic::Aggregate& card = a[0].aggregate;
  const stochastic::Aggregate& leaf = b[0].aggregate;
  ASSERT_EQ(card.element_count(), leaf.element_count());
  ASSERT_FALSE(card.coverage.empty());
  EXPECT_FALSE(a[0].aggregate_texture.empty());
  // The diamond is half its bounding rectangle; 256 centroid samples per triangle put its edge
  // within a sample's spacing (1/16 of a side) on each of ~8 sample rows crossing it: +-1 %.
  EXPECT_NEAR(card.coverage[0], 0.5, 0.01);
  // Eq 3/6's area: the cards' covered area is the modelled leaves' area.
  EXPECT_NEAR(a[0].statistics.mean_element_area / b[0].statistics.mean_element_area, 1.0, 0.01);
  // The texture's mean over the diamond is 1 (grey 1, 1.02, 0.97 tints): each card's colour is
  // its leaf's, within the texture's tint and the samples' 1 %.
  double ratio[3] = {0, 0, 0};
  for (size_t e = 0; e < card.element_count(); ++e) {
    for (int c = 0; c < 3; ++c) ratio[c] += card.colors[e][c] / leaf.colors[e][c];
  }
  const double tint[3] = {1.0, 1.02, 0.97};
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(ratio[c] / card.element_count(), tint[c], 0.015) << "channel " << c;
  }
}

// Mean colour of the card tree simplified at b = 0.1, averaged over `seeds` priority orders,
// against the unsimplified card tree; and the unsimplified card tree against the modelled leaves
// (coverage and colour).
struct AtOneTenth {
  Measured full, modelled;
  double mean[3] = {0, 0, 0}, covered = 0, lambda = 0;
};
AtOneTenth card_tree_at_one_tenth(int seeds, bool coverage) {
  const bench::FidelityConfig cards = config(true, coverage), leaves = config(false);
  AtOneTenth r;
  r.full = render_at(cards, 1, 0.1, false);
  r.modelled = render_at(leaves, 1, 0.1, false);
  for (int seed = 1; seed <= seeds; ++seed) {
    const Measured m = render_at(cards, static_cast<uint64_t>(seed), 0.1, true);
    for (int c = 0; c < 3; ++c) r.mean[c] += m.rgb[c] / seeds;
    r.covered += m.covered / seeds;
    r.lambda = m.lambda;
  }
  std::printf(
      "card tree at b = 0.1 (lambda %.4f): mean colour (%.4f %.4f %.4f) simplified, (%.4f %.4f "
      "%.4f) full, (%.4f %.4f %.4f) modelled leaves; covered %.1f / %.1f / %.1f pixels\n",
      r.lambda, r.mean[0], r.mean[1], r.mean[2], r.full.rgb[0], r.full.rgb[1], r.full.rgb[2],
      r.modelled.rgb[0], r.modelled.rgb[1], r.modelled.rgb[2], r.covered, r.full.covered,
      r.modelled.covered);
  return r;
}

// With the default settings (one silhouette factor, Eq 6's, for leaves and flowers alike) the
// simplified card tree keeps its colour within 5 %; an unpulled texture, a card colour taken
// from its whole rectangle (the texture's mean outside the leaf) or coverage from unmasked cards
// (2x) misses that. The unsimplified cards look like the leaves.
TEST(Cards, CardTreeLooksLikeTheModelledLeavesAndKeepsItsColourWithinFivePercent) {
  const AtOneTenth r = card_tree_at_one_tenth(3, false);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(r.mean[c] / r.full.rgb[c], 1.0, 0.05) << "channel " << c;
    // Cards against modelled leaves: the texture's tint (+2 %, -3 %) and the samples' noise.
    EXPECT_NEAR(r.full.rgb[c] / r.modelled.rgb[c], 1.0, 0.05) << "channel " << c;
  }
  // The same silhouette: the masks cut the cards to the leaves (cards unmasked cover 2x).
  EXPECT_NEAR(r.full.covered / r.modelled.covered, 1.0, 0.03);
}

// The 1 % of the mean colour, with the silhouette measured through the masks group by group
// (simplification.coverage), over 16 priority orders: one order's mean scatters by about 1.5 %
// (the few hundred cards the 45 pixels show), so 16 put the mean within 0.4 % (one standard
// deviation). Measured: +0.55 / +0.54 / +0.53 %, covered -0.5 %. It fails with one factor for
// leaves and flowers (red +1.7 %: the wider, clustered flowers gain on the leaves), with the
// factor fitted on the cards' bare rectangles (coverage +5 %), and with a texture above 1 that
// the renderer clamps more on near, enlarged cards than on far ones (green +2.3 %).
TEST(Cards, CardTreeWithItsMeasuredSilhouetteKeepsItsMeanColourWithinOnePercentAtBOneTenth) {
  const AtOneTenth r = card_tree_at_one_tenth(16, true);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.mean[c] / r.full.rgb[c], 1.0, 0.01) << c;
  // The factor is fitted to 0.2 % on three orthographic views; this camera sees in perspective
  // from the side, through the masks at their mip levels: 1 %.
  EXPECT_NEAR(r.covered / r.full.covered, 1.0, 0.01);
}

}  // namespace
}  // namespace thicket::hybrid
