// thicket::meshlod: how many faces a mesh needs for its size on screen.
#pragma once

#include <cstddef>

namespace thicket::meshlod {

struct ScreenBudgetSettings {
  // Faces kept per pixel of projected area. 0.5 = one triangle per two pixels: a triangle much
  // smaller than a pixel adds cost but no visible detail.
  double faces_per_pixel = 0.5;
  // Never decimate below this (silhouettes of tiny objects still need some faces).
  size_t min_faces = 64;
};

// Face budget for a mesh of `face_count` faces covering `screen_area_pixels` pixels on screen (the
// caller estimates the projected area, e.g. from the bounding box; 0 is allowed).
// Budget = ceil(screen_area_pixels * faces_per_pixel), clamped to [min_faces, face_count] (and to
// face_count if min_faces > face_count). A return value of face_count means "no decimation
// needed": pass the mesh through untouched. Throws std::invalid_argument if screen_area_pixels or
// faces_per_pixel is negative or NaN (+inf area is allowed and gives face_count).
size_t face_budget_for_screen(size_t face_count, double screen_area_pixels,
                              const ScreenBudgetSettings& s = {});

}  // namespace thicket::meshlod
