#pragma once
// Shared pieces of the drlf command line: global flags, strict parsing of flag values, the loader
// flags every subcommand that reads a light field takes, and the focus / aperture / desired-camera
// flags that `render` and `sweep` share. Each subcommand lives in its own file and registers itself
// with the dispatcher (main.cc) through an Add*Command function.

#include <CLI/CLI.hpp>

#include <array>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "drlf/aperture/aperture.h"
#include "drlf/focal/focal_surface.h"
#include "drlf/image/image_io.h"
#include "drlf/lightfield/lightfield.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/render/desired_camera.h"
#include "drlf/render/render.h"
#include "drlf/util/error.h"
#include "drlf/util/staged_folder.h"

namespace drlf::cli {

namespace fs = std::filesystem;

// A command line that could not be understood (a malformed or out-of-range flag value, flags that
// exclude each other). main() prints it like any InputError but exits with status 2.
class UsageError : public InputError {
 public:
  using InputError::InputError;
};

template <typename... Args>
[[noreturn]] void ThrowUsageError(fmt::format_string<Args...> format, Args&&... args) {
  throw UsageError(fmt::format(format, std::forward<Args>(args)...));
}

// Flags of the top-level command, valid before or after the subcommand name.
struct GlobalOptions {
  bool quiet = false;
  bool verbose = false;
  bool force = false;         // allow replacing existing outputs
  std::string threads = "0";  // 0: all cores
  int num_threads = 0;        // parsed threads
};
GlobalOptions& Globals();

// A subcommand: its CLI11 node and what to run once the command line is parsed.
struct Command {
  CLI::App* app = nullptr;
  std::function<void()> run;
};

Command AddInfoCommand(CLI::App& parent);
Command AddRenderCommand(CLI::App& parent);
Command AddSweepCommand(CLI::App& parent);
Command AddConvertCommand(CLI::App& parent);
Command AddSynthCommand(CLI::App& parent);
Command AddScoresCommand(CLI::App& parent);
Command AddDepthCommand(CLI::App& parent);
Command AddEvaluateDepthCommand(CLI::App& parent);
Command AddAutofocusCommand(CLI::App& parent);
Command AddRadianceCommand(CLI::App& parent);
Command AddEpiCommand(CLI::App& parent);
Command AddFourierCommand(CLI::App& parent);
Command AddSpectrumCommand(CLI::App& parent);
Command AddRayDiagramCommand(CLI::App& parent);
Command AddRectifyCommand(CLI::App& parent);
Command AddCaptureCorrectCommand(CLI::App& parent);
Command AddBenchCommand(CLI::App& parent);
Command AddIntegralCommand(CLI::App& parent);
Command AddIntegralViewCommand(CLI::App& parent);
Command AddQuiltCommand(CLI::App& parent);
Command AddLenticularCommand(CLI::App& parent);

// ---- Strict parsing of flag values. Every error is a UsageError whose message starts with the
// flag's name and quotes the offending text.

// A finite number.
double ParseNumber(const std::string& flag, const std::string& text);
// A finite number in (0, max].
double ParsePositive(const std::string& flag, const std::string& text, double max);
// An integer in [lo, hi].
int ParseInt(const std::string& flag, const std::string& text, int lo, int hi);
// "x,y,z": three finite numbers, each of magnitude <= max_abs.
Vec3 ParseVec3(const std::string& flag, const std::string& text, double max_abs = 1e9);
// "WxH" (or "ROWSxCOLS"): two integers in [1, max].
std::pair<int, int> ParseSize(const std::string& flag, const std::string& text, int max);
// "R,C" (grid row and column) or "I" (camera index).
struct CameraRef {
  std::optional<GridIndex> grid;
  int index = -1;
  std::string text;
};
CameraRef ParseCameraRef(const std::string& flag, const std::string& text);
// Index of the referenced camera in lf; InputError naming the flag when there is no such camera.
int ResolveCamera(const LightField& lf, const std::string& flag, const CameraRef& ref);

// ---- Paths and outputs.

// The light field argument must exist (InputError naming it otherwise).
void RequireExists(const fs::path& path, const std::string& what);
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
// Output folders are written through drlf::StagedFolder (util/staged_folder.h); with --force an
// existing folder is replaced. Check early (before long work) with
// CheckOutputFolder(dir, OutputFolderPolicy()).
FolderPolicy OutputFolderPolicy();

// From now on SIGINT and SIGTERM only set a flag that long loops poll with Interrupted(), so they
// can stop cleanly and remove what they staged. Used by `sweep`.
void CatchInterrupts();
bool Interrupted();

// ---- Loading.

struct LoaderFlags {
  std::string format = "auto";
  std::string grid;     // "ROWSxCOLS"
  std::string pattern;  // glob for plain grids
  void Add(CLI::App* app);
  LoadOptions Resolve() const;  // UsageError for bad values
};
// Loads the light field at path with the loader flags (InputError naming it when absent).
LightField LoadInput(const std::string& path, const LoaderFlags& flags);

// ---- Focus ranges (drlf info, the default focus of render and sweep).

struct FocusRange {
  // Disparities at the near and far end, pixels per unit camera spacing (HCI sign).
  double near_disparity = 0, far_disparity = 0;
  // Depths from the camera surface when the light field knows its scene's depth range.
  std::optional<std::pair<double, double>> depths;
  std::string source;       // "data set" or "image size"
  std::string explanation;  // one sentence for `drlf info`
  double MiddleDisparity() const { return 0.5 * (near_disparity + far_disparity); }
};
FocusRange SuggestFocusRange(const LightField& lf);
// Depth (distance from C along its normal) of the plane of disparity d; +inf for the plane at
// infinity, negative behind the camera surface.
double DepthOfDisparity(const LightField& lf, double d);
double DisparityOfDepth(const LightField& lf, double z);

// ---- Which renderer draws the frames (--renderer), shared by render, sweep and bench.

struct RendererFlags {
  std::string name = "coherent";
  void Add(CLI::App* app);
  void Validate();  // UsageError for an unknown name
  RendererKind kind() const { return kind_; }
  bool given() const;                                    // --renderer was on the command line
  bool gl_accumulate() const { return gl_accumulate_; }  // gl-accum: the accumulation method
  // Renders with the chosen renderer, made on first use and kept (an OpenGL context is made once
  // per command). InputError when the OpenGL renderer cannot get an EGL context.
  RenderOutput Render(const LightField& lf, const DesiredCamera& camera,
                      const RenderSettings& settings) const;
  void RenderInto(const LightField& lf, const DesiredCamera& camera, const RenderSettings& settings,
                  RenderOutput* out) const;
  const Renderer& Get() const;

