// Internal to thicket_bench (not installed): the suites' plot colours and the image sheets they
// write beside their plots (text drawn into an image, enlarged and halved copies). The plots
// themselves are bench.h's write_plot.
#pragma once

#include <array>
#include <string>

#include "render/image.h"

namespace thicket::bench {

// Plot colours (linear RGB; the PNG writer applies the sRGB curve).
inline constexpr std::array<float, 3> kBlack{0.f, 0.f, 0.f};
inline constexpr std::array<float, 3> kRed{0.75f, 0.03f, 0.02f};
inline constexpr std::array<float, 3> kBlue{0.02f, 0.12f, 0.70f};
inline constexpr std::array<float, 3> kGreen{0.02f, 0.40f, 0.04f};
inline constexpr std::array<float, 3> kOrange{0.90f, 0.35f, 0.0f};
inline constexpr std::array<float, 3> kGrey{0.35f, 0.35f, 0.35f};
inline constexpr std::array<float, 3> kPurple{0.35f, 0.03f, 0.50f};

// Each pixel repeated factor x factor times (rgb only).
render::Image zoom(const render::Image& in, int factor);

// Half the size, each pixel the mean of four (rgb only): rendered images small enough to commit.
render::Image half(const render::Image& in);

// Draws text into the image's rgb (OpenImageIO render_text); false without a usable font.
bool draw_text(render::Image& image, int x, int y, const std::string& text, int size,
               const std::array<float, 3>& color);

}  // namespace thicket::bench
