#include "drlf/image/image_io.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string_view>
#include <system_error>

#include "drlf/util/atomic_file.h"

namespace drlf {
namespace fs = std::filesystem;
namespace {

std::string LowerExtension(const fs::path& path) {
  std::string e = path.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

void WritePfm(const AtomicFile& file, const float* data, int w, int h, int nch) {
  std::FILE* f = std::fopen(file.temp_path().c_str(), "wb");
  if (!f)
    ThrowInputError("{}: cannot write image: {}", file.target().string(), std::strerror(errno));
  std::fprintf(f, "%s\n%d %d\n-1.0\n", nch == 3 ? "PF" : "Pf", w, h);
  bool ok = true;
  for (int y = h - 1; y >= 0 && ok; --y)
    ok = std::fwrite(data + static_cast<size_t>(y) * w * nch, sizeof(float),
                     static_cast<size_t>(w) * nch, f) == static_cast<size_t>(w) * nch;
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) ThrowInputError("{}: cannot write image: write failed", file.target().string());
}

void WriteWithOiio(const AtomicFile& file, const OIIO::ImageSpec& spec, OIIO::TypeDesc type,
                   const void* data) {
  const std::string tmp = file.temp_path().string();
  auto out = OIIO::ImageOutput::create(tmp);
  if (!out)
    ThrowInputError("{}: no writer for this format: {}", file.target().string(),
                    file.InTargetTerms(OIIO::geterror()));
  bool ok = out->open(tmp, spec) && out->write_image(type, data);
  ok = out->close() && ok;
  if (!ok)
    ThrowInputError("{}: cannot write image: {}", file.target().string(),
                    file.InTargetTerms(out->geterror()));
}

}  // namespace

bool IsFloatFormat(const fs::path& path) {
  const std::string e = LowerExtension(path);
  return e == ".exr" || e == ".pfm" || e == ".hdr";
}

ColorEncoding DefaultEncodingForPath(const fs::path& path) {
  return IsFloatFormat(path) ? ColorEncoding::kLinear : ColorEncoding::kSRGB;
}

ImageSpecInfo ReadImageSpec(const fs::path& path) {
  if (!fs::exists(path)) ThrowInputError("{}: no such file", path.string());
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) ThrowInputError("{}: cannot read image: {}", path.string(), OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  return {spec.width, spec.height, spec.nchannels};
}

Image ReadImage(const fs::path& path, const ReadOptions& options) {
  if (!fs::exists(path)) ThrowInputError("{}: no such file", path.string());
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) {
    std::string err = OIIO::geterror();
    std::replace(err.begin(), err.end(), '\n', ' ');
    ThrowInputError("{}: cannot read image: {}", path.string(), err);
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
    ThrowInputError("{}: image has no pixels", path.string());
  PixelFormat format = PixelFormat::kF32;
  OIIO::TypeDesc type = OIIO::TypeDesc::FLOAT;
  if (spec.format == OIIO::TypeDesc::UINT8) {
    format = PixelFormat::kU8;
    type = OIIO::TypeDesc::UINT8;
  } else if (spec.format == OIIO::TypeDesc::UINT16) {
    format = PixelFormat::kU16;
    type = OIIO::TypeDesc::UINT16;
  }
  const int file_channels = spec.nchannels;
  const int keep = options.force_rgb ? std::min(file_channels, 3) : file_channels;
  // A header that claims far more pixels than its file can hold (no codec drlf reads compresses
  // real pixels a millionfold: deflate stops near 1000:1, a flat lossless WebP near 1e5:1) is
  // refused before its buffer is allocated: a 35-byte WebP claiming 16166x15421 took 9 s and
  // 1.1 GB to refuse after decoding failed (found by the aperture_image fuzz target).
  const double claimed = static_cast<double>(spec.width) * spec.height * file_channels *
                         static_cast<double>(BytesPerChannel(format));
  std::error_code size_error;
  const auto file_bytes = fs::file_size(path, size_error);
  if (!size_error && claimed > 64.0 * 1048576 && claimed > 1e6 * static_cast<double>(file_bytes))
    ThrowInputError("{}: corrupt image: its header claims {}x{}x{} pixels from {} bytes",
                    path.string(), spec.width, spec.height, file_channels, file_bytes);
  // PFM and binary PNM store their pixels raw: a file shorter than its pixels is cut (a PFM
  // claiming 10000000x2 in 121 bytes made OpenImageIO allocate 10 GB; the pfm fuzz target).
  if (!size_error && std::string_view(in->format_name()) == "pnm" &&
      claimed > static_cast<double>(file_bytes))
    ThrowInputError(
        "{}: truncated image: its header claims {}x{}x{} pixels ({} bytes) but the "
        "file has {} bytes",
        path.string(), spec.width, spec.height, file_channels, claimed, file_bytes);
  Image raw(spec.width, spec.height, file_channels, format);
  if (!in->read_image(0, 0, 0, file_channels, type, raw.raw())) {
    std::string err = in->geterror();
    std::replace(err.begin(), err.end(), '\n', ' ');
    ThrowInputError("{}: corrupt or truncated image: {}", path.string(), err);
  }
  // Some decoders (libjpeg's "Premature end of JPEG file") only warn and fill the missing rows
  // with grey: read_image succeeds but leaves the message. A picture with made-up pixels is an
  // error, never a warning.
  if (std::string warn = in->geterror(); !warn.empty()) {
    std::replace(warn.begin(), warn.end(), '\n', ' ');
    ThrowInputError("{}: corrupt or truncated image: {}", path.string(), warn);
  }
  in->close();
  ColorEncoding enc = options.encoding.value_or(DefaultEncodingForPath(path));
  if (!options.force_rgb || file_channels == 3) {
    raw.set_encoding(enc);
    return raw;
  }
  // Expand grey to RGB or drop alpha.
  Image out(spec.width, spec.height, 3, format, enc);
  const int bpc = BytesPerChannel(format);
  const auto* src = static_cast<const uint8_t*>(raw.raw());
  auto* dst = static_cast<uint8_t*>(out.raw());
  const size_t n = static_cast<size_t>(spec.width) * spec.height;
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      const int sc = keep >= 3 ? c : 0;
      std::memcpy(dst + (i * 3 + c) * bpc, src + (i * file_channels + sc) * bpc, bpc);
    }
  return out;
}

