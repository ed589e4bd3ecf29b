// drlf capture-correct RAW_DIR -o DIR: the raw steps of thesis Section 9.1 on every frame of a
// capture: master dark subtraction, flat-field scaling, hot pixel repair, Bayer demosaicing and
// resampling, with a summary image of what each step did. Frames are plain one-channel mosaics
// (PGM, PNG, TIFF, EXR, PFM) or camera raw files (DNG, CR2, NEF, ...) read through LibRaw, whose
// levels, layout, white balance and colour matrix come from the file.

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>

#include "cli_common.h"
#include "drlf/capture/camera_raw.h"
#include "drlf/capture/demosaic.h"
#include "drlf/capture/raw.h"
#include "drlf/image/resample.h"
#include "drlf/util/log.h"
#include "drlf/util/parallel.h"
#include "drlf/util/progress.h"

namespace drlf::cli {
namespace {

struct CaptureCorrectOptions {
  std::string input, output, dark, flat, flat_dark, flat_target = "median", bayer,
                                                    demosaic = "auto";
  std::string white_balance = "auto", color = "srgb";
  std::string size, scale, filter = "lanczos3", hot_sigma = "6", impulse, bits = "16";
  bool no_summary = false;
};

const char* const kRawExtensions[] = {".pgm",  ".ppm", ".pnm", ".png", ".tif",
                                      ".tiff", ".exr", ".pfm", ".bmp"};

// The image files of a folder, sorted by name (or the file itself).
std::vector<fs::path> ImageFiles(const std::string& flag, const fs::path& p) {
  if (!fs::exists(p)) ThrowInputError("{} {}: no such file or folder", flag, p.string());
  if (!fs::is_directory(p)) return {p};
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(p)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (IsCameraRawPath(e.path()) || std::find(std::begin(kRawExtensions), std::end(kRawExtensions),
                                               ext) != std::end(kRawExtensions))
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) ThrowInputError("{} {}: no image files in the folder", flag, p.string());
  return files;
}

// What the first frame of RAW_DIR is: every other frame, dark and flat must be of the same kind
// (camera raw values are black-subtracted fractions of the white level, plain ones fractions of
// full scale), camera raw ones with the same layout.
struct FrameKind {
  bool camera_raw = false;
  BayerPattern pattern = BayerPattern::kRGGB;  // camera raw only
};

Image ReadFrame(const fs::path& p, const FrameKind& kind) {
  if (IsCameraRawPath(p) != kind.camera_raw)
    ThrowInputError("{}: expected {} like the first frame", p.string(),
                    kind.camera_raw ? "a camera raw file" : "a plain mosaic (PGM, PNG, TIFF, EXR)");
  if (!kind.camera_raw) return ReadRawFrame(p);
  CameraRawFrame f = ReadCameraRaw(p);
  if (f.pattern != kind.pattern)
    ThrowInputError("{}: Bayer layout {}, expected {} like the first frame", p.string(),
                    ToString(f.pattern), ToString(kind.pattern));
  return std::move(f.mosaic);
}

Image ReadSized(const fs::path& p, const FrameKind& kind, int w, int h) {
  Image im = ReadFrame(p, kind);
  if (w > 0 && (im.width() != w || im.height() != h))
    ThrowInputError("{}: {}x{}, expected {}x{} like the other frames", p.string(), im.width(),
                    im.height(), w, h);
  return im;
}

Image AverageOf(const std::string& flag, const fs::path& p, const FrameKind& kind, int w, int h) {
  std::vector<Image> frames;
  for (const fs::path& f : ImageFiles(flag, p)) frames.push_back(ReadSized(f, kind, w, h));
  DRLF_LOG_INFO("{}: averaged {} frame{}", flag, frames.size(), frames.size() == 1 ? "" : "s");
  return MasterDark(frames);
}

// Linear RGB tile of a one-channel image, values mapped from [lo, hi] to [0, 1].
Image Tile(const Image& im, float lo, float hi) {
  Image out = MakeRgbImage(im.width(), im.height());
  for (int y = 0; y < im.height(); ++y)
    for (int x = 0; x < im.width(); ++x)
      for (int c = 0; c < 3; ++c) {
        const float v = im.channels() == 1 ? im.at(x, y, 0) : im.at(x, y, c);
        out.at(x, y, c) = std::clamp((v - lo) / std::max(hi - lo, 1e-12f), 0.0f, 1.0f);
      }
  return out;
}

std::pair<float, float> Range(const Image& im) {
  std::vector<float> v(im.data<float>(), im.data<float>() + im.num_values());
  std::sort(v.begin(), v.end());
  // 0.5th to 99.5th percentile, so a few hot pixels do not flatten the picture.
  return {v[v.size() / 200], v[v.size() - 1 - v.size() / 200]};
}

// Tiles side by side at a common height, 4-pixel grey gaps.
Image Strip(const std::vector<Image>& tiles, int height) {
  std::vector<Image> scaled;
  int width = 0;
  for (const Image& t : tiles) {
    const int w =
        std::max(1, static_cast<int>(std::lround(t.width() * double(height) / t.height())));
    scaled.push_back(Resample(t, w, height, "box"));
    width += w + 4;
  }
  Image out = MakeRgbImage(width - 4, height);
  for (size_t i = 0; i < out.num_values(); ++i) out.data<float>()[i] = 0.2f;
  int x0 = 0;
  for (const Image& t : scaled) {
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < t.width(); ++x)
        for (int c = 0; c < 3; ++c) out.at(x0 + x, y, c) = std::clamp(t.at(x, y, c), 0.0f, 1.0f);
    x0 += t.width() + 4;
  }
  return out;
}

