// thicket compare: image error between two renders (RMSE, PSNR with peak 1.0, SSIM, mean and
// standard deviation per channel), over the whole image or a region, as a table or JSON, with an
// optional per-pixel error heat map. The numbers come from render/compare.h and render/ssim.h.
#include "hybrid/cli/compare_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "hybrid/cli/cli_conventions.h"
#include "hybrid/input_error.h"
#include "render/compare.h"
#include "render/heat_map.h"
#include "render/image_io.h"

namespace thicket::hybrid::cli {
namespace {

struct CompareOptions {
  std::string a, b, heatmap, region;
  bool json = false, srgb = false;
  double heatmap_max = 0;
  // Thresholds, as idiff's -fail: crossing one makes the exit code 1 (negative: not set).
  double fail_rmse = -1, fail_psnr = -1, fail_ssim = -1;
  CommonFlags common;
};

// The thresholds the comparison crosses, in words ("" when it passes them all).
std::string failures(const render::Comparison& c, const CompareOptions& o) {
  std::string out;
  auto add = [&](const std::string& what) { out += (out.empty() ? "" : "; ") + what; };
  if (o.fail_rmse >= 0 && c.rmse > o.fail_rmse) {
    add("RMSE " + std::to_string(c.rmse) + " > --fail-rmse " + std::to_string(o.fail_rmse));
  }
  if (o.fail_psnr >= 0 && c.psnr < o.fail_psnr) {
    add("PSNR " + std::to_string(c.psnr) + " dB < --fail-psnr " + std::to_string(o.fail_psnr));
  }
  if (o.fail_ssim >= 0 && c.ssim < o.fail_ssim) {
    add("SSIM " + std::to_string(c.ssim) + " < --fail-ssim " + std::to_string(o.fail_ssim));
  }
  return out;
}

render::Image read_input(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path + ": no such file");
  try {
    return render::read_image(path);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());  // read_image's message names the file
  }
}

// "x0,y0,x1,y1": a half-open pixel rectangle.
render::Region parse_region(const std::string& text, const CompareOptions& o, int width,
                            int height) {
  render::Region r;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d,%d,%d,%d%c", &r.x0, &r.y0, &r.x1, &r.y1, &tail) != 4) {
    throw InputError("--region '" + text + "': expected x0,y0,x1,y1 (four integers)");
  }
  if (!render::region_inside(r, width, height)) {
    throw InputError("--region " + text + ": must be a non-empty rectangle inside " + o.a +
                     " and " + o.b + " (" + std::to_string(width) + " x " + std::to_string(height) +
                     "; x0 < x1 <= width, y0 < y1 <= height)");
  }
  return r;
}

// JSON has no infinity: an exact match (PSNR +inf) is written as null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

