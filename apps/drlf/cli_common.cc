#include "cli_common.h"

#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>

#include "drlf/render/gl/gl_renderer.h"
#include "drlf/util/log.h"

namespace drlf::cli {

GlobalOptions& Globals() {
  static GlobalOptions g;
  return g;
}

// ---- Paths and outputs.

void RequireExists(const fs::path& path, const std::string& what) {
  std::error_code ec;
  if (!fs::exists(path, ec))
    ThrowInputError("{}: no such file or folder ({})", path.string(), what);
}

FolderPolicy OutputFolderPolicy() { return {Globals().force, ""}; }

WriteOptions OutputImageOptions() {
  WriteOptions w;
  w.overwrite = Globals().force;
  return w;
}

namespace {
volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void OnInterrupt(int) { g_interrupted = 1; }
}  // namespace

void CatchInterrupts() {
  std::signal(SIGINT, OnInterrupt);
  std::signal(SIGTERM, OnInterrupt);
}

bool Interrupted() { return g_interrupted != 0; }

// ---- Registering flags.

CLI::Option* AddLightFieldArgument(CLI::App* app, std::string* input, const std::string& help) {
  return app->add_option("LF", *input, help)->required();
}

CLI::Option* AddOutputOption(CLI::App* app, std::string* output, const std::string& help,
                             const std::string& type_name) {
  return app->add_option("-o,--output", *output, help)->type_name(type_name)->required();
}

CLI::Option* AddValueOption(CLI::App* app, const std::string& name, std::string* value,
                            const std::string& help, const std::string& type_name) {
  return app->add_option(name, *value, help)->type_name(type_name)->default_str(*value);
}

// ---- Loading.

void LoaderFlags::Add(CLI::App* app) {
  app->add_option("--format", format, "Light field format: " + LightFieldFormatNames())
      ->type_name("FMT")
      ->default_str("auto")
      ->group("Loading");
  app->add_option("--grid", grid,
                  "Grid shape ROWSxCOLS for plain grids whose file names do not say it")
      ->type_name("RxC")
      ->group("Loading");
  app->add_option("--pattern", pattern,
                  "Only files matching this glob, for plain grids (e.g. 'lowtoys*.png')")
      ->type_name("GLOB")
      ->group("Loading");
  app->add_option("--data-fov", data_fov,
                  "The data cameras' horizontal field of view, for pose lists (poses/*.json), "
                  "which state none (--fov is the desired camera's)")
      ->type_name("DEG")
      ->group("Loading");
  app->add_option("--downscale", downscale,
                  "LLFF: open images_K (the views downscaled by K; default: images/ up to 2048 "
                  "pixels, else the smallest images_K within it)")
      ->type_name("K")
      ->group("Loading");
}

LoadOptions LoaderFlags::Resolve() const {
  LoadOptions o;
  const auto f = ParseLightFieldFormat(format);
  if (!f) ThrowUsageError("--format: expected {}, got '{}'", LightFieldFormatNames(), format);
  o.format = *f;
  if (!grid.empty()) {
    const auto [rows, cols] = ParseSize("--grid", grid, 4096);
    o.grid = GridShape{rows, cols};
  }
  o.pattern = pattern;
  if (!data_fov.empty()) o.fov_deg = ParseNumber("--data-fov", data_fov);
  if (!downscale.empty()) o.downscale = ParseInt("--downscale", downscale, 2, 64);
  o.show_progress = !Globals().quiet;
  return o;
}

LightField LoadInput(const std::string& path, const LoaderFlags& flags) {
  const LoadOptions options = flags.Resolve();
  RequireExists(path, "the light field to read");
  if (!flags.grid.empty() || !flags.pattern.empty()) {
    LightFieldFormat f = options.format;
    if (f == LightFieldFormat::kAuto) {
      try {
        f = DetectFormat(path);
      } catch (const InputError&) {
        // LoadLightField reports it.
      }
    }
    if (f != LightFieldFormat::kGrid && f != LightFieldFormat::kAuto)
      DRLF_LOG_WARN("--grid and --pattern apply to plain grids only; ignored for the {} format",
                    ToString(f));
  }
  const auto start = std::chrono::steady_clock::now();
  LightField lf = LoadLightField(path, options);
  if (lf.provenance.grid.origin == Origin::kGuessed)
    DRLF_LOG_WARN("{}: {}; give --grid ROWSxCOLS to override", path, lf.provenance.grid.detail);
  DRLF_LOG_DEBUG("loaded {} views of {}x{} ({}) in {:.2f} s", lf.size(), lf.width(), lf.height(),
                 lf.source_format(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return lf;
}

}  // namespace drlf::cli
