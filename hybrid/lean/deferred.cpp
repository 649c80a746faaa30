// The functions of thicket-engine that thicket-simplify (main.cpp) does not link, each handing
// the whole run over to the engine when reached: they take the place of the definitions in
// hybrid/assets/texture_file.cpp and render/image_io.cpp (OpenImageIO) and
// hybrid/cli/simplify_scene.cpp (the renderer), which are then not linked. (If another of those
// files' functions were needed, the link would fail on the duplicate definitions.)
#include <string>
#include <vector>

#include "hybrid/assets/texture_file.h"
#include "hybrid/cli/simplify_scene.h"
#include "hybrid/frame/escape_calibration.h"
#include "hybrid/frame/occluder_calibration.h"
#include "hybrid/lean/hand_over.h"
#include "render/image_io.h"

namespace thicket::hybrid {

TextureTexels read_texture_texels(const std::string& /*path*/) { lean::hand_over_to_engine(); }

std::string write_linear_rgba_half(const std::string& /*path*/, int /*width*/, int /*height*/,
                                   const std::vector<float>& /*rgba*/) {
  lean::hand_over_to_engine();
}

std::vector<float> measure_escape_weights(const stochastic::Aggregate& /*prioritized*/,
                                          const stochastic::AggregateStatistics& /*statistics*/,
                                          const stochastic::SimplifySettings& /*frame*/,
                                          const std::vector<uint32_t>& /*patch_offsets*/,
                                          const render::SurfaceTexture& /*texture*/,
                                          size_t /*probe_rays*/) {
  lean::hand_over_to_engine();
}

std::vector<float> measure_kept_shares(const stochastic::Aggregate& /*prioritized*/,
                                       const stochastic::AggregateStatistics& /*statistics*/,
                                       bool /*coverage_correction*/) {
  lean::hand_over_to_engine();
}

namespace cli {
int simplify_scene(const SimplifyOptions& /*o*/, const std::string& /*cache*/) {
  lean::hand_over_to_engine();
}
}  // namespace cli

}  // namespace thicket::hybrid

namespace thicket::render {
bool image_format_writable(const std::string& /*path*/) { hybrid::lean::hand_over_to_engine(); }
}  // namespace thicket::render
