#pragma once
// Output images of render-like commands: checking an output path before the work, writing several
// images all or nothing, and the encoding flags (--bits, --output-color).

#include <CLI/CLI.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cli_common.h"
#include "drlf/image/image_io.h"

namespace drlf::cli {

// Checks an image output path before any work is done: a known extension, an existing folder and
// no existing file unless --force. UsageError for the extension, InputError for the rest.
void CheckImageOutput(const std::string& flag, const fs::path& path);
// Writes several images all or nothing: each goes to a hidden temporary sibling first, and only
// when every one is written are they renamed into place.
struct PendingImage {
  fs::path path;
  const Image* image = nullptr;
  WriteOptions options;
};
void WriteImagesAtomically(const std::vector<PendingImage>& images);

// Output encoding flags of render and sweep.
struct OutputFlags {
  std::string bits;          // 8 or 16 (PNG, TIFF)
  std::string output_color;  // srgb | linear
  void Add(CLI::App* app);
  void Validate();
  // Warns about flags that do not apply to the output path's format (once per command).
  void WarnUnused(const fs::path& path) const;
  // Options for writing a rendered colour image of lf to path.
  WriteOptions ForColor(const LightField& lf, const fs::path& path) const;

 private:
  int bits_ = 8;
  std::optional<ColorEncoding> encoding_;
};

}  // namespace drlf::cli
