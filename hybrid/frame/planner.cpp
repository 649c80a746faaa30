#include "hybrid/frame/planner.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "meshlod/screen_budget.h"
#include "stochastic/blur.h"
#include "stochastic/contrast.h"
#include "stochastic/detail_level.h"
#include "stochastic/footprint.h"
#include "stochastic/occluders.h"
#include "stochastic/transition.h"

namespace thicket::hybrid {

ScreenFootprint screen_footprint(const render::PinholeCamera& camera, const Box& box) {
  const std::array<float, 3>&lo = box.lo, &hi = box.hi;
  ScreenFootprint f;
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  int behind = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const render::Vec3f p{corner & 1 ? hi[0] : lo[0], corner & 2 ? hi[1] : lo[1],
                          corner & 4 ? hi[2] : lo[2]};
    float px, py, depth;
    if (!camera.project(p, px, py, depth)) {
      ++behind;
      continue;
    }
    x0 = std::min<double>(x0, px), x1 = std::max<double>(x1, px);
    y0 = std::min<double>(y0, py), y1 = std::max<double>(y1, py);
  }
  if (behind == 8) {
    // Wholly behind the camera: off screen, but it may cast shadows into the view. Its size is
    // what it would have at the same distance in front, so it is simplified by its own size.
    double extent = 0, distance2 = 0;
    for (int a = 0; a < 3; ++a) {
      extent = std::max<double>(extent, hi[a] - lo[a]);
      const double centre = 0.5 * (double(lo[a]) + hi[a]) - camera.eye[a];
      distance2 += centre * centre;
    }
    const double pixels_per_unit_at_1 =
        camera.height / (2.0 * std::tan(camera.vertical_fov_degrees * M_PI / 360.0));
    f.in_front = false;
    f.on_screen = false;
    f.width = f.height = extent * pixels_per_unit_at_1 / std::max(std::sqrt(distance2), 1e-30);
    return f;
  }
  if (behind > 0) {
    // The box straddles the eye plane: it surrounds or touches the camera. It covers the view
    // and is as large as can be (never simplified).
    f.in_front = false;
    f.width = f.height = 1e30;
    return f;
  }
  f.width = x1 - x0;
  f.height = y1 - y0;
  f.on_screen = x1 >= 0 && y1 >= 0 && x0 <= camera.width && y0 <= camera.height;
  return f;
}

namespace {

// Section 3.1's blur amounts at the box's centre (moving at `velocity`, world units per
// frame), relative to one element's screen size.
stochastic::BlurAmounts blur_at(const render::ThinLensCamera& lens, const Box& box,
                                double element_size, const render::Vec3f& velocity) {
  const render::Vec3f centre = box.centre();
  stochastic::BlurAmounts blur;
  blur.motion = std::min(1e30f, lens.screen_motion(centre, velocity));
  blur.defocus = std::min(1e30f, lens.circle_of_confusion(centre));
  blur.element = std::max(1e-9, double(lens.screen_size(centre, float(element_size))));
  return blur;
}

}  // namespace

namespace {

// Where an object (or an instance of it) is in the frame: its boxes and element size as the
// instance's transform places them, and where its points are at frame times 0 and 1.
struct Placement {
  const render::Transform3x4* transform = nullptr;  // null: as prepared
  const render::Transform3x4* end = nullptr;        // at frame time 1; null: it does not move
  Box aggregate, mesh;
  double element_size = 0;
  // The elements' length over their size (footprint.h), a ratio no placement changes; infinite
  // (the paper's linear model) where the length is not known (an element file before version 3).
  double length_ratio = std::numeric_limits<double>::infinity();

