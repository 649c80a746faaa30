// `thicket classify`'s report of one object.
#pragma once

#include <nlohmann/json.hpp>

#include "hybrid/assets/classify.h"
#include "hybrid/io/triangle_soup.h"

namespace thicket::hybrid {

// {"components": N, "element_detail": [{"faces": F, "vertices": V}, ...],
//  "aggregate": {"elements": E, "groups": [{"count": C, "mean_color": [r, g, b]}, ...]},
//  "reasons": [...]}; element_detail lists each element-detail component.
nlohmann::json classification_report(const TriangleSoup& soup,
                                     const ClassificationSettings& settings);

// The same report for a hair model (hair_file.h): every hair is one aggregate element (a curve
// is never element detail), with its appearance groups and the number of root patches.
nlohmann::json hair_classification_report(const std::string& hair_path);

}  // namespace thicket::hybrid
