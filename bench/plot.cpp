// Plots (bench.h's write_plot) and image sheets (bench/plot.h), drawn with OpenImageIO.

#include "bench/plot.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "bench/bench.h"
#include "render/image_io.h"

namespace thicket::bench {
namespace {

std::string find_font() {
  for (const char* path : {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                           "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
                           "/usr/share/fonts/TTF/DejaVuSans.ttf",
                           "/usr/share/fonts/dejavu/DejaVuSans.ttf"}) {
    std::error_code error;
    if (std::filesystem::exists(path, error)) return path;
  }
  return {};
}

bool draw_text_buf(OIIO::ImageBuf& buf, int x, int y, const std::string& text, int size,
                   const std::array<float, 3>& color,
                   OIIO::ImageBufAlgo::TextAlignX align_x = OIIO::ImageBufAlgo::TextAlignX::Left,
                   OIIO::ImageBufAlgo::TextAlignY align_y =
                       OIIO::ImageBufAlgo::TextAlignY::Baseline) {
  static const std::string font = find_font();
  if (font.empty() || text.empty()) return false;
  const bool ok = OIIO::ImageBufAlgo::render_text(buf, x, y, text, size, font,
                                                  OIIO::cspan<float>(color.data(), 3), align_x,
                                                  align_y);
  if (!ok) {
    buf.geterror();    // fail soft: the plot is still useful without its text
    OIIO::geterror();
  }
  return ok;
}

// Axis ticks: 1, 2, 5 x 10^k inside [lo, hi]; on a log axis lo and hi are log10 values.
std::vector<double> ticks(double lo, double hi, bool log) {
  std::vector<double> out;
  if (log) {
    const double span = hi - lo;
    for (int k = int(std::floor(lo)) - 1; k <= int(std::ceil(hi)); ++k) {
      for (double m : {1.0, 2.0, 5.0}) {
        if (span > 4 && m != 1.0) continue;  // decades only on a wide axis
        const double v = std::log10(m) + k;
        if (v >= lo - 1e-9 && v <= hi + 1e-9) out.push_back(v);
      }
    }
    return out;
  }
  const double raw = (hi - lo) / 6.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  }
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) {
    out.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  }
  return out;
}

std::string tick_label(double v, bool log) {
  const double value = log ? std::pow(10.0, v) : v;
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);  // four significant digits: 0.3, not 0.30000001
  return text;
}

}  // namespace

render::Image zoom(const render::Image& in, int factor) {
  render::Image out;
  out.width = in.width * factor;
  out.height = in.height * factor;
  out.rgb.resize(3 * size_t(out.width) * out.height);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const size_t src = 3 * (size_t(y / factor) * in.width + x / factor);
      const size_t dst = 3 * (size_t(y) * out.width + x);
      for (int k = 0; k < 3; ++k) out.rgb[dst + k] = in.rgb[src + k];
    }
  }
  return out;
}

render::Image half(const render::Image& in) {
  render::Image out;
  out.width = in.width / 2;
  out.height = in.height / 2;
  out.rgb.resize(3 * size_t(out.width) * out.height);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      for (int k = 0; k < 3; ++k) {
        float sum = 0;
        for (int dy = 0; dy < 2; ++dy) {
          for (int dx = 0; dx < 2; ++dx) sum += in.rgb[3 * ((size_t(2 * y + dy)) * in.width + 2 * x + dx) + k];
        }
        out.rgb[3 * (size_t(y) * out.width + x) + k] = 0.25f * sum;
      }
    }
  }
  return out;
}

bool draw_text(render::Image& image, int x, int y, const std::string& text, int size,
               const std::array<float, 3>& color) {
  const OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf buf(spec, image.rgb.data());  // draws straight into the image's memory
  return draw_text_buf(buf, x, y, text, size, color);
}

