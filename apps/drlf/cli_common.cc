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
namespace {

std::string Trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t p = s.find(sep, start);
    parts.push_back(s.substr(start, p == std::string::npos ? std::string::npos : p - start));
    if (p == std::string::npos) break;
    start = p + 1;
  }
  return parts;
}

// Parses a whole string as a double (no trailing characters). nullopt when it is not a number;
// "inf" and "nan" are numbers here and rejected by the callers that need finite values.
std::optional<double> ToDouble(const std::string& text) {
  const std::string t = Trim(text);
  if (t.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size()) return std::nullopt;
  if (errno == ERANGE && std::isfinite(v) && v != 0) return std::nullopt;
  return v;
}

// A number that may be "inf" (a plane at infinity) but not NaN.
double ParseNumberOrInfinity(const std::string& flag, const std::string& text) {
  const auto v = ToDouble(text);
  if (!v || std::isnan(*v)) ThrowUsageError("{}: expected a number or 'inf', got '{}'", flag, text);
  return *v;
}

bool IsApertureName(const std::string& s) {
  const std::string l = Lower(s);
  return l == "box" || l == "tent" || l == "gaussian" || l == "disc";
}

const char* const kImageExtensions[] = {".png", ".jpg", ".jpeg", ".tif", ".tiff",
                                        ".exr", ".pfm", ".hdr",  ".bmp"};

// The first channel of an image as a one-channel float image (raw values, no colour decoding).
Image FirstChannel(const Image& in) {
  Image out(in.width(), in.height(), 1);
  for (int y = 0; y < in.height(); ++y)
    for (int x = 0; x < in.width(); ++x) out.at(x, y, 0) = in.LinearAt(x, y, 0);
  return out;
}

DesiredCamera ReadCameraFile(const fs::path& file) {
  std::ifstream in(file);
  if (!in) ThrowInputError("{}: cannot open camera file", file.string());
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    std::replace(what.begin(), what.end(), '\n', ' ');
    ThrowInputError("{}: not valid JSON: {}", file.string(), what);
  }
  const std::string name = file.string();
  if (!j.is_object())
    ThrowInputError("{}: expected an object {{\"P\": ..., \"width\": W, \"height\": H}}", name);
  // A rows x cols matrix of finite numbers at key.
  auto matrix = [&](const char* key, int rows, int cols) {
    Eigen::MatrixXd m(rows, cols);
    const auto& jm = j[key];
    // A column vector may also be written flat: "t": [x, y, z].
    if (cols == 1 && jm.is_array() && static_cast<int>(jm.size()) == rows &&
        std::all_of(jm.begin(), jm.end(), [](const nlohmann::json& v) { return v.is_number(); })) {
      for (int r = 0; r < rows; ++r) m(r, 0) = jm[r].get<double>();
      if (!m.allFinite()) ThrowInputError("{}: {}: not finite", name, key);
      return m;
    }
    if (!jm.is_array() || static_cast<int>(jm.size()) != rows)
      ThrowInputError("{}: {}: expected {} rows of {} numbers", name, key, rows, cols);
    for (int r = 0; r < rows; ++r) {
      if (!jm[r].is_array() || static_cast<int>(jm[r].size()) != cols)
        ThrowInputError("{}: {}[{}]: expected {} numbers", name, key, r, cols);
      for (int c = 0; c < cols; ++c) {
        if (!jm[r][c].is_number())
          ThrowInputError("{}: {}[{}][{}]: expected a number", name, key, r, c);
        m(r, c) = jm[r][c].get<double>();
        if (!std::isfinite(m(r, c))) ThrowInputError("{}: {}[{}][{}]: not finite", name, key, r, c);
      }
    }
    return m;
  };
  std::optional<Projection> projection;
  const char* which = "P";
  try {
    if (j.contains("P")) {
      projection = Projection(Mat34(matrix("P", 3, 4)));
    } else if (j.contains("K") && j.contains("R") && j.contains("t")) {
      // OpenCV extrinsics: x_cam = R x_world + t.
      which = "K, R, t";
      const Eigen::MatrixXd t = matrix("t", 3, 1);
      projection =
          Projection::FromKRt(Mat3(matrix("K", 3, 3)), Mat3(matrix("R", 3, 3)), Vec3(t.col(0)));
    } else {
      ThrowInputError("{}: expected \"P\" (3x4) or \"K\", \"R\" (3x3) and \"t\" (3x1)", name);
    }
  } catch (const std::invalid_argument& e) {
    ThrowInputError("{}: {}: {}", name, which, e.what());
  }
  int size[2] = {0, 0};
  const char* keys[2] = {"width", "height"};
  for (int k = 0; k < 2; ++k) {
    if (!j.contains(keys[k]) || !j[keys[k]].is_number_integer())
      ThrowInputError("{}: {}: expected a positive integer", name, keys[k]);
    const auto v = j[keys[k]].get<int64_t>();
    if (v < 1 || v > 16384) ThrowInputError("{}: {}: expected 1..16384, got {}", name, keys[k], v);
    size[k] = static_cast<int>(v);
  }
  try {
    return DesiredCamera(*projection, size[0], size[1]);
  } catch (const std::invalid_argument& e) {
    ThrowInputError("{}: {}", name, e.what());
  }
}

}  // namespace

