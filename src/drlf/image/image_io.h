#pragma once
// Image files through OpenImageIO: PNG, JPEG, TIFF, EXR, PFM, BMP, 8/16-bit and float.

#include <filesystem>
#include <optional>
#include <string>

#include "drlf/image/image.h"
#include "drlf/util/atomic_file.h"

namespace drlf {

// Encoding a file's values are in when nothing says otherwise: sRGB for 8/16-bit formats (PNG,
// JPEG, TIFF, BMP), linear for float formats (EXR, PFM, HDR).
ColorEncoding DefaultEncodingForPath(const std::filesystem::path& path);

struct ReadOptions {
  std::optional<ColorEncoding> encoding;  // override of the file's default encoding
  bool force_rgb = true;                  // expand grey to RGB, drop alpha
};

// Reads an image keeping 8- and 16-bit files as integer codes (decoded to linear when sampled)
// and anything else as float. Throws InputError naming the file for a missing, unreadable,
// truncated or corrupt file.
Image ReadImage(const std::filesystem::path& path, const ReadOptions& options = {});

// Width, height and channels of an image file without reading its pixels (InputError if bad).
struct ImageSpecInfo {
  int width = 0, height = 0, channels = 0;
};
ImageSpecInfo ReadImageSpec(const std::filesystem::path& path);

struct WriteOptions {
  int bits = 8;                           // 8 or 16 for PNG/TIFF; ignored for float formats
  std::optional<ColorEncoding> encoding;  // default: DefaultEncodingForPath
  bool overwrite = false;                 // refuse to replace an existing file unless set
  double dpi = 0;                         // resolution metadata when > 0 (PNG, TIFF)
};

// Writes a linear-light image (any format) to path; the file format follows the extension.
// The file appears atomically (AtomicFile): it is written under a temporary name and renamed, so
// a failure leaves no partial output. Throws OutputExistsError for an existing file without
// overwrite, InputError for a missing folder, an unsupported extension or a write failure.
void WriteImage(const std::filesystem::path& path, const Image& image,
                const WriteOptions& options = {});

// The same into file.temp_path(), in the format of file.target()'s extension, without committing:
// for several files that appear all or nothing (CommitAll). options.overwrite is not used (the
// AtomicFile has its own); messages name the target.
void WriteImage(const AtomicFile& file, const Image& image, const WriteOptions& options = {});

// True when the extension names a float format (EXR, PFM, HDR).
bool IsFloatFormat(const std::filesystem::path& path);

}  // namespace drlf