void write_plot(const std::string& path, const Plot& plot) {
  const int W = plot.width, H = plot.height;
  // A legend outside the axes takes a column of 240 pixels on the right.
  const int legend_width = 240;
  const int left = 80, right = plot.legend_outside ? 20 + legend_width : 20, top = 52, bottom = 58;
  const OIIO::ImageSpec spec(W, H, 3, OIIO::TypeDesc::FLOAT);
  render::Image image;
  image.width = W;
  image.height = H;
  image.rgb.assign(3 * size_t(W) * H, 1.f);  // white
  OIIO::ImageBuf buf(spec, image.rgb.data());
  namespace IBA = OIIO::ImageBufAlgo;

  // Data range, in plot coordinates (log10 on log axes).
  auto tx = [&](double v) { return plot.log_x ? std::log10(v) : v; };
  auto ty = [&](double v) { return plot.log_y ? std::log10(v) : v; };
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const PlotSeries& s : plot.series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      const double x = tx(s.x[i]), y = ty(s.y[i]);
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  if (x0 > x1) x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // no data: empty axes
  if (!plot.log_y && y0 > 0) y0 = 0;           // linear value axes start at zero
  auto pad = [](double& lo, double& hi) {
    const double span = hi - lo > 0 ? hi - lo : std::max(std::abs(hi), 1.0);
    lo -= 0.05 * span, hi += 0.05 * span;
  };
  pad(x0, x1), pad(y0, y1);
  const int px0 = left, px1 = W - right, py0 = H - bottom, py1 = top;  // py grows downward
  auto sx = [&](double x) { return int(std::lround(px0 + (x - x0) / (x1 - x0) * (px1 - px0))); };
  auto sy = [&](double y) { return int(std::lround(py0 + (y - y0) / (y1 - y0) * (py1 - py0))); };

  const float grid[3] = {0.85f, 0.85f, 0.85f}, black[3] = {0.f, 0.f, 0.f};
  for (double t : ticks(x0, x1, plot.log_x)) {
    IBA::render_line(buf, sx(t), py0, sx(t), py1, grid);
    draw_text_buf(buf, sx(t), py0 + 18, tick_label(t, plot.log_x), 12, kBlack,
                  IBA::TextAlignX::Center);
  }
  for (double t : ticks(y0, y1, plot.log_y)) {
    IBA::render_line(buf, px0, sy(t), px1, sy(t), grid);
    draw_text_buf(buf, px0 - 6, sy(t) + 4, tick_label(t, plot.log_y), 12, kBlack,
                  IBA::TextAlignX::Right);
  }
  IBA::render_box(buf, px0, py1, px1, py0, black);
  draw_text_buf(buf, W / 2, 20, plot.title, 16, kBlack, IBA::TextAlignX::Center);
  draw_text_buf(buf, (px0 + px1) / 2, H - 14, plot.x_label, 13, kBlack, IBA::TextAlignX::Center);
  draw_text_buf(buf, 8, top - 8, plot.y_label, 13, kBlack);

  // Series: lines two pixels wide, points as filled squares; then the legend, top right, on
  // white so that it stays readable over the data.
  for (const PlotSeries& s : plot.series) {
    const float* colour = s.color.data();
    int last_x = 0, last_y = 0;
    bool have_last = false;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      const double x = tx(s.x[i]), y = ty(s.y[i]);
      if (!std::isfinite(x) || !std::isfinite(y)) {
        have_last = false;
        continue;
      }
      const int X = sx(x), Y = sy(y);
      if (s.lines && have_last) {
        IBA::render_line(buf, last_x, last_y, X, Y, {colour, 3});
        IBA::render_line(buf, last_x, last_y + 1, X, Y + 1, {colour, 3});
      }
      if (s.points) IBA::render_box(buf, X - 3, Y - 3, X + 3, Y + 3, {colour, 3}, true);
      if (i < s.point_labels.size()) draw_text_buf(buf, X + 6, Y - 5, s.point_labels[i], 11, s.color);
      last_x = X, last_y = Y, have_last = true;
    }
  }
  const float white[3] = {1.f, 1.f, 1.f};
  const int legend_height = 17 * int(plot.series.size()) + 6;
  const int lx = plot.legend_outside ? px1 + 12 + 208 : px1;  // the legend box's right edge
  IBA::render_box(buf, lx - 208, py1 + 4, lx - 4, py1 + 4 + legend_height, white, true);
  IBA::render_box(buf, lx - 208, py1 + 4, lx - 4, py1 + 4 + legend_height, grid);
  int legend_y = py1 + 18;
  for (const PlotSeries& s : plot.series) {
    const float* colour = s.color.data();
    IBA::render_box(buf, lx - 200, legend_y - 8, lx - 188, legend_y + 1, {colour, 3}, true);
    draw_text_buf(buf, lx - 182, legend_y + 1, s.label, 12, kBlack);
    legend_y += 17;
  }
  if (buf.has_error()) throw std::runtime_error("plot " + path + ": " + buf.geterror());
  render::write_image(path, image);
}

}  // namespace thicket::bench
