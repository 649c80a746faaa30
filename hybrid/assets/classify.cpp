#include "hybrid/assets/classify.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <unordered_map>

namespace thicket::hybrid {
namespace {

// Union-find with path halving and union by size.
class DisjointSets {
 public:
  explicit DisjointSets(size_t n) : parent_(n), size_(n, 1) {
    std::iota(parent_.begin(), parent_.end(), 0u);
  }
  uint32_t find(uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a), b = find(b);
    if (a == b) return;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
  }

 private:
  std::vector<uint32_t> parent_, size_;
};

struct PositionHash {
  size_t operator()(const std::array<uint32_t, 3>& p) const {
    uint64_t h = 1469598103934665603ull;
    for (uint32_t b : p) h = (h ^ b) * 1099511628211ull;
    return static_cast<size_t>(h);
  }
};

double diagonal(const std::array<float, 3>& lo, const std::array<float, 3>& hi) {
  double d2 = 0;
  for (int c = 0; c < 3; ++c) d2 += double(hi[c] - lo[c]) * double(hi[c] - lo[c]);
  return std::sqrt(d2);
}

double triangle_area(const float* p0, const float* p1, const float* p2) {
  const double u[3] = {double(p1[0]) - p0[0], double(p1[1]) - p0[1], double(p1[2]) - p0[2]};
  const double v[3] = {double(p2[0]) - p0[0], double(p2[1]) - p0[1], double(p2[2]) - p0[2]};
  const double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2],
               z = u[0] * v[1] - u[1] * v[0];
  return 0.5 * std::sqrt(x * x + y * y + z * z);
}

}  // namespace

Classification classify(const TriangleSoup& soup, const ClassificationSettings& settings) {
  const size_t nv = soup.vertex_count(), nf = soup.face_count();
  DisjointSets sets(nv);
  for (size_t f = 0; f < nf; ++f) {
    sets.unite(soup.indices[3 * f], soup.indices[3 * f + 1]);
    sets.unite(soup.indices[3 * f], soup.indices[3 * f + 2]);
  }
  if (!soup.vertex_colors.empty()) {
    // Per-vertex colours keep a colour seam's two copies of a vertex apart (weld.h), at one
    // position: they are connected all the same.
    std::unordered_map<std::array<uint32_t, 3>, uint32_t, PositionHash> first_at;
    first_at.reserve(nv);
    for (uint32_t v = 0; v < nv; ++v) {
      std::array<uint32_t, 3> bits;
      for (int a = 0; a < 3; ++a) {
        const float x = soup.positions[3 * size_t{v} + a] + 0.0f;  // -0 and +0 are one place
        std::memcpy(&bits[a], &x, sizeof x);
      }
      const auto [it, inserted] = first_at.emplace(bits, v);
      if (!inserted) sets.unite(it->second, v);
    }
  }
  Classification c;
  c.face_component.resize(nf);
  std::vector<uint32_t> root_to_component(nv, UINT32_MAX);
  std::vector<uint32_t> vertex_component(nv, UINT32_MAX);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  std::array<float, 3> object_lo{kInf, kInf, kInf}, object_hi{-kInf, -kInf, -kInf};
  for (size_t f = 0; f < nf; ++f) {
    const uint32_t root = sets.find(soup.indices[3 * f]);
    if (root_to_component[root] == UINT32_MAX) {
      root_to_component[root] = static_cast<uint32_t>(c.components.size());
      ComponentInfo info;
      info.bounds_min = {kInf, kInf, kInf};
      info.bounds_max = {-kInf, -kInf, -kInf};
      c.components.push_back(info);
    }
    const uint32_t id = root_to_component[root];
    c.face_component[f] = id;
    ComponentInfo& info = c.components[id];
    ++info.faces;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = soup.indices[3 * f + k];
      if (vertex_component[v] == UINT32_MAX) {
        vertex_component[v] = id;
        ++info.vertices;
        for (int a = 0; a < 3; ++a) {
          const float p = soup.positions[3 * size_t{v} + a];
          info.bounds_min[a] = std::min(info.bounds_min[a], p);
          info.bounds_max[a] = std::max(info.bounds_max[a], p);
          object_lo[a] = std::min(object_lo[a], p);
          object_hi[a] = std::max(object_hi[a], p);
        }
      }
    }
  }
  const double object_diagonal = diagonal(object_lo, object_hi);
  std::vector<uint32_t> small;
  for (uint32_t id = 0; id < c.components.size(); ++id) {
    ComponentInfo& info = c.components[id];
    info.small = info.faces <= settings.max_element_faces &&
                 diagonal(info.bounds_min, info.bounds_max) <=
                     settings.max_element_relative_size * object_diagonal;
    if (info.small) small.push_back(id);
  }
  const size_t n = c.components.size();
  if (small.size() >= settings.min_aggregate_elements) {
    c.aggregate = small;
    c.reasons.push_back(std::to_string(small.size()) + " of " + std::to_string(n) +
                        " components are small (<= " + std::to_string(settings.max_element_faces) +
                        " faces, <= " + std::to_string(settings.max_element_relative_size) +
                        " of the object's size): aggregate detail");
  } else if (!small.empty()) {
    c.reasons.push_back("only " + std::to_string(small.size()) + " small components (fewer than " +
                        std::to_string(settings.min_aggregate_elements) +
                        "): kept as element detail");
  }
  for (uint32_t id = 0; id < n; ++id) {
    if (!c.components[id].small || c.aggregate.empty()) c.element_detail.push_back(id);
  }
  if (!c.element_detail.empty()) {
    c.reasons.push_back(std::to_string(c.element_detail.size()) + " component(s) with " +
                        std::to_string(std::accumulate(
                            c.element_detail.begin(), c.element_detail.end(), size_t{0},
                            [&](size_t s, uint32_t id) { return s + c.components[id].faces; })) +
                        " faces: element detail");
  }
  return c;
}

