// internal to `thicket simplify` (simplify_command.cpp): its options, the writers both of its
// paths use, and the scene path (simplify_scene.cpp), which is its own file so that
// thicket-simplify (hybrid/lean/), which simplifies meshes and hands scenes to thicket-engine,
// links none of the renderer it needs.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <string>
#include <vector>

#include "hybrid/cli/cli_conventions.h"
#include "hybrid/io/simplified_part.h"

namespace thicket::hybrid::cli {

struct SimplifyOptions {
  std::string input, out;
  long long faces = -1;
  double error = -1;
  double lambda = -1;
  double transition = -1;  // not given: no fade band, which a static asset has no use for
  double frame = 0;
  bool no_simplify = false;
  CommonFlags common;
};

// write_parts, saying what the format could not carry.
void write_mesh(const std::string& path, const std::vector<const SimplifiedPart*>& parts,
                const std::array<float, 3>& color);

// Writes the parts to `path`: as a HAIR file (their kept curves) when `hair` is set, otherwise
// as a mesh (their triangles). Says what the chosen format cannot hold.
void write_simplified(const std::string& path, const std::vector<SimplifiedPart>& parts,
                      const std::array<float, 3>& color, bool hair, bool triangles_elsewhere = false,
                      const nlohmann::json& plan = {});

// A scene: every object simplified for the scene's camera, one PLY per object in a folder.
int simplify_scene(const SimplifyOptions& o, const std::string& cache);

}  // namespace thicket::hybrid::cli