GlobalOptions& Globals() {
  static GlobalOptions g;
  return g;
}

// ---- Parsing.

double ParseNumber(const std::string& flag, const std::string& text) {
  const auto v = ToDouble(text);
  if (!v || !std::isfinite(*v))
    ThrowUsageError("{}: expected a finite number, got '{}'", flag, text);
  return *v;
}

double ParsePositive(const std::string& flag, const std::string& text, double max) {
  const auto v = ToDouble(text);
  if (!v || !std::isfinite(*v) || *v <= 0)
    ThrowUsageError("{}: expected a positive finite number, got '{}'", flag, text);
  if (*v > max) ThrowUsageError("{}: {} is too large (at most {})", flag, text, max);
  return *v;
}

int ParseInt(const std::string& flag, const std::string& text, int lo, int hi) {
  const std::string t = Trim(text);
  errno = 0;
  char* end = nullptr;
  const long long v = t.empty() ? 0 : std::strtoll(t.c_str(), &end, 10);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE)
    ThrowUsageError("{}: expected an integer, got '{}'", flag, text);
  if (v < lo || v > hi) ThrowUsageError("{}: expected {}..{}, got {}", flag, lo, hi, v);
  return static_cast<int>(v);
}

Vec3 ParseVec3(const std::string& flag, const std::string& text, double max_abs) {
  const auto parts = Split(text, ',');
  if (parts.size() != 3)
    ThrowUsageError("{}: expected three numbers 'x,y,z', got '{}'", flag, text);
  Vec3 v;
  for (int i = 0; i < 3; ++i) {
    const auto d = ToDouble(parts[i]);
    if (!d || !std::isfinite(*d))
      ThrowUsageError("{}: expected three finite numbers 'x,y,z', got '{}'", flag, text);
    if (std::abs(*d) > max_abs)
      ThrowUsageError("{}: {} is out of range (|value| <= {})", flag, text, max_abs);
    v[i] = *d;
  }
  return v;
}

std::pair<int, int> ParseSize(const std::string& flag, const std::string& text, int max) {
  const std::string l = Lower(text);
  const auto parts = Split(l, 'x');
  if (parts.size() != 2)
    ThrowUsageError("{}: expected 'AxB' (two positive integers), got '{}'", flag, text);
  int v[2];
  for (int i = 0; i < 2; ++i) {
    const std::string t = Trim(parts[i]);
    char* end = nullptr;
    errno = 0;
    const long long n = t.empty() ? 0 : std::strtoll(t.c_str(), &end, 10);
    if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE || n < 1)
      ThrowUsageError("{}: expected 'AxB' (two positive integers), got '{}'", flag, text);
    if (n > max) ThrowUsageError("{}: {} is too large (at most {} each)", flag, text, max);
    v[i] = static_cast<int>(n);
  }
  return {v[0], v[1]};
}