 private:
  RendererKind kind_ = RendererKind::kCoherent;
  bool gl_accumulate_ = false;
  CLI::Option* option_ = nullptr;
  mutable std::shared_ptr<Renderer> renderer_;
};
// A renderer of this kind; InputError naming --renderer when it cannot be made here.
std::unique_ptr<Renderer> MakeCliRenderer(RendererKind kind, bool gl_accumulate = false);

// ---- Aperture, vignetting, desired camera, excluded views: shared by render and sweep.

struct ViewFlags {
  std::string aperture = "tent";
  std::string aperture_size = "2";
  std::string vignetting = "renormalize";
  std::string position, rotate, look_at, fov, focal_length, size, camera_file, camera_of;
  std::vector<std::string> exclude;
  RendererFlags renderer;  // --renderer

  void Add(CLI::App* app);
  // Parses and checks every value (before the light field is loaded, so errors come fast).
  void Validate();
  Aperture MakeAperture() const;
  Vignetting vignetting_mode() const { return vignetting_; }
  DesiredCamera MakeCamera(const LightField& lf) const;
  std::vector<uint8_t> MakeExcluded(const LightField& lf) const;
  std::string DescribeAperture() const;

 private:
  std::optional<ApertureShape> shape_;
  fs::path aperture_file_;
  double size_ = 2.0;
  Vignetting vignetting_ = Vignetting::kRenormalize;
  DesiredCameraEdit edit_;
  std::optional<CameraRef> camera_of_;
  std::vector<CameraRef> exclude_;
};

struct FocusFlags {
  std::string depth, disparity, depthmap, disparitymap, depthmap_camera;
  std::vector<std::string> plane, points;

  void Add(CLI::App* app);
  void Validate();
  bool given() const;
  // The focal surface for the desired camera (default: the middle of the suggested range).
  FocalSurface Make(const LightField& lf, const DesiredCamera& camera,
                    std::string* description) const;

 private:
  std::optional<double> depth_, disparity_;
  std::optional<std::pair<Vec3, Vec3>> plane_;
  std::optional<std::array<Vec3, 3>> points_;
  std::optional<CameraRef> map_camera_;
};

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

// Formatting helpers for messages.
std::string FormatVec(const Vec3& v);
std::string FormatDepth(double z);

}  // namespace drlf::cli
