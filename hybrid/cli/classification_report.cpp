#include "hybrid/cli/classification_report.h"

#include "hybrid/assets/grouping.h"
#include "hybrid/assets/hair_asset.h"
#include "hybrid/io/hair_file.h"
#include "stochastic/contrast.h"

namespace thicket::hybrid {
namespace {

// Each group's count, mean colour and name.
nlohmann::json groups_of(const stochastic::Aggregate& a, const std::vector<std::string>& names) {
  nlohmann::json groups = nlohmann::json::array();
  if (a.element_count() == 0) return groups;
  const auto stats = stochastic::group_color_statistics(a.colors, a.groups, a.group_count);
  for (size_t g = 0; g < stats.size(); ++g) {
    groups.push_back({{"count", stats[g].count},
                      {"mean_color", stats[g].mean},
                      {"name", g < names.size() ? names[g] : "group " + std::to_string(g)}});
  }
  return groups;
}

}  // namespace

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
  return {{"components", c.components.size()},
          {"element_detail", element_detail},
          {"aggregate", {{"elements", a.element_count()}, {"groups", groups_of(a, names)}}},
          {"reasons", c.reasons}};
}

nlohmann::json hair_classification_report(const std::string& path) {
  const GeneratedCurves g = load_hair_asset(path);
  const size_t hairs = g.curves.element_count();
  return {{"components", hairs},
          {"element_detail", nlohmann::json::array()},
          {"aggregate",
           {{"elements", hairs}, {"groups", groups_of(g.curves, g.group_names)},
            {"patches", g.patch_count}}},
          {"reasons",
           {std::to_string(hairs) + " hairs from a HAIR file, " + std::to_string(g.patch_count) +
            " root patches: aggregate detail (a curve is never element detail)"}}};
}

}  // namespace thicket::hybrid
