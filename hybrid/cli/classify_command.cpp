#include "hybrid/cli/classify_command.h"

#include <iostream>
#include <memory>

#include "hybrid/cli/classification_report.h"
#include "hybrid/cli/cli_conventions.h"
#include "hybrid/io/hair_file.h"
#include "hybrid/io/mesh_import.h"

namespace thicket::hybrid::cli {

Command add_classify_command(CLI::App& parent) {
  struct Options {
    std::string mesh;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "classify", "Classify a mesh's geometry into element and aggregate detail");
  app->add_option("mesh", o->mesh, "Mesh file (.obj .ply .off .stl .gltf .glb) or hair model (.hair)")
      ->required();
  app->add_flag("--json", o->json, "Print one JSON object");
  auto common = std::make_shared<CommonFlags>();
  common->add_to(app, false);
  return {app, [o, common] {
            common->apply();
            const nlohmann::json report =
                is_hair_file(o->mesh)
                    ? hair_classification_report(o->mesh)
                    : classification_report(load_mesh(o->mesh), ClassificationSettings{});
            if (o->json) {
              std::cout << report.dump() << "\n";
              return 0;
            }
            std::cout << o->mesh << ": " << report["components"] << " connected components\n";
            for (const auto& reason : report["reasons"]) {
              std::cout << "  " << reason.get<std::string>() << "\n";
            }
            std::cout << "  element detail: " << report["element_detail"].size()
                      << " component(s)\n  aggregate: " << report["aggregate"]["elements"]
                      << " elements in " << report["aggregate"]["groups"].size()
                      << " group(s)\n";
            return 0;
          }};
}

}  // namespace thicket::hybrid::cli
