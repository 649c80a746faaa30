#include "hybrid/cli/simplify_command.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "hybrid/cli/cli_conventions.h"
#include "hybrid/cli/simplify_scene.h"
#include "hybrid/diagnostics.h"
#include "hybrid/io/gltf_export.h"
#include "hybrid/io/hair_file.h"
#include "hybrid/input_error.h"
#include "hybrid/io/mesh_export.h"
#include "hybrid/frame/prepared_object.h"
#include "hybrid/frame/simplify_object.h"
#include "meshlod/simplify.h"
#include "stochastic/contrast.h"
#include "stochastic/patches.h"
#include "stochastic/simplify.h"

namespace thicket::hybrid::cli {
namespace {

bool is_hair_path(const std::string& path) { return lower_extension(path) == ".hair"; }

// A glTF file of the parts (gltf_export.h), and the kept curves, which glTF cannot hold, in a
// .hair file beside it.
void write_gltf_beside_hair(const std::string& path, const std::vector<SimplifiedPart>& parts,
                            const std::array<float, 3>& color, const nlohmann::json& plan) {
  std::vector<const SimplifiedPart*> pointers;
  size_t segments = 0, triangles = 0;
  for (const auto& p : parts) {
    pointers.push_back(&p);
    segments += p.curve_indices.size();
    triangles += p.indices.size() / 3;
  }
  if (triangles > 0) write_gltf(path, pointers, color, plan);
  if (segments > 0) {
    const std::string hair = std::filesystem::path(path).replace_extension(".hair").string();
    std::cerr << "note: " << segments << " curve segments are not in " << path
              << " (glTF has no curves): written to " << hair << "\n";
    write_simplified(hair, parts, color, true, true);
  }
}

}  // namespace

// write_parts, saying what the format could not carry.
void write_mesh(const std::string& path, const std::vector<const SimplifiedPart*>& parts,
                const std::array<float, 3>& color) {
  for (const std::string& dropped : write_parts(path, parts, color)) {
    std::cerr << "note: " << path << ": " << dropped << "\n";
  }
}

// Writes the parts to `path`: as a HAIR file (their kept curves) when `hair` is set, otherwise
// as a mesh (their triangles). Says what the chosen format cannot hold.
void write_simplified(const std::string& path, const std::vector<SimplifiedPart>& parts,
                      const std::array<float, 3>& color, bool hair, bool triangles_elsewhere,
                      const nlohmann::json& plan) {
  size_t triangles = 0, segments = 0;
  for (const SimplifiedPart& p : parts) {
    triangles += p.indices.size() / 3;
    segments += p.curve_indices.size();
  }
  if (hair) {
    SimplifiedPart curves;  // every part's curves in one (one basis: one asset's)
    for (const SimplifiedPart& p : parts) {
      if (p.curve_indices.empty()) continue;
      curves.curve_basis = p.curve_basis;
      const auto base = static_cast<uint32_t>(curves.curve_points.size() / 4);
      curves.curve_points.insert(curves.curve_points.end(), p.curve_points.begin(),
                                 p.curve_points.end());
      for (uint32_t i : p.curve_indices) curves.curve_indices.push_back(base + i);
      curves.curve_colors.insert(curves.curve_colors.end(), p.curve_colors.begin(),
                                 p.curve_colors.end());
    }
    if (segments == 0) throw InputError(path + ": nothing to write: no curve was kept");
    if (triangles > 0 && !triangles_elsewhere) {
      std::cerr << "note: " << triangles << " triangles are not written (" << path
                << " holds curves only)\n";
    }
    write_hair(path, curves);
    return;
  }
  if (is_gltf_path(path)) {
    write_gltf_beside_hair(path, parts, color, plan);
    return;
  }
  if (segments > 0) {
    // PLY, OBJ and OFF have no curve primitive; the kept curves are left out, and said so.
    std::cerr << "note: " << segments << " curve segments of the kept elements are not written ("
              << path << " holds triangles only; write a .hair file for curves)\n";
  }
  std::vector<const SimplifiedPart*> pointers;
  for (const auto& p : parts) pointers.push_back(&p);
  write_mesh(path, pointers, color);
}

namespace {


// Flags that the input's kind of geometry gives nothing to do, said rather than ignored.
void note_ineffective_flags(const SimplifyOptions& o, const PreparedObject& object) {
  if (!object.has_mesh() && (o.faces >= 0 || o.error > 0)) {
    note(std::string(o.faces >= 0 ? "--faces" : "--error") + " has no effect: " + o.input +
         " has no element detail (no connected mesh to decimate)");
  }
  if (!object.has_aggregate() && o.transition > 0) {
    note("--transition has no effect: " + o.input + " has no aggregate detail");
  }
  if (!object.has_aggregate() && o.lambda > 0) {
    note("--lambda has no effect: " + o.input + " has no aggregate detail (no elements to keep "
         "a fraction of)");
  }
}

// A mesh or element soup: classified, then each part simplified its own way.
int simplify_mesh(const SimplifyOptions& o, const std::string& cache) {
  if (o.faces >= 0 && o.error > 0) throw InputError("--faces and --error exclude each other");
  check_output_file(o.out, "-o", {".ply", ".obj", ".off", ".gltf", ".glb", ".hair"}, {o.input});
  ObjectDescription description;
  description.name = std::filesystem::path(o.input).stem().string();
  // An element file (thicket pack) and a hair model are recognised by their magic; anything
  // else is a mesh.
  char magic[8] = {};
  std::ifstream(o.input, std::ios::binary).read(magic, sizeof magic);
  if (std::string(magic, sizeof magic) == "THKTELEM") {
    description.source = ElementsSource{o.input};
  } else if (is_hair_file(o.input)) {
    description.source = CurvesSource{o.input};
  } else {
    description.source = MeshSource{o.input};
  }
  const bool hair_out = is_hair_path(o.out);
  // A mesh is written with its own normals only: computed normals are a choice of the renderer
  // (the scene's "smooth"), not of a file written for another one.
  description.smooth = false;
  PrepareOptions prepare;
  prepare.cache_folder = cache;
  PreparedObject object = [&] {
    const ProgressStep step("importing " + o.input);
    return prepare_object(description, 0, ClassificationSettings{}, prepare);
  }();
  note_ineffective_flags(o, object);
  std::vector<SimplifiedPart> parts;
  nlohmann::json plan;  // in a glTF's extras (lambda, alpha, faces, kept elements)
  if (object.has_mesh()) {
    SimplifiedPart part;  // element detail
    const meshlod::Mesh* mesh = &object.mesh;
    meshlod::SimplifyResult decimated;
    if ((o.faces >= 0 && static_cast<size_t>(o.faces) < object.mesh.face_count()) || o.error > 0) {
      meshlod::SimplifyRequest request;
      if (o.error > 0) {
        request.target_error = o.error;  // relative to the bounding-box diagonal
      } else {
        request.target_faces = static_cast<size_t>(std::max<long long>(o.faces, 1));
      }
      try {
        const ProgressStep step(o.error > 0 ? "searching the coarsest level within --error"
                                            : "decimating to --faces");
        decimated = meshlod::simplify(object.mesh, request);
      } catch (const std::invalid_argument& e) {
        throw InputError(o.input + ": " + e.what());
      }
      mesh = &decimated.mesh;
      if (o.error > 0) {
        std::cerr << "element detail: level with Hausdorff error <= " << decimated.error_bound
                  << " of the diagonal\n";
      }
    }
    std::cerr << "element detail: " << object.mesh.face_count() << " -> " << mesh->face_count()
              << " faces\n";
    for (const std::string& note : object.import_notes) {
      std::cerr << "element detail: " << note << "\n";
    }
    for (const std::string& note : decimated.notes) {
      std::cerr << "element detail: " << note << "\n";
    }
    plan["thicket"]["mesh"] = {{"faces", mesh->face_count()}, {"of", object.mesh.face_count()}};
    part.positions = mesh->positions;
    part.indices = mesh->indices;
    part.vertex_colors = mesh->vertex_colors;
    part.vertex_normals = mesh->vertex_normals;
    part.texcoords = mesh->texcoords;
    parts.push_back(std::move(part));
  }
  if (object.has_aggregate()) {
    stochastic::SimplifySettings settings;
    settings.transition = std::max(o.transition, 0.0);
    if (o.lambda > 0) {
      settings.lambda = o.lambda;
      settings.alpha = std::sqrt(o.lambda);  // Eq 22: no renderer limit is known here
    }
    // From an element file only the prefix this lambda needs is read, guarded: the view points
    // into its mapping, which a truncation of the file would turn into a SIGBUS.
    // An asset stored patch by patch (a hair model) keeps the same fraction of every patch; a
    // plain prefix would be its first patches whole and nothing of the rest.
    const bool patched = object.patch_count() > 1;
    SimplifiedPart aggregate;
    size_t elements_rendered = 0;
    auto simplify = [&] {
      const stochastic::AggregateView view =
          object.element_file
              ? object.element_file->prefix_for(settings.lambda, settings.transition)
              : stochastic::view_of(object.aggregate);
      stochastic::SimplifiedAggregate s =
          patched ? stochastic::simplify_patches(
                        view, object.patch_offsets,
                        std::vector<stochastic::PatchLevel>(object.patch_count(),
                                                            {settings.lambda, settings.alpha}),
                        object.statistics, settings)
                  : stochastic::simplify(view, object.statistics, settings);
      elements_rendered = s.elements_rendered;
      aggregate = aggregate_part(std::move(s), view, !patched);
    };
    try {
      if (object.element_file) {
        object.element_file->read_guarded(simplify);
      } else {
        simplify();
      }
    } catch (const stochastic::ElementFileError& e) {
      throw InputError(e.what());  // a corrupted or truncated file's fault, found when read
    }
    plan["thicket"]["aggregate"] = {{"lambda", settings.lambda},
                                    {"alpha", settings.alpha},
                                    {"elements", elements_rendered},
                                    {"of", object.element_count()}};
    std::cerr << "aggregate: " << object.element_count() << " -> " << elements_rendered
              << " elements (lambda " << settings.lambda << ")\n";
    parts.push_back(std::move(aggregate));
  }
  write_simplified(o.out, parts, object.color, hair_out, false, plan);
  return 0;
}

}  // namespace

Command add_simplify_command(CLI::App& parent) {
  auto o = std::make_shared<SimplifyOptions>();
  CLI::App* app = parent.add_subcommand(
      "simplify",
      "Simplify geometry for another renderer: a mesh or element soup is classified and each "
      "part simplified its own way into one file; a scene is simplified for its camera into one "
      "PLY per object and one glTF scene (scene.gltf: every simplified copy once, every instance "
      "a node, the camera)");
  app->add_option("input", o->input,
                  "Mesh (.obj .ply .off .stl .gltf .glb), element file (thicket pack), hair model (.hair) "
                  "or scene (.json)")
      ->required();
  app->add_option("-o,--output", o->out,
                  "Output mesh (.ply .obj .off, or .gltf .glb: glTF 2.0 with COLOR_0 and the plan "
                  "in extras, kept curves in a .hair beside it) or hair model (.hair, the kept "
                  "curves), or folder for a scene (a PLY per object, a .hair beside it for kept "
                  "curves, and scene.gltf)")
      ->required();
  app->add_option("--faces", o->faces, "Element detail: decimate to at most N faces")
      ->check(integer_at_least(1))
      ->default_str("all");
  app->add_option("--error", o->error,
                  "Element detail: the coarsest level whose Hausdorff error is at most E times "
                  "the bounding-box diagonal (0.01 = 1 %)")
      ->check(CLI::Range(1e-12, 1.0))
      ->default_str("none");
  app->add_option("--lambda", o->lambda, "Aggregates: keep this fraction (alpha = sqrt(lambda))")
      ->check(CLI::Range(1e-12, 1.0))
      ->default_str("1: all");
  app->add_option("--transition", o->transition,
                  "Aggregates: keep a fade band of half-width T (section 3.5: the elements from "
                  "(lambda - T) N to (lambda + T) N shrink to nothing), as an animation rendered "
                  "from the asset needs; without it exactly the first lambda N elements are kept, "
                  "all at full size. Scenes: the scene's simplification.transition")
      ->check(CLI::Range(0.0, 0.5))
      ->default_str("0: no band");
  app->add_flag("--no-simplify", o->no_simplify, "Scene: write every object whole");
  app->add_option("--frame", o->frame, "Scene: the frame of the camera path to simplify for");
  o->common.add_to(app, true);
  return {app, [o] {
            const std::string cache = o->common.apply();
            const bool scene = lower_extension(o->input) == ".json";
            return scene ? simplify_scene(*o, cache) : simplify_mesh(*o, cache);
          }};
}

}  // namespace thicket::hybrid::cli