// --white-balance: "auto", "as-shot", "daylight", "none" or three multipliers R,G,B.
std::optional<Vec3> ParseMultipliers(const std::string& text) {
  Vec3 v;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> v[0] >> c1 >> v[1] >> c2 >> v[2]) || c1 != ',' || c2 != ',' || !in.eof())
    return std::nullopt;
  for (int k = 0; k < 3; ++k)
    if (!(v[k] > 0) || !std::isfinite(v[k])) return std::nullopt;
  return v;
}

// The flags of capture-correct, parsed and checked before any frame is read.
struct CorrectFlags {
  std::optional<BayerPattern> bayer;
  std::optional<DemosaicMethod> method;
  std::optional<Vec3> wb_numbers;  // --white-balance R,G,B
  double hot_sigma = 6;
  std::optional<double> impulse, flat_target, scale;
  std::optional<std::pair<int, int>> size;
  int bits = 16;
};

CorrectFlags ParseCorrectFlags(const CaptureCorrectOptions& opt) {
  CorrectFlags p;
  if (!opt.bayer.empty()) {
    p.bayer = ParseBayerPattern(opt.bayer);
    if (!p.bayer)
      ThrowUsageError("--bayer: expected rggb, bggr, grbg or gbrg, got '{}'", opt.bayer);
  }
  if (opt.demosaic != "auto") {
    p.method = ParseDemosaicMethod(opt.demosaic);
    if (!p.method)
      ThrowUsageError(
          "--demosaic: expected auto, 2x2, bilinear, malvar, edge-aware, directional, vng, ppg, "
          "ahd, dcb, dht or aahd, got '{}'",
          opt.demosaic);
  }
  const std::string& wb = opt.white_balance;
  if (wb != "auto" && wb != "as-shot" && wb != "daylight" && wb != "none") {
    p.wb_numbers = ParseMultipliers(wb);
    if (!p.wb_numbers)
      ThrowUsageError(
          "--white-balance: expected auto, as-shot, daylight, none or R,G,B multipliers, got '{}'",
          wb);
  }
  if (opt.color != "srgb" && opt.color != "camera")
    ThrowUsageError("--color: expected srgb or camera, got '{}'", opt.color);
  p.hot_sigma = ParsePositive("--hot-sigma", opt.hot_sigma, 1000);
  if (!opt.impulse.empty()) p.impulse = ParsePositive("--impulse-threshold", opt.impulse, 1);
  if (opt.flat_target != "median")
    p.flat_target = ParsePositive("--flat-target", opt.flat_target, 1e6);
  if (!opt.size.empty() && !opt.scale.empty())
    ThrowUsageError("--size and --scale exclude each other");
  if (!opt.size.empty()) p.size = ParseSize("--size", opt.size, 1 << 15);
  if (!opt.scale.empty()) p.scale = ParsePositive("--scale", opt.scale, 16);
  p.bits = ParseInt("--bits", opt.bits, 8, 16);
  if (p.bits != 8 && p.bits != 16) ThrowUsageError("--bits: expected 8 or 16, got '{}'", opt.bits);
  if (!opt.flat_dark.empty() && opt.flat.empty()) ThrowUsageError("--flat-dark needs --flat");
  return p;
}

