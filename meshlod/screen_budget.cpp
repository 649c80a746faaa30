#include "meshlod/screen_budget.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace thicket::meshlod {

size_t face_budget_for_screen(size_t face_count, double screen_area_pixels,
                              const ScreenBudgetSettings& s) {
  if (!(screen_area_pixels >= 0.0))
    throw std::invalid_argument("thicket::meshlod::face_budget_for_screen: screen_area_pixels = " +
                                std::to_string(screen_area_pixels) + " must be >= 0");
  if (!(s.faces_per_pixel >= 0.0) || std::isinf(s.faces_per_pixel))
    throw std::invalid_argument("thicket::meshlod::face_budget_for_screen: faces_per_pixel = " +
                                std::to_string(s.faces_per_pixel) + " must be finite and >= 0");
  // faces_per_pixel = 0 asks for the minimum even at infinite area (where 0 * inf would be NaN).
  const double wanted =
      s.faces_per_pixel == 0.0 ? 0.0 : std::ceil(screen_area_pixels * s.faces_per_pixel);
  // Compare in double before converting: a huge (or infinite) area would overflow size_t.
  if (wanted >= static_cast<double>(face_count)) return face_count;
  const size_t budget = static_cast<size_t>(wanted);
  return std::min(face_count, std::max(budget, s.min_faces));
}

double object_space_tolerance(double pixels, double distance, double vertical_fov_radians,
                              double image_height_pixels) {
  auto fail = [](const char* what, double v, const char* rule) {
    throw std::invalid_argument(std::string("thicket::meshlod::object_space_tolerance: ") + what +
                                " = " + std::to_string(v) + " " + rule);
  };
  if (!(pixels >= 0) || std::isinf(pixels)) fail("pixels", pixels, "must be finite and >= 0");
  if (!(distance >= 0) || std::isinf(distance))
    fail("distance", distance, "must be finite and >= 0");
  if (!(vertical_fov_radians > 0 && vertical_fov_radians < 3.14159265358979323846))
    fail("vertical_fov_radians", vertical_fov_radians, "must be in (0, pi)");
  if (!(image_height_pixels > 0) || std::isinf(image_height_pixels))
    fail("image_height_pixels", image_height_pixels, "must be finite and > 0");
  // The image plane at `distance` is 2 d tan(fov/2) tall and image_height pixels high.
  return pixels * 2.0 * distance * std::tan(0.5 * vertical_fov_radians) / image_height_pixels;
}

}  // namespace thicket::meshlod