CameraRef ParseCameraRef(const std::string& flag, const std::string& text) {
  CameraRef ref;
  ref.text = text;
  const auto parts = Split(text, ',');
  if (parts.size() == 2) {
    ref.grid =
        GridIndex{ParseInt(flag, parts[0], 0, 1 << 20), ParseInt(flag, parts[1], 0, 1 << 20)};
  } else if (parts.size() == 1) {
    ref.index = ParseInt(flag, parts[0], 0, 1 << 30);
  } else {
    ThrowUsageError("{}: expected a grid position 'ROW,COL' or a camera index, got '{}'", flag,
                    text);
  }
  return ref;
}

int ResolveCamera(const LightField& lf, const std::string& flag, const CameraRef& ref) {
  if (ref.grid) {
    if (!lf.grid())
      ThrowInputError("{} {}: the light field is not a grid; name the camera by its index 0..{}",
                      flag, ref.text, lf.size() - 1);
    const int i = lf.CameraAt(ref.grid->row, ref.grid->col);
    if (i < 0)
      ThrowInputError(
          "{} {}: no camera at row {}, column {} (the grid is {}x{}, rows and columns count from "
          "0)",
          flag, ref.text, ref.grid->row, ref.grid->col, lf.grid()->rows, lf.grid()->cols);
    return i;
  }
  if (ref.index < 0 || static_cast<size_t>(ref.index) >= lf.size())
    ThrowInputError("{} {}: no camera {} (the light field has cameras 0..{})", flag, ref.text,
                    ref.index, lf.size() - 1);
  return ref.index;
}

// ---- Paths and outputs.

void RequireExists(const fs::path& path, const std::string& what) {
  std::error_code ec;
  if (!fs::exists(path, ec))
    ThrowInputError("{}: no such file or folder ({})", path.string(), what);
}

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

FolderPolicy OutputFolderPolicy() { return {Globals().force, ""}; }

namespace {
volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void OnInterrupt(int) { g_interrupted = 1; }
}  // namespace

void CatchInterrupts() {
  std::signal(SIGINT, OnInterrupt);
  std::signal(SIGTERM, OnInterrupt);
}

bool Interrupted() { return g_interrupted != 0; }

// ---- Loading.

void LoaderFlags::Add(CLI::App* app) {
  app->add_option("--format", format, "Light field format: auto|manifest|stanford|hci|grid")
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
}

