#pragma once
// A fixture for end-to-end tests of the drlf binary: each test suite runs drlf in its own
// temporary folder, which holds the tiny built-in sample `tiny` (4x4 views of 80x60) made once.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "drlf/testing/testing.h"

namespace drlf::testing {

// Derived: the fixture itself, so that every suite has its own folder.
template <typename Derived>
class CliFixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const CommandResult r = Run("-q synth -o tiny --rows 4 --cols 4 --size 80x60 --supersample 1");
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::filesystem::path Path(const std::string& name) { return dir_->path() / name; }
  // Runs drlf with args (a shell word list) in the suite's folder, without stdin.
  static CommandResult Run(const std::string& args) {
    return RunCommand(dir_->path(), DRLF_CLI_BINARY, args);
  }
  inline static TempDir* dir_ = nullptr;
};

}  // namespace drlf::testing