void WriteImage(const fs::path& path, const Image& image, const WriteOptions& options) {
  if (image.empty()) ThrowInvalidArgument("WriteImage: empty image for {}", path.string());
  AtomicFile file(path, options.overwrite);
  WriteImage(file, image, options);
  file.Commit();
}

void WriteImage(const AtomicFile& file, const Image& image, const WriteOptions& options) {
  const fs::path& path = file.target();
  if (image.empty()) ThrowInvalidArgument("WriteImage: empty image for {}", path.string());
  const std::string ext = LowerExtension(path);
  static const char* kKnown[] = {".png", ".jpg", ".jpeg", ".tif", ".tiff",
                                 ".exr", ".pfm", ".hdr",  ".bmp"};
  if (std::none_of(std::begin(kKnown), std::end(kKnown), [&](const char* k) { return ext == k; }))
    ThrowInputError("{}: unsupported output format '{}' (use .png, .jpg, .tif, .exr or .pfm)",
                    path.string(), ext);
  if (options.bits != 8 && options.bits != 16)
    ThrowInputError("{}: bit depth must be 8 or 16, got {}", path.string(), options.bits);
  const bool is_float = IsFloatFormat(path);
  const int bits = (ext == ".jpg" || ext == ".jpeg" || ext == ".bmp") ? 8 : options.bits;
  const ColorEncoding enc = options.encoding.value_or(DefaultEncodingForPath(path));
  const int w = image.width(), h = image.height();
  // PFM holds 1 or 3 channels; everything else keeps the image's channel count.
  const int nch = ext == ".pfm" ? (image.channels() >= 3 ? 3 : 1) : image.channels();

  OIIO::TypeDesc type = is_float ? OIIO::TypeDesc::FLOAT
                                 : (bits == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8);
  OIIO::ImageSpec spec(w, h, nch, type);
  if (options.dpi > 0) {
    spec.attribute("XResolution", static_cast<float>(options.dpi));
    spec.attribute("YResolution", static_cast<float>(options.dpi));
    spec.attribute("ResolutionUnit", "inch");
  }
  if (!is_float) spec.attribute("oiio:ColorSpace", enc == ColorEncoding::kSRGB ? "sRGB" : "linear");

  std::vector<uint8_t> buffer(static_cast<size_t>(w) * h * nch * type.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < nch; ++c) {
        const float v = image.LinearAt(x, y, std::min(c, image.channels() - 1));
        const size_t i = (static_cast<size_t>(y) * w + x) * nch + c;
        if (is_float) {
          const float f = enc == ColorEncoding::kSRGB ? LinearToSrgb(v) : v;
          reinterpret_cast<float*>(buffer.data())[i] = f;
        } else if (bits == 16) {
          reinterpret_cast<uint16_t*>(buffer.data())[i] =
              static_cast<uint16_t>(EncodeToCode(v, enc, 65535));
        } else {
          buffer[i] = static_cast<uint8_t>(EncodeToCode(v, enc, 255));
        }
      }

  if (ext == ".pfm") {
    // OpenImageIO 2.4 (Debian 12) reads PFM but has no PFM writer; the format is a short text
    // header and raw little-endian floats, rows bottom to top.
    WritePfm(file, reinterpret_cast<const float*>(buffer.data()), w, h, nch);
  } else {
    WriteWithOiio(file, spec, type, buffer.data());
  }
}

}  // namespace drlf
