// Classification of an object's geometry into element detail (connected meshes, decimated by
// meshlod) and aggregate detail (many small disconnected elements, simplified stochastically).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hybrid/io/triangle_soup.h"
#include "meshlod/mesh.h"
#include "stochastic/aggregate.h"

namespace thicket::hybrid {

// The rule, in order:
//  1. Faces that share a vertex are connected; each connected component is a candidate element.
//  2. A component is *small* when it has at most max_element_faces faces and its bounding-box
//     diagonal is at most max_element_relative_size times the object's diagonal.
//  3. If the object has at least min_aggregate_elements small components, they are its
//     aggregate detail (each one an element); otherwise nothing is aggregate, since a handful of
//     pieces gains nothing from stochastic simplification and would pop if excluded.
//  4. Every other component is element detail.
struct ClassificationSettings {
  size_t max_element_faces = 256;
  double max_element_relative_size = 0.05;
  size_t min_aggregate_elements = 100;
};

struct ComponentInfo {
  uint32_t faces = 0;
  uint32_t vertices = 0;
  std::array<float, 3> bounds_min{}, bounds_max{};
  bool small = false;
};

struct Classification {
  std::vector<uint32_t> face_component;  // component id of each face
  std::vector<ComponentInfo> components;
  std::vector<uint32_t> element_detail;  // component ids
  std::vector<uint32_t> aggregate;       // component ids, in import order
  std::vector<std::string> reasons;      // why, in words, for reports
};

Classification classify(const TriangleSoup& soup, const ClassificationSettings& settings = {});

// The element-detail components as one mesh (vertices compacted). Normals, texture coordinates
// and colours (a face's colour on each of its corners, else the vertex's own) become vertex
// attributes. A soup vertex whose corners carry different values becomes one mesh vertex per
// distinct value, at the same position: a UV seam, a hard edge or a colour seam (faces of two
// colours meeting) is a boundary in the mesh's topology, which meshlod
// keeps closed by locking it (meshlod::DecimationSettings::lock_seams). Texture coordinates and
// colours are always split so (a colour is never blended across faces); normals are dropped instead
// when more than kMaxNormalSplitFraction of the vertices have several (a faceted mesh, e.g.
// flat-shaded per-face normals: they follow the faces, which a renderer reproduces from the
// geometry, and splitting every vertex would leave nothing to decimate). `notes` (optional)
// receives what was split or dropped, in words. Face colours are split so when the element detail
// has at most kMaxSeamColors distinct face colours (materials, labels, painted regions) or they
// differ at no more than kMaxNormalSplitFraction of its vertices; otherwise they are a colour
// sampled face by face (the generated rock and terrain), which is blended per vertex as the mean of
// its faces' colours, since splitting nearly every vertex would leave nothing to decimate.
constexpr double kMaxNormalSplitFraction = 0.1;
constexpr size_t kMaxSeamColors = 256;
meshlod::Mesh extract_element_detail(const TriangleSoup& soup, const Classification& c,
                                     std::vector<std::string>* notes = nullptr);

// The aggregate components as elements, in import order: colour = area-weighted mean face
// colour (a face's own, else the mean of its vertices'; default_color when the soup has none), group = the most common face group, with
// group ids renumbered densely from 0, scaling kind by stochastic::choose_scaling (width only
// for elements at least 4 times longer than wide). group_names receives each dense group's name.
stochastic::Aggregate extract_aggregate(const TriangleSoup& soup, const Classification& c,
                                        const stochastic::Color& default_color,
                                        std::vector<std::string>* group_names = nullptr);

}  // namespace thicket::hybrid
