#include "hybrid/assets/pack.h"

#include <vector>

#include "hybrid/assets/card_texture.h"
#include "hybrid/assets/classify.h"
#include "hybrid/assets/grouping.h"
#include "hybrid/frame/escape_calibration.h"
#include "hybrid/frame/occluder_calibration.h"
#include "hybrid/frame/scene.h"
#include "hybrid/frame/simplify_object.h"
#include "hybrid/input_error.h"
#include "stochastic/aggregate.h"
#include "stochastic/coverage_table.h"
#include "stochastic/element_scaling.h"
#include "stochastic/priority_order.h"

static_assert(thicket::render::kEscapeBins == thicket::stochastic::kElementFileEscapeBins,
              "the element file stores the renderer's escape bins");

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
  // As prepare_object imports a soup (an object's default colour, 0.5 grey, for faces without
  // colours): cards measured under their texture before grouping, then grouped.
  stochastic::Aggregate imported = extract_aggregate(soup, c, ObjectDescription{}.color);
  std::vector<std::string> notes;
  render::SurfaceTexture texture;
  if (!imported.texcoords.empty()) {
    texture = part_texture(soup, c, c.aggregate, "aggregate", notes);
    if (texture.empty()) {
      imported.texcoords.clear();
    } else {
      measure_cards(imported, texture);
    }
  }
  if (imported.element_count() > 0) group_by_appearance(imported, GroupingSettings{});
  if (imported.element_count() == 0) {
    throw InputError(source + ": no aggregate detail to pack (" +
                     std::to_string(c.components.size()) +
                     " connected components; an aggregate needs at least " +
                     std::to_string(ClassificationSettings{}.min_aggregate_elements) +
                     " small ones)");
  }
  PackResult result = pack_aggregate(std::move(imported), source, path, settings, texture);
  result.components = c.components.size();
  result.notes = std::move(notes);
  return result;
}

PackResult pack_aggregate(stochastic::Aggregate imported, const std::string& source,
                          const std::string& path, const PackSettings& settings,
                          const render::SurfaceTexture& texture) {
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
  // Cards are rasterised through their alpha mask, as the renderer sees them.
  const std::unique_ptr<stochastic::AlphaMask> mask =
      prioritized.texcoords.empty() ? nullptr : card_alpha_mask(texture);
  stochastic::measure_silhouette_factors(prioritized, result.statistics, mask.get());
  // The occluder set's share for scenes that ask for it (simplification.occluders), measured
  // once here so that a frame never reads the whole file for it.
  result.statistics.kept_shares = measure_kept_shares(prioritized, result.statistics);
  // The escape weights for scenes that ask for them (simplification.visibility_correction),
  // measured for the kept elements as frames of the default settings build them.
  // Cards are probed through their alpha mask, as the renderer sees them.
  if (settings.escape_weights) {
    const stochastic::SimplifySettings frames =
        frame_simplify_settings(SimplificationSettings{}, prioritized.triangle_count() > 0);
    result.statistics.escape_weights = measure_escape_weights(
        prioritized, result.statistics, frames, {},
        prioritized.texcoords.empty() ? render::SurfaceTexture{} : texture);
    result.statistics.escape_weights_with_silhouette = frames.coverage_correction;
  }
  stochastic::ElementFileSettings file;
  file.order = settings.order;
  file.order_seed = settings.seed;
  file.chunk_elements = settings.chunk_elements;
  if (!prioritized.texcoords.empty()) {
    file.texture.albedo = texture.albedo;
    file.texture.alpha = texture.alpha;
    file.texture.alpha_cutoff = texture.alpha_cutoff;
    result.texture = texture;
  }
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
