#include "drlf/capture/camera_raw.h"

#include <libraw/libraw.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <memory>
#include <optional>

#include "drlf/util/error.h"
#include "drlf/util/parallel.h"

namespace drlf {
namespace {

// LibRaw's colour index of a visible pixel (0 R, 1 G, 2 B, 3 the second G) as drlf's 0-2.
int RgbIndex(int libraw_colour) { return libraw_colour == 3 ? 1 : libraw_colour; }

// Multipliers of R, G, B normalised to G = 1; nullopt when G or R or B is not positive.
std::optional<Vec3> Normalised(const float mul[4]) {
  if (!(mul[0] > 0 && mul[1] > 0 && mul[2] > 0)) return std::nullopt;
  const Vec3 v(mul[0] / mul[1], 1.0, mul[2] / mul[1]);
  if (!v.allFinite()) return std::nullopt;
  return v;
}

}  // namespace

bool IsCameraRawPath(const std::filesystem::path& path) {
  static const char* const kExtensions[] = {".dng", ".cr2", ".cr3", ".crw", ".nef", ".nrw",
                                            ".arw", ".srf", ".sr2", ".raf", ".orf", ".rw2",
                                            ".pef", ".srw", ".raw", ".rwl", ".3fr", ".iiq",
                                            ".erf", ".kdc", ".dcr", ".mrw", ".mos", ".x3f"};
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return std::find(std::begin(kExtensions), std::end(kExtensions), ext) != std::end(kExtensions);
}

CameraRawFrame ReadCameraRaw(const std::filesystem::path& path) {
  const std::string name = path.string();
  // LibRaw's object holds several hundred kilobytes of state: on the heap, one per call, so
  // frames can be read in parallel (libraw_r keeps no global state).
  auto raw = std::make_unique<LibRaw>(LIBRAW_OPTIONS_NONE);
  // LibRaw prints data errors to stderr; they are counted and reported below instead.
  raw->set_dataerror_handler([](void*, const char*, const int) {}, nullptr);
  int rc = raw->open_file(name.c_str());
  if (rc != LIBRAW_SUCCESS)
    ThrowInputError("{}: not a camera raw file LibRaw can read ({})", name, libraw_strerror(rc));
  rc = raw->unpack();
  if (rc != LIBRAW_SUCCESS)
    ThrowInputError("{}: LibRaw cannot decode the raw data ({})", name, libraw_strerror(rc));
  // A short read (a truncated file) or damaged compressed data is counted, not thrown.
  if (raw->error_count() > 0)
    ThrowInputError("{}: the raw data is truncated or corrupt ({} decoding errors)", name,
                    raw->error_count());

  const libraw_iparams_t& id = raw->imgdata.idata;
  const libraw_image_sizes_t& s = raw->imgdata.sizes;
  const libraw_colordata_t& c = raw->imgdata.color;
  if (raw->imgdata.rawdata.raw_image == nullptr || id.filters < 1000 || id.colors != 3) {
    const std::string got = id.filters == 9   ? "an X-Trans mosaic"
                            : id.colors != 3  ? fmt::format("a sensor of {} colours", id.colors)
                            : id.filters == 0 ? "a colour image (linear DNG or Foveon)"
                                              : "an unsupported colour filter layout";
    ThrowInputError("{}: expected a Bayer mosaic (2x2 colour filter), got {}", name, got);
  }
  const int w = s.width, h = s.height;
  if (w < 2 || h < 2) ThrowInputError("{}: raw image of {}x{} pixels", name, w, h);

  CameraRawFrame f;
  f.make = id.make;
  f.model = id.model;
  // LibRaw's layout repeats every 2 columns and 8 rows; drlf's layouts repeat every 2 rows.
  int cell[4];
  for (int k = 0; k < 4; ++k) cell[k] = RgbIndex(raw->COLOR(k / 2, k % 2));
  for (int y = 2; y < 8; ++y)
    for (int x = 0; x < 2; ++x)
      if (RgbIndex(raw->COLOR(y, x)) != cell[(y & 1) * 2 + x])
        ThrowInputError("{}: expected a Bayer mosaic, got a layout that repeats beyond 2x2", name);
  bool found = false;
  for (BayerPattern p :
       {BayerPattern::kRGGB, BayerPattern::kBGGR, BayerPattern::kGRBG, BayerPattern::kGBRG}) {
    bool same = true;
    for (int k = 0; k < 4; ++k) same = same && BayerColorAt(p, k % 2, k / 2) == cell[k];
    if (same) {
      f.pattern = p;
      found = true;
    }
  }
  if (!found) ThrowInputError("{}: expected a Bayer mosaic (one R, two G, one B per 2x2)", name);

  // Levels as unpack() leaves them: the common black, per-colour cblack[0..3] and a pattern of
  // cblack[4] x cblack[5] values from cblack[6] (LibRaw folds these together only later, when
  // it processes).
  const auto black_at = [&](int y, int x) {
    double b = c.black + c.cblack[raw->COLOR(y, x)];
    if (c.cblack[4] > 0 && c.cblack[5] > 0) {
      const size_t k = 6 + (y % c.cblack[4]) * c.cblack[5] + x % c.cblack[5];
      if (k < LIBRAW_CBLACK_SIZE) b += c.cblack[k];
    }
    return b;
  };
  for (int k = 0; k < 4; ++k) f.black[k] = black_at(k / 2, k % 2);
  f.white = c.maximum;
  const bool black_repeats_in_2x2 =
      c.cblack[4] == 0 || c.cblack[5] == 0 || (2 % c.cblack[4] == 0 && 2 % c.cblack[5] == 0);
  for (int k = 0; k < 4; ++k)
    if (!(f.white > f.black[k]))
      ThrowInputError("{}: white level {} is not above the black level {}", name, f.white,
                      f.black[k]);

  f.mosaic = Image(w, h, 1);
  const ushort* src = raw->imgdata.rawdata.raw_image;
  const size_t pitch = raw->imgdata.rawdata.sizes.raw_pitch / sizeof(ushort);
  ParallelFor(0, h, [&](int64_t y64) {
    const int y = static_cast<int>(y64);
    const ushort* row = src + (y + s.top_margin) * pitch + s.left_margin;
    for (int x = 0; x < w; ++x) {
      const double b = black_repeats_in_2x2 ? f.black[(y & 1) * 2 + (x & 1)] : black_at(y, x);
      f.mosaic.at(x, y, 0) = static_cast<float>((row[x] - b) / (f.white - b));
    }
  });

  if (const auto wb = Normalised(c.pre_mul)) f.daylight_white_balance = *wb;
  if (const auto wb = Normalised(c.cam_mul)) {
    f.as_shot_white_balance = *wb;
    f.has_as_shot_white_balance = true;
  } else {
    f.as_shot_white_balance = f.daylight_white_balance;
  }
  // LibRaw's built-in matrix of a known camera is in cam_xyz; a DNG's own ColorMatrix1/2 in
  // dng_color (cam_xyz then stays zero).
  const auto set_xyz = [&](const float m[4][3]) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) f.camera_from_xyz(i, j) = m[i][j];
    f.has_color_matrix = f.camera_from_xyz.cwiseAbs().sum() > 0;
  };
  for (const float(*m)[3] : {c.cam_xyz, c.dng_color[0].colormatrix, c.dng_color[1].colormatrix})
    if (!f.has_color_matrix) set_xyz(m);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) f.srgb_from_camera(i, j) = c.rgb_cam[i][j];
  if (!f.srgb_from_camera.allFinite()) f.srgb_from_camera = Mat3::Identity();
  return f;
}

