// Runs every file of tests/corpus through the CLI: each must give exit code 2, a message that
// names the file and says what is wrong (tests/corpus/expected.json), and write no output.
#include <gtest/gtest.h>

#include "../run_thicket.h"
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace {


std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) {
    s.replace(at, from.size(), to);
  }
  return s;
}

TEST(BadInputCorpus, EveryFileIsRejectedWithExitTwoAndAMessage) {
  const std::string corpus = THICKET_SOURCE_DIR "/tests/corpus";
  const auto manifest = nlohmann::json::parse(std::ifstream(corpus + "/expected.json"));
  ASSERT_GE(manifest["cases"].size(), 25u);
  size_t covered = 0;
  for (const auto& c : manifest["cases"]) {
    const std::string file = corpus + "/" + c["file"].get<std::string>();
    const std::string out = testing::TempDir() + "/corpus-out-" + std::to_string(covered);
    std::filesystem::remove(out);
    std::filesystem::remove(out + ".ply");
    std::string arguments = replace_all(c["run"].get<std::string>(), "FILE", file);
    arguments = replace_all(arguments, "OUT", out + ".png");
    arguments = replace_all(arguments, "../corpus/", corpus + "/");
    const auto [code, output] = thicket::test::run_thicket(arguments);
    SCOPED_TRACE(arguments);
    EXPECT_EQ(code, 2) << output;
    // The message names the file (or the output path) and then says what is wrong.
    const std::string named = c.contains("names") ? c["names"].get<std::string>() : file;
    const size_t at = output.find(named);
    EXPECT_NE(at, std::string::npos) << output;
    EXPECT_NE(output.find(c["message"].get<std::string>(), at == std::string::npos ? 0 : at),
              std::string::npos)
        << output;
    EXPECT_FALSE(std::filesystem::exists(out + ".png"));  // nothing written on failure
    EXPECT_FALSE(std::filesystem::exists(out + ".ply"));
    ++covered;
  }
  // Every corpus file is exercised by at least one case.
  for (const auto& entry : std::filesystem::directory_iterator(corpus)) {
    const std::string name = entry.path().filename().string();
    if (name == "expected.json") continue;
    bool listed = false;
    for (const auto& c : manifest["cases"]) listed |= c["file"] == name;
    EXPECT_TRUE(listed) << name << " is in the corpus but not in expected.json";
  }
}

}  // namespace
