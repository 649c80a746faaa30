#include "hybrid/frame/detail/render_scene.h"

#include <algorithm>
#include <optional>
#include <utility>

#include "hybrid/frame/escape_calibration.h"

namespace thicket::hybrid {
namespace {

// Who sees a part: an object with an occluder set shows its kept elements to the camera and to
// the secondary rays of the slots past the occluders' share; the occluders only to those below.
render::RayVisibility visibility_of(const SimplifiedPart& part) {
  render::RayVisibility v;
  if (part.occluder_slots == 0) return v;
  const float share = static_cast<float>(part.occluder_slots) / render::kSecondarySlots;
  if (part.kind == SimplifiedPart::Kind::kOccluders) {
    v.camera = false;
    v.secondary_end = share;
  } else {
    v.secondary_begin = share;
  }
  return v;
}

render::TriangleMesh to_render_mesh(SimplifiedPart& part, const PreparedObject& o,
                                    const ObjectPlan& plan) {
  render::TriangleMesh mesh;
  mesh.positions = std::move(part.positions);
  mesh.indices = std::move(part.indices);
  mesh.face_colors = std::move(part.face_colors);
  mesh.vertex_colors = std::move(part.vertex_colors);
  // Smooth shading (ObjectDescription::smooth); without normals the mesh renders flat.
  if (o.smooth && part.kind == SimplifiedPart::Kind::kElementDetail) {
    mesh.vertex_normals = std::move(part.vertex_normals);
    // A surface the object's aggregate grows from (a skin under hair) keeps its shadow rays at
    // the face, below the roots (render::TriangleMesh::terminator_offset).
    mesh.terminator_offset = !o.has_aggregate();
  }
  // Textures (PreparedObject::texture, aggregate_texture) with the part's texture coordinates:
  // the element detail's (decimated) ones, or a textured aggregate's cards'. The occluder set
  // keeps the cards' masks: its holes are the cards' holes.
  const render::SurfaceTexture& texture =
      part.kind == SimplifiedPart::Kind::kElementDetail ? o.texture : o.aggregate_texture;
  if (!texture.empty() && !part.texcoords.empty() &&
      part.texcoords.size() / 2 == mesh.positions.size() / 3) {
    mesh.texcoords = std::move(part.texcoords);
    mesh.texture = texture;
    mesh.face_offsets = std::move(part.face_offsets);
  }
  mesh.color = o.color;
  mesh.object_id = o.id;
  // The EXR lambda channel (a heat map like the paper's Figure 14): the fraction kept.
  if (part.kind != SimplifiedPart::Kind::kElementDetail && plan.aggregate) {
    mesh.lambda = static_cast<float>(plan.aggregate->lambda);
  }
  // The kept elements' escaping secondary rays weighted by the asset's measured ratio at the
  // level rendered (escape_calibration.h); the occluder set and the mesh are never weighted.
  if (part.kind == SimplifiedPart::Kind::kAggregate && plan.aggregate &&
      plan.aggregate->visibility_corrected) {
    mesh.escape = escape_weights_at(o.statistics.escape_weights, plan.aggregate->lambda);
  }
  return mesh;
}

// Leaves are quads split in two (hybrid/assets/classify.h keeps each element's triangles together):
// when every consecutive pair of an aggregate part's triangles is (a b c)(a c d) of one colour,
// the part goes to Embree as the quads (b c d a), whose split (v0 v1 v3)(v2 v3 v1) is the same
// two triangles: the same image with half the primitives, about half the BVH memory and build
// time. Anything else stays triangles.
std::optional<render::QuadMesh> as_quads(const render::TriangleMesh& mesh) {
  const std::vector<uint32_t>& t = mesh.indices;
  const size_t triangles = t.size() / 3;
  if (triangles == 0 || triangles % 2 != 0 || !mesh.vertex_colors.empty() ||
      !mesh.positions_end.empty() || !mesh.vertex_normals.empty()) {
    return std::nullopt;
  }
  const std::vector<float>& colors = mesh.face_colors;
  const std::vector<float>& offsets = mesh.face_offsets;
  for (size_t q = 0; q < triangles / 2; ++q) {
    const uint32_t* a = &t[6 * q];
    if (a[3] != a[0] || a[4] != a[2]) return std::nullopt;
    if (!colors.empty() && !std::equal(&colors[6 * q], &colors[6 * q + 3], &colors[6 * q + 3])) {
      return std::nullopt;
    }
    if (!offsets.empty() &&
        !std::equal(&offsets[6 * q], &offsets[6 * q + 3], &offsets[6 * q + 3])) {
      return std::nullopt;
    }
  }
  render::QuadMesh quads;
  quads.indices.resize(4 * (triangles / 2));
  if (!colors.empty()) quads.face_colors.resize(3 * (triangles / 2));
  if (!offsets.empty()) quads.face_offsets.resize(3 * (triangles / 2));
  for (size_t q = 0; q < triangles / 2; ++q) {
    const uint32_t* a = &t[6 * q];
    uint32_t* out = &quads.indices[4 * q];
    out[0] = a[1], out[1] = a[2], out[2] = a[5], out[3] = a[0];
    if (!colors.empty()) std::copy_n(&colors[6 * q], 3, &quads.face_colors[3 * q]);
    if (!offsets.empty()) std::copy_n(&offsets[6 * q], 3, &quads.face_offsets[3 * q]);
  }
  quads.color = mesh.color;
  quads.object_id = mesh.object_id;
  quads.lambda = mesh.lambda;
  quads.visibility = mesh.visibility;
  quads.escape = mesh.escape;
  // Textures: the quad's vertices are the triangles' (same positions, same texture coordinates).
  quads.texture = mesh.texture;
  quads.texcoords = mesh.texcoords;
  return quads;
}

}  // namespace

render::CurveSet render_curves(stochastic::CurveBasis basis, std::vector<float>&& points_in,
                               std::vector<uint32_t>&& indices) {
  render::CurveSet curves;
  curves.shape = render::CurveShape::kFlat;
  auto emit = [&](const double p[4]) {
    curves.points.insert(curves.points.end(), {float(p[0]), float(p[1]), float(p[2]), float(p[3])});
  };
  if (basis == stochastic::CurveBasis::bspline) {
    const std::vector<float> points = std::move(points_in);
    curves.basis = render::CurveBasis::kBezier;
    for (size_t g = 0; g < indices.size(); ++g) {
      const uint32_t first = indices[g];
      const float* P = &points[4 * size_t{first}];
      // The next B-spline segment of a chain starts one control point later, and its Bezier
      // start is the previous segment's end (the same weights on the same points): shared, so
      // the chain stays one (render::CurveSet::continues) and its joints are stored once.
      const bool continues = g > 0 && first == indices[g - 1] + 1;
      curves.indices.push_back(static_cast<uint32_t>(curves.point_count() - (continues ? 1 : 0)));
      for (int k = continues ? 1 : 0; k < 4; ++k) {
        static constexpr double kWeights[4][4] = {{1 / 6., 4 / 6., 1 / 6., 0},
                                                  {0, 2 / 3., 1 / 3., 0},
                                                  {0, 1 / 3., 2 / 3., 0},
                                                  {0, 1 / 6., 4 / 6., 1 / 6.}};
        double q[4] = {0, 0, 0, 0};
        for (int j = 0; j < 4; ++j) {
          for (int c = 0; c < 4; ++c) q[c] += kWeights[k][j] * P[4 * j + c];
        }
        emit(q);
      }
    }
    return curves;
  }
  curves.basis = basis == stochastic::CurveBasis::linear ? render::CurveBasis::kLinear
                                                         : render::CurveBasis::kBezier;
  curves.points = std::move(points_in);
  curves.indices = std::move(indices);
  return curves;
}

namespace {

// Curve elements as Embree flat curves (ribbons facing the ray: the curves' area statistic,
// 2 r ds, is what a ribbon shows), tagged with the object and its plan.
render::CurveSet to_curve_set(SimplifiedPart& part, const PreparedObject& o,
                              const ObjectPlan& plan) {
  render::CurveSet curves =
      render_curves(part.curve_basis, std::move(part.curve_points), std::move(part.curve_indices));
  curves.color = o.color;
  curves.object_id = o.id;
  if (plan.aggregate) curves.lambda = static_cast<float>(plan.aggregate->lambda);
  curves.segment_colors = std::move(part.curve_colors);
  // The kept curves' escaping secondary rays weighted as the kept triangles' (to_render_mesh).
  if (part.kind == SimplifiedPart::Kind::kAggregate && plan.aggregate &&
      plan.aggregate->visibility_corrected) {
    curves.escape = escape_weights_at(o.statistics.escape_weights, plan.aggregate->lambda);
  }
  return curves;
}

// Adds the part to `scene` (the frame's top level, or an instance's prototype): an aggregate
// part as quads where it can be (as_quads), anything else as triangles, and its curves as a
// curve set. Returns the triangles it stands for.
template <typename Target>
size_t add_part_to(Target& scene, SimplifiedPart& part, const PreparedObject& o,
                   const ObjectPlan& plan, size_t& curve_segments) {
  if (!part.curve_indices.empty()) {
    scene.curves.push_back(to_curve_set(part, o, plan));
    scene.curves.back().visibility = visibility_of(part);
    curve_segments += scene.curves.back().segment_count();
  }
  if (part.indices.empty()) return 0;
  const bool aggregate = part.kind != SimplifiedPart::Kind::kElementDetail;
  render::TriangleMesh mesh = to_render_mesh(part, o, plan);
  mesh.visibility = visibility_of(part);
  const size_t triangles = mesh.triangle_count();
  std::optional<render::QuadMesh> quads;
  if (aggregate) quads = as_quads(mesh);
  if (quads) {
    quads->positions = std::move(mesh.positions);
    scene.quads.push_back(std::move(*quads));
  } else {
    scene.meshes.push_back(std::move(mesh));
  }
  return triangles;
}

}  // namespace

size_t add_part(render::Scene& scene, SimplifiedPart& part, const PreparedObject& o,
                const ObjectPlan& plan, size_t& curve_segments) {
  return add_part_to(scene, part, o, plan, curve_segments);
}

size_t add_part(render::Prototype& prototype, SimplifiedPart& part, const PreparedObject& o,
                const ObjectPlan& plan, size_t& curve_segments) {
  return add_part_to(prototype, part, o, plan, curve_segments);
}

}  // namespace thicket::hybrid