// The frames of RAW_DIR. The calibration files (--dark, --flat, --flat-dark, or the files of those
// folders) are never frames, even when they sit in RAW_DIR.
std::vector<fs::path> FramesToCorrect(const CaptureCorrectOptions& opt) {
  std::vector<fs::path> calibration;
  for (const auto& [flag, path] : {std::pair{"--dark", opt.dark}, std::pair{"--flat", opt.flat},
                                   std::pair{"--flat-dark", opt.flat_dark}})
    if (!path.empty())
      for (const fs::path& f : ImageFiles(flag, path)) calibration.push_back(f);
  std::vector<fs::path> frames = ImageFiles("RAW_DIR", opt.input);
  std::erase_if(frames, [&](const fs::path& f) {
    return std::any_of(calibration.begin(), calibration.end(),
                       [&](const fs::path& c) { return fs::equivalent(f, c); });
  });
  if (frames.empty())
    ThrowInputError("RAW_DIR {}: no frames besides the dark and flat files", opt.input);
  return frames;
}

// The first frame, and what it says about the others and the colour steps.
struct FirstFrame {
  FrameKind kind;
  Image mosaic;
  Vec3 multipliers = Vec3::Ones();
  Mat3 srgb_from_camera = Mat3::Identity();
};

// A camera raw first frame states its layout (which replaces --bayer), white balance and colour
// matrix.
FirstFrame ReadFirstCameraRaw(const fs::path& path, const CaptureCorrectOptions& opt,
                              CorrectFlags* p) {
  const std::string& wb = opt.white_balance;
  FirstFrame first;
  first.kind.camera_raw = true;
  CameraRawFrame f = ReadCameraRaw(path);
  first.kind.pattern = f.pattern;
  if (p->bayer && *p->bayer != f.pattern)
    DRLF_LOG_WARN("--bayer {}: {} states the layout {}, which is used", ToString(*p->bayer),
                  path.string(), ToString(f.pattern));
  p->bayer = f.pattern;
  if (wb == "auto" || wb == "as-shot") {
    first.multipliers = f.as_shot_white_balance;
    if (!f.has_as_shot_white_balance)
      DRLF_LOG_WARN("{}: no as-shot white balance in the file; using daylight", path.string());
  } else if (wb == "daylight") {
    first.multipliers = f.daylight_white_balance;
  } else if (p->wb_numbers) {
    first.multipliers = *p->wb_numbers;
  }
  if (opt.color == "srgb") {
    first.srgb_from_camera = f.srgb_from_camera;
    if (!f.has_color_matrix)
      DRLF_LOG_WARN("{}: LibRaw knows no colour matrix for {} {}; colours stay the camera's",
                    path.string(), f.make, f.model);
  }
  const Vec3& m = first.multipliers;
  DRLF_LOG_INFO(
      "{}: {} {}, {}x{}, layout {}, black {}/{}/{}/{}, white {}, white balance {:.3f} {:.3f} "
      "{:.3f}",
      path.string(), f.make, f.model, f.mosaic.width(), f.mosaic.height(), ToString(f.pattern),
      f.black[0], f.black[1], f.black[2], f.black[3], f.white, m[0], m[1], m[2]);
  first.mosaic = std::move(f.mosaic);
  return first;
}

FirstFrame ReadFirstFrame(const fs::path& path, const CaptureCorrectOptions& opt, CorrectFlags* p) {
  if (IsCameraRawPath(path)) return ReadFirstCameraRaw(path, opt, p);
  const std::string& wb = opt.white_balance;
  FirstFrame first;
  if (wb == "as-shot" || wb == "daylight")
    ThrowUsageError("--white-balance {}: only camera raw files state one; {} is a plain mosaic", wb,
                    path.string());
  if (opt.color == "camera")
    DRLF_LOG_WARN("--color camera: plain mosaics have no colour matrix; it changes nothing");
  if (p->wb_numbers) {
    if (!p->bayer) ThrowUsageError("--white-balance {} needs --bayer", wb);
    first.multipliers = *p->wb_numbers;
  }
  first.mosaic = ReadRawFrame(path);
  return first;
}

