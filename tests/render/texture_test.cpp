// Textured, alpha-masked geometry (render/texture.h): a masked card covers exactly its alpha's
// shape for camera rays and for shadow rays, its albedo comes from the texture (sRGB decoded),
// and renders with textures stay bit-identical for any thread count and tile size.

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>

#include "render/renderer.h"
#include "test_scenes.h"

namespace thicket::render {
namespace {

constexpr float kPi = 3.14159265358979323846f;

// A folder of the test's own, removed at the end.
class TempFolder {
 public:
  TempFolder() {
    std::string pattern = ::testing::TempDir() + "/thicket_texture_XXXXXX";
    path_ = mkdtemp(pattern.data());
  }
  ~TempFolder() { std::filesystem::remove_all(path_); }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// The disk mask's radius in texture coordinates (uv units).
constexpr float kDiskRadius = 0.35f;

// An RGBA float texture of size x size texels: colour rgb, alpha a ramp one texel wide across the
// circle of radius kDiskRadius about the centre, alpha = clamp(0.5 + (R - r) / texel, 0, 1).
// Bilinear interpolation reproduces a linear ramp, so the alpha = 0.5 contour the renderer tests
// against is the circle r = R to within the ramp's curvature (about texel^2 / R, 1e-4 of R here):
// the covered area is pi R^2 in uv units, analytically.
std::string write_disk_texture(const std::string& path, int size, const Vec3f& rgb) {
  OIIO::ImageSpec spec(size, size, 4, OIIO::TypeDesc::FLOAT);
  spec.alpha_channel = 3;
  OIIO::ImageBuf buf(spec);
  const float texel = 1.f / static_cast<float>(size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const float s = (static_cast<float>(x) + 0.5f) * texel - 0.5f;
      const float t = (static_cast<float>(y) + 0.5f) * texel - 0.5f;
      const float r = std::sqrt(s * s + t * t);
      const float a = std::clamp(0.5f + (kDiskRadius - r) / texel, 0.f, 1.f);
      const float px[4] = {rgb[0], rgb[1], rgb[2], a};
      buf.setpixel(x, y, px);
    }
  }
  EXPECT_TRUE(buf.write(path)) << buf.geterror();
  return path;
}

// A square card [-h, h]^2 in the plane z = z (or, horizontal, y = z), uv (0,0)..(1,1).
template <class Mesh>
void add_card(Mesh& mesh, float h, float z, bool horizontal) {
  const uint32_t base = static_cast<uint32_t>(mesh.positions.size() / 3);
  const float corners[4][2] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  const float uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int k = 0; k < 4; ++k) {
    if (horizontal) {
      mesh.positions.insert(mesh.positions.end(), {corners[k][0], z, corners[k][1]});
    } else {
      mesh.positions.insert(mesh.positions.end(), {corners[k][0], corners[k][1], z});
    }
    mesh.texcoords.insert(mesh.texcoords.end(), {uv[k][0], uv[k][1]});
  }
  if constexpr (std::is_same_v<Mesh, QuadMesh>) {
    for (uint32_t i : {0u, 1u, 2u, 3u}) mesh.indices.push_back(base + i);
  } else {
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) mesh.indices.push_back(base + i);
  }
}

// A sun straight behind the camera of render_card_frame, and no sky: a card pixel is its
// albedo times E / pi.
Lighting sun_behind_camera() {
  Lighting lighting;
  lighting.sun_direction = {0.f, 0.f, 1.f};
  lighting.sky_radiance = {0.f, 0.f, 0.f};
  return lighting;
}

// `card` (add_card's, vertical at z = 0) filling a size x size frame seen from z = 5, under
// sun_behind_camera(), samples_per_axis^2 samples a pixel.
Image render_card_frame(const TriangleMesh& card, int size, int samples_per_axis) {
  Scene scene;
  scene.meshes.push_back(card);
  PinholeCamera camera;
  camera.eye = {0.f, 0.f, 5.f};
  camera.width = camera.height = size;
  camera.vertical_fov_degrees = 10.f;  // the card fills the frame: every pixel looks it up
  RenderSettings settings;
  settings.samples_per_axis = samples_per_axis;
  settings.sky_samples = 0;
  settings.progress = false;
  return render(scene, camera, sun_behind_camera(), settings);
}

