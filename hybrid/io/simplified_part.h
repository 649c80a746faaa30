// The geometry a simplified object hands on: plain arrays, ready for any renderer (thicket's
// own, or written out by hybrid/io/mesh_export.h and hair_file.h).
#pragma once

#include <cstdint>
#include <vector>

#include "stochastic/curves.h"

namespace thicket::hybrid {

// Plain triangles, ready for any renderer (thicket's own, or written out as PLY).
struct SimplifiedPart {
  // kOccluders: an aggregate's occluder set (stochastic/occluders.h), which only shadow and sky
  // rays see; never exported as geometry of the object.
  enum class Kind { kElementDetail, kAggregate, kOccluders } kind = Kind::kElementDetail;
  // Aggregate and occluder parts of an object with occluders: how many of the renderer's
  // secondary-ray slots (render::kSecondarySlots) see the occluders, the rest seeing the kept
  // elements; 0 for every other part, which all rays see.
  int occluder_slots = 0;
  std::vector<float> positions;      // 3 per vertex
  std::vector<uint32_t> indices;     // 3 per triangle
  std::vector<float> face_colors;    // 3 per triangle, or empty (then vertex_colors or color)
  std::vector<float> vertex_colors;  // 3 per vertex, or empty
  std::vector<uint32_t> face_groups; // aggregate parts: the group of each triangle's element
  std::vector<float> vertex_normals; // element detail: 3 per vertex, or empty
  std::vector<float> texcoords;      // 2 per vertex (element detail, textured aggregates), or empty
  // Textured aggregate parts: 3 per triangle added to face_colors * texel
  // (stochastic::SimplifiedAggregate::face_offsets), or empty.
  std::vector<float> face_offsets;
  // Aggregate parts with curve elements, as stochastic::SimplifiedAggregate holds them
  // (stochastic/curves.h): 4 floats per control point (x, y, z, radius), each segment's first
  // control point, 3 colour floats per segment. Empty when no curve was kept.
  stochastic::CurveBasis curve_basis = stochastic::CurveBasis::bezier;
  std::vector<float> curve_points;
  std::vector<uint32_t> curve_indices;
  std::vector<float> curve_colors;
};

}  // namespace thicket::hybrid