// The master dark, the flat-field gain and the pixels to repair in every frame.
struct Calibration {
  Image dark, gain;
  std::vector<uint8_t> defects;
};

Calibration MakeCalibration(const CaptureCorrectOptions& opt, const CorrectFlags& p,
                            const FrameKind& kind, int w, int h) {
  Calibration c{Image(w, h, 1), Image(w, h, 1), std::vector<uint8_t>(static_cast<size_t>(w) * h)};
  if (!opt.dark.empty()) {
    c.dark = AverageOf("--dark", opt.dark, kind, w, h);
    c.defects = DetectHotPixels(c.dark, p.hot_sigma);
    DRLF_LOG_INFO("--dark: {} hot pixels", std::count(c.defects.begin(), c.defects.end(), 1));
  }
  for (size_t i = 0; i < c.gain.num_values(); ++i) c.gain.data<float>()[i] = 1.0f;
  if (!opt.flat.empty()) {
    const Image flat_dark =
        opt.flat_dark.empty() ? c.dark : AverageOf("--flat-dark", opt.flat_dark, kind, w, h);
    const Image flat = SubtractDark(AverageOf("--flat", opt.flat, kind, w, h), flat_dark);
    // Camera raw: the target is what the flat's green maps to (its colours keep their balance).
    const double target = p.flat_target     ? *p.flat_target
                          : kind.camera_raw ? ColourMedian(flat, kind.pattern, 1)
                                            : MedianValue(flat);
    std::vector<uint8_t> dead;
    c.gain = FlatFieldGain(flat, target, 0.05, &dead);
    // A camera raw file's white balance and matrix expect the sensor's own colour balance.
    if (kind.camera_raw) KeepColourBalance(&c.gain, flat, kind.pattern);
    for (size_t i = 0; i < dead.size(); ++i) c.defects[i] |= dead[i];
    DRLF_LOG_INFO("--flat: target {:.4f}, {} pixels too dark to correct", target,
                  std::count(dead.begin(), dead.end(), 1));
  }
  return c;
}

// The summary of the first frame: raw | master dark | flat gain | defects | corrected mosaic |
// demosaiced | resampled (when resampled).
std::vector<Image> SummaryTiles(const Image& raw, const Calibration& cal,
                                const std::vector<uint8_t>& mask, const Image& corrected,
                                const Image& rgb, const Image* resampled) {
  std::vector<Image> tiles;
  const auto [rlo, rhi] = Range(raw);
  tiles.push_back(Tile(raw, rlo, rhi));
  const auto [dlo, dhi] = Range(cal.dark);
  tiles.push_back(Tile(cal.dark, dlo, dhi + 1e-6f));
  const auto [glo, ghi] = Range(cal.gain);
  tiles.push_back(Tile(cal.gain, glo, ghi + 1e-6f));
  Image m(raw.width(), raw.height(), 1);
  for (size_t k = 0; k < mask.size(); ++k) m.data<float>()[k] = mask[k];
  tiles.push_back(Tile(m, 0.0f, 1.0f));
  const auto [clo, chi] = Range(corrected);
  tiles.push_back(Tile(corrected, clo, chi));
  Image shown = rgb;
  ClampValues(&shown);
  tiles.push_back(shown);
  if (resampled) tiles.push_back(*resampled);
  return tiles;
}