LoadOptions LoaderFlags::Resolve() const {
  LoadOptions o;
  const std::string f = Lower(format);
  if (f == "auto")
    o.format = LightFieldFormat::kAuto;
  else if (f == "manifest")
    o.format = LightFieldFormat::kManifest;
  else if (f == "stanford")
    o.format = LightFieldFormat::kStanford;
  else if (f == "hci")
    o.format = LightFieldFormat::kHci;
  else if (f == "grid")
    o.format = LightFieldFormat::kGrid;
  else
    ThrowUsageError("--format: expected auto, manifest, stanford, hci or grid, got '{}'", format);
  if (!grid.empty()) {
    const auto [rows, cols] = ParseSize("--grid", grid, 4096);
    o.grid = GridShape{rows, cols};
  }
  o.pattern = pattern;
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
  DRLF_LOG_DEBUG("loaded {} views of {}x{} ({}) in {:.2f} s", lf.size(), lf.width(), lf.height(),
                 lf.source_format(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return lf;
}

// ---- Focus ranges.

double DepthOfDisparity(const LightField& lf, double d) {
  const double q = lf.disparity_model().InverseDistanceFromDisparity(d);
  return q == 0 ? std::numeric_limits<double>::infinity() : 1.0 / q;
}

double DisparityOfDepth(const LightField& lf, double z) {
  const double q = std::isfinite(z) ? 1.0 / z : 0.0;
  return lf.disparity_model().DisparityFromInverseDistance(q);
}

FocusRange SuggestFocusRange(const LightField& lf) {
  FocusRange r;
  if (lf.depth_range && std::isfinite(lf.depth_range->first) && lf.depth_range->first > 0) {
    r.depths = lf.depth_range;
    r.near_disparity = DisparityOfDepth(lf, lf.depth_range->first);
    r.far_disparity = DisparityOfDepth(lf, lf.depth_range->second);
    r.source = "data set";
    r.explanation =
        "the data set gives its scene's depth range; focusing between these depths (uniformly in "
        "disparity) sweeps through the scene";
    return r;
  }
  // No scene knowledge: a point at disparity d moves d * span pixels between the outermost views
  // in s; +-width/8 of such motion is the widest range worth looking at with a small aperture.
  double span = 0;
  if (lf.grid() && lf.grid()->cols > 1) {
    span = lf.grid()->cols - 1;
  } else {
    double lo = lf.camera(0).st.x(), hi = lo;
    for (const auto& c : lf.cameras()) {
      lo = std::min(lo, c.st.x());
      hi = std::max(hi, c.st.x());
    }
    span = hi - lo;
  }
  if (!(span >= 1)) span = 1;
  const double dmax = lf.width() / (8.0 * span);
  // Nearer planes have larger disparity when alpha > 0 (the usual case).
  const bool nearer_is_larger = lf.disparity_model().alpha >= 0;
  r.near_disparity = nearer_is_larger ? dmax : -dmax;
  r.far_disparity = -r.near_disparity;
  r.source = "image size";
  r.explanation = fmt::format(
      "the scene's depth is unknown; this is +-width/(8*{:g}) px, the disparity at which a point "
      "moves by 1/8 of the image width between the outermost views; run `drlf sweep` to find the "
      "depths of interest",
      span);
  return r;
}

// ---- ViewFlags.

void RendererFlags::Add(CLI::App* app) {
  option_ = app->add_option(
                   "--renderer", name,
                   "coherent: the memory-coherent SIMD renderer (default; the reference's result "
                   "to float precision); raytrace: the per-pixel reference (Section 7.1); gl: "
                   "OpenGL (Section 7.3), one fragment-shader pass per frame; gl-accum: OpenGL, "
                   "each camera's polygon added into a float accumulation buffer. Both gl "
                   "methods run headless through EGL (Mesa's llvmpipe when there is no GPU) and "
                   "need a planar focal surface")
                ->type_name("NAME")
                ->default_str("coherent")
                ->group("Rendering");
}

bool RendererFlags::given() const { return option_ && option_->count() > 0; }

void RendererFlags::Validate() {
  const std::string l = Lower(name);
  if (l == "coherent")
    kind_ = RendererKind::kCoherent;
  else if (l == "raytrace")
    kind_ = RendererKind::kRayTrace;
  else if (l == "gl" || l == "gl-single" || l == "gl-accum")
    kind_ = RendererKind::kGl;
  else
    ThrowUsageError("--renderer: expected coherent, raytrace, gl or gl-accum, got '{}'", name);
  gl_accumulate_ = l == "gl-accum";
}

const Renderer& RendererFlags::Get() const {
  if (!renderer_) renderer_ = MakeCliRenderer(kind_, gl_accumulate_);
  return *renderer_;
}

RenderOutput RendererFlags::Render(const LightField& lf, const DesiredCamera& camera,
                                   const RenderSettings& settings) const {
  RenderOutput out;
  RenderInto(lf, camera, settings, &out);
  return out;
}

void RendererFlags::RenderInto(const LightField& lf, const DesiredCamera& camera,
                               const RenderSettings& settings, RenderOutput* out) const {
  try {
    Get().RenderInto(lf, camera, settings, out);
  } catch (const GlError& e) {  // e.g. views beyond the GPU's texture limits
    ThrowInputError("--renderer {}: {}", name, e.what());
  }
}

std::unique_ptr<Renderer> MakeCliRenderer(RendererKind kind, bool gl_accumulate) {
  if (kind != RendererKind::kGl) return MakeRenderer(kind);
  try {
    auto r = MakeGlRenderer(gl_accumulate ? GlMethod::kAccumulate : GlMethod::kSinglePass);
    return r;
  } catch (const GlError& e) {
    ThrowInputError("--renderer gl: no OpenGL here ({}); use --renderer coherent or raytrace",
                    e.what());
  }
}

void ViewFlags::Add(CLI::App* app) {
  renderer.Add(app);
  app->add_option("--aperture", aperture,
                  "Aperture filter: box|tent|gaussian|disc, or a grayscale image file whose first "
                  "channel (read as linear values) is the filter")
      ->type_name("SHAPE|FILE")
      ->default_str("tent")
      ->group("Aperture");
  app->add_option("--aperture-size", aperture_size,
                  "Aperture support width in camera spacings (the disc's diameter); the default "
                  "tent of width 2 is bilinear interpolation between the 4 nearest cameras")
      ->type_name("D")
      ->default_str("2")
      ->group("Aperture");
  app->add_option("--vignetting", vignetting,
                  "Where the aperture reaches past the cameras: raw (image darkens) or renormalize")
      ->type_name("MODE")
      ->default_str("renormalize")
      ->group("Aperture");
  auto* pos =
      app->add_option("--position", position,
                      "Desired camera position S,T,Z: (S, T) on the camera surface in camera "
                      "spacings (0,0 = centre), Z along its normal (negative: behind the "
                      "cameras, positive: towards the scene)")
          ->type_name("S,T,Z")
          ->group("Desired camera");
  auto* rot =
      app->add_option("--rotate", rotate, "Rotate the desired camera by YAW,PITCH,ROLL degrees")
          ->type_name("Y,P,R")
          ->group("Desired camera");
  auto* look =
      app->add_option("--look-at", look_at, "Turn the desired camera to look at world point X,Y,Z")
          ->type_name("X,Y,Z")
          ->group("Desired camera");
  auto* fovo = app->add_option("--fov", fov, "Horizontal field of view in degrees (0..180)")
                   ->type_name("DEG")
                   ->group("Desired camera");
  auto* fl = app->add_option("--focal-length", focal_length, "Focal length in pixels")
                 ->type_name("PX")
                 ->group("Desired camera");
  fovo->excludes(fl);
  auto* sz = app->add_option("--size", size, "Output size WxH in pixels (scales the intrinsics)")
                 ->type_name("WxH")
                 ->group("Desired camera");
  auto* of =
      app->add_option("--camera-of", camera_of,
                      "Start from data camera R,C (grid row, column) or I (index): its pose, "
                      "intrinsics and size")
          ->type_name("R,C")
          ->group("Desired camera");
  auto* cam = app->add_option("--camera", camera_file,
                              "Desired camera from a JSON file: {\"P\": 3x4 rows, \"width\": W, "
                              "\"height\": H}, or K, R, t (x_cam = R x_world + t) instead of P")
                  ->type_name("FILE")
                  ->group("Desired camera");
  for (CLI::Option* o : {pos, rot, look, fovo, fl, sz, of}) cam->excludes(o);
  app->add_option("--exclude", exclude,
                  "Leave data camera R,C (or index I) out of the reconstruction; repeatable")
      ->type_name("R,C")
      ->group("Views")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

void ViewFlags::Validate() {
  renderer.Validate();
  if (IsApertureName(aperture)) {
    const std::string l = Lower(aperture);
    shape_ = l == "box"        ? ApertureShape::kBox
             : l == "tent"     ? ApertureShape::kTent
             : l == "gaussian" ? ApertureShape::kGaussian
                               : ApertureShape::kDisc;
  } else {
    shape_.reset();
    aperture_file_ = aperture;
    std::error_code ec;
    if (aperture.empty() || !fs::is_regular_file(aperture_file_, ec))
      ThrowInputError("--aperture {}: not box, tent, gaussian or disc, and no such image file",
                      aperture);
  }
  size_ = ParsePositive("--aperture-size", aperture_size, 1000.0);
  const std::string v = Lower(vignetting);
  if (v == "raw")
    vignetting_ = Vignetting::kRaw;
  else if (v == "renormalize" || v == "renormalise")
    vignetting_ = Vignetting::kRenormalize;
  else
    ThrowUsageError("--vignetting: expected raw or renormalize, got '{}'", vignetting);

  edit_ = {};
  if (!position.empty()) edit_.position_stz = ParseVec3("--position", position, 1e6);
  if (!rotate.empty()) edit_.rotate_deg = ParseVec3("--rotate", rotate, 360.0);
  if (!look_at.empty()) edit_.look_at = ParseVec3("--look-at", look_at, 1e12);
  if (!fov.empty()) {
    const auto d = ToDouble(fov);
    if (!d || !std::isfinite(*d) || *d <= 0 || *d >= 180)
      ThrowUsageError("--fov: expected degrees strictly between 0 and 180, got '{}'", fov);
    edit_.fov_deg = *d;
  }
  if (!focal_length.empty()) edit_.focal_px = ParsePositive("--focal-length", focal_length, 1e7);
  if (!size.empty()) {
    const auto [w, h] = ParseSize("--size", size, 16384);
    if (static_cast<int64_t>(w) * h > (int64_t{64} << 20))
      ThrowUsageError("--size: {} is too large (at most 64 megapixels)", size);
    edit_.size = std::make_pair(w, h);
  }
  camera_of_.reset();
  if (!camera_of.empty()) camera_of_ = ParseCameraRef("--camera-of", camera_of);
  if (!camera_file.empty()) RequireExists(camera_file, "--camera");
  exclude_.clear();
  for (const auto& e : exclude) exclude_.push_back(ParseCameraRef("--exclude", e));
}

Aperture ViewFlags::MakeAperture() const {
  if (shape_) return Aperture(*shape_, size_);
  const Image filter = ReadImage(aperture_file_, ReadOptions{ColorEncoding::kLinear, false});
  try {
    return Aperture::FromImage(filter, size_);
  } catch (const std::invalid_argument& e) {
    ThrowInputError("--aperture {}: {}", aperture_file_.string(), e.what());
  }
}

std::string ViewFlags::DescribeAperture() const {
  const std::string shape =
      shape_ ? ToString(*shape_) : "image " + aperture_file_.filename().string();
  return fmt::format("{} aperture of size {:g}, {} vignetting", shape, size_,
                     ToString(vignetting_));
}

DesiredCamera ViewFlags::MakeCamera(const LightField& lf) const {
  if (!camera_file.empty()) return ReadCameraFile(camera_file);
  const DesiredCamera base =
      camera_of_ ? DesiredCamera::OfDataCamera(lf, ResolveCamera(lf, "--camera-of", *camera_of_))
                 : DesiredCamera::Default(lf);
  const bool any_edit = edit_.size || edit_.fov_deg || edit_.focal_px || edit_.position_stz ||
                        edit_.rotate_deg || edit_.look_at;
  if (!any_edit) return base;
  return MakeDesiredCamera(lf, base, edit_);
}

std::vector<uint8_t> ViewFlags::MakeExcluded(const LightField& lf) const {
  if (exclude_.empty()) return {};
  std::vector<uint8_t> mask(lf.size(), 0);
  for (const auto& ref : exclude_) mask[ResolveCamera(lf, "--exclude", ref)] = 1;
  if (std::all_of(mask.begin(), mask.end(), [](uint8_t m) { return m != 0; }))
    ThrowInputError(
        "--exclude: every camera of the light field is excluded; nothing is left to render");
  return mask;
}

// ---- FocusFlags.

void FocusFlags::Add(CLI::App* app) {
  app->add_option("--focus-depth", depth,
                  "Focus on the plane parallel to the camera surface at distance Z (world units; "
                  "'inf' for infinity)")
      ->type_name("Z")
      ->group("Focus");
  app->add_option("--focus-disparity", disparity,
                  "Focus on the plane parallel to the camera surface with disparity D (pixels per "
                  "unit camera spacing in the reference view)")
      ->type_name("D")
      ->group("Focus");
  app->add_option("--focus-plane", plane,
                  "Focus on the plane through point PX,PY,PZ with normal NX,NY,NZ")
      ->expected(2)
      ->allow_extra_args(false)
      ->type_name("X,Y,Z")
      ->group("Focus");
  app->add_option("--focus-points", points, "Focus on the plane through three world points x,y,z")
      ->expected(3)
      ->allow_extra_args(false)
      ->type_name("X,Y,Z")
      ->group("Focus");
  app->add_option("--focus-depthmap", depthmap,
                  "Focus on a depth map: float image of camera-space z for the desired camera (or "
                  "the --depthmap-camera)")
      ->type_name("FILE")
      ->group("Focus");
  app->add_option("--focus-disparitymap", disparitymap,
                  "Focus on a disparity map (pixels per unit camera spacing, HCI sign) for the "
                  "desired camera (or the --depthmap-camera)")
      ->type_name("FILE")
      ->group("Focus");
  app->add_option("--depthmap-camera", depthmap_camera,
                  "The depth or disparity map belongs to data camera R,C (or index I), not to the "
                  "desired camera")
      ->type_name("R,C")
      ->group("Focus");
}

bool FocusFlags::given() const {
  return !depth.empty() || !disparity.empty() || !plane.empty() || !points.empty() ||
         !depthmap.empty() || !disparitymap.empty();
}

void FocusFlags::Validate() {
  std::vector<std::string> named;
  if (!depth.empty()) named.push_back("--focus-depth");
  if (!disparity.empty()) named.push_back("--focus-disparity");
  if (!plane.empty()) named.push_back("--focus-plane");
  if (!points.empty()) named.push_back("--focus-points");
  if (!depthmap.empty()) named.push_back("--focus-depthmap");
  if (!disparitymap.empty()) named.push_back("--focus-disparitymap");
  if (named.size() > 1)
    ThrowUsageError("{} and {} exclude each other: give one focus", named[0], named[1]);

  depth_.reset();
  disparity_.reset();
  plane_.reset();
  points_.reset();
  map_camera_.reset();
  if (!depth.empty()) {
    const double z = ParseNumberOrInfinity("--focus-depth", depth);
    if (z == 0)
      ThrowUsageError("--focus-depth: 0 lies on the camera surface; expected a non-zero distance");
    if (std::isinf(z) && z < 0)
      ThrowUsageError("--focus-depth: expected a number or 'inf', got '{}'", depth);
    depth_ = z;
  }
  if (!disparity.empty()) {
    const double d = ParseNumber("--focus-disparity", disparity);
    if (std::abs(d) > 1e6) ThrowUsageError("--focus-disparity: {} is out of range", disparity);
    disparity_ = d;
  }
  if (!plane.empty()) {
    if (plane.size() != 2)
      ThrowUsageError("--focus-plane: expected a point and a normal, 'PX,PY,PZ NX,NY,NZ'");
    const Vec3 p = ParseVec3("--focus-plane", plane[0], 1e12);
    const Vec3 n = ParseVec3("--focus-plane", plane[1], 1e12);
    if (n.norm() == 0) ThrowUsageError("--focus-plane: the normal {} is zero", plane[1]);
    plane_ = std::make_pair(p, n);
  }
  if (!points.empty()) {
    if (points.size() != 3)
      ThrowUsageError("--focus-points: expected three points 'x,y,z x,y,z x,y,z'");
    std::array<Vec3, 3> pts;
    for (int i = 0; i < 3; ++i) pts[i] = ParseVec3("--focus-points", points[i], 1e12);
    const Vec3 n = (pts[1] - pts[0]).cross(pts[2] - pts[0]);
    const double scale = std::max((pts[1] - pts[0]).norm() * (pts[2] - pts[0]).norm(), 1e-300);
    if (!(n.norm() > 1e-12 * scale))
      ThrowUsageError(
          "--focus-points: the three points are collinear (or repeat); they span no plane");
    points_ = pts;
  }
  if (!depthmap.empty()) RequireExists(depthmap, "--focus-depthmap");
  if (!disparitymap.empty()) RequireExists(disparitymap, "--focus-disparitymap");
  if (!depthmap_camera.empty()) {
    if (depthmap.empty() && disparitymap.empty())
      DRLF_LOG_WARN(
          "--depthmap-camera is ignored without --focus-depthmap or --focus-disparitymap");
    else
      map_camera_ = ParseCameraRef("--depthmap-camera", depthmap_camera);
  }
}

FocalSurface FocusFlags::Make(const LightField& lf, const DesiredCamera& camera,
                              std::string* description) const {
  std::string desc;
  FocalSurface surface;
  if (depth_) {
    surface = FocalPlane::ParallelToSurface(lf.surface(), *depth_);
    desc = fmt::format("plane at depth {} (disparity {:.4g})", FormatDepth(*depth_),
                       DisparityOfDepth(lf, *depth_));
  } else if (disparity_) {
    surface = FocalPlane::AtDisparity(lf, *disparity_);
    desc = fmt::format("plane at disparity {:g} (depth {})", *disparity_,
                       FormatDepth(DepthOfDisparity(lf, *disparity_)));
  } else if (plane_) {
    surface = FocalPlane::ThroughPoint(plane_->first, plane_->second);
    desc = fmt::format("plane through {} with normal {}", FormatVec(plane_->first),
                       FormatVec(plane_->second));
  } else if (points_) {
    try {
      surface = FocalPlane::ThroughPoints((*points_)[0], (*points_)[1], (*points_)[2]);
    } catch (const std::invalid_argument& e) {
      ThrowUsageError("--focus-points: {}", e.what());
    }
    desc = fmt::format("plane through {}, {}, {}", FormatVec((*points_)[0]),
                       FormatVec((*points_)[1]), FormatVec((*points_)[2]));
  } else if (!depthmap.empty() || !disparitymap.empty()) {
    const bool is_depth = !depthmap.empty();
    const std::string flag = is_depth ? "--focus-depthmap" : "--focus-disparitymap";
    const fs::path file = is_depth ? depthmap : disparitymap;
    Projection reference = camera.projection();
    int w = camera.width(), h = camera.height();
    std::string owner = "desired camera";
    if (map_camera_) {
      const int i = ResolveCamera(lf, "--depthmap-camera", *map_camera_);
      reference = lf.camera(i).projection;
      w = lf.width();
      h = lf.height();
      owner = "data camera " + map_camera_->text;
    }
    const Image raw = ReadImage(file, ReadOptions{ColorEncoding::kLinear, false});
    if (raw.width() != w || raw.height() != h)
      ThrowInputError("{} {}: the map is {}x{}, but the {} is {}x{}", flag, file.string(),
                      raw.width(), raw.height(), owner, w, h);
    if (raw.format() != PixelFormat::kF32)
      DRLF_LOG_WARN(
          "{} {}: an integer image; its values are read as code/max in [0, 1] (use PFM or EXR)",
          flag, file.string());
    Image map = FirstChannel(raw);
    try {
      if (is_depth)
        surface = std::make_shared<const DepthMapSurface>(reference, std::move(map));
      else
        surface = std::make_shared<const DepthMapSurface>(
            DepthMapSurface::FromDisparity(lf, reference, map));
    } catch (const std::invalid_argument& e) {
      ThrowInputError("{} {}: {}", flag, file.string(), e.what());
    }
    desc =
        fmt::format("{} map {} of the {}", is_depth ? "depth" : "disparity", file.string(), owner);
  } else {
    const FocusRange range = SuggestFocusRange(lf);
    const double d = range.MiddleDisparity();
    surface = FocalPlane::AtDisparity(lf, d);
    desc = fmt::format("plane at disparity {:.4g} (depth {}), the middle of the suggested range", d,
                       FormatDepth(DepthOfDisparity(lf, d)));
  }
  if (description) *description = desc;
  return surface;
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

// ---- Formatting.

std::string FormatVec(const Vec3& v) {
  // Round-off residue (1e-16 next to values of order 1, or -0) prints as 0.
  const double scale = v.cwiseAbs().maxCoeff();
  auto clean = [&](double x) {
    return std::abs(x) < 1e-9 * scale || std::abs(x) < 1e-12 ? 0.0 : x;
  };
  return fmt::format("({:.4g}, {:.4g}, {:.4g})", clean(v.x()), clean(v.y()), clean(v.z()));
}

std::string FormatDepth(double z) {
  if (std::isinf(z)) return z > 0 ? "infinity" : "-infinity";
  // A plane "behind" the cameras: for views rectified on a plane (zero disparity at a finite
  // depth) these are the points beyond infinity of a converging set.
  if (z < 0) return fmt::format("{:.4g} (behind the camera surface)", z);
  return fmt::format("{:.4g}", z);
}

}  // namespace drlf::cli
