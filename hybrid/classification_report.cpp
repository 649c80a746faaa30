#include "hybrid/classification_report.h"

#include "hybrid/grouping.h"
#include "stochastic/contrast.h"

namespace thicket::hybrid {

nlohmann::json classification_report(const TriangleSoup& soup,
                                     const ClassificationSettings& settings) {
  const Classification c = classify(soup, settings);
  nlohmann::json element_detail = nlohmann::json::array();
  for (uint32_t id : c.element_detail) {
    element_detail.push_back(
        {{"faces", c.components[id].faces}, {"vertices", c.components[id].vertices}});
  }
  std::vector<std::string> names;
  stochastic::Aggregate a = extract_aggregate(soup, c, {0.5f, 0.5f, 0.5f}, &names);
  group_by_appearance(a, GroupingSettings{}, &names);
  nlohmann::json groups = nlohmann::json::array();
  if (a.element_count() > 0) {
    const auto stats = stochastic::group_color_statistics(a.colors, a.groups, a.group_count);
    for (size_t g = 0; g < stats.size(); ++g) {
      groups.push_back({{"count", stats[g].count},
                        {"mean_color", stats[g].mean},
                        {"name", names[g]}});
    }
  }
  return {{"components", c.components.size()},
          {"element_detail", element_detail},
          {"aggregate", {{"elements", a.element_count()}, {"groups", groups}}},
          {"reasons", c.reasons}};
}

}  // namespace thicket::hybrid
