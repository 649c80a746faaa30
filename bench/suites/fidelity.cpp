// The `fidelity` suite (bench/suites/fidelity.h): the simplified sagebrush, grass field and
// furball against their unsimplified selves through the renderer, with sun shadows and sky light,
// on a flat ground, under three suns and at b from 0.5 to 0.01; and the same without shadows and
// with an unoccluded sky, to tell the two causes of a brightness bias apart.

#include "bench/suites/fidelity.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "bench/demo.h"
#include "bench/plot.h"
#include "bench/suites/suite.h"
#include "hybrid/frame/frame_plan.h"
#include "files/atomic_file.h"
#include "render/compare.h"

namespace thicket::bench {
using namespace hybrid;

namespace {

constexpr const char* kAll = "shadows + sky";
constexpr const char* kNoShadows = "no shadows";
constexpr const char* kOpenSky = "sky unoccluded";
constexpr const char* kNeither = "no shadows + sky unoccluded";  // primary rays alone

double luminance(const render::Image& image, size_t p) {
  return 0.2126 * image.rgb[3 * p] + 0.7152 * image.rgb[3 * p + 1] + 0.0722 * image.rgb[3 * p + 2];
}

double relative_percent(double value, double reference) {
  return reference != 0 ? 100.0 * (value / reference - 1.0) : kNaN;
}

// Sum of alpha over the pixels whose object_id is `id`.
double covered(const render::Image& image, uint32_t id) {
  double sum = 0;
  for (size_t p = 0; p < image.object_id.size(); ++p) {
    if (image.object_id[p] == id) sum += image.alpha[p];
  }
  return sum;
}

}  // namespace

FidelityConfig fidelity_config(size_t leaves) {
  FidelityConfig c;
  const auto scaled = [&](double n) { return static_cast<uint32_t>(std::max(1.0, std::round(n))); };
  FidelityAsset plant{"sagebrush", {}};
  plant.object.name = "sagebrush";
  plant.object.source = SagebrushSettings{};
  plant.object.get<SagebrushSettings>()->leaves = scaled(double(leaves));
  FidelityAsset grass{"grass", {}};
  grass.object.name = "grass";
  grass.object.source = GrassSettings{};
  grass.object.get<GrassSettings>()->blades = scaled(double(leaves) * 0.625);
  FidelityAsset fur{"furball", {}};
  fur.object.name = "furball";
  fur.object.source = FurballSettings{};
  fur.object.get<FurballSettings>()->hairs = scaled(double(leaves) * 0.625);
  // The same shrub with each leaf a textured, alpha-masked card (issue 16).
  FidelityAsset cards = plant;
  cards.name = "sagebrush-cards";
  cards.object.name = "sagebrush-cards";
  cards.object.get<SagebrushSettings>()->cards = true;
  c.assets = {plant, grass, fur, cards};
  // The camera looks along -(0.3, 0.25, 0.92) (place_camera). High: 70 degrees up; low side:
  // 15 degrees up, across the view from the right; back: 30 degrees up, behind the object.
  c.lights = {{"high sun", {0.25f, 0.94f, 0.22f}},
              {"low side sun", {0.92f, 0.26f, -0.30f}},
              {"back light", {-0.27f, 0.50f, -0.82f}}};
  c.b_values = {0.5, 0.2, 0.1, 0.05, 0.02, 0.01};
  c.cause_b = {0.5, 0.2, 0.1};
  return c;
}

std::vector<FidelityAsset> fidelity_extra_assets(size_t leaves) {
  const auto count = static_cast<uint32_t>(std::max<size_t>(1, leaves));
  FidelityAsset dense{"shrub-dense", {}};
  dense.object.name = "shrub-dense";
  SagebrushSettings d;
  d.seed = 7, d.leaves = count, d.height = 1.6f, d.width = 0.8f, d.leaves_per_twig = 256;
  dense.object.source = d;
  FidelityAsset scattered{"shrub-scattered", {}};
  scattered.object.name = "shrub-scattered";
  SagebrushSettings s;
  s.seed = 3, s.leaves = count, s.leaves_per_twig = 1;
  scattered.object.source = s;
  return {dense, scattered};
}

void select_fidelity_assets(FidelityConfig& config, const std::vector<std::string>& names,
                            size_t leaves) {
  if (names.empty()) return;
  std::vector<FidelityAsset> known = config.assets;
  for (FidelityAsset& a : fidelity_extra_assets(leaves)) known.push_back(std::move(a));
  std::vector<FidelityAsset> chosen;
  for (const std::string& name : names) {
    auto it = std::find_if(known.begin(), known.end(),
                           [&](const FidelityAsset& a) { return a.name == name; });
    if (it == known.end()) {
      std::string list;
      for (const FidelityAsset& a : known) list += (list.empty() ? "" : ", ") + a.name;
      throw std::invalid_argument("unknown fidelity asset '" + name + "' (known: " + list + ")");
    }
    chosen.push_back(*it);
  }
  config.assets = std::move(chosen);
}

FidelityConfig fidelity_tiny_config() {
  FidelityConfig c = fidelity_config(1500);
  // Larger leaves, blades and hairs so that 1,500 still make a closed crown, field and coat.
  for (FidelityAsset* shrub : {&c.assets[0], &c.assets[3]}) {
    SagebrushSettings& g = *shrub->object.get<SagebrushSettings>();
    g.leaf_length = 0.08f, g.leaf_width = 0.032f, g.leaves_per_twig = 16;
  }
  c.assets[1].object.get<GrassSettings>()->width = 0.03f;
  c.assets[1].object.get<GrassSettings>()->patches = 2;
  c.assets[2].object.get<FurballSettings>()->hair_width = 0.012f;
  c.assets[2].object.get<FurballSettings>()->rings = 2;
  c.assets[2].object.get<FurballSettings>()->segments = 3;
  c.lights.resize(2);
  c.b_values = {0.5, 0.1};
  c.cause_b = {0.1};
  c.order_seeds = 2;
  c.samples_per_axis = 2;
  c.max_height = 64;
  return c;
}

FidelityMetrics fidelity_metrics(const FidelityImages& in) {
  const render::Image& a = *in.reference;
  const render::Image& b = *in.candidate;
  const size_t n = a.object_id.size();
  if (b.object_id.size() != n || in.ground_alone->rgb.size() != a.rgb.size()) {
    throw std::invalid_argument("fidelity_metrics: images of different sizes");
  }
  FidelityMetrics m;
  std::vector<uint8_t> mask(n);
  double ya = 0, ya2 = 0, yb = 0, yb2 = 0;
  std::array<double, 3> ca{}, cb{};
  for (size_t p = 0; p < n; ++p) {
    mask[p] = a.object_id[p] == in.object || b.object_id[p] == in.object;
    if (!mask[p]) continue;
    ++m.object_pixels;
    const double la = luminance(a, p), lb = luminance(b, p);
    ya += la, ya2 += la * la, yb += lb, yb2 += lb * lb;
    for (int k = 0; k < 3; ++k) ca[k] += a.rgb[3 * p + k], cb[k] += b.rgb[3 * p + k];
  }
  m.covered_reference = covered(*in.reference_alone, in.object);
  m.covered_candidate = covered(*in.candidate_alone, in.object);
  m.coverage = relative_percent(m.covered_candidate, m.covered_reference);
  if (m.object_pixels > 0) {
    const double count = double(m.object_pixels);
    m.luminance = relative_percent(yb, ya);
    for (int k = 0; k < 3; ++k) m.rgb[k] = relative_percent(cb[k], ca[k]);
    const double sa = std::sqrt(std::max(0.0, ya2 / count - (ya / count) * (ya / count)));
    const double sb = std::sqrt(std::max(0.0, yb2 / count - (yb / count) * (yb / count)));
    m.stddev_ratio = sa > 0 ? sb / sa : kNaN;
    m.rmse = render::compare(a, b, &mask).rmse;
  } else {
    m.luminance = m.stddev_ratio = m.rmse = kNaN;
    m.rgb = {kNaN, kNaN, kNaN};
  }
  // The shadow region: ground in the reference, darker than the unshadowed ground by > 5 %.
  double sa = 0, sb = 0;
  for (size_t p = 0; p < n; ++p) {
    if (a.object_id[p] != in.ground) continue;
    if (luminance(a, p) >= 0.95 * luminance(*in.ground_alone, p)) continue;
    ++m.shadow_pixels;
    sa += luminance(a, p), sb += luminance(b, p);
  }
  m.shadow = m.shadow_pixels > 0 ? relative_percent(sb, sa) : kNaN;
  return m;
}

SceneDescription fidelity_scene(const FidelityAsset& asset, const FidelityConfig& c,
                                uint64_t order_seed) {
  SceneDescription s = demo_scene(10.0);
  s.source = "<bench fidelity>";
  s.render.progress = false;
  s.render.samples_per_axis = c.samples_per_axis;
  s.render.sky_samples = c.sky_samples;
  s.simplification.occluders = c.occluders;
  s.simplification.visibility_correction = c.visibility_correction;
  s.simplification.visibility_correction_curves = c.visibility_correction_curves;
  s.simplification.coverage = c.coverage;
  if (c.footprint_lambda) {
    s.simplification.lambda_model = SimplificationSettings::LambdaModel::footprint;
  }
  s.render.shadows = true;
  ObjectDescription object = asset.object;
  object.order_seed = order_seed;
  ObjectDescription ground;
  ground.name = "ground";
  TerrainSettings flat;
  flat.size = 40.f;
  flat.resolution = 4;
  flat.height = 0.f;
  flat.flat_radius = 40.f;
  ground.source = flat;
  ground.simplify = false;
  s.objects = {object, ground};
  return s;
}

int fidelity_samples_per_axis(const FidelityConfig& c, int width, int height) {
  if (!c.equal_samples || width <= 0 || height <= 0) return c.samples_per_axis;
  const double largest = double(c.max_height) * double((4 * c.max_height + 2) / 3);
  const double axis = std::ceil(double(c.samples_per_axis) *
                                std::sqrt(std::max(1.0, largest / (double(width) * double(height)))));
  return std::clamp(int(axis), c.samples_per_axis, std::max(c.samples_per_axis, c.max_samples_per_axis));
}

FidelityFraming fidelity_frame(const std::vector<PreparedObject>& objects, SceneDescription s,
                               double b, const FidelityConfig& c) {
  const PreparedObject& o = objects[0];
  const std::array<float, 3> middle{
      0.5f * (o.statistics.bounds_min[0] + o.statistics.bounds_max[0]),
      0.5f * (o.statistics.bounds_min[1] + o.statistics.bounds_max[1]),
      0.5f * (o.statistics.bounds_min[2] + o.statistics.bounds_max[2])};
  place_camera(s, 10.0, middle);
  const double B0 = plan_frame(objects, s, true).objects.at(0).aggregate->B0;
  const int height = std::clamp(int(std::ceil(c.margin * b * B0)) + 8, c.min_height, c.max_height);
  s.camera.height = height;
  s.camera.width = (4 * height + 2) / 3;
  s.render.samples_per_axis = fidelity_samples_per_axis(c, s.camera.width, height);
  FidelityFraming f;
  f.distance = distance_for_b(objects, s, b, middle);
  place_camera(s, f.distance, middle);
  f.B = plan_frame(objects, s, true).objects.at(0).aggregate->B;
  f.scene = s;
  return f;
}

namespace {

// One asset prepared once per order seed (set 0, order seed 1, is also the reference), and the
// ground alone.
struct PreparedAsset {
  std::vector<std::vector<PreparedObject>> seeds;
  std::vector<PreparedObject> ground;
  double seconds = 0;
};

// The object of `objects` (index 0) alone: moved out for one render and back.
FrameResult render_alone(std::vector<PreparedObject>& objects, const SceneDescription& scene,
                         bool simplify) {
  SceneDescription alone = scene;
  alone.objects.resize(1);
  alone.render.shadows = false;  // coverage alone is wanted: no secondary rays
  alone.render.sky_samples = 0;
  std::vector<PreparedObject> one;
  one.push_back(std::move(objects[0]));
  FrameResult f = render_frame(one, alone, simplify);
  objects[0] = std::move(one[0]);
  return f;
}

SceneDescription lit(const SceneDescription& s, const FidelityLight& light, const char* variant) {
  SceneDescription v = s;
  v.lighting.sun_direction = {light.sun_direction[0], light.sun_direction[1],
                              light.sun_direction[2]};
  const std::string name = variant;
  if (name == kNoShadows || name == kNeither) v.render.shadows = false;
  if (name == kOpenSky || name == kNeither) v.render.sky_samples = 0;
  return v;
}

// The cells of one asset at one b: the coverage passes once, then every light and variant.
void fidelity_b(Runner& run, const FidelityConfig& c, const FidelityAsset& asset,
                PreparedAsset& prepared, size_t b_index, std::vector<FidelityCell>& cells) {
  const double b = c.b_values[b_index];
  const FidelityFraming framing =
      fidelity_frame(prepared.seeds[0], fidelity_scene(asset, c, 1), b, c);
  const std::set<uint32_t> ids{prepared.seeds[0][0].id};
  const uint32_t ground_id = prepared.seeds[0][1].id;
  const FrameResult reference_alone = render_alone(prepared.seeds[0], framing.scene, false);
  std::vector<FrameResult> alone;
  for (auto& set : prepared.seeds) alone.push_back(render_alone(set, framing.scene, true));
  const bool causes = std::find(c.cause_b.begin(), c.cause_b.end(), b) != c.cause_b.end();
  std::vector<const char*> variants{kAll};
  if (causes) variants.insert(variants.end(), {kNoShadows, kOpenSky, kNeither});
  const int frame = static_cast<int>(b_index);
  for (const FidelityLight& light : c.lights) {
    SceneDescription ground_scene = lit(framing.scene, light, kAll);
    ground_scene.objects = {ground_scene.objects[1]};
    const FrameResult ground = render_frame(prepared.ground, ground_scene, false);
    for (const char* variant : variants) {
      const SceneDescription s = lit(framing.scene, light, variant);
      const std::string name = "fidelity " + asset.name + " / " + light.name + " / " + variant;
      // The reference at reference_factor^2 times the samples: its own noise in the object's
      // mean is several % at 16 spp (a plant's sun-lit samples are few and bright), which would
      // otherwise be every cell's bias.
      SceneDescription reference = s;
      reference.render.samples_per_axis = s.render.samples_per_axis * c.reference_factor;
      const Measured full = measure(prepared.seeds[0], reference, false, nullptr);
      run.add(name, "full", frame, framing.distance, s, full, &full.frame, ids, prepared.seconds);
      SceneDescription other = s;
      other.render.seed = s.render.seed + 1;
      const Measured noise = measure(prepared.seeds[0], other, false, nullptr);
      run.add(name, "other seed", frame, framing.distance, other, noise, &full.frame, ids,
              prepared.seconds);
      FidelityCell cell;
      cell.asset = asset.name, cell.light = light.name, cell.variant = variant;
      cell.b = b, cell.B = framing.B;
      cell.width = s.camera.width, cell.height = s.camera.height;
      cell.samples_per_pixel = s.render.samples_per_axis * s.render.samples_per_axis;
      cell.full_scene_bytes = full.frame.scene_bytes;
      FidelityImages images{&full.frame.image,
                            &noise.frame.image,
                            &reference_alone.image,
                            &reference_alone.image,
                            &ground.image,
                            *ids.begin(),
                            ground_id};
      cell.noise = fidelity_metrics(images);
      for (size_t k = 0; k < prepared.seeds.size(); ++k) {
        const Measured m = measure(prepared.seeds[k], s, true, nullptr);
        BenchRow& row = run.add(name, "order seed " + std::to_string(k + 1), frame,
                                framing.distance, s, m, &full.frame, ids, prepared.seconds);
        cell.lambda = row.lambda;
        cell.elements = row.elements;
        cell.kept.push_back(row.elements_rendered);
        cell.scene_bytes.push_back(m.frame.scene_bytes);
        images.candidate = &m.frame.image;
        images.candidate_alone = &alone[k].image;
        cell.seeds.push_back(fidelity_metrics(images));
      }
      cell.flagged = cell.noise.covered_reference < 10.0;
      cells.push_back(std::move(cell));
    }
  }
}

}  // namespace

std::vector<FidelityCell> run_fidelity(Runner& run, const FidelityConfig& c) {
  std::vector<FidelityCell> cells;
  for (const FidelityAsset& asset : c.assets) {
    run.note("preparing " + asset.name + " in " + std::to_string(c.order_seeds) + " orders");
    PreparedAsset prepared;
    const auto start = Clock::now();
    for (int k = 0; k < c.order_seeds; ++k) {
      prepared.seeds.push_back(prepare_timed(fidelity_scene(asset, c, uint64_t(k) + 1)).objects);
    }
    SceneDescription ground = fidelity_scene(asset, c, 1);
    ground.objects = {ground.objects[1]};
    prepared.ground = prepare_timed(ground).objects;
    prepared.seconds = seconds_since(start) / std::max(1, c.order_seeds);
    for (size_t i = 0; i < c.b_values.size(); ++i) fidelity_b(run, c, asset, prepared, i, cells);
  }
  return cells;
}

// ---------------------------------------------------------------------------------------------
// Output

namespace {

struct Spread {
  double mean = kNaN, min = kNaN, max = kNaN;
};
// Mean, min and max of the finite values.
Spread spread_of(const std::vector<double>& values) {
  Spread s;
  double sum = 0;
  int n = 0;
  for (const double v : values) {
    if (!std::isfinite(v)) continue;
    sum += v, ++n;
    s.min = n == 1 ? v : std::min(s.min, v);
    s.max = n == 1 ? v : std::max(s.max, v);
  }
  if (n > 0) s.mean = sum / n;
  return s;
}
template <class F>
Spread spread(const std::vector<FidelityMetrics>& seeds, F value) {
  std::vector<double> values;
  for (const FidelityMetrics& m : seeds) values.push_back(value(m));
  return spread_of(values);
}

double mean_of(const std::vector<size_t>& v) {
  double sum = 0;
  for (size_t x : v) sum += double(x);
  return v.empty() ? kNaN : sum / double(v.size());
}

}  // namespace

std::vector<double> elements_per_pixel(const FidelityCell& cell) {
  std::vector<double> out;
  for (size_t k = 0; k < cell.seeds.size(); ++k) {
    const double covered = cell.seeds[k].covered_candidate;
    out.push_back(covered > 0 ? double(cell.kept[k]) / covered : kNaN);
  }
  return out;
}

std::string fidelity_csv(const std::vector<FidelityCell>& cells) {
  std::ostringstream out;
  out << "asset,light,variant,b,B_pixels,width,height,lambda,elements,kept_elements,"
         "covered_pixels,elements_per_pixel,elements_per_pixel_min,elements_per_pixel_max,"
         "elements_per_pixel_unsimplified,scene_bytes,scene_bytes_unsimplified,"
         "luminance_diff_pct,luminance_diff_pct_min,luminance_diff_pct_max,"
         "rgb_diff_r_pct,rgb_diff_g_pct,rgb_diff_b_pct,"
         "coverage_diff_pct,coverage_diff_pct_min,coverage_diff_pct_max,"
         "stddev_ratio,stddev_ratio_min,stddev_ratio_max,rmse,rmse_min,rmse_max,noise_rmse,"
         "rmse_over_noise,rmse_over_noise_min,rmse_over_noise_max,shadow_pixels,"
         "shadow_luminance_diff_pct,shadow_luminance_diff_pct_min,shadow_luminance_diff_pct_max,"
         "noise_luminance_diff_pct,noise_shadow_luminance_diff_pct,object_pixels,seeds,flagged,"
         "samples_per_pixel\n";
  const auto num = [&](double v) {
    if (std::isfinite(v)) out << format("%.6g", v);
    out << ',';
  };
  for (const FidelityCell& c : cells) {
    out << c.asset << ',' << c.light << ',' << c.variant << ',';
    num(c.b), num(c.B);
    out << c.width << ',' << c.height << ',';
    num(c.lambda);
    out << c.elements << ',';
    num(mean_of(c.kept));
    const Spread covered =
        spread(c.seeds, [](const FidelityMetrics& m) { return m.covered_candidate; });
    num(covered.mean);
    const Spread epp = spread_of(elements_per_pixel(c));
    num(epp.mean), num(epp.min), num(epp.max);
    num(c.noise.covered_reference > 0 ? double(c.elements) / c.noise.covered_reference : kNaN);
    num(mean_of(c.scene_bytes));
    out << c.full_scene_bytes << ',';
    for (const Spread& s :
         {spread(c.seeds, [](const FidelityMetrics& m) { return m.luminance; })}) {
      num(s.mean), num(s.min), num(s.max);
    }
    for (int k = 0; k < 3; ++k)
      num(spread(c.seeds, [k](const FidelityMetrics& m) { return m.rgb[k]; }).mean);
    for (const Spread& s :
         {spread(c.seeds, [](const FidelityMetrics& m) { return m.coverage; }),
          spread(c.seeds, [](const FidelityMetrics& m) { return m.stddev_ratio; }),
          spread(c.seeds, [](const FidelityMetrics& m) { return m.rmse; })}) {
      num(s.mean), num(s.min), num(s.max);
    }
    num(c.noise.rmse);
    const double noise = c.noise.rmse;
    const Spread ratio =
        spread(c.seeds, [noise](const FidelityMetrics& m) { return m.rmse / noise; });
    num(ratio.mean), num(ratio.min), num(ratio.max);
    out << (c.seeds.empty() ? 0 : c.seeds[0].shadow_pixels) << ',';
    const Spread shadow = spread(c.seeds, [](const FidelityMetrics& m) { return m.shadow; });
    num(shadow.mean), num(shadow.min), num(shadow.max);
    num(c.noise.luminance), num(c.noise.shadow);
    out << c.noise.object_pixels << ',' << c.seeds.size() << ',' << (c.flagged ? 1 : 0) << ','
      << c.samples_per_pixel << '\n';
  }
  return out.str();
}

namespace {

// The value with fmt, or "-" when it is not finite.
std::string or_dash(const char* fmt, double v) { return std::isfinite(v) ? format(fmt, v) : "-"; }

// "mean [min, max]" with fmt, or "-".
std::string with_range(const Spread& s, const char* fmt) {
  if (!std::isfinite(s.mean)) return "-";
  return format(fmt, s.mean) + " [" + format(fmt, s.min) + ", " + format(fmt, s.max) + "]";
}

}  // namespace

std::string fidelity_summary(const std::vector<FidelityCell>& cells, const FidelityConfig& config,
                             const std::string& command) {
  std::ostringstream out;
  out << "### Fidelity: the simplified aggregate against the unsimplified one, with shadows and "
         "sky light\n\n"
      << "Command: `" << command << "`\n\n"
      << "Each asset on a flat ground, " << config.samples_per_axis * config.samples_per_axis
      << " samples per pixel"
      << (config.equal_samples
              ? " in the largest image and more in smaller ones, up to as many samples per image "
                "(*image* says each one's; at most " +
                    std::to_string(config.max_samples_per_axis * config.max_samples_per_axis) +
                    " per pixel)"
              : std::string())
      << " (the unsimplified reference " << config.reference_factor * config.reference_factor
      << " x as many), " << config.sky_samples
      << " sky ray(s) per sample, the image sized to the object (" << format("%g", config.margin)
      << " x its size B on screen, " << config.min_height << " to " << config.max_height
      << " rows). Every cell is the mean over " << config.order_seeds
      << " priority-order seeds of the simplified object, [min, max] over the seeds, against one "
         "unsimplified render (sampling seed S); *noise* is the unsimplified object at the "
         "simplified frames' samples with seed S + 1, compared the same way. Differences are relative, in %, over the object's "
         "pixels (object id in either image); *coverage* is the sum of alpha over the object's "
         "pixels with the object alone; *el/px* is kept elements over that coverage; *shadow* is "
         "the mean luminance over the ground pixels darker than the unshadowed ground by more "
         "than 5 % in the unsimplified render. Cells marked * cover fewer than 10 pixels.\n\n";
  std::vector<std::string> assets;
  for (const FidelityCell& c : cells) {
    if (std::find(assets.begin(), assets.end(), c.asset) == assets.end()) assets.push_back(c.asset);
  }
  for (const std::string& asset : assets) {
    out << "#### " << asset << "\n\n"
        << "| light | b | image | lambda | kept | el/px (unsimpl.) | scene MB (unsimpl.) | "
           "luminance % | RGB % | coverage % | std ratio | RMSE / noise | noise RMSE | shadow % | "
           "noise: lum % / shadow % |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const FidelityCell& c : cells) {
      if (c.asset != asset || c.variant != kAll) continue;
      const Spread epp = spread_of(elements_per_pixel(c));
      const double noise = c.noise.rmse;
      char line[1024];
      std::snprintf(
          line, sizeof line,
          "| %s | %g%s | %dx%d @ %d | %.3g | %.0f | %.3g (%.3g) | %.2f (%.2f) | %s | %s %s %s | %s | %s "
          "| "
          "%s | %s | %s | %s / %s |\n",
          c.light.c_str(), c.b, c.flagged ? "*" : "", c.width, c.height, c.samples_per_pixel,
          c.lambda, mean_of(c.kept),
          epp.mean,
          c.noise.covered_reference > 0 ? double(c.elements) / c.noise.covered_reference : kNaN,
          megabytes(size_t(mean_of(c.scene_bytes))), megabytes(c.full_scene_bytes),
          with_range(spread(c.seeds, [](const FidelityMetrics& m) { return m.luminance; }), "%+.1f")
              .c_str(),
          or_dash("%+.1f", spread(c.seeds, [](const FidelityMetrics& m) { return m.rgb[0]; }).mean)
              .c_str(),
          or_dash("%+.1f", spread(c.seeds, [](const FidelityMetrics& m) { return m.rgb[1]; }).mean)
              .c_str(),
          or_dash("%+.1f", spread(c.seeds, [](const FidelityMetrics& m) { return m.rgb[2]; }).mean)
              .c_str(),
          with_range(spread(c.seeds, [](const FidelityMetrics& m) { return m.coverage; }), "%+.1f")
              .c_str(),
          with_range(spread(c.seeds, [](const FidelityMetrics& m) { return m.stddev_ratio; }),
                     "%.2f")
              .c_str(),
          with_range(spread(c.seeds, [noise](const FidelityMetrics& m) { return m.rmse / noise; }),
                     "%.2f")
              .c_str(),
          or_dash("%.4f", noise).c_str(),
          with_range(spread(c.seeds, [](const FidelityMetrics& m) { return m.shadow; }), "%+.1f")
              .c_str(),
          or_dash("%+.1f", c.noise.luminance).c_str(), or_dash("%+.1f", c.noise.shadow).c_str());
      out << line;
    }
    out << "\n";
  }
  // The causes: the same cells without sun shadows and with the sky unoccluded.
  out << "#### Causes of the luminance bias\n\n"
      << "Mean luminance difference (%, mean over the seeds) of the simplified object with "
         "shadows and sky light, without sun shadows (`shadows: false`), with the sky "
         "unoccluded (`sky_samples: 0`) and with neither (primary rays alone: the geometry's "
         "own share), each against the unsimplified object rendered the same way; and the same "
         "for the ground's shadow.\n\n"
      << "| asset | light | b | luminance: all | no shadows | sky unoccluded | neither | shadow: "
         "all | no shadows (sky only) |\n|---|---|---|---|---|---|---|---|---|\n";
  const auto find = [&](const FidelityCell& c, const char* variant) -> const FidelityCell* {
    for (const FidelityCell& d : cells) {
      if (d.asset == c.asset && d.light == c.light && d.b == c.b && d.variant == variant) return &d;
    }
    return nullptr;
  };
  const auto lum = [](const FidelityCell* c) {
    return c ? or_dash("%+.1f",
                       spread(c->seeds, [](const FidelityMetrics& m) { return m.luminance; }).mean)
             : std::string("-");
  };
  const auto shadow = [](const FidelityCell* c) {
    return c ? or_dash("%+.1f",
                       spread(c->seeds, [](const FidelityMetrics& m) { return m.shadow; }).mean)
             : std::string("-");
  };
  for (const FidelityCell& c : cells) {
    if (c.variant != kAll) continue;
    const FidelityCell* none = find(c, kNoShadows);
    const FidelityCell* open = find(c, kOpenSky);
    const FidelityCell* neither = find(c, kNeither);
    if (!none && !open && !neither) continue;
    out << "| " << c.asset << " | " << c.light << " | " << format("%g", c.b)
        << (c.flagged ? "*" : "") << " | " << lum(&c) << " | " << lum(none) << " | " << lum(open)
        << " | " << lum(neither) << " | " << shadow(&c) << " | " << shadow(none) << " |\n";
  }
  out << "\n";
  return out.str();
}