// Pixels per world unit on a plane facing the camera at depth d.
float pixels_per_unit(const PinholeCamera& camera, float d) {
  const float focal = static_cast<float>(camera.height) /
                      (2.f * std::tan(0.5f * camera.vertical_fov_degrees * kPi / 180.f));
  return focal / d;
}

double sum(const std::vector<float>& v) {
  double s = 0;
  for (float x : v) s += x;
  return s;
}

// The tolerance of the coverage tests: the 1 %. What it must absorb is the pixel
// sampling of the disk's edge, 16 stratified samples per pixel over a ~1,200-pixel disk whose
// ~125 edge pixels each carry at most 1/16 of a pixel of error, with random signs: about
// 0.1 % expected; a mask that was ignored, blurred by mipmapping or tested at the wrong
// cutoff misses by 20 % or more (the card's square is 2.6x the disk, the mask's 0.25 and 0.75
// contours are 4 % apart in area).
constexpr double kCoverageTolerance = 0.01;

template <class Mesh>
void expect_disk_coverage(Scene& scene, const std::string& texture) {
  Mesh card;
  add_card(card, 1.f, 0.f, false);
  card.texture.albedo = texture;
  card.texture.alpha = texture;
  if constexpr (std::is_same_v<Mesh, QuadMesh>) {
    scene.quads.push_back(card);
  } else {
    scene.meshes.push_back(card);
  }
  PinholeCamera camera;
  camera.eye = {0.f, 0.f, 5.f};
  camera.width = camera.height = 96;
  RenderSettings settings;
  settings.samples_per_axis = 4;
  settings.progress = false;
  const Image image = render(scene, camera, Lighting{}, settings);
  // The card spans [-1, 1]^2 world for uv [0, 1]^2: the disk's world radius is 2 R.
  const double radius_px = 2.0 * kDiskRadius * pixels_per_unit(camera, 5.f);
  const double expected = kPi * radius_px * radius_px;
  std::printf("covered / analytic disk: %.5f\n", sum(image.alpha) / expected);
  EXPECT_NEAR(sum(image.alpha) / expected, 1.0, kCoverageTolerance)
      << "covered " << sum(image.alpha) << " pixels, the disk is " << expected;
}

TEST(Texture, AlphaMaskedTrianglesCoverExactlyTheMasksShape) {
  TempFolder folder;
  Scene scene;
  expect_disk_coverage<TriangleMesh>(
      scene, write_disk_texture(folder.file("disk.exr"), 256, {0.6f, 0.6f, 0.6f}));
}

TEST(Texture, AlphaMaskedQuadsCoverExactlyTheMasksShape) {
  TempFolder folder;
  Scene scene;
  expect_disk_coverage<QuadMesh>(
      scene, write_disk_texture(folder.file("disk.exr"), 256, {0.6f, 0.6f, 0.6f}));
}

// A card that only secondary rays see, above a floor, the sun straight above: the floor's shadow
// is the disk, projected straight down (the same size: parallel light).
TEST(Texture, AlphaMaskedCardCastsAShadowOfTheMasksShape) {
  TempFolder folder;
  const std::string texture = write_disk_texture(folder.file("disk.exr"), 256, {1, 1, 1});
  Scene scene;
  scene.meshes.push_back(testing::horizontal_quad(-4.f, 4.f, -4.f, 4.f, 0.f));
  scene.meshes.back().color = {0.5f, 0.5f, 0.5f};
  QuadMesh card;
  add_card(card, 1.f, 1.f, true);
  card.texture.alpha = texture;
  card.visibility.camera = false;
  scene.quads.push_back(card);
  const PinholeCamera camera = testing::looking_down(6.f, 96, 40.f);
  Lighting lighting;
  lighting.sun_direction = {0.f, 1.f, 0.f};
  lighting.sky_radiance = {0.f, 0.f, 0.f};
  RenderSettings settings;
  settings.samples_per_axis = 4;
  settings.sky_samples = 0;
  settings.progress = false;
  const Image image = render(scene, camera, lighting, settings);
  const double lit = 0.5 / kPi * lighting.sun_irradiance[0];
  double shadow = 0;
  for (size_t p = 0; p < image.alpha.size(); ++p) shadow += 1.0 - image.rgb[3 * p] / lit;
  const double radius_px = 2.0 * kDiskRadius * pixels_per_unit(camera, 6.f);
  const double expected = kPi * radius_px * radius_px;
  std::printf("shadowed / analytic disk: %.5f\n", shadow / expected);
  EXPECT_NEAR(shadow / expected, 1.0, kCoverageTolerance)
      << "shadowed " << shadow << " pixels, the disk is " << expected;
}

