// The stats file (`thicket render --stats`): each object's plan (what was decided and why) and
// the frame's numbers, as JSON.
#pragma once

#include <nlohmann/json.hpp>

#include "hybrid/frame/pipeline.h"
#include "hybrid/frame/planner.h"

namespace thicket::hybrid {

nlohmann::json to_json(const ObjectPlan& plan);
// Per-object plans, the renderer's counts, times and memory.
nlohmann::json to_json(const FrameResult& frame);

}  // namespace thicket::hybrid