namespace {

// What import did to the mesh's vertices, in words: how many vertices were copied so that each
// copy carries one normal, one texture coordinate and one colour (soup_vertex: each mesh vertex's
// soup vertex).
void note_vertex_copies(const TriangleSoup& soup, const std::vector<uint32_t>& soup_vertex,
                        bool normals, bool textured, bool colored,
                        std::vector<std::string>* notes) {
  std::vector<bool> seen(soup.vertex_count(), false);
  size_t distinct = 0;
  for (uint32_t v : soup_vertex) {
    if (!seen[v]) ++distinct;
    seen[v] = true;
  }
  if (soup_vertex.size() > distinct) {
    std::string along;
    for (const auto& [present, name] :
         {std::pair{textured, "UV seams"}, {normals, "hard edges"}, {colored, "colour seams"}}) {
      if (present) along += (along.empty() ? "" : ", ") + std::string(name);
    }
    notes->push_back(std::to_string(soup_vertex.size() - distinct) + " vertex copies along " +
                     along + " (kept in place when decimating)");
  }
}

}  // namespace

meshlod::Mesh extract_element_detail(const TriangleSoup& soup, const Classification& c,
                                     std::vector<std::string>* notes) {
  meshlod::Mesh mesh;
  if (c.element_detail.empty()) return mesh;
  std::vector<bool> wanted(c.components.size(), false);
  for (uint32_t id : c.element_detail) wanted[id] = true;
  // A corner's colour: its face's, else its vertex's; or, for face colours that vary face to
  // face (see kMaxSeamColors), the mean of the vertex's faces'.
  const bool face_colored = !soup.face_colors.empty();
  const bool colored = face_colored || !soup.vertex_colors.empty();
  std::vector<float> blended;  // per soup vertex, when face colours are blended
  if (face_colored) {
    std::vector<uint32_t> first(soup.vertex_count(), UINT32_MAX);  // a face of each vertex
    std::vector<bool> split(soup.vertex_count(), false);
    std::unordered_map<uint64_t, bool> distinct;  // hashes of the colours seen, up to the limit
    size_t used = 0, splits = 0;
    auto same = [&](uint32_t a, size_t b) {
      return std::equal(&soup.face_colors[3 * size_t{a}], &soup.face_colors[3 * size_t{a}] + 3,
                        &soup.face_colors[3 * b]);
    };
    for (size_t f = 0; f < soup.face_count(); ++f) {
      if (!wanted[c.face_component[f]]) continue;
      if (distinct.size() <= kMaxSeamColors) {
        uint64_t h = 1469598103934665603ull;
        for (int a = 0; a < 3; ++a) {
          uint32_t bits;
          const float x = soup.face_colors[3 * f + a] + 0.0f;
          std::memcpy(&bits, &x, sizeof bits);
          h = (h ^ bits) * 1099511628211ull;
        }
        distinct.emplace(h, true);
      }
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = soup.indices[3 * f + k];
        if (first[v] == UINT32_MAX) {
          first[v] = static_cast<uint32_t>(f);
          ++used;
        } else if (!split[v] && !same(first[v], f)) {
          split[v] = true;
          ++splits;
        }
      }
    }
    if (distinct.size() > kMaxSeamColors &&
        static_cast<double>(splits) > kMaxNormalSplitFraction * static_cast<double>(used)) {
      std::vector<double> sum(3 * soup.vertex_count(), 0.0);
      std::vector<uint32_t> count(soup.vertex_count(), 0);
      for (size_t f = 0; f < soup.face_count(); ++f) {
        if (!wanted[c.face_component[f]]) continue;
        for (int k = 0; k < 3; ++k) {
          const uint32_t v = soup.indices[3 * f + k];
          for (int a = 0; a < 3; ++a) sum[3 * size_t{v} + a] += soup.face_colors[3 * f + a];
          ++count[v];
        }
      }
      blended.assign(3 * soup.vertex_count(), 0.0f);
      for (size_t v = 0; v < soup.vertex_count(); ++v) {
        for (int a = 0; a < 3; ++a) {
          if (count[v] > 0) blended[3 * v + a] = static_cast<float>(sum[3 * v + a] / count[v]);
        }
      }
      if (notes) {
        notes->push_back("face colours blended per vertex: more than " +
                         std::to_string(kMaxSeamColors) + " colours, differing at " +
                         std::to_string(splits) + " of " + std::to_string(used) +
                         " vertices (a colour sampled face by face; splitting would leave "
                         "nothing to decimate)");
      }
    }
  }
  auto color_of = [&](size_t face, uint32_t vertex) -> const float* {
    if (!blended.empty()) return &blended[3 * size_t{vertex}];
    return face_colored ? &soup.face_colors[3 * face] : &soup.vertex_colors[3 * size_t{vertex}];
  };
  const bool textured = !soup.texcoord_indices.empty();
  bool normals = !soup.normal_indices.empty();
  auto normal_of = [&](size_t corner) {
    return &soup.normals[3 * size_t{soup.normal_indices[corner]}];
  };
  auto texcoord_of = [&](size_t corner) {
    return &soup.texcoords[2 * size_t{soup.texcoord_indices[corner]}];
  };
  if (normals) {
    // Vertices whose corners disagree on the normal (compared by value: files repeat normals).
    std::vector<uint32_t> first(soup.vertex_count(), UINT32_MAX);  // a corner of each vertex
    std::vector<bool> split(soup.vertex_count(), false);
    size_t used = 0, splits = 0;
    for (size_t f = 0; f < soup.face_count(); ++f) {
      if (!wanted[c.face_component[f]]) continue;
      for (int k = 0; k < 3; ++k) {
        const size_t corner = 3 * f + k;
        const uint32_t v = soup.indices[corner];
        if (first[v] == UINT32_MAX) {
          first[v] = static_cast<uint32_t>(corner);
          ++used;
        } else if (!split[v] &&
                   !std::equal(normal_of(corner), normal_of(corner) + 3, normal_of(first[v]))) {
          split[v] = true;
          ++splits;
        }
      }
    }
    if (static_cast<double>(splits) > kMaxNormalSplitFraction * static_cast<double>(used)) {
      normals = false;
      if (notes) {
        notes->push_back("normals dropped: " + std::to_string(splits) + " of " +
                         std::to_string(used) +
                         " vertices have several (a faceted mesh; shading follows its faces)");
      }
    }
  }
  // A mesh vertex per distinct (soup vertex, normal, uv, colour), numbered in order of first
  // use: values [0, 3) the normal, [3, 5) the uv, [5, 8) the colour.
  struct Key {
    uint32_t vertex;
    float values[8];
    bool operator==(const Key& o) const {
      return vertex == o.vertex && std::equal(values, values + 8, o.values);
    }
  };
  struct KeyHash {
    size_t operator()(const Key& k) const {
      uint64_t h = 1469598103934665603ull ^ k.vertex;
      for (float v : k.values) {
        uint32_t bits;
        std::memcpy(&bits, &v, sizeof bits);
        h = (h ^ bits) * 1099511628211ull;
      }
      return static_cast<size_t>(h);
    }
  };
  std::unordered_map<Key, uint32_t, KeyHash> index_of;
  std::vector<uint32_t> soup_vertex;  // of each mesh vertex
  for (size_t f = 0; f < soup.face_count(); ++f) {
    if (!wanted[c.face_component[f]]) continue;
    for (int k = 0; k < 3; ++k) {
      const size_t corner = 3 * f + k;
      const uint32_t v = soup.indices[corner];
      Key key{v, {0, 0, 0, 0, 0, 0, 0, 0}};
      // + 0.0f: -0 and +0 are one value.
      if (normals) {
        for (int a = 0; a < 3; ++a) key.values[a] = normal_of(corner)[a] + 0.0f;
      }
      if (textured) {
        for (int a = 0; a < 2; ++a) key.values[3 + a] = texcoord_of(corner)[a] + 0.0f;
      }
      if (colored) {
        for (int a = 0; a < 3; ++a) key.values[5 + a] = color_of(f, v)[a] + 0.0f;
      }
      const auto [it, inserted] = index_of.emplace(key, static_cast<uint32_t>(soup_vertex.size()));
      if (inserted) {
        soup_vertex.push_back(v);
        mesh.positions.insert(mesh.positions.end(), &soup.positions[3 * size_t{v}],
                              &soup.positions[3 * size_t{v}] + 3);
        if (normals)
          mesh.vertex_normals.insert(mesh.vertex_normals.end(), key.values, key.values + 3);
        if (textured) mesh.texcoords.insert(mesh.texcoords.end(), key.values + 3, key.values + 5);
        if (colored)
          mesh.vertex_colors.insert(mesh.vertex_colors.end(), key.values + 5, key.values + 8);
      }
      mesh.indices.push_back(it->second);
    }
  }
  if (notes && (normals || textured || colored))
    note_vertex_copies(soup, soup_vertex, normals, textured, colored, notes);
  return mesh;
}