// An 8-bit sRGB texture's value 128 is linear 0.2158 (the sRGB curve), and it multiplies the
// mesh's colour: a card facing the sun, no sky, shows rho / pi * E.
TEST(Texture, AlbedoComesFromTheTextureDecodedFromSrgb) {
  TempFolder folder;
  const std::string path = folder.file("grey.png");
  {
    OIIO::ImageBuf buf(OIIO::ImageSpec(32, 32, 3, OIIO::TypeDesc::UINT8));
    const float v[3] = {128.f / 255.f, 128.f / 255.f, 128.f / 255.f};
    OIIO::ImageBufAlgo::fill(buf, v);
    ASSERT_TRUE(buf.write(path)) << buf.geterror();
  }
  TriangleMesh card;
  add_card(card, 1.f, 0.f, false);
  card.color = {1.f, 0.5f, 1.f};
  card.texture.albedo = path;
  const Image image = render_card_frame(card, 16, 1);
  const Lighting lighting = sun_behind_camera();
  const float c = 128.f / 255.f;
  const float linear = std::pow((c + 0.055f) / 1.055f, 2.4f);
  // 1e-4: float rounding of the lookup and the shading; an undecoded 0.502 or a missed
  // colour multiply is off by 0.1 or more.
  EXPECT_NEAR(image.rgb[0] * kPi / lighting.sun_irradiance[0], linear, 1e-4);
  EXPECT_NEAR(image.rgb[1] * kPi / lighting.sun_irradiance[1], 0.5f * linear, 1e-4);
}

// The linear RGB of a card textured with `path`, lit like AlbedoComesFromTheTextureDecodedFromSrgb.
float card_albedo(const std::string& path) {
  TriangleMesh card;
  add_card(card, 1.f, 0.f, false);
  card.color = {1.f, 1.f, 1.f};
  card.texture.albedo = path;
  return render_card_frame(card, 16, 1).rgb[0] * kPi / sun_behind_camera().sun_irradiance[0];
}

// A PNG with a gAMA chunk and no sRGB chunk, as painting tools write them, is tagged "Gamma2.2"
// by OpenImageIO, not "sRGB": it is still an 8-bit colour image, decoded like the sRGB one. A
// PNG tagged linear is not decoded.
TEST(Texture, GammaTaggedPngIsDecodedLikeSrgb) {
  TempFolder folder;
  auto write = [&](const std::string& name, const char* space) {
    OIIO::ImageSpec spec(32, 32, 3, OIIO::TypeDesc::UINT8);
    if (space) spec.attribute("oiio:ColorSpace", space);
    OIIO::ImageBuf buf(spec);
    const float v[3] = {128.f / 255.f, 128.f / 255.f, 128.f / 255.f};
    OIIO::ImageBufAlgo::fill(buf, v);
    EXPECT_TRUE(buf.write(folder.file(name))) << buf.geterror();
    return folder.file(name);
  };
  const std::string srgb = write("srgb.png", "sRGB");
  const std::string gamma = write("gamma.png", "Gamma2.2");
  const std::string linear = write("linear.png", "Linear");
  {  // the premise: the file reads back tagged otherwise than sRGB
    OIIO::ImageBuf read(gamma);
    ASSERT_TRUE(read.init_spec(gamma, 0, 0));
    const std::string space = read.spec().get_string_attribute("oiio:ColorSpace");
    ASSERT_FALSE(OIIO::Strutil::iequals(space, "sRGB")) << space;
    std::printf("a PNG with a gAMA chunk reads back as oiio:ColorSpace '%s'\n", space.c_str());
  }
  const float c = 128.f / 255.f;
  const float decoded = std::pow((c + 0.055f) / 1.055f, 2.4f);
  // 1e-4 as in AlbedoComesFromTheTextureDecodedFromSrgb; taken as linear it is 0.502.
  EXPECT_NEAR(card_albedo(srgb), decoded, 1e-4);
  EXPECT_NEAR(card_albedo(gamma), decoded, 1e-4);
  EXPECT_NEAR(card_albedo(linear), c, 1e-4);
}

