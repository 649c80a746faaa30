// Image files: exact EXR round trips, PNG within its quantisation, and failed writes that leave
// nothing behind.

#include "render/image_io.h"

#include <OpenImageIO/color.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>

namespace thicket::render {
namespace {

namespace fs = std::filesystem;

class ImageIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("thicket_image_io_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Everything in the test folder, so leftover temporary files show up.
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

Image random_image(int width, int height, float lo, float hi, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(lo, hi);
  Image image;
  image.width = width;
  image.height = height;
  const size_t pixels = static_cast<size_t>(width) * height;
  for (size_t i = 0; i < 3 * pixels; ++i) image.rgb.push_back(u(rng));
  for (size_t i = 0; i < pixels; ++i) {
    image.alpha.push_back(std::abs(u(rng)));
    image.depth.push_back(i % 5 == 0 ? std::numeric_limits<float>::infinity() : 1e3f * u(rng));
    image.object_id.push_back(i % 7 == 0 ? kNoObject : static_cast<uint32_t>(rng()));
  }
  return image;
}

std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

TEST_F(ImageIo, ExrRoundTripIsExact) {
  // Values well outside [0, 1], negative, infinite depth and ids above 2^24 (which a float
  // channel would round): all must come back bit for bit.
  const Image image = random_image(13, 7, -50.f, 50.f, 1);
  write_image(path("a.exr"), image);
  const Image back = read_image(path("a.exr"));
  EXPECT_EQ(back.width, 13);
  EXPECT_EQ(back.height, 7);
  EXPECT_TRUE(same_bits(back.rgb, image.rgb));
  EXPECT_TRUE(same_bits(back.alpha, image.alpha));
  EXPECT_TRUE(same_bits(back.depth, image.depth));
  EXPECT_TRUE(same_bits(back.object_id, image.object_id));
  EXPECT_EQ(entries(), std::vector<std::string>{"a.exr"});  // no temporary left

  // Optional channels stay optional.
  Image rgb_only = image;
  rgb_only.alpha.clear();
  rgb_only.depth.clear();
  rgb_only.object_id.clear();
  write_image(path("b.exr"), rgb_only);
  const Image back_rgb = read_image(path("b.exr"));
  EXPECT_TRUE(same_bits(back_rgb.rgb, image.rgb));
  EXPECT_TRUE(back_rgb.alpha.empty());
  EXPECT_TRUE(back_rgb.depth.empty());
  EXPECT_TRUE(back_rgb.object_id.empty());
}

// A tile of a frame keeps its place (OpenEXR's data window in the display window) and its pixels;
// only EXR records the place, so another format refuses a tile instead of dropping the offset.
TEST_F(ImageIo, TileKeepsItsPlaceInTheFrame) {
  Image tile = random_image(13, 7, -2.f, 2.f, 3);
  tile.x = 5;
  tile.y = 16;
  tile.full_width = 20;
  tile.full_height = 30;
  ASSERT_TRUE(is_part_of_frame(tile));
  write_image(path("t.exr"), tile);
  const Image back = read_image(path("t.exr"));
  EXPECT_EQ(back.width, 13);
  EXPECT_EQ(back.height, 7);
  EXPECT_EQ(back.x, 5);
  EXPECT_EQ(back.y, 16);
  EXPECT_EQ(back.full_width, 20);
  EXPECT_EQ(back.full_height, 30);
  EXPECT_TRUE(same_bits(back.rgb, tile.rgb));
  EXPECT_TRUE(same_bits(back.object_id, tile.object_id));
  EXPECT_THROW(write_image(path("t.png"), tile), std::invalid_argument);
  EXPECT_FALSE(fs::exists(path("t.png")));
  // A whole frame reads back as one: at (0, 0), its own size.
  write_image(path("w.exr"), random_image(4, 3, 0.f, 1.f, 4));
  const Image whole = read_image(path("w.exr"));
  EXPECT_FALSE(is_part_of_frame(whole));
  EXPECT_EQ(whole.full_width, 4);
  EXPECT_EQ(whole.full_height, 3);
}

// 8-bit sRGB quantises to within half a code value in the encoded space; decoded back to linear
// the error depends on the curve's slope, so compare in the encoded space.
// The same image gives the same EXR file, byte for byte, whenever it is written: no time stamp
// (OpenImageIO adds a DateTime attribute unless told not to), so renders can be compared as files.
TEST_F(ImageIo, ExrFilesCarryNoTimeStamp) {
  const Image image = random_image(5, 4, 0.f, 1.f, 2);
  write_image(path("a.exr"), image);
  EXPECT_EQ(contents(path("a.exr")).find("DateTime"), std::string::npos);
}

TEST_F(ImageIo, PngRoundTripWithinQuantisation) {
  Image image = random_image(17, 9, 0.f, 1.f, 2);
  image.rgb[0] = 0.5f;  // encodes to 0.7354 = code 187.5
  image.rgb[1] = 2.f;   // clamped to 1
  image.rgb[2] = -1.f;  // clamped to 0
  write_image(path("a.png"), image);
  const Image back = read_image(path("a.png"));
  ASSERT_EQ(back.rgb.size(), image.rgb.size());
  EXPECT_TRUE(back.alpha.empty());  // PNGs are written as RGB
  for (size_t i = 3; i < image.rgb.size(); ++i) {
    const float encoded = OIIO::linear_to_sRGB(image.rgb[i]);
    const float encoded_back = OIIO::linear_to_sRGB(back.rgb[i]);
    ASSERT_NEAR(encoded_back, encoded, 0.5f / 255.f + 1e-5f) << i;
    ASSERT_NEAR(back.rgb[i], image.rgb[i], 1.f / 255.f * 1.2f) << i;  // slope <= 2.27 at 1
  }
  // Codes 187 and 188 decode to 0.4969 and 0.5029; skipping the curve on write would read 0.216.
  EXPECT_NEAR(back.rgb[0], 0.5f, 0.004f);
  EXPECT_EQ(back.rgb[1], 1.f);
  EXPECT_EQ(back.rgb[2], 0.f);
}

TEST_F(ImageIo, UnwritablePathThrowsAndLeavesNoFile) {
  const Image image = random_image(4, 4, 0.f, 1.f, 3);
  const std::string missing_dir = path("no/such/dir/a.exr");
  try {
    write_image(missing_dir, image);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing_dir), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(missing_dir));
  // /proc refuses new files even to root, where permission bits would not.
  EXPECT_THROW(write_image("/proc/thicket_image_io_test.png", image), std::runtime_error);
  EXPECT_FALSE(fs::exists("/proc/thicket_image_io_test.png"));
  EXPECT_TRUE(entries().empty());
}

TEST_F(ImageIo, FailedWriteLeavesExistingFileIntact) {
  const std::string target = path("a.tga");
  { std::ofstream(target) << "previous contents"; }
  // TGA cannot store images wider than 65535 pixels: OIIO's writer refuses to open it.
  Image wide;
  wide.width = 70000;
  wide.height = 1;
  wide.rgb.assign(3 * 70000, 0.5f);
  EXPECT_THROW(write_image(target, wide), std::runtime_error);
  EXPECT_EQ(contents(target), "previous contents");
  EXPECT_EQ(entries(), std::vector<std::string>{"a.tga"});

  // The rename itself failing (the target is a directory) removes the temporary too.
  const std::string dir_target = path("d.exr");
  fs::create_directories(fs::path(dir_target) / "keep");
  EXPECT_THROW(write_image(dir_target, random_image(2, 2, 0.f, 1.f, 4)), std::runtime_error);
  EXPECT_TRUE(fs::exists(fs::path(dir_target) / "keep"));
  EXPECT_EQ(entries(), (std::vector<std::string>{"a.tga", "d.exr"}));

  // Inconsistent images are refused before any file is touched.
  Image bad = random_image(2, 2, 0.f, 1.f, 5);
  bad.rgb.pop_back();
  EXPECT_THROW(write_image(target, bad), std::invalid_argument);
  EXPECT_EQ(contents(target), "previous contents");
}

TEST_F(ImageIo, SuccessfulWriteReplacesExistingFile) {
  const std::string target = path("a.exr");
  { std::ofstream(target) << "previous contents"; }
  const Image image = random_image(3, 2, 0.f, 1.f, 6);
  write_image(target, image);
  EXPECT_TRUE(same_bits(read_image(target).rgb, image.rgb));
  EXPECT_EQ(entries(), std::vector<std::string>{"a.exr"});
}

TEST_F(ImageIo, ReadingAMissingFileNamesIt) {
  const std::string missing = path("missing.exr");
  try {
    read_image(missing);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace thicket::render