stochastic::Aggregate extract_aggregate(const TriangleSoup& soup, const Classification& c,
                                        const stochastic::Color& default_color,
                                        std::vector<std::string>* group_names) {
  stochastic::Aggregate a;
  if (c.aggregate.empty()) {
    a.group_count = 0;
    return a;
  }
  // Faces of each aggregate component, found in one pass.
  std::vector<uint32_t> element_of_component(c.components.size(), UINT32_MAX);
  for (uint32_t e = 0; e < c.aggregate.size(); ++e) element_of_component[c.aggregate[e]] = e;
  std::vector<uint32_t> face_start(c.aggregate.size() + 1, 0);
  for (size_t f = 0; f < soup.face_count(); ++f) {
    const uint32_t e = element_of_component[c.face_component[f]];
    if (e != UINT32_MAX) ++face_start[e + 1];
  }
  std::partial_sum(face_start.begin(), face_start.end(), face_start.begin());
  std::vector<uint32_t> faces(face_start.back());
  {
    std::vector<uint32_t> cursor(face_start.begin(), face_start.end() - 1);
    for (size_t f = 0; f < soup.face_count(); ++f) {
      const uint32_t e = element_of_component[c.face_component[f]];
      if (e != UINT32_MAX) faces[cursor[e]++] = static_cast<uint32_t>(f);
    }
  }
  std::map<uint32_t, uint32_t> dense_group;  // soup group id -> dense id, in first-seen order
  std::vector<uint32_t> remap(soup.vertex_count(), UINT32_MAX);
  // Textured elements (cards: the soup has textures) keep their texture coordinates: an
  // element's vertex per distinct
  // (soup vertex, texture coordinate) pair, so a seam inside a card stays one.
  const bool textured = !soup.texcoord_indices.empty() && !soup.group_textures.empty();
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> textured_remap;  // per element
  std::map<uint32_t, double> group_area;
  for (uint32_t e = 0; e < c.aggregate.size(); ++e) {
    const uint32_t vertex_base = static_cast<uint32_t>(a.positions.size() / 3);
    double area_sum = 0, rgb[3] = {0, 0, 0};
    group_area.clear();
    textured_remap.clear();
    for (uint32_t i = face_start[e]; i < face_start[e + 1]; ++i) {
      const uint32_t f = faces[i];
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = soup.indices[3 * size_t{f} + k];
        if (textured) {
          const uint32_t t = soup.texcoord_indices[3 * size_t{f} + k];
          const uint32_t next = static_cast<uint32_t>(a.positions.size() / 3);
          const auto [it, inserted] = textured_remap.emplace(std::pair{v, t}, next);
          if (inserted) {
            a.positions.insert(a.positions.end(), &soup.positions[3 * size_t{v}],
                               &soup.positions[3 * size_t{v}] + 3);
            a.texcoords.insert(a.texcoords.end(), &soup.texcoords[2 * size_t{t}],
                               &soup.texcoords[2 * size_t{t}] + 2);
          }
          a.indices.push_back(it->second);
          continue;
        }
        if (remap[v] == UINT32_MAX || remap[v] < vertex_base) {
          remap[v] = static_cast<uint32_t>(a.positions.size() / 3);
          a.positions.insert(a.positions.end(), &soup.positions[3 * size_t{v}],
                             &soup.positions[3 * size_t{v}] + 3);
        }
        a.indices.push_back(remap[v]);
      }
      const double area = triangle_area(&soup.positions[3 * size_t{soup.indices[3 * f]}],
                                        &soup.positions[3 * size_t{soup.indices[3 * f + 1]}],
                                        &soup.positions[3 * size_t{soup.indices[3 * f + 2]}]);
      area_sum += area;
      if (!soup.face_colors.empty()) {
        for (int k = 0; k < 3; ++k) rgb[k] += area * soup.face_colors[3 * size_t{f} + k];
      } else if (!soup.vertex_colors.empty()) {  // the mean of its corners' colours
        for (int corner = 0; corner < 3; ++corner) {
          const uint32_t v = soup.indices[3 * size_t{f} + corner];
          for (int k = 0; k < 3; ++k) rgb[k] += area / 3 * soup.vertex_colors[3 * size_t{v} + k];
        }
      }
      group_area[soup.face_groups.empty() ? 0 : soup.face_groups[f]] += area + 1e-300;
    }
    a.vertex_offsets.push_back(static_cast<uint32_t>(a.positions.size() / 3));
    a.triangle_offsets.push_back(static_cast<uint32_t>(a.indices.size() / 3));
    stochastic::Color color = default_color;
    if ((!soup.face_colors.empty() || !soup.vertex_colors.empty()) && area_sum > 0) {
      for (int k = 0; k < 3; ++k) color[k] = static_cast<float>(rgb[k] / area_sum);
    }
    a.colors.push_back(color);
    const uint32_t group =
        std::max_element(group_area.begin(), group_area.end(), [](const auto& x, const auto& y) {
          return x.second < y.second;
        })->first;
    auto [it, inserted] = dense_group.emplace(group, static_cast<uint32_t>(dense_group.size()));
    a.groups.push_back(it->second);
    (void)inserted;
  }
  a.group_count = dense_group.size();
  if (group_names) {
    group_names->assign(a.group_count, "");
    for (const auto& [soup_group, dense] : dense_group) {
      (*group_names)[dense] = soup_group < soup.group_names.size()
                                  ? soup.group_names[soup_group]
                                  : "group " + std::to_string(dense);
    }
  }
  // One scaling rule for an element whatever its source (scene, mesh, element file, generator):
  // width only for elements long enough for it (stochastic/element_scaling.h).
  a.scaling = stochastic::choose_scaling(a);
  return a;
}

}  // namespace thicket::hybrid