void RunCaptureCorrect(CaptureCorrectOptions& opt) {
  CorrectFlags p = ParseCorrectFlags(opt);
  CheckOutputFolder(opt.output, OutputFolderPolicy());

  const std::vector<fs::path> frames = FramesToCorrect(opt);
  const FirstFrame first_frame = ReadFirstFrame(frames[0], opt, &p);
  const FrameKind& kind = first_frame.kind;
  const Image& first = first_frame.mosaic;
  const Vec3& multipliers = first_frame.multipliers;
  const Mat3& srgb_from_camera = first_frame.srgb_from_camera;
  const std::optional<BayerPattern>& bayer = p.bayer;
  const auto& impulse = p.impulse;
  // LibRaw's algorithms for camera raw files (DHT measured best of them), drlf's directional
  // method for plain mosaics.
  const DemosaicMethod method = p.method          ? *p.method
                                : kind.camera_raw ? DemosaicMethod::kDht
                                                  : DemosaicMethod::kDirectional;
  const bool balance = (multipliers - Vec3::Ones()).cwiseAbs().maxCoeff() > 0;
  const bool use_matrix = !srgb_from_camera.isIdentity(0.0);
  const int w = first.width(), h = first.height();

  const Calibration cal = MakeCalibration(opt, p, kind, w, h);
  const Image& dark = cal.dark;
  const Image& gain = cal.gain;
  const std::vector<uint8_t>& defects = cal.defects;
  int out_w = w, out_h = h;
  if (p.size) std::tie(out_w, out_h) = *p.size;
  if (p.scale) {
    out_w = std::max(1, static_cast<int>(std::lround(w * *p.scale)));
    out_h = std::max(1, static_cast<int>(std::lround(h * *p.scale)));
  }

  StagedFolder staged(opt.output, OutputFolderPolicy());
  std::vector<Image> summary;  // of the first frame
  std::mutex summary_mutex;
  std::atomic<int64_t> repaired{0};
  Progress progress("correcting frames", static_cast<int64_t>(frames.size()));
  ParallelFor(0, static_cast<int64_t>(frames.size()), [&](int64_t i) {
    const Image raw = i == 0 ? first : ReadSized(frames[i], kind, w, h);
    Image corrected = ApplyFlatField(SubtractDark(raw, dark), gain);
    std::vector<uint8_t> mask = defects;
    if (impulse) {
      const auto found = DetectImpulses(corrected, *impulse);
      for (size_t k = 0; k < mask.size(); ++k) mask[k] |= found[k];
    }
    repaired += RepairPixels(&corrected, mask);
    ClampValues(&corrected, 0.0f, std::numeric_limits<float>::max());
    Image rgb;
    if (bayer) {
      Image balanced = corrected;
      if (balance) {
        ApplyWhiteBalance(&balanced, *bayer, multipliers);
        // Saturated pixels reach 1 in every channel after the balance, so highlights stay
        // white; flat-fielded values may legitimately pass 1 and are kept.
        if (opt.flat.empty()) ClampValues(&balanced, 0.0f, 1.0f);
      }
      rgb = Demosaic(balanced, *bayer, method);
      if (use_matrix) rgb = ApplyColorMatrix(rgb, srgb_from_camera);
    } else {
      rgb = Tile(corrected, 0.0f, 1.0f);
    }
    Image final_image = (out_w != w || out_h != h) ? Resample(rgb, out_w, out_h, opt.filter) : rgb;
    ClampValues(&final_image);
    WriteOptions wo;
    wo.bits = p.bits;
    WriteImage(staged.path() / (frames[i].stem().string() + ".png"), final_image, wo);
    if (i == 0 && !opt.no_summary) {
      std::vector<Image> tiles = SummaryTiles(raw, cal, mask, corrected, rgb,
                                              out_w != w || out_h != h ? &final_image : nullptr);
      std::lock_guard lock(summary_mutex);
      summary = std::move(tiles);
    }
    progress.Advance();
  });
  progress.Finish();
  if (!summary.empty()) {
    const Image strip = Strip(summary, std::min(h, 240));
    WriteImage(staged.path() / "summary.png", strip);
  }
  staged.Commit();
  DRLF_LOG_INFO("wrote {} frames ({}x{}{}{}) to {}; {} pixels repaired{}", frames.size(), out_w,
                out_h, bayer ? ", demosaiced " + ToString(method) : ", grey",
                kind.camera_raw ? (use_matrix ? ", sRGB" : ", camera colours") : "", opt.output,
                repaired.load(), opt.no_summary ? "" : "; summary.png shows the steps");
}

}  // namespace

