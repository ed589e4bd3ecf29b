#pragma once
// Loaders for the formats users already have (../shared/FORMATS.md), detected from the path given,
// and the writer of drlf's own lightfield.json folder.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "drlf/lightfield/lightfield.h"

namespace drlf {

enum class LightFieldFormat {
  kAuto,
  kManifest,
  kStanford,
  kHci,                 // HCI 4D benchmark (2016): input_CamNNN.png [+ parameters.cfg]
  kHci2013,             // old HCI archive (2013): numbered views + cfg, or an HDF5 file
  kLightFieldRenderer,  // light-field-renderer's Blender exports (+ config.cfg)
  kGrid,
  kQuilt,
  kLlff,      // poses_bounds.npy with images/ or images_K/ (posed, not a grid)
  kColmap,    // a COLMAP sparse model (sparse/0/cameras, images, points3D; text or binary)
  kPoseList,  // a JSON pose list (airborne optical sectioning's poses/*.json)
};

struct LoadOptions {
  LightFieldFormat format = LightFieldFormat::kAuto;
  // Plain grids: the views' row-major order is taken from sorted file names (or RR_CC in them);
  // grid gives the shape (required when the names do not carry it).
  std::optional<GridShape> grid;
  std::string pattern;        // glob-like filter for plain grids, e.g. "lowtoys*.png"
  bool show_progress = true;  // progress bar on stderr while decoding
  // Pose lists state no intrinsics: the cameras' horizontal field of view, degrees.
  std::optional<double> fov_deg;
  // LLFF: open images_K (the views downscaled by K) instead of the folder chosen by default.
  std::optional<int> downscale;
};

// Loads a light field from a folder (Stanford, HCI, old HCI, light-field-renderer, plain grid, or
// one holding lightfield.json) or from a lightfield.json, HDF5 or quilt file. Views are decoded in
// parallel. Files that are not views (ground truth, masks, cfg, json, depth or disparity maps) are
// never taken as views. Throws InputError naming the input for missing or extra views, mismatched
// image sizes, unreadable images, or a malformed manifest or cfg. lf.provenance says where each
// quantity came from; a grid the loader had to guess (unnamed views, a square count) has
// provenance.grid.origin == Origin::kGuessed.
LightField LoadLightField(const std::filesystem::path& path, const LoadOptions& options = {});

// Which format LoadLightField would use for path (kAuto resolved); InputError if none fits.
LightFieldFormat DetectFormat(const std::filesystem::path& path);
std::string ToString(LightFieldFormat f);  // "auto", "manifest", "stanford", "hci", "hci2013", ...
// The format named as ToString names it (any case); nullopt for another name.
std::optional<LightFieldFormat> ParseLightFieldFormat(const std::string& name);
// Every name ParseLightFieldFormat takes, for messages: "auto, manifest, ..., grid or quilt".
std::string LightFieldFormatNames();

// Individual loaders (see FORMATS.md for each format's facts).
LightField LoadManifest(const std::filesystem::path& json_file, const LoadOptions& options = {});
LightField LoadStanford(const std::filesystem::path& folder, const LoadOptions& options = {});
LightField LoadHci(const std::filesystem::path& folder, const LoadOptions& options = {});
LightField LoadGrid(const std::filesystem::path& folder, const LoadOptions& options = {});
// light-field-renderer folders (FORMATS.md): views <camera>_<row>_<col>_<y mm>_<x mm>_<lens
// mm>_<sensor width mm>.<ext> and an optional config.cfg whose focus-distance, f-stop and
// focal-length become the default focus and aperture. Metric cameras in metres.
LightField LoadLightFieldRenderer(const std::filesystem::path& folder,
                                  const LoadOptions& options = {});
// The old HCI archive (Wanner, Meister, Goldluecke 2013): a folder of numbered views
// (0000.png..) with a cfg giving cams_h, cams_v, baseline and focal length, or one of its HDF5
// files (/LF with the attributes dH, dV, focalLength, shift, xRes, yRes, sRes, tRes, channels).
LightField LoadHci2013(const std::filesystem::path& path, const LoadOptions& options = {});

// Posed captures (FORMATS.md): cameras off any grid, each with its own projection, on the plane
// fitted to their centres. LLFF: poses_bounds.npy (N x 17: a 3x5 [R | c | hwf] in LLFF's axes,
// near and far) with images/ (views up to 2048 pixels) or images_K/ (options.downscale, else the
// smallest within 2048), intrinsics scaled to the folder used, the bounds as the depth range.
LightField LoadLlff(const std::filesystem::path& folder, const LoadOptions& options = {});
// COLMAP sparse models in folder/sparse/0, folder/sparse or folder (text or binary), views in
// folder/images: SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL and OPENCV cameras (distorted
// views resampled to their pinholes), the other models refused; the 3-D points give the depth
// range. Views must share one size.
LightField LoadColmap(const std::filesystem::path& folder, const LoadOptions& options = {});
// Pose lists: {"images": [{"imagefile", "M3x4"}]} (numbers may be strings), M3x4 world to
// camera in OpenCV's axes (x right, y down, z forward); path is the .json or a folder holding
// poses/*.json; views in root/images, matched by stem when the extension differs (with a warning).
// options.fov_deg is required (ParameterError("data_cameras.fov_deg") without it).
LightField LoadPoseList(const std::filesystem::path& path, const LoadOptions& options = {});
// The camera surface of posed cameras (what the three loaders above give): the least-squares
// plane through the centres (its normal their direction of least spread, facing the views), or,
// where the centres lie along a line (a drone's flight, a slider), the plane through that line
// facing the cameras' mean viewing direction. s follows the cameras' mean right (image x)
// direction and t their down (image y); one unit is the median nearest-neighbour spacing. Warns,
// naming `where`, when the cameras are far from any plane or look away from it. rotations are
// world to camera (drlf's frame), one per centre (std::invalid_argument otherwise).
CameraSurface FitPosedSurface(const std::vector<Mat3>& rotations, const std::vector<Vec3>& centres,
                              const std::string& where);

// The default aperture of posed cameras (LightField::default_aperture_diameter, a disc): the
// diameter, in camera spacings, of the disc about the cameras' mean centre (where the default
// desired camera stands) that reaches its nearest `count` cameras, with 5% to spare; at least 2
// (a grid's nearest neighbours).
double NearestCamerasAperture(const LightField& lf, int count = 4);

// Writers of posed captures, as LLFF's and COLMAP's tools write them, so that any light field
// whose cameras are pinholes (no skew) can be read back by LoadLlff and LoadColmap. Views are
// named by `image_names` (one per camera, in the cameras' order), which the caller writes into
// the images/ folder. InputError when a camera is not a pinhole or the folder cannot be written.
//  - LLFF: folder/poses_bounds.npy, with each camera's near and far bounds (LLFF needs
//    fx = fy and the principal point at the image centre; InputError otherwise).
//  - COLMAP text: folder/sparse/0/cameras.txt (one PINHOLE camera per distinct intrinsics),
//    images.txt (the world-to-camera quaternion and translation) and points3D.txt (the points
//    with their sRGB colours; no tracks).
void WriteLlffPoses(const LightField& lf, const std::filesystem::path& folder,
                    const std::vector<std::pair<double, double>>& bounds);
void WriteColmapText(const LightField& lf, const std::filesystem::path& folder,
                     const std::vector<std::string>& image_names, const std::vector<Vec3>& points,
                     const std::vector<Vec3f>& colours);

// Whether a .json file is a pose list (it names "images" and "M3x4" near its start).
bool IsPoseList(const std::filesystem::path& json_file);

// A light-field-renderer view name, as parsed.
struct LightFieldRendererName {
  std::string camera;  // the Blender camera's name, e.g. "Original Camera"
  int row = 0, col = 0;
  double y_mm = 0, x_mm = 0;  // offset from the centre camera along Blender's -up and right
  double lens_mm = 0, sensor_width_mm = 0;
};
std::optional<LightFieldRendererName> ParseLightFieldRendererName(
    const std::filesystem::path& path);

// The old HCI archive's cfg ("key : value" or "key = value;" lines, '#' comments), as parsed.
struct Hci2013Parameters {
  int cams_h = 0, cams_v = 0;
  double baseline_h = 0, baseline_v = 0;  // metres (cfg baseline_h, baseline_v or baseline)
  double focal_length = 0;                // cfg focal_length: metres with a sensor size, else px
  std::optional<double> sensor_size_h;    // metres
  std::optional<double> horopter;         // distance of zero disparity (cfg DH or horopter)
};
// InputError naming the file (and line) for a malformed line or a missing or non-positive value.
Hci2013Parameters ReadHci2013Parameters(const std::filesystem::path& cfg);

// Looking Glass quilts (FORMATS.md): one image tiling cols x rows views, view 0 (the leftmost
// camera) the bottom-left tile, the last the top-right; each tile floor(W / cols) x
// floor(H / rows) pixels, counted from the bottom-left corner. Named
// <stem>_qs<cols>x<rows>a<aspect>.
struct QuiltName {
  std::string stem;
  int cols = 0, rows = 0;
  double aspect = 0;  // width / height of the display a view is shown on
};
// Parses a quilt file name (an image extension and _qs<cols>x<rows>a<aspect> at the end of the
// stem); nullopt when the name is not one.
std::optional<QuiltName> ParseQuiltName(const std::filesystem::path& path);
// "<stem>_qs<cols>x<rows>a<aspect>" with the aspect in at most 4 significant digits.
std::string QuiltFileStem(const std::string& stem, int cols, int rows, double aspect);
// Top-left pixel of view k's tile in a quilt of the given size and grid.
inline std::pair<int, int> QuiltTileOrigin(int k, int cols, int rows, int width, int height) {
  const int tw = width / cols, th = height / rows;
  return {(k % cols) * tw, height - (k / cols + 1) * th};
}
// Loads a quilt as a 1 x (cols * rows) light field: shift-only cameras one unit apart along s,
// converging at infinity in drlf's frame (the quilt's own focal plane has disparity 0), pixels
// scaled to the display aspect. InputError naming the file for a bad name, an image too small
// for its grid, or an unreadable image.
LightField LoadQuilt(const std::filesystem::path& file, const LoadOptions& options = {});

// Writes lf as a drlf folder: dir/lightfield.json and dir/views/view_RR_CC.png (8- or 16-bit as
// the source, sRGB). Refuses an existing non-empty dir unless overwrite. Written to a temporary
// folder and renamed, so a failure leaves nothing behind.
void WriteManifestFolder(const LightField& lf, const std::filesystem::path& dir,
                         bool overwrite = false);

// The HCI benchmark's parameters.cfg, as parsed.
struct HciParameters {
  double focal_length_mm = 0, sensor_size_mm = 0, baseline_mm = 0, focus_distance_m = 0;
  int width = 0, height = 0, num_cams_x = 0, num_cams_y = 0;
  double disp_min = 0, disp_max = 0;
  // Focal length in pixels: focal_length_mm / sensor_size_mm * max(width, height).
  double FocalPx() const;
};
HciParameters ReadHciParameters(const std::filesystem::path& cfg);

}  // namespace drlf
