#include "hybrid/frame/prepared_object.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <tuple>
#include <utility>

#include "hybrid/assets/card_texture.h"
#include "hybrid/assets/grouping.h"
#include "hybrid/assets/hair_asset.h"
#include "hybrid/assets/vertex_normals.h"
#include "hybrid/diagnostics.h"
#include "hybrid/frame/escape_calibration.h"
#include "hybrid/frame/occluder_calibration.h"
#include "hybrid/frame/placement.h"
#include "hybrid/frame/prepared_cache.h"
#include "hybrid/frame/simplify_object.h"
#include "hybrid/input_error.h"
#include "hybrid/io/hair_file.h"
#include "hybrid/io/mesh_import.h"
#include "stochastic/coverage_table.h"
#include "stochastic/patches.h"
#include "stochastic/priority_order.h"

namespace thicket::hybrid {
namespace {

// What an object keeps of its description whatever its geometry: id, name, settings, colour.
PreparedObject described_by(const ObjectDescription& d, uint32_t id) {
  PreparedObject o;
  o.id = id;
  o.name = d.name;
  o.simplify = d.simplify;
  o.smooth = d.smooth;
  o.simplification = d.simplification;
  o.color = d.color;
  return o;
}

}  // namespace

PreparedObject prepare_object(const ObjectDescription& d, TriangleSoup soup, uint32_t id,
                              const ClassificationSettings& classification) {
  PreparedObject o = described_by(d, id);
  const Classification c = classify(soup, classification);
  o.component_count = c.components.size();
  o.reasons = c.reasons;
  if (d.smooth && soup.normal_indices.empty() && !c.element_detail.empty()) {
    compute_vertex_normals(soup, d.crease_angle);
    o.normals_computed = true;
    o.import_notes.push_back("vertex normals computed (crease angle " +
                             std::to_string(static_cast<int>(std::lround(d.crease_angle))) +
                             " degrees)");
  }
  o.mesh = extract_element_detail(soup, c, &o.import_notes);
  if (!o.mesh.texcoords.empty()) {
    o.texture = part_texture(soup, c, c.element_detail, "element detail", o.import_notes);
  }
  if (o.has_mesh()) {
    o.mesh_bounds = Box::empty();
    for (size_t v = 0; v < o.mesh.vertex_count(); ++v) {
      const float* p = &o.mesh.positions[3 * v];
      o.mesh_bounds.extend(std::array<float, 3>{p[0], p[1], p[2]});
    }
  }
  stochastic::Aggregate imported = extract_aggregate(soup, c, d.color, &o.group_names);
  if (!imported.texcoords.empty()) {
    // Cards: their covered area and mean texture colour, measured once, before grouping (which
    // groups by the colours the cards show) and the statistics (Eq 3 and 6's area).
    o.aggregate_texture = part_texture(soup, c, c.aggregate, "aggregate", o.import_notes);
    if (o.aggregate_texture.empty()) {
      imported.texcoords.clear();
    } else {
      measure_cards(imported, o.aggregate_texture);
    }
  }
  if (imported.element_count() > 0) {
    group_by_appearance(imported, GroupingSettings{}, &o.group_names);
    // The priority order is fixed per asset (its own seed, not the render seed), so the same
    // elements are excluded in every frame and animation stays coherent (section 3.2).
    o.aggregate = stochastic::reorder(
        imported, stochastic::random_priority_order(imported.element_count(), d.order_seed));
    o.statistics = stochastic::compute_statistics(o.aggregate);
  }
  return o;
}

namespace {

// A curve generator's asset: the surface (if any) through classification like any soup, the
// curves as the aggregate, patch by patch, each patch in its own stratified priority order.
PreparedObject prepare_generated_curves(const ObjectDescription& d, GeneratedCurves g, uint32_t id,
                                        const ClassificationSettings& classification) {
  const ObjectPlacement placement{d.position, d.scale};
  placement.place_points(g.surface.positions);
  placement.place_curve_points(g.curves.curve_points);
  PreparedObject o;
  if (g.surface.face_count() > 0) {
    // The skin the curves grow from stays flat, without computed normals: decimated with them
    // (vertex normals are attributes the decimator keeps), the furball's skin came out a
    // different, coarser level that let its coat come out far brighter than the full one (the
    // fidelity suite's furball at b = 0.1, high sun: +23 % against +9 % without normals, for a
    // reason not found yet).
    ObjectDescription skin = d;
    skin.smooth = false;
    o = prepare_object(skin, std::move(g.surface), id, classification);
  } else {
    o = described_by(d, id);
  }
  o.group_names = g.group_names;
  o.aggregate = stochastic::reorder(
      g.curves, stochastic::patch_priority_order(g.curves, g.patch_of_element, g.patch_count,
                                                 d.order_seed, &o.patch_offsets));
  o.statistics = stochastic::compute_statistics(o.aggregate);
  o.reasons.push_back(std::to_string(o.aggregate.element_count()) + " generated curves in " +
                      std::to_string(g.patch_count) + " patches: aggregate detail");
  // Each patch's box, around its control points widened by their radii.
  const size_t patches = o.patch_count();
  o.patch_bounds.assign(patches, Box::empty());
  const stochastic::Aggregate& a = o.aggregate;
  for (size_t p = 0; p < patches; ++p) {
    for (uint32_t e = o.patch_offsets[p]; e < o.patch_offsets[p + 1]; ++e) {
      for (uint32_t k = a.curve_point_offsets[e]; k < a.curve_point_offsets[e + 1]; ++k) {
        const float* q = &a.curve_points[4 * size_t{k}];
        // The control point widened by its radius.
        o.patch_bounds[p].extend(std::array<float, 3>{q[0] - q[3], q[1] - q[3], q[2] - q[3]});
        o.patch_bounds[p].extend(std::array<float, 3>{q[0] + q[3], q[1] + q[3], q[2] + q[3]});
      }
    }
  }
  o.patch_blend = stochastic::patch_blend_of(o.aggregate, o.patch_offsets);
  return o;
}

}  // namespace

namespace {

PreparedObject prepare_placed_object(const ObjectDescription& d, uint32_t id,
                                     const ClassificationSettings& classification,
                                     const PrepareOptions& options) {
  if (std::holds_alternative<std::monostate>(d.source)) {
    throw InputError(d.name + ": no geometry: needs a mesh, elements, curves or a generator");
  }
  if (const GrassSettings* grass = d.get<GrassSettings>()) {
    return prepare_generated_curves(d, generate_grass(*grass), id, classification);
  }
  if (const CurvesSource* hair = d.get<CurvesSource>()) {
    return prepare_generated_curves(d, load_hair_asset(hair->path), id, classification);
  }
  if (const FurballSettings* furball = d.get<FurballSettings>()) {
    return prepare_generated_curves(d, generate_furball(*furball), id, classification);
  }
  if (const ElementsSource* elements = d.get<ElementsSource>()) {
    // An element file: only its header and statistics are read now; frames read prefixes.
    PreparedObject o = described_by(d, id);
    o.position = d.position;
    o.scale = d.scale;
    try {
      o.element_file = std::make_shared<stochastic::ElementFile>(elements->path);
    } catch (const stochastic::ElementFileError& e) {
      throw InputError(e.what());
    }
    // Its statistics as thicket pack measured them, the escape weights and occluder shares
    // included (for the default simplification settings): frames of scenes that ask for them
    // use them as they use an in-memory object's.
    o.statistics = o.element_file->statistics();
    ObjectPlacement{d.position, d.scale}.place_statistics(o.statistics);  // like its geometry
    // Cards: the texture the file records (its paths resolved against the file's folder), for
    // the texture coordinates its prefixes carry.
    const stochastic::ElementFileTexture& texture = o.element_file->texture();
    for (const std::string* image : {&texture.albedo, &texture.alpha}) {
      if (!image->empty() && !std::filesystem::is_regular_file(*image)) {
        throw InputError(elements->path + ": the texture '" + *image +
                         "' it records does not exist (textures are found relative to the "
                         "element file's folder)");
      }
    }
    o.aggregate_texture.albedo = texture.albedo;
    o.aggregate_texture.alpha = texture.alpha;
    o.aggregate_texture.alpha_cutoff = texture.alpha_cutoff;
    o.group_names.resize(o.statistics.groups.size());
    for (size_t g = 0; g < o.group_names.size(); ++g)
      o.group_names[g] = "group " + std::to_string(g);
    o.reasons.push_back(std::to_string(o.element_count()) + " elements from element file " +
                        elements->path + ": aggregate detail");
    return o;
  }
  TriangleSoup soup;
  if (const MeshSource* file = d.get<MeshSource>()) {
    soup = load_mesh(file->path);
    // Textured meshes keep their texture coordinates: the renderer reads them.
    if (!options.texcoords && !soup.texcoord_indices.empty() && soup.group_textures.empty()) {
      soup.texcoords.clear();
      soup.texcoord_indices.clear();
    }
  } else if (const SagebrushSettings* sagebrush = d.get<SagebrushSettings>()) {
    soup = generate_sagebrush(*sagebrush);
    if (sagebrush->cards) {
      // The card's leaf texture, generated into the cache folder (or the system's temporary
      // folder without one): both groups, leaf and flower, show it, tinted by their colours.
      std::string folder = usable_cache_folder(options.cache_folder);
      if (folder.empty()) folder = std::filesystem::temp_directory_path().string();
      const std::string texture = write_leaf_card_texture(folder);
      soup.group_textures.assign(soup.group_names.size(), GroupTexture{texture, texture});
    }
  } else if (const TerrainSettings* terrain = d.get<TerrainSettings>()) {
    soup = generate_terrain(*terrain);
  } else if (const RockSettings* rock = d.get<RockSettings>()) {
    soup = generate_rock(*rock);
  }
  ObjectPlacement{d.position, d.scale}.place_points(soup.positions);
  return prepare_object(d, std::move(soup), id, classification);
}

}  // namespace

PreparedObject prepare_object(const ObjectDescription& d, uint32_t id,
                              const ClassificationSettings& classification,
                              const PrepareOptions& options) {
  PreparedObject o = prepare_placed_object(d, id, classification, options);
  // Any mesh's collapse sequence, a file's or a generator's (a furball's skin too), is cached in
  // the cache folder under the fingerprint of the mesh it was recorded from.
  if (o.has_mesh()) o.progressive_cache_folder = usable_cache_folder(options.cache_folder);
  // Its geometry is placed in world space; it turns about its position.
  if (d.motion.moves()) o.motion = d.motion.end_transform(render::kIdentityTransform, d.position);
  return o;
}

namespace {

// An object read from the cache, with what its description sets outside import.
PreparedObject described_from_cache(PreparedObject o, const ObjectDescription& d, uint32_t id,
                                    const std::string& cache_folder) {
  o.id = id;
  o.name = d.name;
  o.simplify = d.simplify;
  o.simplification = d.simplification;
  if (o.has_mesh()) o.progressive_cache_folder = cache_folder;
  if (d.motion.moves()) o.motion = d.motion.end_transform(render::kIdentityTransform, d.position);
  return o;
}

// The cache is optional: what keeps an object from it (a folder that cannot be listed, a full
// disk, a folder made read-only since it was checked) is said once per cache folder, and the
// object is imported as if there were no cache. A user's error is still the user's error.
void note_cache_failure(const std::string& cache, const std::string& what) {
  note_once("prepared-cache:" + cache, what + "; imported without the cache");
}

std::string cache_key_or_none(const ObjectDescription& d, const SimplificationSettings& settings,
                              const PrepareOptions& options, const std::string& cache) {
  try {
    return prepared_cache_key(d, settings, options);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    note_cache_failure(cache, d.name + ": no prepared-cache key (" + e.what() + ")");
    return "";
  }
}

void save_or_note(const std::string& file, const std::string& key, const PreparedObject& o,
                  const std::string& cache) {
  try {
    save_prepared_object(file, key, o);
  } catch (const std::exception& e) {  // files::AtomicFile names the file and the reason
    note_cache_failure(cache, std::string("prepared cache not written: ") + e.what());
  }
}

}  // namespace

std::vector<PreparedObject> prepare_scene(const SceneDescription& scene,
                                          const PrepareOptions& options) {
  std::vector<PreparedObject> objects;
  objects.reserve(scene.objects.size());
  const std::string cache = options.read_prepared || options.write_prepared
                                ? usable_cache_folder(options.cache_folder)
                                : "";
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    try {
      const ObjectDescription& d = scene.objects[i];
      const SimplificationSettings& settings =
          d.simplification ? *d.simplification : scene.simplification;
      const std::string key = cache.empty() ? "" : cache_key_or_none(d, settings, options, cache);
      const std::string file = key.empty() ? "" : prepared_cache_file(cache, key);
      if (!file.empty() && options.read_prepared) {
        if (std::optional<PreparedObject> cached = load_prepared_object(file, key)) {
          detail(d.name + ": its import read from " + file);
          objects.push_back(
              described_from_cache(std::move(*cached), d, static_cast<uint32_t>(i), cache));
          continue;
        }
      }
      const ProgressStep step("importing " + d.name);
      objects.push_back(
          prepare_object(d, static_cast<uint32_t>(i), settings.classification, options));
      PreparedObject& o = objects.back();
      // The silhouette factor, measured only for a scene that uses it (an element file carries
      // what thicket pack measured; patched aggregates have one prefix per patch, not one).
      const bool one_prefix = !o.element_file && o.patch_count() <= 1 && o.has_aggregate();
      if (uses_coverage(settings, o.has_triangle_elements()) && one_prefix &&
          o.statistics.coverage_factors.empty() &&
          o.statistics.group_coverage_factors.empty()) {
        // One table per group (of several groups), else one for the whole; cards are
        // rasterised through their alpha mask, as the renderer sees them.
        const std::unique_ptr<stochastic::AlphaMask> mask =
            o.aggregate.texcoords.empty() ? nullptr : card_alpha_mask(o.aggregate_texture);
        stochastic::measure_silhouette_factors(o.aggregate, o.statistics, mask.get());
      }
      // The occluder set's share, measured for an aggregate held in memory in one prefix (an
      // element file carries what thicket pack measured, for the default coverage setting;
      // patched aggregates keep the model).
      if (settings.occluders && one_prefix && o.has_triangle_elements() &&
          o.statistics.kept_shares.empty()) {
        o.statistics.kept_shares =
            measure_kept_shares(o.aggregate, o.statistics,
                                uses_coverage(settings, o.has_triangle_elements()));
      }
      // The escape weights (escape_calibration.h) of an aggregate held in memory, in one prefix
      // or patch by patch, measured with the kept elements built as this scene's frames build
      // them (whatever the scene's render settings, as the cache key knows only these).
      if (settings.visibility_correction && !o.element_file && o.has_aggregate() &&
          (o.has_triangle_elements() || settings.visibility_correction_curves) &&
          o.statistics.escape_weights.empty()) {
        const stochastic::SimplifySettings frames =
            frame_simplify_settings(settings, o.has_triangle_elements());
        o.statistics.escape_weights = measure_escape_weights(
            o.aggregate, o.statistics, frames,
            o.patch_count() > 1 ? o.patch_offsets : std::vector<uint32_t>{}, o.aggregate_texture);
        o.statistics.escape_weights_with_silhouette = frames.coverage_correction;
      }
      // An element file's weights were measured as thicket pack's frames build the kept
      // elements; a scene that builds them the other way (the silhouette factor on or off) is
      // told, since its weights then under- or over-correct.
      if (o.element_file && settings.visibility_correction && o.has_triangle_elements() &&
          !o.statistics.escape_weights.empty()) {
        const bool frames_use_it = uses_coverage(settings, true);
        if (frames_use_it != o.statistics.escape_weights_with_silhouette) {
          note(d.name + ": " + o.element_file->path() +
              ": its escape weights were measured " +
              (frames_use_it ? "without" : "with") +
              " the silhouette factor and this scene's frames build the kept elements " +
              (frames_use_it ? "with" : "without") + " it (simplification.coverage), so they " +
              (frames_use_it ? "under" : "over") +
              "-correct the kept elements' light; pack the file again (thicket pack) to match");
        }
      }
      if (!file.empty() && options.write_prepared) save_or_note(file, key, o, cache);
    } catch (const InputError& e) {
      // Name the scene file and the object as well as the mesh file and its problem.
      throw InputError(scene.source + ": objects[" + std::to_string(i) + "] ('" +
                       scene.objects[i].name + "'): " + e.what());
    } catch (const std::invalid_argument& e) {
      throw InputError(scene.source + ": objects[" + std::to_string(i) + "] ('" +
                       scene.objects[i].name + "'): " + e.what());
    }
  }
  return objects;
}

}  // namespace thicket::hybrid