int run(const CompareOptions& o) {
  o.common.apply();
  if (!o.heatmap.empty()) check_image_output(o.heatmap, "--heatmap", {o.a, o.b});
  render::Image a = read_input(o.a);
  render::Image b = read_input(o.b);
  if (o.srgb) a = render::display_encoded(std::move(a)), b = render::display_encoded(std::move(b));
  if (a.width != b.width || a.height != b.height) {
    throw InputError(o.a + " (" + std::to_string(a.width) + " x " + std::to_string(a.height) +
                     ") and " + o.b + " (" + std::to_string(b.width) + " x " +
                     std::to_string(b.height) + ") differ in size");
  }
  render::Region region{0, 0, a.width, a.height};
  if (!o.region.empty()) region = parse_region(o.region, o, a.width, a.height);
  render::Comparison c;
  try {
    c = render::compare(a, b, region);
  } catch (const std::invalid_argument& e) {
    throw InputError(o.a + " vs " + o.b + ": " + e.what());  // e.g. NaN pixels
  }
  float heat_scale = 0;
  if (!o.heatmap.empty()) {
    const render::Image ca = render::crop(a, region), cb = render::crop(b, region);
    heat_scale = o.heatmap_max > 0 ? static_cast<float>(o.heatmap_max)
                                   : render::largest_pixel_error(ca, cb);
    try {
      render::write_image(o.heatmap, render::error_heat_map(ca, cb, heat_scale));
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
  }
  const std::string failed = failures(c, o);
  const int code = failed.empty() ? 0 : 1;
  const char* space = o.srgb ? "sRGB-encoded" : "linear";
  static const char* kNames[3] = {"R", "G", "B"};
  if (o.json) {
    nlohmann::json channels;
    for (int k = 0; k < 3; ++k) {
      const render::ChannelComparison& ch = c.channels[k];
      channels[kNames[k]] = {{"mean_a", ch.mean_a},     {"mean_b", ch.mean_b},
                             {"stddev_a", ch.stddev_a}, {"stddev_b", ch.stddev_b},
                             {"rmse", ch.rmse},         {"psnr", number(ch.psnr)},
                             {"ssim", number(ch.ssim)}};
    }
    nlohmann::json out = {{"a", o.a},
                                {"b", o.b},
                                {"region", {region.x0, region.y0, region.x1, region.y1}},
                                {"pixels", c.pixels},
                                {"rmse", c.rmse},
                                {"psnr", number(c.psnr)},
                                {"ssim", number(c.ssim)},
                                {"channels", channels},
                                {"values", space},
                                {"passed", failed.empty()}};
    if (!o.heatmap.empty()) out["heatmap"] = {{"path", o.heatmap}, {"max_error", heat_scale}};
    std::cout << out.dump(2) << "\n";
    if (!failed.empty()) std::cerr << "thicket: compare failed: " << failed << "\n";
    return code;
  }
  std::ostringstream s;
  s << o.a << " vs " << o.b << " (" << space << " values), region " << region.x0 << "," << region.y0 << "," << region.x1
    << "," << region.y1 << " (" << c.pixels << " pixels)\n";
  char line[200];
  std::snprintf(line, sizeof line, "%-3s %10s %10s %10s %10s %10s %9s %8s\n", "", "mean A",
                "mean B", "stddev A", "stddev B", "RMSE", "PSNR dB", "SSIM");
  s << line;
  for (int k = 0; k < 3; ++k) {
    const render::ChannelComparison& ch = c.channels[k];
    std::snprintf(line, sizeof line, "%-3s %10.6f %10.6f %10.6f %10.6f %10.6f %9.3f %8.5f\n",
                  kNames[k], ch.mean_a, ch.mean_b, ch.stddev_a, ch.stddev_b, ch.rmse, ch.psnr,
                  ch.ssim);
    s << line;
  }
  std::snprintf(line, sizeof line,
                "all: RMSE %.6f, PSNR %.3f dB (peak 1.0), SSIM %.5f (luminance)\n", c.rmse, c.psnr,
                c.ssim);
  s << line;
  if (!o.heatmap.empty()) {
    std::snprintf(line, sizeof line,
                  "heat map %s: black = 0, brightest (pale yellow) = per-pixel RMS error %.6f\n",
                  o.heatmap.c_str(), heat_scale);
    s << line;
  }
  std::cout << s.str();
  if (!failed.empty()) std::cerr << "thicket: compare failed: " << failed << "\n";
  return code;
}

}  // namespace

Command add_compare_command(CLI::App& parent) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* app = parent.add_subcommand(
      "compare",
      "Image error between two images: RMSE, PSNR (peak 1.0), SSIM, mean and standard "
      "deviation per channel, computed on linear-light values (8-bit PNG and JPEG are decoded "
      "from sRGB first; --srgb compares display-encoded values, as idiff and most tools do). Exit "
      "code 1 when a --fail-* threshold is crossed");
  app->add_option("a", o->a, "First image (the reference), any format OpenImageIO reads")
      ->required();
  app->add_option("b", o->b, "Second image, the same size")->required();
  app->add_flag("--json", o->json, "Print JSON instead of a table (PSNR of equal images: null)");
  app->add_option("--heatmap", o->heatmap,
                  "Write the per-pixel RMS error over the region as a heat map (any image format), "
                  "black = 0, brightest = --heatmap-max (printed)");
  app->add_option("--heatmap-max", o->heatmap_max,
                  "The error the heat map's brightest colour stands for (default: the largest "
                  "per-pixel error, so two runs' maps are comparable only when this is set)")
      ->check(number_at_least(0, true))
      ->default_str("largest");
  app->add_flag("--srgb", o->srgb,
                "Compute every metric on sRGB-encoded values clamped to [0, 1] (comparable with "
                "idiff, oiiotool --diff and other tools) instead of linear light");
  app->add_option("--fail-rmse", o->fail_rmse, "Exit 1 when the RMSE is above this")
      ->check(number_at_least(0))
      ->default_str("none");
  app->add_option("--fail-psnr", o->fail_psnr, "Exit 1 when the PSNR (dB) is below this")
      ->check(number_at_least(0))
      ->default_str("none");
  app->add_option("--fail-ssim", o->fail_ssim, "Exit 1 when the SSIM is below this")
      ->check(CLI::Range(0.0, 1.0))
      ->default_str("none");
  o->common.add_to(app, false);
  app->add_option("--region", o->region,
                  "Compare only the pixels x0 <= x < x1, y0 <= y < y1 (x0,y0,x1,y1)");
  return {app, [o] { return run(*o); }};
}

}  // namespace thicket::hybrid::cli
