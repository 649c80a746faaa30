#include "hybrid/cli/pack_command.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "hybrid/assets/card_texture.h"
#include "hybrid/assets/curve_generators.h"
#include "hybrid/assets/generators.h"
#include "hybrid/assets/hair_asset.h"
#include "hybrid/assets/pack.h"
#include "hybrid/cli/cli_conventions.h"
#include "hybrid/input_error.h"
#include "hybrid/io/hair_file.h"
#include "hybrid/io/mesh_import.h"
#include "stochastic/element_file.h"

namespace thicket::hybrid::cli {
namespace {

struct PackOptions {
  std::string input, out, order = "random", generator;
  long long seed = 1;
  long long leaves = -1;
  long long chunk = 1024;
  bool cards = false;
  std::string escape_weights = "on";
  CommonFlags common;
};

int run(const PackOptions& o) {
  o.common.apply();
  if (o.input.empty() == o.generator.empty()) {
    throw InputError("pack: give either an input file or --generator (not both, not neither)");
  }
  if (o.order != "random" && o.order != "stratified") {
    throw InputError("pack: --order must be random or stratified (got '" + o.order + "')");
  }
  if (o.seed < 0) throw InputError("pack: --seed must be >= 0");
  if (o.chunk < 1 || o.chunk > UINT32_MAX) {
    throw InputError("pack: --chunk must be in [1, 2^32 - 1] (got " + std::to_string(o.chunk) +
                     ")");
  }
  if (o.leaves >= 0 && o.generator.empty()) {
    throw InputError("pack: --leaves is a setting of --generator; it was given without one");
  }
  if (o.cards && o.generator != "sagebrush") {
    throw InputError("pack: --cards is a setting of --generator sagebrush");
  }
  check_output_file(o.out, "-o", {}, {o.input});

  PackSettings settings;
  settings.order = o.order == "stratified" ? stochastic::PriorityOrderKind::stratified
                                           : stochastic::PriorityOrderKind::random;
  settings.seed = static_cast<uint64_t>(o.seed);
  settings.chunk_elements = static_cast<uint32_t>(o.chunk);
  settings.escape_weights = o.escape_weights == "on";
  if (o.leaves >= 0 && (o.leaves < 1 || o.leaves > UINT32_MAX)) {
    throw InputError("pack: --leaves must be in [1, 2^32 - 1]");
  }
  const auto count = static_cast<uint32_t>(o.leaves);
  PackResult packed;
  if (o.generator == "grass" || o.generator == "furball") {
    // Curves only: an element file holds one priority order over the whole asset (no patches:
    // an object read from it gets one lambda), and not the furball's body, which is a mesh.
    GeneratedCurves g;
    if (o.generator == "grass") {
      GrassSettings s;
      if (o.leaves >= 0) s.blades = count;
      g = generate_grass(s);
    } else {
      FurballSettings s;
      if (o.leaves >= 0) s.hairs = count;
      g = generate_furball(s);
    }
    packed = pack_aggregate(std::move(g.curves), o.generator + " generator", o.out, settings);
  } else if (o.generator.empty() && is_hair_file(o.input)) {
    // A hair model: its curves, grouped by appearance (an element file keeps no patches).
    packed = pack_aggregate(load_hair_asset(o.input).curves, o.input, o.out, settings);
  } else {
    TriangleSoup soup;
    std::string source = o.input;
    if (!o.generator.empty()) {
      if (o.generator != "sagebrush") {
        throw InputError("pack: unknown --generator '" + o.generator +
                         "' (known: sagebrush, grass, furball)");
      }
      SagebrushSettings s;
      if (o.leaves >= 0) s.leaves = count;
      s.cards = o.cards;
      soup = generate_sagebrush(s);
      source = "sagebrush generator";
      if (s.cards) {
        // The leaf texture beside the element file (the file records it relative to its own
        // folder): both groups, leaf and flower, show it, as a scene's sagebrush does.
        std::string folder = std::filesystem::path(o.out).parent_path().string();
        if (folder.empty()) folder = ".";
        const std::string texture = write_leaf_card_texture(folder);
        soup.group_textures.assign(soup.group_names.size(), GroupTexture{texture, texture});
      }
    } else {
      soup = load_mesh(o.input);  // throws InputError naming the file and line
    }
    packed = pack_elements(soup, source, o.out, settings);
  }
  std::cerr << "packed " << o.out << ": " << packed.elements << " elements ("
            << packed.width_scaled << " width-scaled), " << packed.triangles << " triangles, "
            << packed.groups << " groups, " << o.order << " order (seed " << settings.seed
            << "), r = " << packed.statistics.r << " (bounding-box estimate "
            << packed.statistics.r_estimate << "), k1 = " << packed.statistics.k1
            << ", element length / size = "
            << packed.statistics.element_length / std::max(packed.statistics.element_size, 1e-300)
            << "\n";
  if (!packed.texture.empty()) {
    std::cerr << "  cards: texture "
              << (packed.texture.albedo.empty() ? "none" : packed.texture.albedo) << ", alpha "
              << (packed.texture.alpha.empty() ? "none" : packed.texture.alpha)
              << " (recorded relative to the element file's folder)\n";
  }
  for (const std::string& note : packed.notes) std::cerr << "  note: " << note << "\n";
  return 0;
}

}  // namespace

Command add_pack_command(CLI::App& parent) {
  auto o = std::make_shared<PackOptions>();
  CLI::App* app = parent.add_subcommand(
      "pack",
      "Pack an aggregate (OBJ/OFF element soup, HAIR model or a generator) into a "
      "priority-ordered element file");
  app->add_option("input", o->input, "Element soup (.obj or .off) or hair model (.hair)");
  app->add_option("-o,--output", o->out, "Element file to write")->required();
  app->add_option("--order", o->order, "Priority order: random or stratified");
  app->add_option("--seed", o->seed, "Seed of the priority order")->check(integer_at_least(0));
  app->add_option("--chunk", o->chunk, "Elements per checksummed chunk")
      ->check(integer_at_least(1));
  app->add_option("--generator", o->generator,
                  "Generate the asset instead: sagebrush (leaves), grass or furball (curves)");
  app->add_flag("--cards", o->cards,
                "Sagebrush leaves as textured, alpha-masked cards (the leaf texture is written "
                "beside the output)");
  app->add_option("--escape-weights", o->escape_weights,
                  "on (default) or off: measure the escape weights that scenes with "
                  "simplification.visibility_correction use (about half the packing time)")
      ->check(CLI::IsMember({"on", "off"}));
  app->add_option("--leaves", o->leaves,
                  "Elements of the generator: leaves (default 320000), blades or hairs (200000)")
      ->check(integer_at_least(1))
      ->default_str("the generator's");
  o->common.add_to(app, false);
  return {app, [o] { return run(*o); }};
}

}  // namespace thicket::hybrid::cli
