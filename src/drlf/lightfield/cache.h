#pragma once
// A binary cache of a decoded light field (.drlfcache), memory-mapped on open: reopening a set
// costs a small fraction of decoding its PNGs or JPEGs, and views are paged in from the file only
// when a renderer reads them, so a light field larger than RAM still renders (the memory-coherent
// renderer reads each view once per frame, and the kernel evicts clean pages as it needs).
//
// Layout (little-endian): 16-byte magic "DRLFCACHE" + zeros; u32 version (1); u32 0; u64 length
// of the JSON header; u64 offset of the pixel data; the JSON header (cameras' 3x4 P, grid indices,
// names, pixel formats and byte offsets; grid shape, camera surface, calibration flag, source
// format, depth range); then each view's pixels, interleaved rows top to bottom, 4096-aligned.

#include <filesystem>

#include "drlf/lightfield/lightfield.h"
#include "drlf/util/error.h"

namespace drlf {

inline constexpr const char* kCacheExtension = ".drlfcache";
inline constexpr const char* kCacheFileName = "lightfield.drlfcache";

// Writes lf to path atomically (AtomicFile: a temporary sibling renamed into place).
// OutputExistsError when path exists and !overwrite, InputError on a write error (nothing is left
// behind either way).
void WriteLightFieldCache(const LightField& lf, const std::filesystem::path& path,
                          bool overwrite = false);

// A cache written by another version of drlf: "<file>: cache version N, this drlf reads M". It
// must be written again from its source (WriteLightFieldCache); a front end says how.
class CacheVersionError : public InputError {
 public:
  using InputError::InputError;
};

// Memory-maps a cache written by WriteLightFieldCache; the views are Image::View()s of the
// mapping (private, so writes to them never reach the file). InputError naming the file when it
// is missing, not a cache, truncated or its header is malformed; CacheVersionError for another
// version.
LightField OpenLightFieldCache(const std::filesystem::path& path);

// Whether path is a regular file that starts with the cache magic.
bool IsLightFieldCache(const std::filesystem::path& path);

}  // namespace drlf
