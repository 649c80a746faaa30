// thicket-simplify (hybrid/lean/), which the launcher runs for `thicket simplify`: it loads none
// of OpenImageIO's libraries, writes what thicket-engine writes, and hands the engine what it
// does not do itself (textures, scenes, help and usage errors) with the same result.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../run_thicket.h"

namespace {

using thicket::test::Outcome;
using thicket::test::run_command;

std::string beside_launcher(const std::string& program) {
  return (std::filesystem::path(THICKET_EXECUTABLE).parent_path() / program).string();
}

std::string temp(const std::string& name) {
  return testing::TempDir() + "/simplify_engine_" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" + name;
}

using thicket::test::contents;

// A bumpy closed surface, a 60 x 40 grid on a torus (4,800 faces), as OFF.
void write_torus(const std::string& path) {
  std::ofstream out(path);
  const int nu = 60, nv = 40;
  out << "OFF\n" << nu * nv << " " << 2 * nu * nv << " 0\n";
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      const double r = 0.4 + 0.03 * std::sin(5 * u) * std::cos(3 * v);
      out << (1 + r * std::cos(v)) * std::cos(u) << " " << (1 + r * std::cos(v)) * std::sin(u)
          << " " << r * std::sin(v) << "\n";
    }
  auto at = [&](int i, int j) { return (i % nu) * nv + (j % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      out << "3 " << at(i, j) << " " << at(i + 1, j) << " " << at(i + 1, j + 1) << "\n";
      out << "3 " << at(i, j) << " " << at(i + 1, j + 1) << " " << at(i, j + 1) << "\n";
    }
}

TEST(SimplifyEngine, LinksNoneOfOpenImageIOsLibraries) {
  const Outcome libraries = run_command("ldd " + beside_launcher("thicket-simplify"));
  ASSERT_EQ(libraries.code, 0) << libraries.output;
  EXPECT_EQ(libraries.output.find("libOpenImageIO"), std::string::npos) << libraries.output;
  EXPECT_EQ(libraries.output.find("libembree"), std::string::npos) << libraries.output;
  // The engine does link it: the check above is not vacuous.
  const Outcome engine = run_command("ldd " + beside_launcher("thicket-engine"));
  EXPECT_NE(engine.output.find("libOpenImageIO"), std::string::npos) << engine.output;
}

// The same command through the launcher (thicket-simplify) and through the engine.
void expect_same(const std::string& arguments, const std::string& out_a, const std::string& out_b) {
  const Outcome a = run_command(std::string(THICKET_EXECUTABLE) + " simplify " + arguments +
                                (out_a.empty() ? "" : " -o " + out_a));
  const Outcome b = run_command(beside_launcher("thicket-engine") + " simplify " + arguments +
                                (out_b.empty() ? "" : " -o " + out_b));
  EXPECT_EQ(a.code, b.code) << a.output << "\n---\n" << b.output;
  std::string said = a.output, engine_said = b.output;
  if (!out_a.empty()) {
    // The messages name the output file, which differs.
    for (size_t at; (at = said.find(out_a)) != std::string::npos;) said.replace(at, out_a.size(), "OUT");
    for (size_t at; (at = engine_said.find(out_b)) != std::string::npos;)
      engine_said.replace(at, out_b.size(), "OUT");
  }
  EXPECT_EQ(said, engine_said);
  if (!out_a.empty() && a.code == 0) {
    EXPECT_FALSE(contents(out_a).empty());
    EXPECT_TRUE(contents(out_a) == contents(out_b)) << arguments << " -o " << out_a;
  }
}

// Output files of the same name (a glTF names its mesh after the file) in two folders.
struct TwoFolders {
  std::string lean = temp("lean"), engine = temp("engine");
  TwoFolders() {
    std::filesystem::create_directories(lean);
    std::filesystem::create_directories(engine);
  }
  ~TwoFolders() {
    std::filesystem::remove_all(lean);
    std::filesystem::remove_all(engine);
  }
};

TEST(SimplifyEngine, WritesWhatTheEngineWrites) {
  write_torus(temp("torus.off"));
  const TwoFolders out;
  for (const std::string flags : {"--faces 480", "--faces 60", "--error 0.01"}) {
    for (const std::string ext : {".ply", ".obj", ".glb"}) {
      expect_same(temp("torus.off") + " " + flags + " --no-cache", out.lean + "/torus" + ext,
                  out.engine + "/torus" + ext);
    }
  }
}

TEST(SimplifyEngine, HandsHelpAndUsageErrorsToTheEngine) {
  write_torus(temp("torus.off"));
  expect_same("--help", "", "");
  expect_same(temp("torus.off") + " --fcaes 10", temp("a.ply"), temp("b.ply"));  // exit 2
  expect_same(temp("torus.off") + " --faces 0", temp("a.ply"), temp("b.ply"));
  expect_same(temp("missing.off"), temp("a.ply"), temp("b.ply"));
}

// Cards (loose quads whose material has an alpha mask): their texture is read at import, which
// thicket-simplify leaves to the engine, with the same output.
TEST(SimplifyEngine, HandsTexturedCardsToTheEngine) {
  const std::filesystem::path folder = temp("cards");
  std::filesystem::create_directories(folder);
  {
    const int size = 32;
    OIIO::ImageSpec spec(size, size, 4, OIIO::TypeDesc::UINT8);
    spec.alpha_channel = 3;
    OIIO::ImageBuf buf(spec);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const float r = std::hypot((x + 0.5f) / size - 0.5f, (y + 0.5f) / size - 0.5f);
        const float px[4] = {0.2f, 0.8f, 0.3f, r < 0.4f ? 1.f : 0.f};
        buf.setpixel(x, y, px);
      }
    ASSERT_TRUE(buf.write((folder / "leaf.png").string())) << buf.geterror();
  }
  std::ofstream(folder / "cards.mtl") << "newmtl leaf\nKd 1 1 1\nmap_Kd leaf.png\nmap_d leaf.png\n";
  std::ofstream obj(folder / "cards.obj");
  obj << "mtllib cards.mtl\nusemtl leaf\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";
  const int n = 300;
  for (int e = 0; e < n; ++e) {
    const double x = e % 20, z = e / 20, y = 0.1 * (e % 7);
    obj << "v " << x << " " << y << " " << z << "\nv " << x + 0.3 << " " << y << " " << z
        << "\nv " << x + 0.3 << " " << y + 0.3 << " " << z << "\nv " << x << " " << y + 0.3
        << " " << z << "\n";
  }
  for (int e = 0; e < n; ++e) {
    const int v = 4 * e + 1;
    obj << "f " << v << "/1 " << v + 1 << "/2 " << v + 2 << "/3\nf " << v << "/1 " << v + 2
        << "/3 " << v + 3 << "/4\n";
  }
  obj.close();
  const TwoFolders out;
  expect_same((folder / "cards.obj").string() + " --lambda 0.5 --no-cache", out.lean + "/cards.glb",
              out.engine + "/cards.glb");
  std::filesystem::remove_all(folder);
}

}  // namespace