TEST(Texture, MissingTextureIsAnErrorNamingTheFile) {
  Scene scene;
  QuadMesh card;
  add_card(card, 1.f, 0.f, false);
  card.texture.alpha = "/nonexistent/leaf.png";
  scene.quads.push_back(card);
  PinholeCamera camera;
  camera.width = camera.height = 4;
  RenderSettings settings;
  settings.progress = false;
  try {
    render(scene, camera, Lighting{}, settings);
    FAIL() << "rendered a missing texture";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/leaf.png"), std::string::npos) << e.what();
  }
}

// A PNG whose header reads but whose pixels stop half way (a copy cut short): every lookup into
// it fails. The render must fail naming the file, not show black albedo or, for a mask, a
// surface that is all holes.
std::string write_truncated_png(const std::string& path) {
  OIIO::ImageBuf buf(OIIO::ImageSpec(64, 64, 4, OIIO::TypeDesc::UINT8));
  std::mt19937 rng(3);  // noise, so that the pixels fill most of the file
  std::uniform_real_distribution<float> value(0.f, 1.f);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const float px[4] = {value(rng), value(rng), value(rng), 1.f};
      buf.setpixel(x, y, px);
    }
  }
  EXPECT_TRUE(buf.write(path)) << buf.geterror();
  const auto size = std::filesystem::file_size(path);
  EXPECT_GT(size, 8000u);
  std::filesystem::resize_file(path, size / 2);
  return path;
}

