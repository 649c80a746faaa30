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

// Screen-space tolerance -> object-space error bound: the world-space length that projects to
// `pixels` pixels at `distance` from a pinhole camera with vertical field of view
// `vertical_fov_radians` rendering `image_height_pixels` rows:
//   pixels * 2 * distance * tan(fov / 2) / image_height.
// (At the centre of the image; towards the edges a length projects slightly larger, so this is
// the conservative value for objects off-centre too.) Pass it to level_for_error
// (progressive_mesh.h) with the distance from the camera to the mesh's nearest point.
// Throws std::invalid_argument unless pixels >= 0, distance >= 0, fov in (0, pi) and
// image_height_pixels > 0 (all finite).
double object_space_tolerance(double pixels, double distance, double vertical_fov_radians,
                              double image_height_pixels);

}  // namespace thicket::meshlod