Command AddCaptureCorrectCommand(CLI::App& parent) {
  auto [app, opt] = NewSubcommand<CaptureCorrectOptions>(
      parent, "capture-correct",
      "Raw frames to views (thesis 9.1): dark frames, flat field, hot pixels, demosaic, resize");
  app->add_option("RAW_DIR", opt->input,
                  "Folder of raw frames, or one frame: camera raw files (DNG, CR2, CR3, NEF, ARW, "
                  "RAF, ORF, RW2, ... through LibRaw) or one-channel 8/16-bit PGM, PNG, TIFF, "
                  "EXR/PFM mosaics")
      ->required();
  AddOutputOption(app, &opt->output, "Output folder of corrected PNGs + summary.png", "DIR");
  app->add_option("--dark", opt->dark,
                  "Dark frames (folder, or one file), averaged into the master "
                  "dark that is subtracted; hot pixels are found in it")
      ->type_name("DIR");
  app->add_option("--flat", opt->flat,
                  "Flat-field frame (or folder, averaged): a diffuse white "
                  "target shot through the lens")
      ->type_name("FILE");
  app->add_option("--flat-dark", opt->flat_dark, "Dark frames for the flat (default: --dark)")
      ->type_name("DIR");
  AddValueOption(app, "--flat-target", &opt->flat_target,
                 "Value the flat field maps to (the thesis' arbitrary colour value), as a fraction "
                 "of full scale; default: the flat's median (camera raw files: its green median)",
                 "V");
  app->add_option("--bayer", opt->bayer,
                  "Bayer layout of a plain mosaic: rggb, bggr, grbg (the thesis' gRBG), gbrg; "
                  "none: grey frames. Camera raw files state their own (a different --bayer is "
                  "ignored with a warning)")
      ->type_name("LAYOUT");
  AddValueOption(app, "--demosaic", &opt->demosaic,
                 "auto (dht for camera raw files, directional for plain mosaics), 2x2 (the "
                 "thesis' filter), bilinear, malvar, edge-aware (OpenCV), directional (drlf's "
                 "edge-directed residual interpolation), or LibRaw's vng, ppg, ahd, dcb, dht, "
                 "aahd",
                 "METHOD");
  AddValueOption(app, "--white-balance", &opt->white_balance,
                 "Channel multipliers applied before demosaicing: auto (as-shot for camera raw "
                 "files, none for plain mosaics), as-shot, daylight (from the colour matrix), "
                 "none, or R,G,B numbers",
                 "WB");
  AddValueOption(app, "--color", &opt->color,
                 "Colour of camera raw output: srgb (the file's camera-to-sRGB matrix applied "
                 "in linear light) or camera (the camera's native primaries, white-balanced)",
                 "SPACE");
  app->add_option("--size", opt->size, "Resample the output to WxH")->type_name("WxH");
  app->add_option("--scale", opt->scale, "Resample the output by this factor (0.5: half size)")
      ->type_name("S");
  AddValueOption(app, "--filter", &opt->filter, "OpenImageIO resampling filter", "NAME");
  AddValueOption(app, "--hot-sigma", &opt->hot_sigma,
                 "A dark pixel this many robust sigmas above the median is hot", "K");
  app->add_option("--impulse-threshold", opt->impulse,
                  "Also repair pixels beyond all same-colour neighbours by this much (fraction of "
                  "full scale), for frames without darks")
      ->type_name("T");
  AddValueOption(app, "--bits", &opt->bits, "Output PNG bits: 8 or 16", "B");
  app->add_flag("--no-summary", opt->no_summary, "Do not write summary.png");
  app->footer(
      R"(Each frame becomes (raw - dark) * target / (flat - dark); hot pixels of the master dark and
pixels too dark in the flat are replaced by the median of their same-colour neighbours; then
the mosaic is white-balanced, demosaiced, converted to sRGB (camera raw files) and resampled.
Camera raw files give their black and white levels (values become (code - black) /
(white - black)), Bayer layout, as-shot white balance and colour matrix; their darks and flats
must be camera raw files of the same camera, and a flat then keeps the sensor's colour
balance. Outputs are sRGB PNGs named after the frames, in the sensor's orientation, and
summary.png shows, for the first frame: raw | master dark | flat gain | repaired pixels |
corrected mosaic | demosaiced | resampled (each stretched to be seen).

Examples:
  drlf capture-correct raw/ --dark darks/ --flat flat.pgm --bayer grbg -o views
  drlf capture-correct raw/ --dark darks/ --flat flat.pgm --bayer grbg --scale 0.5 -o views
  drlf capture-correct raw/ --bayer rggb --demosaic bilinear --impulse-threshold 0.2 -o views
  drlf capture-correct dng/ --dark dng_darks/ --flat flat.dng -o views
  drlf capture-correct nef/ --demosaic ahd --white-balance daylight --color camera -o views
  drlf rectify views --grid 16x16 -o lf)");
  return {app, [opt = opt] { RunCaptureCorrect(*opt); }};
}

}  // namespace drlf::cli
