#include "flags_output.h"

#include <algorithm>

#include "drlf/util/atomic_file.h"
#include "drlf/util/log.h"

namespace drlf::cli {
namespace {

const char* const kImageExtensions[] = {".png", ".jpg", ".jpeg", ".tif", ".tiff",
                                        ".exr", ".pfm", ".hdr",  ".bmp"};

}  // namespace

void CheckImageOutput(const std::string& flag, const fs::path& path) {
  const std::string ext = Lower(path.extension().string());
  if (std::none_of(std::begin(kImageExtensions), std::end(kImageExtensions),
                   [&](const char* k) { return ext == k; }))
    ThrowUsageError("{} {}: unsupported image format '{}' (use .png, .jpg, .tif, .exr or .pfm)",
                    flag, path.string(), ext);
  const fs::path dir = path.parent_path();
  std::error_code ec;
  if (!dir.empty() && !fs::is_directory(dir, ec))
    ThrowInputError("{}: output folder {} does not exist", path.string(), dir.string());
  if (fs::is_directory(path, ec))
    ThrowInputError("{}: is a folder, expected an image file name", path.string());
  if (fs::exists(path, ec) && !Globals().force)
    ThrowInputError("{}: already exists (pass --force to overwrite)", path.string());
}

void WriteImagesAtomically(const std::vector<PendingImage>& images) {
  // Every image goes to its temporary first; only then are they committed together, so a refusal
  // or a failure leaves none of them in place.
  std::vector<AtomicFile> files;
  files.reserve(images.size());
  for (const auto& img : images) {
    files.emplace_back(img.path, Globals().force);
    WriteImage(files.back(), *img.image, img.options);
  }
  CommitAll(files);
}

// ---- OutputFlags.

void OutputFlags::Add(CLI::App* app) {
  app->add_option("--bits", bits, "Bits per channel for PNG and TIFF output: 8 or 16")
      ->type_name("8|16")
      ->default_str("8")
      ->group("Output");
  app->add_option(
         "--output-color", output_color,
         "Encoding of PNG/TIFF/JPEG output: srgb or linear (default: like the input views)")
      ->type_name("ENC")
      ->group("Output");
}

void OutputFlags::Validate() {
  bits_ = 8;
  if (!bits.empty()) {
    bits_ = ParseInt("--bits", bits, 1, 64);
    if (bits_ != 8 && bits_ != 16) ThrowUsageError("--bits: expected 8 or 16, got {}", bits);
  }
  encoding_.reset();
  if (!output_color.empty()) {
    const std::string l = Lower(output_color);
    if (l == "srgb")
      encoding_ = ColorEncoding::kSRGB;
    else if (l == "linear")
      encoding_ = ColorEncoding::kLinear;
    else
      ThrowUsageError("--output-color: expected srgb or linear, got '{}'", output_color);
  }
}

void OutputFlags::WarnUnused(const fs::path& path) const {
  const std::string ext = Lower(path.extension().string());
  if (IsFloatFormat(path) && encoding_)
    DRLF_LOG_WARN("--output-color is ignored for {}: float formats hold linear light", ext);
  const bool has_bits = ext == ".png" || ext == ".tif" || ext == ".tiff";
  if (!has_bits && !bits.empty()) DRLF_LOG_WARN("--bits is ignored for {} output", ext);
}

WriteOptions OutputFlags::ForColor(const LightField& lf, const fs::path& path) const {
  WriteOptions o;
  o.overwrite = Globals().force;
  o.bits = bits_;
  if (IsFloatFormat(path)) {
    o.encoding = ColorEncoding::kLinear;
  } else {
    const ColorEncoding views =
        lf.size() > 0 ? lf.camera(0).image.encoding() : ColorEncoding::kSRGB;
    o.encoding = encoding_.value_or(views);
  }
  return o;
}

}  // namespace drlf::cli