namespace {

// Per asset: the mean luminance difference and RMSE / noise against b, one line per light
// (shadows and sky light on; flagged cells left out).
void fidelity_plots(Runner& run, const std::vector<FidelityCell>& cells,
                    const FidelityConfig& config) {
  const std::array<float, 3> colours[] = {kRed, kBlue, kGreen, kOrange, kPurple};
  for (const FidelityAsset& asset : config.assets) {
    const std::string path = run.output(run.suite() + "-" + asset.name + ".png");
    if (path.empty()) return;
    Plot plot;
    plot.title = "Fidelity, " + asset.name + ": simplified against unsimplified (shadows, sky)";
    plot.x_label = "b (size on screen / size where an element is a pixel)";
    plot.y_label = "% mean luminance difference (lines), RMSE / noise x 10 (points)";
    plot.log_x = true;
    plot.width = 960;
    plot.legend_outside = true;
    for (size_t l = 0; l < config.lights.size(); ++l) {
      const std::array<float, 3> colour = colours[l % 5];
      PlotSeries luminance{config.lights[l].name + ": luminance %", colour, {}, {}, true, true, {}};
      PlotSeries ratio{
          config.lights[l].name + ": RMSE / noise x 10", colour, {}, {}, false, true, {}};
      for (const FidelityCell& c : cells) {
        if (c.asset != asset.name || c.light != config.lights[l].name || c.variant != kAll ||
            c.flagged) {
          continue;
        }
        const double noise = c.noise.rmse;
        luminance.x.push_back(c.b);
        luminance.y.push_back(
            spread(c.seeds, [](const FidelityMetrics& m) { return m.luminance; }).mean);
        ratio.x.push_back(c.b);
        ratio.y.push_back(10.0 * spread(c.seeds, [noise](const FidelityMetrics& m) {
                                   return m.rmse / noise;
                                 }).mean);
      }
      plot.series.push_back(luminance);
      plot.series.push_back(ratio);
    }
    plot.series.push_back(PlotSeries{"goal: within 1 %",
                                     kGrey,
                                     {config.b_values.back(), config.b_values.front()},
                                     {1.0, 1.0},
                                     true,
                                     false,
                                     {}});
    plot.series.push_back(PlotSeries{"goal: RMSE 1.15 x noise",
                                     kBlack,
                                     {config.b_values.back(), config.b_values.front()},
                                     {11.5, 11.5},
                                     true,
                                     false,
                                     {}});
    write_plot(path, plot);
  }
}

}  // namespace

