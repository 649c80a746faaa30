#include "hybrid/assets/pack.h"

#include <vector>

#include "hybrid/assets/classify.h"
#include "hybrid/frame/occluder_calibration.h"
#include "hybrid/input_error.h"
#include "stochastic/aggregate.h"
#include "stochastic/coverage_table.h"
#include "stochastic/element_scaling.h"
#include "stochastic/priority_order.h"

namespace thicket::hybrid {

PackResult pack_elements(const TriangleSoup& soup, const std::string& source,
                         const std::string& path, const PackSettings& settings) {
  using stochastic::PriorityOrderKind;
  if (settings.order != PriorityOrderKind::random &&
      settings.order != PriorityOrderKind::stratified) {
    throw InputError(source + ": the priority order must be random or stratified");
  }
  if (settings.chunk_elements == 0) throw InputError(source + ": chunks must hold >= 1 element");
  const Classification c = classify(soup);
  stochastic::Aggregate imported = extract_aggregate(soup, c, {0.5f, 0.5f, 0.5f});
  if (imported.element_count() == 0) {
    throw InputError(source + ": no aggregate detail to pack (" +
                     std::to_string(c.components.size()) +
                     " connected components; an aggregate needs at least " +
                     std::to_string(ClassificationSettings{}.min_aggregate_elements) +
                     " small ones)");
  }
  PackResult result = pack_aggregate(std::move(imported), source, path, settings);
  result.components = c.components.size();
  return result;
}

PackResult pack_aggregate(stochastic::Aggregate imported, const std::string& source,
                          const std::string& path, const PackSettings& settings) {
  using stochastic::PriorityOrderKind;
  if (imported.element_count() == 0) throw InputError(source + ": no elements to pack");
  if (settings.order != PriorityOrderKind::random &&
      settings.order != PriorityOrderKind::stratified) {
    throw InputError(source + ": the priority order must be random or stratified");
  }
  stochastic::validate(imported);
  // Soups come through extract_aggregate, which chose each element's scaling already; other
  // aggregates (hair models, generated curves) get the same rule here.
  if (imported.scaling.empty()) imported.scaling = stochastic::choose_scaling(imported);
  const std::vector<uint32_t> order =
      settings.order == PriorityOrderKind::stratified
          ? stochastic::stratified_priority_order(imported, settings.seed)
          : stochastic::random_priority_order(imported.element_count(), settings.seed);
  const stochastic::Aggregate prioritized = stochastic::reorder(imported, order);
  imported = {};  // the unordered copy is not needed while the file is written

  PackResult result;
  result.statistics = stochastic::compute_statistics(prioritized);
  result.statistics.coverage_factors =
      stochastic::measure_coverage_factors(prioritized, result.statistics);
  // The occluder set's share for scenes that ask for it (simplification.occluders), measured
  // once here so that a frame never reads the whole file for it.
  result.statistics.kept_shares = measure_kept_shares(prioritized, result.statistics);
  stochastic::ElementFileSettings file;
  file.order = settings.order;
  file.order_seed = settings.seed;
  file.chunk_elements = settings.chunk_elements;
  stochastic::write_element_file(path, prioritized, result.statistics, file);

  result.elements = prioritized.element_count();
  result.triangles = prioritized.triangle_count();
  result.groups = prioritized.group_count;
  for (size_t e = 0; e < prioritized.element_count(); ++e) {
    result.width_scaled += prioritized.is_curve(e) ||
                           (!prioritized.scaling.empty() &&
                            prioritized.scaling[e] == stochastic::ElementScaling::width);
  }
  return result;
}

}  // namespace thicket::hybrid
