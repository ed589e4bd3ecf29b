#pragma once
// Looking Glass quilts (FORMATS.md): views from a horizontal line of camera positions, all
// converging on one focal plane, tiled cols x rows with view 0 (the leftmost camera) at the bottom
// left, in a file named <stem>_qs<cols>x<rows>a<aspect>. drlf reads them back (LoadQuilt).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "drlf/integral/integral.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/render/render.h"

namespace drlf {

// A device's quilt: grid, quilt size in pixels and the display's aspect (width / height).
struct QuiltPreset {
  std::string name;
  std::string device;
  int cols = 0, rows = 0;
  int width = 0, height = 0;
  double aspect = 1;
};
const std::vector<QuiltPreset>& QuiltPresets();
std::optional<QuiltPreset> FindQuiltPreset(const std::string& name);

struct QuiltLayout {
  int cols = 8, rows = 6;
  int width = 3360, height = 3360;  // quilt image size
  double aspect = 0.75;             // display aspect the views are framed for
  int views() const { return cols * rows; }
  int tile_width() const { return width / cols; }
  int tile_height() const { return height / rows; }
};
// The layout of a device preset (its grid, quilt size and aspect).
QuiltLayout QuiltLayoutOf(const QuiltPreset& preset);
// Throws InputError for a grid or size that leaves tiles under 2 pixels or a non-positive aspect.
void ValidateQuiltLayout(const QuiltLayout& layout);
// The file a quilt of this layout is written to for an output named `output`: its stem with
// _qs<cols>x<rows>a<aspect> appended (QuiltFileStem: the Looking Glass software reads the grid
// and aspect from the name), its extension kept when .png, .jpg or .jpeg, else .png.
std::filesystem::path QuiltOutputPath(const std::filesystem::path& output,
                                      const QuiltLayout& layout);

struct QuiltCameraOptions {
  // Camera positions along C's s axis, in camera spacings: view 0 at s_min, the last at s_max
  // (default: the light field's own extent along s), at t (default: the middle of C).
  std::optional<double> s_min, s_max, t;
  // Distance along C's normal of the plane the views converge on (the display plane). Required.
  double focus_depth = 0;
};

// The camera options of a quilt's (or a lenticular print's) views for a view resolved on lf, as
// drlf quilt derives them: converging where the focal surface meets the default camera's central
// ray (FocusDistanceOnAxis), on the row (t) of row_camera's centre when given (a view that names
// its camera; else the middle of C), from s_min to s_max along s (nullopt: the light field's
// extent). ParameterError("focus") when the focus meets that ray at infinity or on C.
QuiltCameraOptions QuiltCameraOptionsForView(const LightField& lf, const FocalSurface& focal,
                                             const DesiredCamera* row_camera,
                                             std::optional<double> s_min = std::nullopt,
                                             std::optional<double> s_max = std::nullopt);

// The desired cameras of the quilt's views: centres on the line, the orientation of the default
// camera, framed so the convergence plane appears the same in every view (off-axis, sheared
// frusta, as the Looking Glass renders): the default camera's vertical field of view, the layout's
// aspect across. InputError for a zero focus depth or an empty range.
std::vector<DesiredCamera> QuiltCameras(const LightField& lf, const QuiltLayout& layout,
                                        const QuiltCameraOptions& options);

// Renders every view and tiles them into the quilt (linear float RGB, layout.width x height;
// pixels outside the tiles black). Progress on stderr when show_progress.
Image RenderQuilt(const LightField& lf, const QuiltLayout& layout,
                  const std::vector<DesiredCamera>& cameras, const RenderSettings& settings,
                  const Renderer& renderer, bool show_progress = true);

}  // namespace drlf
