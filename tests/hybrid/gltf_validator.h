// Khronos' glTF-Validator on a file thicket wrote: scripts/gltf-validate installs it (npm package
// gltf-validator) into the build tree when missing. A validator that cannot be installed or run
// fails the test: every glTF the suite writes must be validated, never silently skipped.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "run_thicket.h"

namespace thicket::test {

// The validator's report on `path`; fails the calling test (non-fatally) unless it has no errors.
inline void expect_valid_gltf(const std::string& path) {
  const Outcome r = run_command("env THICKET_TOOLS_DIR=" + std::string(THICKET_TOOLS_DIR) + " " +
                                THICKET_SOURCE_DIR + "/scripts/gltf-validate " + path);
  ASSERT_NE(r.code, 2) << "glTF-Validator could not be installed or run:\n" << r.output;
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(r.output.rfind("0 errors", 0) == 0 ||
              r.output.find("\n0 errors") != std::string::npos)
      << r.output;
}

}  // namespace thicket::test
