#include "hybrid/frame/scene_manifest.h"

namespace thicket::hybrid {

nlohmann::json plan_extras(const ObjectPlan& plan) {
  nlohmann::json t;
  t["name"] = plan.name;
  if (!plan.decision.empty()) t["decision"] = plan.decision;
  if (plan.skipped) t["skipped"] = true;
  if (plan.mesh) {
    t["mesh"] = {{"faces", plan.mesh->faces_rendered},
                 {"of", plan.mesh->faces},
                 {"decimated", plan.mesh->decimated},
                 {"decision", plan.mesh->decision}};
  }
  if (plan.aggregate) {
    const AggregatePlan& a = *plan.aggregate;
    t["aggregate"] = {{"lambda", a.lambda},
                      {"alpha", a.alpha},
                      {"elements", a.elements_rendered},
                      {"of", a.elements},
                      {"decision", a.decision}};
  }
  return {{"thicket", t}};
}

}  // namespace thicket::hybrid
