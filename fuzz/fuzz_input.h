#pragma once
// Shared by the libFuzzer targets (fuzz/README.md). drlf's parsers read files, so each input is
// written to a file of the name the parser expects, in a private folder (in /dev/shm when there
// is one, so the disk is not touched millions of times).
//
// The contract every target checks: whatever the bytes, a parser either succeeds or throws
// drlf::InputError (the one-line message the CLI prints). Any other exception escapes the target
// and libFuzzer reports it as a crash, as it does for a sanitizer error, an abort or a hang.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <spdlog/spdlog.h>
#include "drlf/util/error.h"

namespace drlf::fuzz {

// The process's scratch folder, made on first use and removed at exit.
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    std::error_code ec;
    std::filesystem::path root = std::filesystem::is_directory("/dev/shm", ec)
                                     ? std::filesystem::path("/dev/shm")
                                     : std::filesystem::temp_directory_path();
    std::filesystem::path d = root / ("drlf-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    // Quiet: the parsers' warnings (unknown keys, ...) would flood libFuzzer's output.
    spdlog::set_level(spdlog::level::off);
    std::atexit([] {
      std::error_code e;
      std::filesystem::remove_all(ScratchDir(), e);
    });
    return d;
  }();
  return dir;
}

// Writes the input to ScratchDir()/name and returns that path.
inline std::filesystem::path WriteInput(const std::string& name, const uint8_t* data, size_t size) {
  const std::filesystem::path p = ScratchDir() / name;
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p;
}

inline std::string_view AsText(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs f; an InputError is the expected refusal of bad input. Anything else propagates.
template <typename F>
void ExpectSuccessOrInputError(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  }
}

}  // namespace drlf::fuzz
