#include "drlf/testing/testing.h"

#include <unistd.h>

#include <sys/wait.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "drlf/image/image_io.h"

namespace drlf::testing {
namespace fs = std::filesystem;

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  path_ = fs::temp_directory_path() /
          ("drlf-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::optional<fs::path> SharedData(const std::string& name) {
  std::vector<fs::path> roots;
  if (const char* env = std::getenv("DRLF_DATA_DIR")) roots.emplace_back(env);
  roots.emplace_back(fs::path("..") / "shared" / "data");
  for (const auto& r : roots) {
    std::error_code ec;
    if (fs::is_directory(r / name, ec)) return r / name;
  }
  return std::nullopt;
}

bool Required(const char* env_var) {
  const char* v = std::getenv(env_var);
  return v != nullptr && *v != '\0' && std::string(v) != "0";
}

std::string ReadTextFile(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

CommandResult RunCommand(const fs::path& cwd, const std::string& binary, const std::string& args) {
  const TempDir capture;  // stdout and stderr go beside, not into, the folder under test
  const fs::path out = capture.path() / "stdout.txt", err = capture.path() / "stderr.txt";
  const std::string cmd = "cd '" + cwd.string() + "' && '" + binary + "' " + args + " >'" +
                          out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int raw = std::system(cmd.c_str());
  CommandResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = ReadTextFile(out);
  r.err = ReadTextFile(err);
  return r;
}

namespace {

// Calls f(difference) for every code of two same-sized 8-bit image files; false if sizes differ.
template <typename F>
bool ForEachCodeDifference(const fs::path& a, const fs::path& b, F&& f) {
  const Image x = ReadImage(a), y = ReadImage(b);
  EXPECT_EQ(x.size_bytes(), y.size_bytes()) << a << " vs " << b;
  if (x.size_bytes() != y.size_bytes()) return false;
  const auto* p = x.data<uint8_t>();
  const auto* q = y.data<uint8_t>();
  for (size_t i = 0; i < x.size_bytes(); ++i)
    f(std::abs(static_cast<int>(p[i]) - static_cast<int>(q[i])));
  return true;
}

}  // namespace

int MaxCodeDifference(const fs::path& a, const fs::path& b) {
  int m = 0;
  return ForEachCodeDifference(a, b, [&](int d) { m = std::max(m, d); }) ? m : 255;
}

double FractionOfCodesOff(const fs::path& a, const fs::path& b, int codes) {
  size_t off = 0, all = 0;
  if (!ForEachCodeDifference(a, b, [&](int d) {
        ++all;
        off += d > codes ? 1 : 0;
      }))
    return 1.0;
  return all ? static_cast<double>(off) / all : 0.0;
}

}  // namespace drlf::testing
