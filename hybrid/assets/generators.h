// Procedural assets, each deterministic from its seed (the same soup on every platform).
#pragma once

#include <array>
#include <cstdint>

#include "hybrid/io/triangle_soup.h"

namespace thicket::hybrid {

// A sagebrush-like shrub: leaves clustered along twigs in a rounded crown, in two groups, green
// leaves (group "leaf") and yellow flower tips on the upper crown (group "flower"), each leaf a
// small diamond of two triangles with its own shade. The shrub stands on y = 0, centred on the
// y axis. With the defaults (320,000 leaves, 1 m tall) it matches the paper's Figure 2 plant.
struct SagebrushSettings {
  uint64_t seed = 1;
  uint32_t leaves = 320000;
  float height = 1.0f;
  float width = 1.2f;
  float leaf_length = 0.02f;
  float leaf_width = 0.008f;
  float flower_fraction = 0.2f;  // fraction of the upper crown's twigs that end in flowers
  uint32_t leaves_per_twig = 64;
  // Cards: each leaf is its bounding rectangle, with texture coordinates (0, 0) at its base's
  // right corner to (1, 1) at its tip's left, for a leaf-shaped mask (card_texture.h's diamond
  // is exactly the modelled leaf); the same shrub, leaf for leaf, as without. The soup then has
  // texcoords but no textures: whoever has a folder to write the texture into sets them.
  bool cards = false;
};
TriangleSoup generate_sagebrush(const SagebrushSettings& settings);

// A rolling terrain: a height field of resolution x resolution vertices over size x size scene
// units centred on the origin, summed octaves of value noise, flattened near the origin so that
// an object placed there stands on y = 0. Faces are coloured from dry soil to grass by height.
struct TerrainSettings {
  uint64_t seed = 1;
  float size = 40.0f;
  uint32_t resolution = 320;  // 320 x 320 vertices: 203,522 triangles
  float height = 1.5f;
  float flat_radius = 2.0f;
};
TriangleSoup generate_terrain(const TerrainSettings& settings);

// A rock: a sphere of the given radius on a latitude-longitude grid, displaced along its normal by
// summed octaves of 3D value noise and flattened at the bottom so it sits on y = 0. One closed,
// connected mesh: element detail. 400 x 256 segments give 204,000 triangles.
struct RockSettings {
  uint64_t seed = 1;
  float radius = 0.5f;
  uint32_t segments = 400;  // around; half as many plus a little from pole to pole
  uint32_t rings = 256;
  float roughness = 0.25f;  // displacement amplitude relative to the radius
  std::array<float, 3> color{0.42f, 0.40f, 0.37f};
};
TriangleSoup generate_rock(const RockSettings& settings);

}  // namespace thicket::hybrid