TEST(Texture, TextureWhosePixelsCannotBeReadFailsTheRender) {
  TempFolder folder;
  for (const bool albedo : {true, false}) {
    SCOPED_TRACE(albedo ? "albedo" : "alpha");
    const std::string path =
        write_truncated_png(folder.file(albedo ? "albedo_cut.png" : "alpha_cut.png"));
    TriangleMesh card;
    add_card(card, 1.f, 0.f, false);
    (albedo ? card.texture.albedo : card.texture.alpha) = path;
    try {
      render_card_frame(card, 16, 1);
      FAIL() << "rendered a texture whose pixels cannot be read";
    } catch (const TextureError& e) {
      std::printf("%s\n", e.what());
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

// A float EXR albedo with NaN, infinite, negative and huge texels, RGB and RGBA (where a texel
// of all but zero alpha divides its colour by that alpha): no pixel is non-finite, negative or
// brighter than a white card (rho = 1: E / pi, the sun facing the card, no sky).
TEST(Texture, NonFiniteTexelsNeverReachThePixels) {
  TempFolder folder;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (const int channels : {3, 4}) {
    SCOPED_TRACE(channels);
    const std::string path = folder.file("bad" + std::to_string(channels) + ".exr");
    {
      OIIO::ImageSpec spec(16, 16, channels, OIIO::TypeDesc::FLOAT);
      if (channels == 4) spec.alpha_channel = 3;
      OIIO::ImageBuf buf(spec);
      const float values[] = {nan, inf, -inf, -2.f, 1e30f, 0.5f};
      for (int y = 0; y < 16; ++y) {
        for (int x = 0; x < 16; ++x) {
          const float v = values[(x + 3 * y) % 6];
          const float alpha[] = {1.f, nan, 1e-30f, inf, 0.5f};
          const float px[4] = {v, 0.5f, values[(x + y) % 6], alpha[(2 * x + y) % 5]};
          buf.setpixel(x, y, px);
        }
      }
      ASSERT_TRUE(buf.write(path)) << buf.geterror();
    }
    TriangleMesh card;
    add_card(card, 1.f, 0.f, false);
    card.texture.albedo = path;
    const Image image = render_card_frame(card, 32, 2);
    const Lighting lighting = sun_behind_camera();
    size_t bad = 0;
    for (size_t i = 0; i < image.rgb.size(); ++i) {
      const float white = lighting.sun_irradiance[i % 3] / kPi;
      // 1e-5 relative: float rounding of the shading of a white card.
      if (!std::isfinite(image.rgb[i]) || image.rgb[i] < 0.f ||
          image.rgb[i] > white * (1.f + 1e-5f)) {
        ++bad;
      }
    }
    EXPECT_EQ(bad, 0u) << "e.g. pixel 0: " << image.rgb[0] << " " << image.rgb[1] << " "
                       << image.rgb[2];
  }
}

bool identical(const Image& a, const Image& b) {
  auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0;
  };
  return same(a.rgb, b.rgb) && same(a.alpha, b.alpha) && same(a.depth, b.depth);
}

// Many overlapping masked cards of a patterned texture (mipmapped lookups at many footprints),
// with shadows and sky rays through their holes: the same bits on 1 and 2 threads and any tile
// size, and different from the untextured render (so the textures were used).
TEST(Texture, BitIdenticalForAnyThreadCountWithTextures) {
  TempFolder folder;
  const std::string path = folder.file("pattern.exr");
  {
    const int size = 128;
    OIIO::ImageSpec spec(size, size, 4, OIIO::TypeDesc::HALF);
    spec.alpha_channel = 3;
    OIIO::ImageBuf buf(spec);
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        const float s = (x + 0.5f) / size - 0.5f, t = (y + 0.5f) / size - 0.5f;
        const float px[4] = {((x / 8 + y / 8) % 2) ? 0.9f : 0.1f, 0.5f + 0.4f * s, 0.3f,
                             s * s + t * t < 0.2f ? 1.f : 0.f};
        buf.setpixel(x, y, px);
      }
    }
    ASSERT_TRUE(buf.write(path));
  }
  Scene scene;
  scene.meshes.push_back(testing::horizontal_quad(-10.f, 10.f, -10.f, 10.f, -1.5f));
  QuadMesh cards;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> pos(-1.5f, 1.5f), off(-0.5f, 0.5f);
  for (int c = 0; c < 60; ++c) {
    const float cx = pos(rng), cy = pos(rng), cz = pos(rng);
    const uint32_t base = static_cast<uint32_t>(cards.positions.size() / 3);
    const float uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    const Vec3f a{off(rng), off(rng), off(rng)}, b{off(rng), off(rng), off(rng)};
    for (int k = 0; k < 4; ++k) {
      const float sa = (k == 1 || k == 2) ? 1.f : -1.f, sb = k >= 2 ? 1.f : -1.f;
      for (int i = 0; i < 3; ++i)
        cards.positions.push_back((i == 0 ? cx : i == 1 ? cy : cz) + sa * a[i] + sb * b[i]);
      cards.texcoords.insert(cards.texcoords.end(), {uv[k][0], uv[k][1]});
      cards.indices.push_back(base + static_cast<uint32_t>(k));
    }
  }
  Scene untextured = scene;
  untextured.quads.push_back(cards);
  cards.texture.albedo = cards.texture.alpha = path;
  scene.quads.push_back(cards);
  PinholeCamera camera;
  camera.eye = {0.5f, 1.f, 6.f};
  camera.width = 45;
  camera.height = 37;
  RenderSettings settings;
  settings.samples_per_axis = 3;
  settings.sky_samples = 2;
  settings.progress = false;
  settings.threads = 1;
  const Image one = render(scene, camera, Lighting{}, settings);
  settings.threads = 2;
  settings.tile_size = 7;
  const Image two = render(scene, camera, Lighting{}, settings);
  EXPECT_TRUE(identical(one, two));
  const Image plain = render(untextured, camera, Lighting{}, settings);
  EXPECT_FALSE(identical(one, plain));
  EXPECT_LT(sum(one.alpha), sum(plain.alpha));  // the holes let the sky through
}

}  // namespace
}  // namespace thicket::render
