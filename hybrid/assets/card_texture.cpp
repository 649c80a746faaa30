// Cards' measurements at import and the generator's leaf texture (see card_texture.h).
#include "hybrid/assets/card_texture.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "hybrid/assets/texture_file.h"
#include "hybrid/input_error.h"

namespace thicket::hybrid {
namespace {

// An image held as floats for bilinear lookups with periodic wrap, OpenImageIO's convention:
// texel (i, j) has its centre at ((i + 0.5) / w, (j + 0.5) / h), t runs down the image.
struct Texels {
  int width = 0, height = 0, channels = 0;
  bool srgb = false;
  int alpha_channel = -1;  // the file's own, if it names one
  std::vector<float> data;
  float at(int x, int y, int c) const {
    x = ((x % width) + width) % width;
    y = ((y % height) + height) % height;
    return data[(static_cast<size_t>(y) * width + x) * channels + c];
  }
  float bilinear(float s, float t, int c) const {
    const float x = s * width - 0.5f, y = t * height - 0.5f;
    const float fx = std::floor(x), fy = std::floor(y);
    const int i = static_cast<int>(fx), j = static_cast<int>(fy);
    const float u = x - fx, v = y - fy;
    return (1 - v) * ((1 - u) * at(i, j, c) + u * at(i + 1, j, c)) +
           v * ((1 - u) * at(i, j + 1, c) + u * at(i + 1, j + 1, c));
  }
};

Texels load(const std::string& path) {
  TextureTexels file = read_texture_texels(path);
  Texels t;
  t.width = file.width;
  t.height = file.height;
  t.channels = file.channels;
  t.srgb = file.srgb;
  t.alpha_channel = file.alpha_channel;
  t.data = std::move(file.data);
  return t;
}

// The alpha channel the renderer reads (render::SurfaceTexture::alpha).
int alpha_channel(const Texels& t) {
  if (t.alpha_channel >= 0) return t.alpha_channel;
  return t.channels == 2 || t.channels == 4 ? t.channels - 1 : 0;
}

float srgb_to_linear(float c) {
  c = std::clamp(c, 0.f, 1.f);
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

struct Measure {
  float coverage = 1.f;
  stochastic::Color mean{1, 1, 1};
};

class TexelMask final : public stochastic::AlphaMask {
 public:
  TexelMask(Texels alpha, int channel, float cutoff)
      : alpha_(std::move(alpha)), channel_(channel), cutoff_(cutoff) {}
  bool keeps(float u, float v) const override {
    return !(alpha_.bilinear(u, 1.f - v, channel_) < cutoff_);  // OBJ's v up, the image's t down
  }

 private:
  Texels alpha_;
  int channel_;
  float cutoff_;
};

}  // namespace

std::unique_ptr<stochastic::AlphaMask> card_alpha_mask(const render::SurfaceTexture& texture) {
  if (texture.alpha.empty()) return nullptr;
  Texels alpha = load(texture.alpha);
  const int channel = alpha_channel(alpha);
  return std::make_unique<TexelMask>(std::move(alpha), channel, texture.alpha_cutoff);
}

void measure_cards(stochastic::Aggregate& a, const render::SurfaceTexture& texture) {
  const size_t n = a.element_count();
  if (a.texcoords.empty() || texture.empty() || n == 0) return;
  Texels albedo, alpha;
  int alpha_c = 0;
  if (!texture.albedo.empty()) albedo = load(texture.albedo);
  if (!texture.alpha.empty()) {
    alpha = load(texture.alpha);
    alpha_c = alpha_channel(alpha);
  }
  const int albedo_rgb = albedo.channels >= 3 ? 3 : 1;
  // An RGBA albedo is premultiplied: its colour at a point is rgb / alpha, as the renderer
  // filters it (render/texture_sampler.cpp).
  const int albedo_alpha = albedo.channels == 4 ? 3 : -1;
  constexpr int kSplit = 16;                       // 256 centroid samples per triangle
  std::map<std::vector<float>, Measure> measured;  // by the element's texture coordinates
  a.coverage.assign(n, 1.f);
  a.texture_means.assign(n, {1, 1, 1});
  for (size_t e = 0; e < n; ++e) {
    const uint32_t v0 = a.vertex_offsets[e], v1 = a.vertex_offsets[e + 1];
    std::vector<float> key(a.texcoords.begin() + 2 * size_t{v0},
                           a.texcoords.begin() + 2 * size_t{v1});
    // The uv of each triangle corner as well: elements with the same texture coordinates but
    // other triangles would measure differently.
    for (uint32_t t = a.triangle_offsets[e]; t < a.triangle_offsets[e + 1]; ++t) {
      for (int k = 0; k < 3; ++k) key.push_back(static_cast<float>(a.indices[3 * t + k] - v0));
    }
    auto found = measured.find(key);
    if (found == measured.end()) {
      double area = 0, covered = 0, rgb[3] = {0, 0, 0};
      for (uint32_t t = a.triangle_offsets[e]; t < a.triangle_offsets[e + 1]; ++t) {
        const uint32_t* tri = &a.indices[3 * size_t{t}];
        const float* p[3];
        const float* uv[3];
        for (int k = 0; k < 3; ++k) {
          p[k] = &a.positions[3 * size_t{tri[k]}];
          uv[k] = &a.texcoords[2 * size_t{tri[k]}];
        }
        const double e1[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
        const double e2[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
        const double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2],
                     cz = e1[0] * e2[1] - e1[1] * e2[0];
        const double tri_area = 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
        const double w = tri_area / (kSplit * kSplit);
        area += tri_area;
        // The centroids of the kSplit^2 equal sub-triangles: kSplit(kSplit+1)/2 upright ones at
        // barycentrics ((i + 1/3), (j + 1/3)) / kSplit and the inverted ones at (i + 2/3, j + 2/3).
        for (int i = 0; i < kSplit; ++i) {
          for (int j = 0; i + j < kSplit; ++j) {
            for (int flip = 0; flip < 2; ++flip) {
              if (flip && i + j + 1 >= kSplit) continue;
              const float b1 = (i + (flip ? 2.f : 1.f) / 3.f) / kSplit;
              const float b2 = (j + (flip ? 2.f : 1.f) / 3.f) / kSplit;
              const float b0 = 1.f - b1 - b2;
              const float u = b0 * uv[0][0] + b1 * uv[1][0] + b2 * uv[2][0];
              const float v = b0 * uv[0][1] + b1 * uv[1][1] + b2 * uv[2][1];
              const float s = u, tt = 1.f - v;  // OBJ's v up, the image's t down
              if (!alpha.data.empty() && alpha.bilinear(s, tt, alpha_c) < texture.alpha_cutoff) {
                continue;
              }
              covered += w;
              float weight = 1.f;
              if (!albedo.data.empty() && albedo_alpha >= 0) {
                const float aa = albedo.bilinear(s, tt, albedo_alpha);
                weight = aa > 0.f ? 1.f / aa : 0.f;
              }
              for (int c = 0; c < 3; ++c) {
                float x = 1.f;
                if (!albedo.data.empty()) {
                  // Clamped as the renderer clamps its filtered albedo (a reflectance).
                  x = std::clamp(albedo.bilinear(s, tt, albedo_rgb == 3 ? c : 0) * weight, 0.f,
                                 1.f);
                  if (albedo.srgb) x = srgb_to_linear(x);
                }
                rgb[c] += w * x;
              }
            }
          }
        }
      }
      Measure m;
      m.coverage = area > 0 ? static_cast<float>(std::clamp(covered / area, 1e-6, 1.0)) : 1.f;
      if (covered > 0) {
        for (int c = 0; c < 3; ++c) m.mean[c] = static_cast<float>(rgb[c] / covered);
      }
      found = measured.emplace(std::move(key), m).first;
    }
    a.coverage[e] = found->second.coverage;
    a.texture_means[e] = found->second.mean;
    for (int c = 0; c < 3; ++c) a.colors[e][c] *= found->second.mean[c];
  }
}

// The most common texture of the components' faces (card_texture.h).
render::SurfaceTexture part_texture(const TriangleSoup& soup, const Classification& c,
                                    const std::vector<uint32_t>& components, const char* what,
                                    std::vector<std::string>& notes) {
  if (soup.group_textures.empty() || soup.face_groups.empty()) return {};
  std::vector<bool> wanted(c.components.size(), false);
  for (uint32_t id : components) wanted[id] = true;
  // (albedo, alpha, cutoff) -> faces
  std::map<std::tuple<std::string, std::string, float>, size_t> faces;
  size_t untextured = 0;
  for (size_t f = 0; f < soup.face_count(); ++f) {
    if (!wanted[c.face_component[f]]) continue;
    const uint32_t g = soup.face_groups[f];
    if (g >= soup.group_textures.size() || soup.group_textures[g].empty()) {
      ++untextured;
      continue;
    }
    const GroupTexture& t = soup.group_textures[g];
    ++faces[{t.albedo, t.alpha, t.alpha_cutoff}];
  }
  if (faces.empty()) return {};
  auto best = faces.begin();
  for (auto it = faces.begin(); it != faces.end(); ++it) {
    if (it->second > best->second) best = it;
  }
  if (faces.size() > 1 || untextured > 0) {
    notes.push_back(
        std::string(what) + " rendered with one texture ('" +
        (std::get<0>(best->first).empty() ? std::get<1>(best->first) : std::get<0>(best->first)) +
        "', on " + std::to_string(best->second) + " faces) of its " +
        std::to_string(faces.size() + (untextured > 0 ? 1 : 0)) + " materials");
  }
  render::SurfaceTexture t;
  t.albedo = std::get<0>(best->first);
  t.alpha = std::get<1>(best->first);
  t.alpha_cutoff = std::get<2>(best->first);
  return t;
}

std::string write_leaf_card_texture(const std::string& folder) {
  const std::filesystem::path path = std::filesystem::path(folder) / kLeafCardTextureName;
  if (std::filesystem::is_regular_file(path)) return path.string();
  const int size = 256;
  std::vector<float> rgba(4 * static_cast<size_t>(size) * size);
  // Albedo: 1 + 0.15 cos(veins) - 0.25 near the midrib, then scaled so that its mean over the
  // diamond is kLeafCardTextureMean (measured below on the texel centres the diamond covers);
  // its largest texel, 1.15 x 1.02 x the scale, stays below 1.
  std::vector<float> shade(static_cast<size_t>(size) * size), alpha(shade.size());
  double sum = 0, count = 0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const float u = (x + 0.5f) / size, v = 1.f - (y + 0.5f) / size;  // v up the leaf
      const float across = std::fabs(2.f * u - 1.f), along = std::fabs(2.f * v - 1.f);
      // Signed distance to the diamond's edge in texels (|x| + |y| = 1 in the unit square's
      // [-1, 1] coordinates, whose edge normal has length sqrt(2)).
      const float inside = (1.f - across - along) * 0.5f * size / std::sqrt(2.f);
      const size_t i = static_cast<size_t>(y) * size + x;
      alpha[i] = std::clamp(0.5f + inside, 0.f, 1.f);
      const float midrib = std::exp(-across * across * 400.f);
      const float veins = std::cos(40.f * (v - 0.6f * across));
      shade[i] = 1.f + 0.15f * veins - 0.25f * midrib;
      if (alpha[i] >= 0.5f) {
        sum += shade[i];
        ++count;
      }
    }
  }
  const float scale = static_cast<float>(kLeafCardTextureMean * count / sum);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const size_t i = static_cast<size_t>(y) * size + x;
      const float s = shade[i] * scale;
      // Premultiplied, as EXR stores colour with alpha.
      const float a = alpha[i];
      const float px[4] = {s * a, s * 1.02f * a, s * 0.97f * a, a};
      std::copy(px, px + 4, &rgba[4 * i]);
    }
  }
  // A temporary of this process's own, renamed into place: two processes writing the same
  // texture write the same bytes under the same name.
  const std::filesystem::path temporary =
      path.string() + ".tmp" + std::to_string(static_cast<long>(::getpid())) + ".exr";
  if (const std::string error = write_linear_rgba_half(temporary.string(), size, size, rgba);
      !error.empty()) {
    throw InputError(temporary.string() + ": cannot write the leaf card texture: " + error);
  }
  std::filesystem::rename(temporary, path);
  return path.string();
}

}  // namespace thicket::hybrid