void ApplyWhiteBalance(Image* mosaic, BayerPattern pattern, const Vec3& multipliers) {
  if (mosaic->empty() || mosaic->channels() != 1 || mosaic->format() != PixelFormat::kF32)
    ThrowInvalidArgument("ApplyWhiteBalance: expected a one-channel float mosaic");
  for (int k = 0; k < 3; ++k)
    if (!(multipliers[k] > 0) || !std::isfinite(multipliers[k]))
      ThrowInvalidArgument("ApplyWhiteBalance: multipliers must be positive, got {} {} {}",
                           multipliers[0], multipliers[1], multipliers[2]);
  const float m[3] = {static_cast<float>(multipliers[0]), static_cast<float>(multipliers[1]),
                      static_cast<float>(multipliers[2])};
  for (int y = 0; y < mosaic->height(); ++y)
    for (int x = 0; x < mosaic->width(); ++x) mosaic->at(x, y, 0) *= m[BayerColorAt(pattern, x, y)];
}

Image ApplyColorMatrix(const Image& rgb, const Mat3& matrix) {
  if (rgb.empty() || rgb.channels() < 3)
    ThrowInvalidArgument("ApplyColorMatrix: expected an RGB image");
  const Image src = rgb.ToLinearFloat();
  const Eigen::Matrix3f m = matrix.cast<float>();
  Image out = MakeRgbImage(src.width(), src.height());
  ParallelFor(0, src.height(), [&](int64_t y64) {
    const int y = static_cast<int>(y64);
    for (int x = 0; x < src.width(); ++x) {
      const Eigen::Vector3f v =
          m * Eigen::Vector3f(src.at(x, y, 0), src.at(x, y, 1), src.at(x, y, 2));
      for (int k = 0; k < 3; ++k) out.at(x, y, k) = v[k];
    }
  });
  return out;
}

}  // namespace drlf
