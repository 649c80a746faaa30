// An object after import: its geometry classified and made ready for per-frame planning. This
// is the work done once per asset, reused across frames.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hybrid/frame/box.h"
#include "hybrid/frame/scene.h"
#include "hybrid/io/cache_folder.h"
#include "meshlod/mesh.h"
#include "render/instance.h"
#include "render/texture.h"
#include "meshlod/progressive_mesh.h"
#include "stochastic/aggregate.h"
#include "stochastic/element_file.h"
#include "stochastic/patches.h"
#include "stochastic/statistics.h"

namespace thicket::hybrid {

struct PreparedObject {
  uint32_t id = 0;  // the renderer's object id
  std::string name;
  bool simplify = true;
  bool smooth = true;  // ObjectDescription::smooth: the renderer gets the mesh's vertex normals
  // The mesh's normals were computed at import (the file had none): they are computed again on
  // each decimated level.
  bool normals_computed = false;
  std::optional<SimplificationSettings> simplification;  // the object's own override, if any
  size_t component_count = 0;
  std::vector<std::string> reasons;  // the classification's reasons
  // What import did with the mesh's normals and texture coordinates (split at seams, or
  // dropped), in words; empty when there was nothing to say (see extract_element_detail).
  std::vector<std::string> import_notes;

  // Element detail: one mesh of every connected component classified as element detail, with
  // the file's normals and texture coordinates when it has them.
  meshlod::Mesh mesh;
  Box mesh_bounds;
  std::array<float, 3> color{0.5f, 0.5f, 0.5f};  // when the mesh has no vertex colours
  // The element detail's textures (its material's .mtl map_Kd and map_d), rendered with the
  // mesh's texture coordinates through every decimated level; empty when untextured. One per
  // object: when its faces use several textured materials, the one on most faces (a note says
  // so).
  render::SurfaceTexture texture;
  // The aggregate's textures (cards: an albedo and alpha mask on each element, with the
  // elements' texture coordinates, stochastic::Aggregate::texcoords); empty when untextured.
  // Each element's covered area and mean texel colour are measured at import (card_texture.h);
  // an element file carries them, and records its texture (stochastic/element_file.h).
  render::SurfaceTexture aggregate_texture;
  // The collapse sequence, recorded once on the first frame that needs a decimated level (null
  // until then: a mesh large on screen in every frame is never decimated); every level after
  // that is a prefix extracted in time proportional to its size.
  std::shared_ptr<const meshlod::ProgressiveMesh> progressive;
  // The cache folder it is kept in across runs (hybrid/io/cache_folder.h; "" for none).
  std::string progressive_cache_folder;

  // Aggregate detail: elements stored in their fixed priority order, with whole-asset statistics;
  // in memory, or in a memory-mapped element file of which each frame reads only its prefix.
  stochastic::Aggregate aggregate;
  std::shared_ptr<stochastic::ElementFile> element_file;
  // The object's placement, applied to what is read from an element file (stored in its own
  // space); in-memory aggregates are placed at import.
  std::array<float, 3> position{0, 0, 0};
  float scale = 1.0f;
  stochastic::AggregateStatistics statistics;
  std::vector<std::string> group_names;
  // Aggregates grown in patches (hybrid/assets/curve_generators.h): the aggregate holds the patches one
  // after another, each in its own priority order (stochastic/patches.h); patch p is elements
  // [patch_offsets[p], patch_offsets[p + 1]) within the box patch_bounds[p].
  // Empty: one patch, the whole aggregate.
  std::vector<uint32_t> patch_offsets;
  std::vector<Box> patch_bounds;
  // The patches' neighbours for lambda blended across their borders (SimplificationSettings::
  // patch_blend), built once from the boxes above.
  stochastic::PatchBlend patch_blend;
  // Where the object's geometry is at frame time 1 (ObjectDescription::motion), when it moves:
  // rendered through an instance moving from the identity to this transform over the frame.
  std::optional<render::Transform3x4> motion;
  size_t patch_count() const { return patch_offsets.empty() ? 0 : patch_offsets.size() - 1; }

  bool has_mesh() const { return mesh.face_count() > 0; }
  Box aggregate_bounds() const { return Box::of(statistics.bounds_min, statistics.bounds_max); }
  bool has_aggregate() const { return aggregate.element_count() > 0 || element_file != nullptr; }
  size_t element_count() const {
    return element_file ? element_file->element_count() : aggregate.element_count();
  }
  // Triangle elements (leaves, blades as quads), not curves only: the occluder set is built for
  // these (SimplificationSettings::occluders).
  bool has_triangle_elements() const {
    return (element_file ? element_file->triangle_count() : aggregate.triangle_count()) > 0;
  }
};

// What prepared geometry keeps from its files.
struct PrepareOptions {
  // Texture coordinates, for simplified meshes that are written out (thicket simplify). The
  // renderer shades with positions, normals and colours only, and in an indexed mesh every UV
  // seam is two boundaries that decimation must keep (bench/meshlod.md: a seamed sphere stops
  // at 844 faces, the same sphere without uvs goes down to 4), so rendering prepares without
  // them: the seams weld shut and meshes decimate to their screen budget.
  bool texcoords = true;
  // Where progressive meshes are cached across runs, named by what they were recorded from (so
  // a mesh without its uvs, or with computed normals, is another entry): "" for no cache. The
  // default is default_cache_folder() (hybrid/io/cache_folder.h).
  std::string cache_folder = default_cache_folder();
  // Whole imports kept in the cache folder too (hybrid/frame/prepared_cache.h): an object found
  // there is read, never imported again; with write_prepared one imported is stored (thicket
  // prepare stores, thicket render only reads).
  bool read_prepared = false;
  bool write_prepared = false;
};

// Loads or generates the object's geometry, applies its position and scale, classifies it and
// prepares both parts. Throws InputError for unreadable or invalid files.
PreparedObject prepare_object(const ObjectDescription& description, uint32_t id,
                              const ClassificationSettings& classification,
                              const PrepareOptions& options = {});
// The same for geometry already in memory (already placed in world space).
PreparedObject prepare_object(const ObjectDescription& description, TriangleSoup soup,
                              uint32_t id, const ClassificationSettings& classification);

std::vector<PreparedObject> prepare_scene(const SceneDescription& scene,
                                          const PrepareOptions& options = {});

}  // namespace thicket::hybrid
