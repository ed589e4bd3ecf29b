#pragma once
// Helpers shared by the tests: a self-deleting temporary folder and the shared data path.

#include <filesystem>
#include <optional>
#include <string>

namespace drlf::testing {

// A fresh folder under the system temp dir, removed with everything in it on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The folder of a shared real data set (../shared/data/<name>, or $DRLF_DATA_DIR/<name>), or
// nullopt when it is absent; tests then GTEST_SKIP() with a message naming it.
std::optional<std::filesystem::path> SharedData(const std::string& name);

// What a command run by RunCommand did: its exit status (-1 if it did not exit) and its output.
struct CommandResult {
  int status = -1;
  std::string out, err;
};

// Runs `binary args` (args: a shell word list) in the folder cwd with no stdin, and returns its
// exit status, stdout and stderr. Leaves nothing behind in cwd.
CommandResult RunCommand(const std::filesystem::path& cwd, const std::string& binary,
                         const std::string& args);

// The whole content of a file ("" when it cannot be read).
std::string ReadTextFile(const std::filesystem::path& path);

// Largest difference between the 8-bit codes of two image files (e.g. two renderers' PNGs). Fails
// the current test (and returns 255) when their sizes differ.
int MaxCodeDifference(const std::filesystem::path& a, const std::filesystem::path& b);
// Fraction of the 8-bit codes (pixels x channels) of two same-sized image files that differ by
// more than `codes`; 1 (and a failure) when their sizes differ.
double FractionOfCodesOff(const std::filesystem::path& a, const std::filesystem::path& b,
                          int codes);

// Whether the environment demands a test's prerequisite instead of letting the test skip: CI
// (.ci/run) sets DRLF_REQUIRE_DATA=1 (the shared data sets are there), DRLF_REQUIRE_GL=1 (Mesa
// gives an EGL context and Xvfb a window) and DRLF_REQUIRE_TOOLS=1 (ffmpeg, chromium, ... from
// scripts/setup.sh). Any value but "" and "0" demands.
bool Required(const char* env_var);

}  // namespace drlf::testing

// Skips the current test with the streamed message, or fails it when env_var demands the
// prerequisite (a CI that cannot skip its proof).
#define DRLF_SKIP_OR_FAIL(env_var, message)                       \
  do {                                                            \
    if (::drlf::testing::Required(env_var)) {                     \
      GTEST_FAIL() << message << " (and " env_var " demands it)"; \
    } else {                                                      \
      GTEST_SKIP() << message;                                    \
    }                                                             \
  } while (0)

// Skips (or, under DRLF_REQUIRE_DATA, fails) the current test when the shared data set is absent.
#define DRLF_REQUIRE_SHARED_DATA(var, name)                                           \
  const auto var##_opt = ::drlf::testing::SharedData(name);                           \
  if (!var##_opt)                                                                     \
    DRLF_SKIP_OR_FAIL("DRLF_REQUIRE_DATA",                                            \
                      "shared data set '" << name << "' not found (../shared/data)"); \
  const std::filesystem::path var = *var##_opt
