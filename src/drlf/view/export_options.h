#pragma once
// What a front end asks of a view's web page export (web/web_export.h writes it): the options and
// their ranges, stated here, below the web layer, so that the schema (view/schema.h,
// Schema::kExport) reads the same ranges that ExportWeb checks.

#include <cstdint>
#include <optional>

#include "drlf/lightfield/lightfield.h"
#include "drlf/util/enum_names.h"
#include "drlf/util/parameter.h"

namespace drlf {

enum class WebImageFormat { kJpeg, kPng };
inline constexpr EnumNames<WebImageFormat, 3> kWebImageFormatNames{
    "atlas image format",
    {{{WebImageFormat::kJpeg, "jpeg"},
      {WebImageFormat::kPng, "png"},
      {WebImageFormat::kJpeg, "jpg"}}}};

inline constexpr ParameterSpec kWebMaxSizeSpec{"export.max_size", {16, 16384}, "", "pixels", true};
inline constexpr ParameterSpec kWebMaxTextureSpec{
    "export.max_texture_size", {256, 16384}, "", "pixels", true};
inline constexpr ParameterSpec kWebQualitySpec{"export.jpeg_quality", {1, 100}, "", "", true};
inline constexpr ParameterSpec kWebDepthPlanesSpec{
    "export.depth_planes", {3, 1024}, "", "planes", true};
inline constexpr ParameterSpec kWebBudgetSpec{"export.budget_mb", {0.0625, 1e6}, "a budget", "MiB"};
inline constexpr ParameterSpec kWebGpuBudgetSpec{
    "export.gpu_budget_mb", {1, 1e6}, "a budget", "MiB"};
// Rows and columns of views kept, each (and at most the grid's).
inline constexpr ParameterSpec kWebViewsSpec{"export.views", {1, 4096}, "", "views", true};

struct WebExportOptions {
  // The longest side of a view in the page, in pixels (views are resized in linear light).
  int max_size = 1024;
  // Keep this many rows and columns of the grid, evenly spread over it (corners kept); nullopt:
  // every view. Only for grid light fields.
  std::optional<GridShape> views;
  // The download budget in bytes: what the folder may weigh in all. Views are resized, then
  // subsampled, until the folder fits. kWebBudgetSpec states its range in MiB.
  int64_t budget_bytes = int64_t{32} << 20;
  // The GPU memory budget in bytes: what the atlases may take on the graphics card once decoded
  // (4 bytes a texel, every atlas at the full atlas size). Views are resized, then subsampled,
  // until they fit, as for the download budget. kWebGpuBudgetSpec states its range in MiB; the
  // default, 256 MiB, is a quarter of a phone's or an integrated GPU's usual share.
  int64_t gpu_budget_bytes = int64_t{256} << 20;
  WebImageFormat format = WebImageFormat::kJpeg;
  int jpeg_quality = 90;
  // The largest atlas side (WebGL2's minimum MAX_TEXTURE_SIZE is 2048; 4096 is all but universal).
  int max_texture_size = 4096;
  // Precompute the click-to-focus depth map (depth from focus of the reference view).
  bool depth_map = true;
  int depth_planes = 48;
  bool overwrite = false;  // replace an existing folder
  bool show_progress = false;
};

}  // namespace drlf
