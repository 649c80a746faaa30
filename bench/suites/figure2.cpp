// The paper's Figure 2: the plant far away at lambda = 0.1, the corrections one by one (subset,
// area, area and contrast, then the scene defaults' escape weights and silhouette factor), as a
// table and a sheet of enlarged crops.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench/plot.h"
#include "bench/runner.h"
#include "bench/suites/suite.h"
#include "render/compare.h"
#include "render/image_io.h"

namespace thicket::bench {
using namespace hybrid;

void figure2(Runner& run, const SuiteConfig& c) {
  SceneDescription scene = plant_scene(c);
  scene.render.samples_per_axis = c.figure2_samples_per_axis;
  Timed prepared = prepare_timed(scene);
  std::vector<PreparedObject>& objects = prepared.objects;
  const std::set<uint32_t> plant{objects[0].id};
  const double d = distance_for_b(objects, scene, c.figure2_b);
  place_camera(scene, d);

  struct Variant {
    const char* setting;
    const char* caption;
    bool area, contrast;
  };
  const Variant variants[] = {{"subset", "(b) 90% excluded", false, false},
                              {"area", "(c) area corrected", true, false},
                              {"area+contrast", "(d) area + contrast", true, true}};
  const Measured full = measure(objects, scene, false, nullptr);
  run.add("figure2", "full", 0, d, scene, full, &full.frame, plant, prepared.seconds);
  std::vector<Measured> frames;
  for (const Variant& v : variants) {
    SceneDescription s = scene;
    // Exactly lambda N leaves: no transition band, so (b) is a plain 10 % subset.
    s.simplification.lambda_override = 0.1;
    s.simplification.transition = 0.0;
    s.simplification.area = s.simplification.depth = v.area;
    s.simplification.contrast = v.contrast;
    frames.push_back(measure(objects, s, true, nullptr));
    run.add("figure2", v.setting, 0, d, s, frames.back(), &full.frame, plant, prepared.seconds);
  }
  // (e) what a scene renders by default on top of (d): the escape weights and the silhouette
  // factor (simplification.visibility_correction and coverage), which plant_scene turns off for
  // the paper's own figures; both are measured when the plant is imported, so it is prepared
  // again with them.
  {
    SceneDescription s = scene;
    s.simplification.visibility_correction = true;
    s.simplification.coverage = true;
    Timed with_tables = prepare_timed(s);
    s.simplification.lambda_override = 0.1;
    s.simplification.transition = 0.0;
    frames.push_back(measure(with_tables.objects, s, true, nullptr));
    run.add("figure2", "defaults", 0, d, s, frames.back(), &full.frame, plant,
            with_tables.seconds);
  }

  // Luminance statistics over the plant's pixels in the unsimplified image or this one.
  std::ostringstream& out = run.summary();
  out << "### Figure 2: the plant far away, lambda = 0.1\n\n"
      << c.plant.leaves << " leaves at b = " << format("%.3g", c.figure2_b) << " ("
      << c.width << " x " << c.height << " pixels, "
      << c.figure2_samples_per_axis * c.figure2_samples_per_axis
      << " samples per pixel), no transition band; luminance Y (linear Rec. 709) over the "
         "plant's pixels in either image.\n\n"
      << "| image | leaves | alpha | mean Y | std Y | mean RGB | std RGB | RMSE | SSIM |\n"
      << "|---|---|---|---|---|---|---|---|---|\n";
  std::vector<const render::Image*> images{&full.frame.image};
  for (const Measured& m : frames) images.push_back(&m.frame.image);
  const char* captions[] = {"(a) unsimplified", variants[0].caption, variants[1].caption,
                            variants[2].caption, "(e) the scene defaults"};
  const char* settings[] = {"full", "subset", "area", "area+contrast", "defaults"};
  std::vector<std::string> labels;
  for (size_t i = 0; i < images.size(); ++i) {
    const auto mask = object_mask(full.frame.image, *images[i], plant);
    const LumaStats y = luma_stats(*images[i], mask);
    const BenchRow* r = find_row(run.rows(), "figure2", settings[i], 0);
    char line[400];
    std::snprintf(line, sizeof line,
                  "| %s | %zu | %.3f | %.4f | %.4f | %.4f %.4f %.4f | %.4f %.4f %.4f | %.4f | "
                  "%.3f |\n",
                  captions[i], r->elements_rendered, r->alpha, y.mean, y.stddev, r->mean[0],
                  r->mean[1], r->mean[2], r->stddev[0], r->stddev[1], r->stddev[2], r->rmse,
                  r->ssim);
    out << line;
    char label[96];
    std::snprintf(label, sizeof label, "mean %.4f  std %.4f", y.mean, y.stddev);
    labels.push_back(label);
  }
  out << "\n";

  const std::string path = run.output(run.suite() + "-figure2.png");
  if (path.empty()) return;
  // Crop every image to the plant's box in the unsimplified one (plus a margin), enlarge.
  int x0 = c.width, y0 = c.height, x1 = -1, y1 = -1;
  const render::Image& ref = full.frame.image;
  for (int y = 0; y < ref.height; ++y) {
    for (int x = 0; x < ref.width; ++x) {
      if (!plant.count(ref.object_id[size_t(y) * ref.width + x])) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  const int margin = 4;
  render::Region region{std::max(0, x0 - margin), std::max(0, y0 - margin),
                        std::min(c.width, x1 + 1 + margin), std::min(c.height, y1 + 1 + margin)};
  if (x1 < 0) region = {0, 0, c.width, c.height};
  // Panels at least 200 px wide so the captions fit.
  const int w = region.x1 - region.x0;
  const int factor = std::max(c.figure2_zoom, (200 + w - 1) / w);
  std::vector<render::Image> panels;
  for (const render::Image* image : images) {
    render::Image panel = zoom(render::crop(*image, region), factor);
    // A caption strip below the image.
    const int strip = 40;
    panel.rgb.resize(3 * size_t(panel.width) * (panel.height + strip), 0.f);
    panel.height += strip;
    panels.push_back(std::move(panel));
  }
  for (size_t i = 0; i < panels.size(); ++i) {
    render::Image& p = panels[i];
    draw_text(p, 6, p.height - 24, captions[i], 14, {1.f, 1.f, 1.f});
    draw_text(p, 6, p.height - 7, labels[i], 13, {1.f, 1.f, 1.f});
  }
  std::vector<const render::Image*> list;
  for (const render::Image& p : panels) list.push_back(&p);
  render::Image sheet = render::side_by_side(list);
  sheet.alpha.clear(), sheet.depth.clear(), sheet.object_id.clear(), sheet.lambda.clear();
  render::write_image(path, sheet);
}

}  // namespace thicket::bench
