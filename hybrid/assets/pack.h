// Packing an aggregate asset into a priority-ordered element file (stochastic/element_file.h):
// the one-time step behind `thicket pack`, and what lets a scene of many distinct aggregates
// stream them from disk instead of holding them in memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hybrid/io/triangle_soup.h"
#include "render/texture.h"
#include "stochastic/aggregate.h"
#include "stochastic/element_file.h"
#include "stochastic/statistics.h"

namespace thicket::hybrid {

struct PackSettings {
  // random or stratified (section 3.2); `other` is not an order this step computes.
  stochastic::PriorityOrderKind order = stochastic::PriorityOrderKind::random;
  uint64_t seed = 1;
  uint32_t chunk_elements = 1024;
  // Measure the escape weights (hybrid/frame/escape_calibration.h) for scenes with
  // simplification.visibility_correction: a million probe rays per measured coverage level,
  // about 11 s of a 320,000-leaf sagebrush's 21 s (9 s without). Without them such scenes render
  // the file uncorrected.
  bool escape_weights = true;
};

struct PackResult {
  size_t elements = 0, triangles = 0, groups = 0;
  size_t width_scaled = 0;  // elements enlarged along their width only (element_scaling.h)
  size_t components = 0;    // connected components of the soup
  stochastic::AggregateStatistics statistics;
  render::SurfaceTexture texture;  // the cards' texture, recorded in the file; empty: none
  std::vector<std::string> notes;  // what import chose (one texture of several), in words
};

// Classifies `soup`, takes its aggregate detail (element detail is left out: it belongs in a
// mesh file) as a scene's import does (hybrid/frame/prepared_object.h: cards measured under their
// texture, elements grouped by appearance), puts it in the priority order and writes it with its
// statistics and texture to `path` (atomically: a temporary file renamed into place), so that
// an `elements` object of it renders as the soup's object would. `source` names the soup in
// messages.
// Throws InputError when the soup holds no aggregate detail or the settings are invalid,
// stochastic::ElementFileError when the file cannot be written.
PackResult pack_elements(const TriangleSoup& soup, const std::string& source,
                         const std::string& path, const PackSettings& settings = {});

// The same for elements already extracted (triangles, curves or both; any order): puts them in
// the priority order and writes them with their statistics (the measured tables: coverage
// factors, occluder shares and escape weights, each for the default simplification settings)
// and `texture` (cards: elements with texcoords, coverage and texture_means, measure_cards').
// Throws InputError for an empty aggregate, std::invalid_argument for an inconsistent one.
PackResult pack_aggregate(stochastic::Aggregate elements, const std::string& source,
                          const std::string& path, const PackSettings& settings = {},
                          const render::SurfaceTexture& texture = {});

}  // namespace thicket::hybrid