  Placement(const PreparedObject& o, const render::Transform3x4* transform_start,
            const render::Transform3x4* transform_end)
      : transform(transform_start),
        end(transform_start ? (transform_end ? transform_end : transform_start)
                            : (o.motion ? &*o.motion : nullptr)),
        aggregate(o.aggregate_bounds()),
        mesh(o.mesh_bounds),
        element_size(o.statistics.element_size) {
    if (o.statistics.element_length > 0 && o.statistics.element_size > 0) {
      length_ratio = o.statistics.element_length / o.statistics.element_size;
    }
    if (transform) {
      const auto& m = *transform;
      element_size *= std::cbrt(std::abs(transform_determinant(m)));
      if (o.has_aggregate()) aggregate = aggregate.transformed(m);
      if (o.has_mesh()) mesh = mesh.transformed(m);
    }
  }
  // The velocity over the frame of the centre of an object-space box.
  render::Vec3f velocity_of(const Box& box) const {
    const auto place = [](const render::Transform3x4* m, const render::Vec3f& p) {
      return m ? render::transform_point(*m, p.data()) : p;
    };
    const render::Vec3f c = box.centre();
    const render::Vec3f a = place(transform, c), b = place(end, c);
    return render::Vec3f{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  }
};

// Lambda within the object (section 3.1): each patch by its own size on screen, its own blur and
// the memory budget's factor, exactly as the whole object would be planned.
void plan_patches(AggregatePlan& a, const PreparedObject& o, const Placement& at,
                  const render::PinholeCamera& camera, const SimplificationSettings& settings,
                  const render::ThinLensCamera* lens) {
  a.patches.assign(o.patch_count(), stochastic::PatchLevel{});
  double kept = 0;
  a.patch_lambda_min = 1, a.patch_lambda_max = 0;
  for (size_t p = 0; p < o.patch_count(); ++p) {
    const size_t n = o.patch_offsets[p + 1] - o.patch_offsets[p];
    if (n == 0) continue;
    Box box = o.patch_bounds[p];
    const render::Vec3f velocity = at.velocity_of(box);
    if (at.transform) box = box.transformed(*at.transform);
    const double extent = std::max(0.0, box.largest_side());
    const double b =
        screen_footprint(camera, box).size() * at.element_size / std::max(extent, 1e-30);
    const double footprint = stochastic::footprint_size(b, a.length_ratio);
    double lambda =
        b >= 1.0 ? 1.0 : stochastic::lambda_size(std::max(footprint, 1e-300), settings.h);
    double factor = std::min(1.0, settings.detail_scale);
    if (lens) {
      factor *=
          stochastic::lambda_blur(blur_at(*lens, box, at.element_size, velocity), settings.h_blur);
    }
    lambda = stochastic::combined_lambda(lambda, factor, static_cast<double>(n));  // Eq 1
    stochastic::PatchLevel& level = a.patches[p];
    level.lambda = lambda;
    level.alpha = stochastic::contrast_alpha(lambda, a.k1, std::max(footprint, 1e-300), a.k_max);
    kept += lambda * static_cast<double>(n);
    a.patch_lambda_min = std::min(a.patch_lambda_min, lambda);
    a.patch_lambda_max = std::max(a.patch_lambda_max, lambda);
  }
  a.lambda = kept / static_cast<double>(std::max<size_t>(a.elements, 1));
  a.alpha = std::sqrt(a.lambda);  // for reports only: each patch uses its own
  a.patch_blend = settings.patch_blend && o.patch_blend.patch_count() == o.patch_count();
  a.elements_read = stochastic::patch_elements_read(o.patch_offsets, a.patches, settings.transition,
                                                    a.patch_blend ? &o.patch_blend : nullptr);
  a.simplified = a.patch_lambda_min < 1.0;
  a.decision = a.simplified ? "stochastic simplification per patch (" +
                                  std::to_string(o.patch_count()) + " patches)"
                            : "no simplification: every patch at b >= 1";
}

// One lambda for a patched object: the aggregate is stored patch by patch, so its prefix would
// be the first patches whole and nothing of the rest; every patch keeps the same fraction of
// its own elements instead.
void same_fraction_of_every_patch(AggregatePlan& a, const PreparedObject& o,
                                  const SimplificationSettings& settings) {
  // One lambda for a patched object: the aggregate is stored patch by patch, so its prefix
  // would be the first patches whole and nothing of the rest; every patch keeps the same
  // fraction of its own elements instead.
  a.patches.assign(o.patch_count(), stochastic::PatchLevel{a.lambda, a.alpha});
  a.elements_read = 0;
  for (size_t p = 0; p < o.patch_count(); ++p) {
    const size_t n = o.patch_offsets[p + 1] - o.patch_offsets[p];
    if (n == 0) continue;
    a.patches[p].lambda = stochastic::combined_lambda(a.lambda, 1.0, static_cast<double>(n));
    a.elements_read +=
        stochastic::TransitionBand(a.patches[p].lambda, settings.transition).elements_read(n);
  }
  a.patch_lambda_min = a.patch_lambda_max = a.lambda;
}

// The elements the occluder set will read (stochastic/occluders.h), for the memory estimate:
// patch by patch up to each patch's read lambda (a bound), or for the object's one lambda.
size_t planned_occluders(const AggregatePlan& a, const PreparedObject& o,
                         const SimplificationSettings& settings) {
  if (a.patches.empty()) {
    return stochastic::occluder_elements_read(
        a.elements, a.lambda, settings.transition,
        stochastic::calibrated_share(o.statistics.kept_shares, a.lambda));
  }
  const stochastic::PatchBlend* blend = a.patch_blend ? &o.patch_blend : nullptr;
  size_t read = 0;
  for (size_t p = 0; p < a.patches.size(); ++p) {
    read += stochastic::occluder_elements_read_up_to(
        o.patch_offsets[p + 1] - o.patch_offsets[p],
        stochastic::patch_read_lambda(blend, a.patches, p), settings.transition);
  }
  return read;
}

// The aggregate's lambda (Eq 1-2, the memory budget's factor, lambda_blur) and alpha (Eq 23).
AggregatePlan plan_aggregate(const PreparedObject& o, const Placement& at,
                             const render::PinholeCamera& camera,
                             const SimplificationSettings& settings, int samples_per_pixel,
                             const render::ThinLensCamera* lens, bool& on_screen) {
  const bool allowed = settings.enabled && o.simplify;
  const stochastic::AggregateStatistics& st = o.statistics;
  const ScreenFootprint f = screen_footprint(camera, at.aggregate);
  AggregatePlan a;
  a.elements = st.element_count;
  a.B = f.size();
  const double max_extent = std::max(0.0, at.aggregate.largest_side());
  a.B0 = at.element_size > 0 ? max_extent / at.element_size : 1.0;
  a.b = a.B / std::max(a.B0, 1e-30);
  // The linear model is the footprint of infinitely long elements (footprint.h).
  a.length_ratio = settings.lambda_model == SimplificationSettings::LambdaModel::linear
                       ? std::numeric_limits<double>::infinity()
                       : at.length_ratio;
  a.footprint = stochastic::footprint_size(a.b, a.length_ratio);
  a.k1 = st.k1;
  a.k_max = samples_per_pixel;
  if (!allowed) {
    a.decision = "no simplification: disabled";
  } else if (settings.lambda_override != 0.0) {
    // A fixed lambda (experiments), clamped as Eq 1 clamps; combined_lambda rejects values
    // outside [0, 1].
    a.lambda =
        stochastic::combined_lambda(settings.lambda_override, 1.0, static_cast<double>(a.elements));
    a.alpha = stochastic::contrast_alpha(a.lambda, a.k1, std::max(a.footprint, 1e-300), a.k_max);
    a.simplified = a.lambda < 1.0;
    a.decision = "stochastic simplification: lambda fixed by the settings";
  } else if (a.b >= 1.0) {
    a.decision = "no simplification: b >= 1";
  } else {
    // Eq 2 with the elements' footprint in place of b (footprint.h: the kept elements per
    // covered pixel stay constant at h = 1/2; lambda_blur = 1 until the camera reports blur),
    // clamped so one element remains.
    a.lambda = stochastic::combined_lambda(
        stochastic::lambda_size(std::max(a.footprint, 1e-300), settings.h), 1.0,
        static_cast<double>(a.elements));
    a.alpha = stochastic::contrast_alpha(a.lambda, a.k1, std::max(a.footprint, 1e-300), a.k_max);
    a.simplified = a.lambda < 1.0;
    a.decision = a.simplified ? "stochastic simplification" : "no simplification: lambda = 1";
  }
  if (allowed && settings.detail_scale < 1.0) {
    // A memory budget asks for less than the screen size does (Eq 1 gains a factor).
    a.lambda = stochastic::combined_lambda(a.lambda, settings.detail_scale,
                                           static_cast<double>(a.elements));
    a.alpha = stochastic::contrast_alpha(a.lambda, a.k1, std::max(a.footprint, 1e-300), a.k_max);
    a.simplified = a.lambda < 1.0;
    a.decision += "; lambda scaled to fit the memory budget";
  }
  if (allowed && lens) {
    // Section 3.1: blurred elements blur into one another, so fewer are needed. The blur is
    // measured at the aggregate's centre, relative to one element's size on screen.
    const stochastic::BlurAmounts blur =
        blur_at(*lens, at.aggregate, at.element_size, at.velocity_of(o.aggregate_bounds()));
    a.blur = stochastic::relative_blur(blur);
    a.lambda_blur = stochastic::lambda_blur(blur, settings.h_blur);
    if (a.lambda_blur < 1.0) {
      a.lambda = stochastic::combined_lambda(a.lambda, a.lambda_blur,
                                             static_cast<double>(a.elements));  // Eq 1
      a.alpha = stochastic::contrast_alpha(a.lambda, a.k1, std::max(a.footprint, 1e-300), a.k_max);
      a.simplified = a.lambda < 1.0;
      a.decision += "; blurred (lambda_blur " + std::to_string(a.lambda_blur) + ")";
    }
  }
  a.elements_read =
      stochastic::TransitionBand(a.lambda, settings.transition).elements_read(a.elements);
  on_screen = f.on_screen;
  if (allowed && settings.patches && settings.lambda_override == 0.0 && o.patch_count() > 1) {
    plan_patches(a, o, at, camera, settings, lens);
  }
  if (a.patches.empty() && o.patch_count() > 1 && a.lambda < 1.0) {
    same_fraction_of_every_patch(a, o, settings);
  }
  if (!f.on_screen) a.decision = "off screen, kept for shadows; " + a.decision;
  if (settings.occluders && a.simplified && o.has_triangle_elements()) {
    a.occluder_elements = planned_occluders(a, o, settings);
  }
  // A plan by patches takes the table at its element-weighted mean lambda: the table is measured
  // with every patch at one lambda, and patch lambdas change smoothly (patch_blend).
  // Curves alone only with visibility_correction_curves, whether the weights were measured at
  // import or by thicket pack.
  a.visibility_corrected = settings.visibility_correction && a.simplified &&
                           (o.has_triangle_elements() || settings.visibility_correction_curves) &&
                           !o.statistics.escape_weights.empty();
  return a;
}

// The mesh's face budget from its projected area, in power-of-two levels.
MeshPlan plan_mesh(const PreparedObject& o, const Placement& at,
                   const render::PinholeCamera& camera, const SimplificationSettings& settings,
                   bool& on_screen) {
  const bool allowed = settings.enabled && o.simplify;
  const ScreenFootprint f = screen_footprint(camera, at.mesh);
  MeshPlan m;
  m.faces = o.mesh.face_count();
  m.screen_area = f.in_front || !f.on_screen ? f.area() : std::numeric_limits<double>::infinity();
  meshlod::ScreenBudgetSettings budget;
  budget.faces_per_pixel = settings.faces_per_pixel;
  m.face_budget =
      allowed ? meshlod::face_budget_for_screen(m.faces, m.screen_area, budget) : m.faces;
  if (!allowed) {
    m.decision = "no decimation: disabled";
  } else if (m.face_budget >= m.faces) {
    m.decision = "no decimation: large on screen";
  } else {
    // Budgets are rounded up to a power of two so that nearby frames share one level.
    size_t level = 64;
    while (level < m.face_budget) level *= 2;
    m.face_budget = std::min(level, m.faces);
    m.decimated = m.face_budget < m.faces;
    m.decision =
        m.decimated ? "decimated to the screen-size budget" : "no decimation: large on screen";
  }
  if (allowed && settings.detail_scale < 1.0) {
    size_t level = 64;  // the same power-of-two levels as above, so frames share them
    while (level < settings.detail_scale * static_cast<double>(m.face_budget)) level *= 2;
    if (level < m.face_budget) {
      m.face_budget = level;
      m.decimated = true;
      m.decision = "decimated to fit the memory budget";
    }
  }
  if (!f.on_screen) m.decision = "off screen, kept for shadows; " + m.decision;
  on_screen = f.on_screen;
  return m;
}

// A moving object is in view if it is there at any time of the frame: its box over the frame,
// the union of its boxes at frame times 0 and 1 (which holds a translation's path).
bool in_view_while_moving(const PreparedObject& o, const Placement& at,
                          const render::PinholeCamera& camera) {
  const Box aggregate = o.aggregate_bounds();
  Box prepared = o.has_mesh() ? o.mesh_bounds : aggregate;
  if (o.has_mesh() && o.has_aggregate()) prepared.extend(aggregate);
  Box over_the_frame = prepared.transformed(*at.end);
  if (o.has_mesh()) over_the_frame.extend(at.mesh);
  if (o.has_aggregate()) over_the_frame.extend(at.aggregate);
  return screen_footprint(camera, over_the_frame).on_screen;
}

// Whether the shadow of an object off screen can fall into the view: the swept box, the union
// of the object's box and the same box moved by -reach along the sun's direction, contains every
// point its shadow can darken within the scene.
bool shadow_in_view(const PreparedObject& o, const Placement& at,
                    const render::PinholeCamera& camera, const ShadowQuery& shadows) {
  // The swept box: the union of the object's box and the same box moved by -reach along the
  // sun's direction contains every point its shadow can darken within the scene.
  Box swept = o.has_mesh() ? at.mesh : at.aggregate;
  if (o.has_mesh() && o.has_aggregate()) swept.extend(at.aggregate);
  std::array<float, 3>&lo = swept.lo, &hi = swept.hi;
  const double length = std::sqrt(double(shadows.sun_direction[0]) * shadows.sun_direction[0] +
                                  double(shadows.sun_direction[1]) * shadows.sun_direction[1] +
                                  double(shadows.sun_direction[2]) * shadows.sun_direction[2]);
  for (int a = 0; a < 3; ++a) {
    const float shift =
        length > 0 ? static_cast<float>(-shadows.sun_direction[a] / length * shadows.reach) : 0.f;
    lo[a] = std::min(lo[a], lo[a] + shift);
    hi[a] = std::max(hi[a], hi[a] + shift);
  }
  return screen_footprint(camera, swept).on_screen;
}

}  // namespace

ObjectPlan plan_object(const PreparedObject& o, const render::PinholeCamera& camera,
                       const SimplificationSettings& settings, int samples_per_pixel,
                       const ShadowQuery* shadows, const render::ThinLensCamera* lens,
                       const render::Transform3x4* transform,
                       const render::Transform3x4* transform_end) {
  ObjectPlan plan;
  plan.id = o.id;
  plan.name = o.name;
  const Placement at(o, transform, transform_end);
  bool any_on_screen = false, on_screen = false;
  if (o.has_aggregate()) {
    plan.aggregate = plan_aggregate(o, at, camera, settings, samples_per_pixel, lens, on_screen);
    any_on_screen |= on_screen;
  }
  if (o.has_mesh()) {
    plan.mesh = plan_mesh(o, at, camera, settings, on_screen);
    any_on_screen |= on_screen;
  }
  if (!any_on_screen && at.end && at.end != transform) {
    any_on_screen = in_view_while_moving(o, at, camera);
  }
  plan.on_screen = any_on_screen;
  if (!any_on_screen && shadows) {
    if (shadow_in_view(o, at, camera, *shadows)) {
      plan.decision = "off screen, casts shadows into the view: kept";
    } else {
      plan.skipped = true;
      plan.decision = "off screen, no shadow: skipped";
    }
  }
  return plan;
}

}  // namespace thicket::hybrid