void fidelity(Runner& run, const BenchOptions& options) {
  FidelityConfig config = fidelity_config(options.fidelity_leaves);
  config.samples_per_axis = options.fidelity_samples_per_axis;
  config.occluders = options.fidelity_occluders;
  config.visibility_correction = options.fidelity_visibility_correction;
  config.visibility_correction_curves = options.fidelity_visibility_correction_curves;
  select_fidelity_assets(config, options.fidelity_assets, options.fidelity_leaves);
  config.footprint_lambda = options.fidelity_footprint_lambda;
  config.coverage = options.fidelity_coverage;
  config.equal_samples = options.fidelity_equal_samples;
  const auto start = Clock::now();
  const std::vector<FidelityCell> cells = run_fidelity(run, config);
  std::string command = "thicket bench fidelity --out " +
                        (options.out_dir.empty() ? std::string("DIR") : options.out_dir);
  if (options.fidelity_leaves != 320000)
    command += " --leaves " + std::to_string(options.fidelity_leaves);
  if (config.samples_per_axis != 4)
    command += " --spp " + std::to_string(config.samples_per_axis * config.samples_per_axis);
  if (config.occluders) command += " --occluders on";
  // The default is on without occluders, off with them.
  if (config.visibility_correction == config.occluders) {
    command += config.visibility_correction ? " --visibility-correction on"
                                            : " --visibility-correction off";
  }
  if (config.visibility_correction_curves) command += " --visibility-correction-curves on";
  if (!options.fidelity_assets.empty()) {
    std::string list;
    for (const std::string& a : options.fidelity_assets) list += (list.empty() ? "" : ",") + a;
    command += " --assets " + list;
  }
  if (config.footprint_lambda) command += " --lambda-model footprint";
  // The default follows --visibility-correction.
  if (config.coverage != config.visibility_correction) {
    command += config.coverage ? " --coverage on" : " --coverage off";
  }
  if (!config.equal_samples) command += " --equal-samples off";
  std::string summary = fidelity_summary(cells, config, command);
  summary += "Run time: " + format("%.0f", seconds_since(start)) + " s.\n\n";
  run.summary() << summary;
  const std::string csv = run.output("fidelity.csv");
  if (!csv.empty()) files::write_file_atomically(csv, fidelity_csv(cells));
  fidelity_plots(run, cells, config);
}

}  // namespace thicket::bench
