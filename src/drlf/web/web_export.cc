#include "drlf/web/web_export.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "drlf/analysis/depth_from_focus.h"
#include "drlf/image/color.h"
#include "drlf/lightfield/focus_range.h"
#include "drlf/util/error.h"
#include "drlf/util/log.h"
#include "drlf/util/parallel.h"
#include "drlf/util/staged_folder.h"
#include "drlf/view/schema.h"
#include "drlf/view/view_file.h"
#include "drlf/web/web_glsl_files.h"  // generated at build time from src/drlf/render/gl/
#include "drlf/web/web_page_files.h"  // generated at build time from src/drlf/web/page/

namespace drlf {

namespace fs = std::filesystem;
using OJson = nlohmann::ordered_json;

std::string ToString(WebImageFormat f) { return std::string(kWebImageFormatNames.Name(f)); }

namespace {

// A page shader with the GLSL it shares with the OpenGL renderer (render/gl/bilerp.glsl and
// aperture.glsl) spliced in at its lines `#include "NAME"` (GLSL has no #include).
std::string SpliceSharedGlsl(std::string text) {
  for (const auto& f : web_glsl::kFiles) {
    const std::string line = fmt::format("#include \"{}\"\n", f.name);
    const size_t at = text.find(line);
    if (at != std::string::npos)
      text.replace(at, line.size(), reinterpret_cast<const char*>(f.data), f.size);
  }
  return text;
}

}  // namespace

std::vector<WebPageFile> WebPageSources() {
  std::vector<WebPageFile> out;
  for (const auto& f : web_page::kFiles) {
    std::string content(reinterpret_cast<const char*>(f.data), f.size);
    out.push_back({f.name, SpliceSharedGlsl(std::move(content))});
  }
  return out;
}

namespace {

// The smallest view side the budget may shrink views to before it drops views instead.
constexpr int kMinBudgetSide = 96;
// JPEG codes 16x16 macroblocks (4:2:0): tiles start on multiples of 16, so no block mixes views.
constexpr int kTileAlign = 16;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) ThrowInputError("{}: cannot be read back", p.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteText(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  out.close();
  if (!out) ThrowInputError("{}: cannot be written", p.string());
}

// `count` indices spread evenly over 0..n-1, first and last included.
std::vector<int> Spread(int n, int count) {
  std::vector<int> out;
  if (count >= n) {
    for (int i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  if (count == 1) return {n / 2};
  for (int k = 0; k < count; ++k)
    out.push_back(static_cast<int>(std::lround(k * (n - 1.0) / (count - 1.0))));
  return out;
}

// How many of n grid rows (or columns) to keep, at most `target`: the most that are evenly spaced
// with both ends kept ((n - 1) divisible by (count - 1)), so the kept cameras form a regular
// lattice; `target` itself when no such count comes within half of it.
int UniformCount(int n, int target) {
  if (target >= n) return n;
  for (int c = target; c >= 2; --c)
    if ((n - 1) % (c - 1) == 0) return 2 * c >= target ? c : target;
  return target;
}

// A view resized to w x h in linear light (OpenImageIO's default filter), as 8-bit sRGB RGB.
std::vector<uint8_t> MakeTile(const Image& view, int w, int h) {
  const int sw = view.width(), sh = view.height();
  std::vector<float> linear(static_cast<size_t>(sw) * sh * 3);
  for (int y = 0; y < sh; ++y)
    for (int x = 0; x < sw; ++x) {
      const Vec3f c = view.LinearRgbAt(x, y);
      for (int k = 0; k < 3; ++k) linear[(static_cast<size_t>(y) * sw + x) * 3 + k] = c[k];
    }
  std::vector<float> resized;
  const float* src = linear.data();
  if (w != sw || h != sh) {
    OIIO::ImageBuf in(OIIO::ImageSpec(sw, sh, 3, OIIO::TypeDesc::FLOAT), linear.data());
    OIIO::ImageBuf out(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT));
    if (!OIIO::ImageBufAlgo::resize(out, in))
      ThrowInvalidArgument("resizing a view failed: {}", out.geterror());
    resized.resize(static_cast<size_t>(w) * h * 3);
    out.get_pixels(OIIO::ROI(0, w, 0, h, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, resized.data());
    src = resized.data();
  }
  std::vector<uint8_t> tile(static_cast<size_t>(w) * h * 3);
  for (size_t i = 0; i < tile.size(); ++i)
    tile[i] = static_cast<uint8_t>(EncodeToCode(std::max(0.0f, src[i]), ColorEncoding::kSRGB, 255));
  return tile;
}

struct Layout {
  int tile_w = 0, tile_h = 0;  // the views' size in the page
  int pitch_w = 0, pitch_h = 0;
  int cols = 0, rows = 0;  // tiles per atlas row and column
  int per_atlas = 0, atlases = 0;
  int atlas_w = 0, atlas_h = 0;
};

Layout MakeLayout(int n, int w, int h, int max_side) {
  Layout L;
  L.tile_w = w;
  L.tile_h = h;
  L.pitch_w = (w + kTileAlign - 1) / kTileAlign * kTileAlign;
  L.pitch_h = (h + kTileAlign - 1) / kTileAlign * kTileAlign;
  const int max_cols = std::max(1, max_side / L.pitch_w),
            max_rows = std::max(1, max_side / L.pitch_h);
  const int capacity = max_cols * max_rows;
  L.atlases = (n + capacity - 1) / capacity;
  const int per = (n + L.atlases - 1) / L.atlases;
  // Near-square atlases: as many columns as keep the atlas about as tall as wide.
  L.cols = std::clamp(static_cast<int>(std::ceil(std::sqrt(per * double(L.pitch_h) / L.pitch_w))),
                      1, max_cols);
  L.rows = (per + L.cols - 1) / L.cols;
  while (L.rows > max_rows) {
    ++L.cols;
    L.rows = (per + L.cols - 1) / L.cols;
  }
  L.per_atlas = L.cols * L.rows;
  L.atlas_w = L.cols * L.pitch_w;
  L.atlas_h = L.rows * L.pitch_h;
  return L;
}

// Encodes one atlas into `file` (its format from the extension) and returns the file's bytes.
std::string EncodeAtlas(const fs::path& file, const std::vector<uint8_t>& rgb, int w, int h,
                        const WebExportOptions& options) {
  auto out = OIIO::ImageOutput::create(file.string());
  if (!out) ThrowInputError("{}: no image writer: {}", file.string(), OIIO::geterror());
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  if (options.format == WebImageFormat::kJpeg) {
    spec.attribute("Compression", fmt::format("jpeg:{}", options.jpeg_quality));
    spec.attribute("CompressionQuality", options.jpeg_quality);
    // Full-resolution chroma: 4:2:0 would blur the colour edges that refocusing brings out.
    spec.attribute("jpeg:subsampling", "4:4:4");
  }
  if (!out->open(file.string(), spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgb.data()) ||
      !out->close())
    ThrowInputError("{}: cannot be written: {}", file.string(), out->geterror());
  std::string bytes = Slurp(file);
  fs::remove(file);
  return bytes;
}

struct Selection {
  std::vector<int> cameras;  // indices into lf
  std::optional<GridShape> grid;
  std::vector<GridIndex> cells;  // each kept camera's place in the kept grid
};

// The kept cameras in the order the page loads them: nearest the middle of the camera surface
// first (grid cells by their distance from the middle cell, camera lists by st from the mean), so
// that the first atlas to arrive holds the centre views and the page can show a preview.
void CentreFirst(const LightField& lf, Selection* s) {
  const size_t n = s->cameras.size();
  std::vector<double> dist(n);
  Vec2 mean = Vec2::Zero();
  for (int i : s->cameras) mean += lf.camera(i).st / static_cast<double>(n);
  for (size_t k = 0; k < n; ++k) {
    if (s->grid) {
      const double r = s->cells[k].row - (s->grid->rows - 1) / 2.0,
                   c = s->cells[k].col - (s->grid->cols - 1) / 2.0;
      dist[k] = r * r + c * c;
    } else {
      dist[k] = (lf.camera(s->cameras[k]).st - mean).squaredNorm();
    }
  }
  std::vector<size_t> order(n);
  for (size_t k = 0; k < n; ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return dist[a] < dist[b]; });
  Selection sorted;
  sorted.grid = s->grid;
  for (size_t k : order) {
    sorted.cameras.push_back(s->cameras[k]);
    if (s->grid) sorted.cells.push_back(s->cells[k]);
  }
  *s = std::move(sorted);
}

Selection Select(const LightField& lf, int rows, int cols) {
  Selection s;
  if (!lf.grid()) {
    for (size_t i = 0; i < lf.size(); ++i) s.cameras.push_back(static_cast<int>(i));
    CentreFirst(lf, &s);
    return s;
  }
  const std::vector<int> rs = Spread(lf.grid()->rows, rows), cs = Spread(lf.grid()->cols, cols);
  s.grid = GridShape{static_cast<int>(rs.size()), static_cast<int>(cs.size())};
  for (size_t r = 0; r < rs.size(); ++r)
    for (size_t c = 0; c < cs.size(); ++c) {
      const int i = lf.CameraAt(rs[r], cs[c]);
      if (i < 0) continue;
      s.cameras.push_back(i);
      s.cells.push_back({static_cast<int>(r), static_cast<int>(c)});
    }
  CentreFirst(lf, &s);
  return s;
}

std::string CameraName(const LightField& lf, int i) {
  const auto& g = lf.camera(i).grid;
  return g ? fmt::format("{},{}", g->row, g->col) : std::to_string(i);
}

OJson Mat34Json(const Mat34& M) {
  OJson rows = OJson::array();
  for (int r = 0; r < 3; ++r) rows.push_back({M(r, 0), M(r, 1), M(r, 2), M(r, 3)});
  return rows;
}
OJson VecJson(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
OJson Vec2Json(const Vec2& v) { return {v.x(), v.y()}; }

// The projection of a view resized by (kx, ky): u' = kx (u + 0.5) - 0.5 (pixel centres at integer
// coordinates, conventions.md).
Mat34 ScaledProjection(const Mat34& P, double kx, double ky) {
  Mat3 A = Mat3::Identity();
  A(0, 0) = kx;
  A(0, 2) = 0.5 * (kx - 1);
  A(1, 1) = ky;
  A(1, 2) = 0.5 * (ky - 1);
  return A * P;
}

// ExportWeb's request: ParameterError for options out of range and for a view the page cannot
// draw, OutputExistsError for a folder in the way (ExportWeb's contract).
void CheckExportRequest(const LightField& lf, const View& view, const fs::path& dir,
                        const WebExportOptions& options) {
  if (lf.size() == 0) ThrowInvalidArgument("ExportWeb: the light field has no views");
  kWebMaxSizeSpec.Check(options.max_size);
  kWebMaxTextureSpec.Check(options.max_texture_size);
  kWebQualitySpec.Check(options.jpeg_quality);
  kWebDepthPlanesSpec.Check(options.depth_planes);
  kWebBudgetSpec.Check(static_cast<double>(options.budget_bytes) / 1048576.0);
  kWebGpuBudgetSpec.Check(static_cast<double>(options.gpu_budget_bytes) / 1048576.0);
  if (options.views) {
    const std::string views(kWebViewsSpec.name);
    if (!lf.grid())
      ThrowParameterError(views,
                          "the light field is not a grid, so its views cannot be "
                          "subsampled by rows and columns");
    kWebViewsSpec.Check(options.views->rows);
    kWebViewsSpec.Check(options.views->cols);
    if (options.views->rows > lf.grid()->rows || options.views->cols > lf.grid()->cols)
      ThrowParameterError(views, "expected 1..{} rows and 1..{} columns, got {}x{}",
                          lf.grid()->rows, lf.grid()->cols, options.views->rows,
                          options.views->cols);
  }
  // The page draws one focal plane and an analytic aperture (its shader mirrors Aperture::Weight).
  if (!view.exclude.empty())
    ThrowParameterError("exclude", "the web page draws every exported view; leave none out");
  if (view.aperture.shape == ApertureShape::kImage)
    ThrowParameterError("aperture.shape",
                        "the web page draws box, tent, gaussian and disc apertures, not an image");
  if (view.aperture.shrink_at_edge)
    ThrowParameterError("aperture.shrink_at_edge",
                        "the web page draws one aperture per frame; it cannot shrink per ray");
  if (!std::holds_alternative<FocusDefault>(view.focus) &&
      !std::holds_alternative<FocusDepth>(view.focus) &&
      !std::holds_alternative<FocusDisparity>(view.focus) &&
      !std::holds_alternative<FocusPlane>(view.focus) &&
      !std::holds_alternative<FocusPoints>(view.focus))
    ThrowParameterError("focus",
                        "the web page draws one focal plane (parallel or tilted), not a "
                        "depth map or a plane set");
  CheckOutputFolder(dir, {options.overwrite, "drlf-data.js"});
}

// The views as the page gets them: which are kept, the atlas layout, each view's tile and each
// atlas as a script.
// The atlases' GPU memory: a texture array of `atlases` layers at the atlas size, 4 bytes a texel
// (SRGB8 is stored as RGBA8 by most drivers).
int64_t GpuBytes(const Layout& L) { return int64_t{4} * L.atlas_w * L.atlas_h * L.atlases; }

struct Atlases {
  Selection sel;
  Layout layout;
  std::vector<std::vector<uint8_t>> tiles;
  std::vector<std::string> atlas_js;
};

// Encodes the atlases (through files in out_dir, removed again) and, while the folder would
// exceed the budget with page_bytes of page sources, shrinks the views, then keeps fewer of
// them; each step is a note in report, with the atlases' bytes.
Atlases FitBudget(const LightField& lf, const WebExportOptions& options, int64_t page_bytes,
                  const fs::path& out_dir, WebExportReport* report) {
  const std::string ext = options.format == WebImageFormat::kJpeg ? ".jpg" : ".png";
  const std::string mime = options.format == WebImageFormat::kJpeg ? "image/jpeg" : "image/png";
  // Start from what was asked; shrink the views, then drop views, until the folder fits.
  double scale =
      std::min(1.0, options.max_size / static_cast<double>(std::max(lf.width(), lf.height())));
  int rows = lf.grid() ? (options.views ? options.views->rows : lf.grid()->rows) : 0;
  int cols = lf.grid() ? (options.views ? options.views->cols : lf.grid()->cols) : 0;
  if (scale < 1)
    report->notes.push_back(fmt::format("views resized from {}x{} to at most {} pixels a side",
                                        lf.width(), lf.height(), options.max_size));
  if (options.views && (rows < lf.grid()->rows || cols < lf.grid()->cols))
    report->notes.push_back(fmt::format("views subsampled to {}x{} of {}x{} as asked", rows, cols,
                                        lf.grid()->rows, lf.grid()->cols));
  // The metadata and depth map: a generous estimate per camera plus the map.
  const auto other_bytes = [&](int n, int w, int h) {
    return page_bytes + 4096 + int64_t{900} * n +
           (options.depth_map ? int64_t{w} * h * 2 * 4 / 3 + 1024 : 0);
  };

  Atlases out;
  Selection& sel = out.sel;
  Layout& layout = out.layout;
  std::vector<std::vector<uint8_t>>& tiles = out.tiles;
  std::vector<std::string>& atlas_js = out.atlas_js;
  for (int attempt = 0;; ++attempt) {
    sel = Select(lf, rows, cols);
    const int n = static_cast<int>(sel.cameras.size());
    const int w = std::max(1, static_cast<int>(std::lround(lf.width() * scale)));
    const int h = std::max(1, static_cast<int>(std::lround(lf.height() * scale)));
    if (std::max(w, h) > options.max_texture_size)
      ThrowParameterError(std::string(kWebMaxSizeSpec.name),
                          "views of {}x{} exceed the atlas limit of {} pixels", w, h,
                          options.max_texture_size);
    layout = MakeLayout(n, w, h, options.max_texture_size);
    // The GPU memory the atlases take decoded (RGBA8 on most GPUs, every layer at the atlas size):
    // over the GPU budget, shrink the views (then keep fewer of them) before encoding anything.
    const int64_t gpu = GpuBytes(layout);
    report->gpu_bytes = gpu;
    if (gpu > options.gpu_budget_bytes) {
      if (attempt > 24)
        ThrowParameterError(std::string(kWebGpuBudgetSpec.name),
                            "{:.1f} MiB cannot hold even {} views of {}x{} ({:.1f} MiB)",
                            options.gpu_budget_bytes / 1048576.0, n, w, h, gpu / 1048576.0);
      const double f = std::sqrt(options.gpu_budget_bytes / static_cast<double>(gpu)) * 0.97;
      if (std::max(w, h) * f >= kMinBudgetSide || !lf.grid() || (rows <= 2 && cols <= 2)) {
        report->notes.push_back(fmt::format(
            "{:.1f} MiB of GPU memory over the GPU budget of {:.1f} MiB: views resized from {}x{}",
            gpu / 1048576.0, options.gpu_budget_bytes / 1048576.0, w, h));
        scale *= std::min(f, 0.97);
        if (std::max(lf.width(), lf.height()) * scale < 8)
          ThrowParameterError(std::string(kWebGpuBudgetSpec.name),
                              "{:.1f} MiB is too small for {} views",
                              options.gpu_budget_bytes / 1048576.0, n);
      } else {
        const double keep = std::max(0.3, f * std::max(w, h) / kMinBudgetSide);
        const int new_rows = UniformCount(
            lf.grid()->rows, std::max(2, std::min(rows - 1, static_cast<int>(rows * keep))));
        const int new_cols = UniformCount(
            lf.grid()->cols, std::max(2, std::min(cols - 1, static_cast<int>(cols * keep))));
        report->notes.push_back(fmt::format(
            "{:.1f} MiB of GPU memory over the GPU budget of {:.1f} MiB: views subsampled from "
            "{}x{} to {}x{}",
            gpu / 1048576.0, options.gpu_budget_bytes / 1048576.0, rows, cols, new_rows, new_cols));
        rows = new_rows;
        cols = new_cols;
      }
      continue;
    }
    tiles.assign(n, {});
    ParallelFor(0, n,
                [&](int64_t k) { tiles[k] = MakeTile(lf.camera(sel.cameras[k]).image, w, h); });
    atlas_js.clear();
    int64_t atlas_bytes = 0;
    for (int a = 0; a < layout.atlases; ++a) {
      std::vector<uint8_t> rgb(static_cast<size_t>(layout.atlas_w) * layout.atlas_h * 3, 0);
      for (int slot = 0; slot < layout.per_atlas; ++slot) {
        const int k = a * layout.per_atlas + slot;
        if (k >= n) break;
        const int x0 = (slot % layout.cols) * layout.pitch_w,
                  y0 = (slot / layout.cols) * layout.pitch_h;
        // The tile, its last column and row repeated into the padding (no edge for JPEG to ring).
        for (int y = 0; y < layout.pitch_h; ++y)
          for (int x = 0; x < layout.pitch_w; ++x) {
            const int sx = std::min(x, w - 1), sy = std::min(y, h - 1);
            for (int c = 0; c < 3; ++c)
              rgb[(static_cast<size_t>(y0 + y) * layout.atlas_w + x0 + x) * 3 + c] =
                  tiles[k][(static_cast<size_t>(sy) * w + sx) * 3 + c];
          }
      }
      const std::string bytes = EncodeAtlas(out_dir / fmt::format("atlas-{}{}", a, ext), rgb,
                                            layout.atlas_w, layout.atlas_h, options);
      atlas_js.push_back(fmt::format(
          "// drlf export-web: texture atlas {} ({}x{}, {} views), as a data: URL so that a page "
          "opened from disk may upload it to WebGL.\n(window.DRLF_ATLASES = window.DRLF_ATLASES "
          "|| [])[{}] = \"data:{};base64,{}\";\n",
          a, layout.atlas_w, layout.atlas_h, std::min(layout.per_atlas, n - a * layout.per_atlas),
          a, mime, OIIO::Strutil::base64_encode(bytes)));
      atlas_bytes += static_cast<int64_t>(atlas_js.back().size());
    }
    const int64_t total = atlas_bytes + other_bytes(n, w, h);
    report->atlas_bytes = atlas_bytes;
    if (total <= options.budget_bytes) break;
    const double available = static_cast<double>(options.budget_bytes - other_bytes(n, w, h));
    if (available <= 0 || attempt > 12)
      ThrowParameterError(std::string(kWebBudgetSpec.name),
                          "{:.1f} MiB cannot hold even {} views of {}x{} ({:.1f} MiB)",
                          options.budget_bytes / 1048576.0, n, w, h, total / 1048576.0);
    // Bytes grow with the pixel count: shrink both sides by the square root of the excess.
    const double f = std::sqrt(available / atlas_bytes) * 0.95;
    if (std::max(w, h) * f >= kMinBudgetSide || !lf.grid() || (rows <= 2 && cols <= 2)) {
      const double new_scale = scale * std::min(f, 0.95);
      if (std::max(lf.width(), lf.height()) * new_scale < 8)
        ThrowParameterError(std::string(kWebBudgetSpec.name),
                            "{:.1f} MiB is too small for {} views",
                            options.budget_bytes / 1048576.0, n);
      report->notes.push_back(
          fmt::format("{:.1f} MiB over the budget of {:.1f} MiB: views resized from {}x{} to {}x{}",
                      total / 1048576.0, options.budget_bytes / 1048576.0, w, h,
                      std::lround(lf.width() * new_scale), std::lround(lf.height() * new_scale)));
      scale = new_scale;
    } else {
      // Keep the views at the smallest useful size and drop views instead (each axis by the
      // square root of what the size alone would need).
      const double keep = std::sqrt(std::max(
          f * f * std::max(w, h) * std::max(w, h) / double(kMinBudgetSide * kMinBudgetSide), 0.05));
      const int new_rows = UniformCount(
          lf.grid()->rows, std::max(2, std::min(rows - 1, static_cast<int>(rows * keep))));
      const int new_cols = UniformCount(
          lf.grid()->cols, std::max(2, std::min(cols - 1, static_cast<int>(cols * keep))));
      const double side_scale =
          kMinBudgetSide / static_cast<double>(std::max(lf.width(), lf.height()));
      const double new_scale = std::min(scale, std::max(side_scale, scale * f));
      report->notes.push_back(fmt::format(
          "{:.1f} MiB over the budget of {:.1f} MiB: views subsampled from {}x{} to {}x{} and "
          "resized from {}x{} to {}x{}",
          total / 1048576.0, options.budget_bytes / 1048576.0, rows, cols, new_rows, new_cols, w, h,
          std::lround(lf.width() * new_scale), std::lround(lf.height() * new_scale)));
      rows = new_rows;
      cols = new_cols;
      scale = new_scale;
    }
  }
  return out;
}

// The exported light field: the kept views at their page size, with their projections scaled
// to match, on the source's camera surface (so st keeps the source's camera spacing and a view
// file means the same on both).
LightField PageLightField(const LightField& lf, const Atlases& atlases) {
  const Selection& sel = atlases.sel;
  const std::vector<std::vector<uint8_t>>& tiles = atlases.tiles;
  const int n = static_cast<int>(sel.cameras.size());
  const int w = atlases.layout.tile_w, h = atlases.layout.tile_h;
  const double kx = w / static_cast<double>(lf.width()), ky = h / static_cast<double>(lf.height());
  std::vector<DataCamera> cams(n);
  for (int k = 0; k < n; ++k) {
    const DataCamera& src = lf.camera(sel.cameras[k]);
    DataCamera& c = cams[k];
    c.image = Image(w, h, 3, PixelFormat::kU8, ColorEncoding::kSRGB);
    std::copy(tiles[k].begin(), tiles[k].end(), c.image.data<uint8_t>());
    c.projection = Projection(ScaledProjection(src.pixel_from_world(), kx, ky));
    c.name = src.name;
    if (sel.grid) c.grid = sel.cells[k];
  }
  LightField web(std::move(cams), sel.grid, lf.surface());
  web.depth_range = lf.depth_range;
  web.set_calibrated(lf.calibrated());
  return web;
}

// Click-to-focus: the reference view's depth from focus (Ch. 10), as inverse depths q = 1/z
// quantised to 16 bits (code 0: unknown); null without one (a note in report when it failed).
OJson DepthMapJson(const LightField& web, const WebExportOptions& options,
                   WebExportReport* report) {
  OJson depth_json = nullptr;
  if (options.depth_map && web.size() >= 2) {
    const int w = web.width(), h = web.height();
    DepthOptions d;
    d.view = web.CentreCamera();
    d.planes = options.depth_planes;
    d.scores.show_progress = options.show_progress;
    try {
      const DepthMap map = DepthFromFocus(web, d);
      const DisparityModel& m = web.disparity_model();
      std::vector<double> q(static_cast<size_t>(w) * h, std::nan(""));
      double lo = INFINITY, hi = -INFINITY;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const float disp = map.disparity.at(x, y, 0);
          if (!std::isfinite(disp)) continue;
          const double v = m.InverseDistanceFromDisparity(disp);
          q[static_cast<size_t>(y) * w + x] = v;
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
      if (lo <= hi) {
        if (hi == lo) hi = lo + 1e-9;
        std::string codes(q.size() * 2, '\0');
        for (size_t i = 0; i < q.size(); ++i) {
          const uint16_t c =
              std::isfinite(q[i])
                  ? static_cast<uint16_t>(1 + std::lround((q[i] - lo) / (hi - lo) * 65534))
                  : 0;
          codes[2 * i] = static_cast<char>(c & 0xff);  // little-endian
          codes[2 * i + 1] = static_cast<char>(c >> 8);
        }
        depth_json = {{"camera", web.CentreCamera()},
                      {"width", w},
                      {"height", h},
                      {"q_min", lo},
                      {"q_max", hi},
                      {"d_min", m.DisparityFromInverseDistance(lo)},
                      {"d_max", m.DisparityFromInverseDistance(hi)},
                      {"planes", options.depth_planes},
                      {"codes_u16le_base64", OIIO::Strutil::base64_encode(codes)}};
      }
    } catch (const InputError& e) {
      DRLF_LOG_WARN("no click-to-focus depth map: {}", e.what());
      report->notes.push_back(fmt::format("no click-to-focus depth map: {}", e.what()));
    }
  }
  return depth_json;
}

// The view fields whose values the page reads from a view file or sets with its inputs, each with
// a range in the schema (view/schema.h).
constexpr const char* kPageRangeFields[] = {"focus.depth", "focus.disparity", "aperture.size",
                                            "aperture.aspect", "aperture.angle_deg"};

// Their ranges as every front end's (data.ranges, keyed by the row's path): the spec's bounds,
// open or closed, whether it takes inf and 0, and what it expects (ParameterSpec::Expected, the
// library's words, for the page's refusal of a view file), and the row's widget range where it has
// one (the page's sliders).
OJson PageRanges() {
  OJson ranges = OJson::object();
  for (const char* path : kPageRangeFields) {
    const SchemaField& f = Field(Schema::kView, path);
    const NumberRange& r = f.spec->range;
    OJson j = {{"lo", r.lo},
               {"hi", r.hi},
               {"lo_open", r.lo_open},
               {"hi_open", r.hi_open},
               {"infinity", r.infinity},
               {"nonzero", r.nonzero},
               {"expected", f.spec->Expected()}};
    if (f.has_widget())
      j["widget"] = {{"lo", f.widget_lo}, {"hi", f.widget_hi}, {"log", f.widget_log}};
    ranges[std::string(path)] = j;
  }
  return ranges;
}

// The names the page reads in a view file for its enum fields, each spelling the library's table
// takes (lower case, aliases such as disk and renormalise) to its canonical name, with the choices
// its refusal lists; and the defaults of the aperture's fields, which the page fills in where a
// view file leaves them out. From the schema rows, so the page parses and defaults as view files
// do.
template <typename E, size_t N>
OJson PageNames(const EnumNames<E, N>& table) {
  OJson names = OJson::object();
  for (const auto& n : table.names) {
    std::string lower(n.name);
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    names[lower] = std::string(table.Name(n.value));
  }
  return {{"choices", table.Choices()}, {"names", names}};
}

OJson PageDefaults() {
  OJson defaults = OJson::object();
  for (const char* path : {"aperture.shape", "aperture.size", "aperture.aspect",
                           "aperture.angle_deg", "aperture.vignetting"}) {
    const SchemaField& f = Field(Schema::kView, path);
    if (f.kind == FieldKind::kEnum)
      defaults[path] = f.default_text;
    else
      defaults[path] = std::stod(f.default_text);
  }
  return defaults;
}

// The disparity range the page offers, pixels per camera spacing (signed): the suggested focus
// range joined with the depth map's.
OJson DisparityRangeJson(const FocusRange& range, const OJson& depth_json) {
  double lo = std::min(range.near_disparity, range.far_disparity);
  double hi = std::max(range.near_disparity, range.far_disparity);
  if (depth_json.is_object()) {
    const double a = depth_json["d_min"], b = depth_json["d_max"];
    lo = std::min({lo, a, b});
    hi = std::max({hi, a, b});
  }
  return {{"lo", lo}, {"hi", hi}};
}

// The metadata the page reads (drlf-data.js): cameras, their atlas tiles, the camera surface,
// the grid lattice, the disparity model, the schema's ranges of the fields the page reads and
// sets, the suggested focus range, the opening view (with its aperture's aspect and angle), the
// depth map and the views left out.
OJson PageData(ViewSession& session, const LightField& web, const Atlases& atlases,
               const WebExportOptions& options, const View& view, const ResolvedView& resolved,
               const DesiredCamera& default_camera, const fs::path& dir, const OJson& depth_json,
               const std::vector<std::string>& dropped_views) {
  const LightField& lf = session.light_field();
  const Layout& layout = atlases.layout;
  const std::vector<int>& source_camera = atlases.sel.cameras;  // each kept view's index in lf
  const int n = static_cast<int>(source_camera.size()), w = layout.tile_w, h = layout.tile_h;
  OJson data;
  data["drlf_web"] = 1;
  data["name"] = lf.source_format();
  data["source"] = {{"width", lf.width()},
                    {"height", lf.height()},
                    {"views", lf.size()},
                    {"grid", lf.grid() ? OJson{lf.grid()->rows, lf.grid()->cols} : OJson(nullptr)}};
  data["view_size"] = {w, h};
  OJson atlas_bytes = OJson::array();
  for (const std::string& js : atlases.atlas_js) atlas_bytes.push_back(js.size());
  data["atlas"] = {{"count", layout.atlases},  {"width", layout.atlas_w},
                   {"height", layout.atlas_h}, {"cols", layout.cols},
                   {"rows", layout.rows},      {"format", ToString(options.format)},
                   {"bytes", atlas_bytes}};
  OJson cameras = OJson::array();
  for (int k = 0; k < n; ++k) {
    const DataCamera& c = web.camera(k);
    const int a = k / layout.per_atlas, slot = k % layout.per_atlas;
    cameras.push_back(
        {{"name", CameraName(lf, source_camera[k])},
         {"source_index", source_camera[k]},
         {"grid", c.grid ? OJson{c.grid->row, c.grid->col} : OJson(nullptr)},
         {"st", Vec2Json(c.st)},
         {"P", Mat34Json(c.pixel_from_world())},
         {"atlas", a},
         {"tile", {(slot % layout.cols) * layout.pitch_w, (slot / layout.cols) * layout.pitch_h}}});
  }
  data["cameras"] = cameras;
  const CameraSurface& C = web.surface();
  {
    // st_from_world restricted to C, affine (StFromDesiredPixel's construction).
    Mat34 st_from_world = Mat34::Zero();
    const Vec2 st_o = C.st_from_world(C.origin());
    for (int j = 0; j < 3; ++j)
      st_from_world.block<2, 1>(0, j) = C.st_from_world(C.origin() + Vec3::Unit(j)) - st_o;
    st_from_world.block<2, 1>(0, 3) = st_o - st_from_world.block<2, 3>(0, 0) * C.origin();
    st_from_world(2, 3) = 1.0;
    data["surface"] = {{"origin", VecJson(C.origin())},
                       {"s_axis", VecJson(C.s_axis())},
                       {"t_axis", VecJson(C.t_axis())},
                       {"normal", VecJson(C.normal())},
                       {"st_from_world", Mat34Json(st_from_world)}};
  }
  if (web.grid()) {
    OJson lookup = OJson::array();
    for (int r = 0; r < web.grid()->rows; ++r)
      for (int c = 0; c < web.grid()->cols; ++c) lookup.push_back(web.CameraAt(r, c));
    const Vec2 o = web.st_from_grid(0, 0);
    data["grid"] = {{"rows", web.grid()->rows},
                    {"cols", web.grid()->cols},
                    {"cameras", lookup},
                    {"origin", Vec2Json(o)},
                    {"col_step", Vec2Json(web.st_from_grid(1, 0) - o)},
                    {"row_step", Vec2Json(web.st_from_grid(0, 1) - o)}};
    // The spacing of the kept lattice in source grid steps (1 unless subsampled).
    const auto stride = [](int n, int kept) { return kept > 1 ? (n - 1.0) / (kept - 1.0) : 1.0; };
    data["grid_stride"] = std::max(stride(lf.grid()->rows, web.grid()->rows),
                                   stride(lf.grid()->cols, web.grid()->cols));
  } else {
    data["grid"] = nullptr;
    data["grid_stride"] = 1;
  }
  const DisparityModel& model = lf.disparity_model();
  data["disparity_model"] = {{"alpha", model.alpha}, {"beta", model.beta}};
  // The one rule for sets without calibration (DisparityModel::depth_known): where it is false
  // the page speaks in disparity and camera spacings and never shows a depth.
  data["depth_known"] = model.depth_known();
  data["ranges"] = PageRanges();
  data["names"] = {{"aperture.shape", PageNames(kApertureShapeNames)},
                   {"aperture.vignetting", PageNames(kVignettingNames)}};
  data["defaults"] = PageDefaults();
  {
    const FocusRange range = SuggestFocusRange(lf);
    data["focus_range_q"] = {model.InverseDistanceFromDisparity(range.near_disparity),
                             model.InverseDistanceFromDisparity(range.far_disparity)};
    data["disparity_range"] = DisparityRangeJson(range, depth_json);
  }
  data["default_camera"] = {{"P", Mat34Json(default_camera.projection().pixel_from_world())},
                            {"width", default_camera.width()},
                            {"height", default_camera.height()}};
  {
    // The opening view, as a view file (the page reads view files), and the default focus (the
    // session's one rule, for the view's camera).
    View default_view = view;
    default_view.focus = FocusDefault{};
    const ResolvedView def = session.Resolve(default_view);
    const HPlane& dp = std::get<FocalPlane>(def.settings.focal).plane();
    data["default_focus_plane"] = {dp.pi.x(), dp.pi.y(), dp.pi.z(), dp.pi.w()};
    View opening = WithCamera(view, resolved.camera);
    data["view"] = ViewToJson(opening, dir);
  }
  data["depth_map"] = depth_json;
  data["dropped_views"] = dropped_views;
  return data;
}

// Writes the page's files, the metadata and the atlases into out_dir (each file's size in
// report), then manifest.json.
void WritePage(const fs::path& out_dir, const std::vector<WebPageFile>& page, const OJson& data,
               const Atlases& atlases, const WebExportOptions& options, bool depth_map,
               WebExportReport* report) {
  const Layout& layout = atlases.layout;
  const Selection& sel = atlases.sel;
  const std::vector<std::string>& atlas_js = atlases.atlas_js;
  const int n = static_cast<int>(sel.cameras.size()), w = layout.tile_w, h = layout.tile_h;
  const auto add = [&](const std::string& name, const std::string& text) {
    WriteText(out_dir / name, text);
    report->files.emplace_back(name, static_cast<int64_t>(text.size()));
  };
  for (const auto& f : page)
    if (f.name.size() < 5 || f.name.substr(f.name.size() - 5) != ".glsl") add(f.name, f.content);
  {
    // The shaders, from their .glsl sources, as strings of a script (no fetch from file://).
    OJson shaders = OJson::object();
    for (const auto& f : page)
      if (f.name.size() >= 5 && f.name.substr(f.name.size() - 5) == ".glsl")
        shaders[f.name] = f.content;
    add("drlf-shaders.js",
        "// drlf export-web: the page's GLSL (src/drlf/web/page/*.glsl).\n"
        "window.DRLF_SHADERS = " +
            shaders.dump(1) + ";\n");
  }
  add("drlf-data.js",
      "// drlf export-web: the light field's cameras, surface and grid.\n"
      "window.DRLF_DATA = " +
          data.dump() + ";\n");
  for (int a = 0; a < layout.atlases; ++a) add(fmt::format("atlas-{}.js", a), atlas_js[a]);

  int64_t total = 0;
  for (const auto& [name, bytes] : report->files) total += bytes;
  OJson manifest;
  manifest["drlf_web"] = 1;
  manifest["budget_bytes"] = options.budget_bytes;
  manifest["files"] = OJson::object();
  for (const auto& [name, bytes] : report->files) manifest["files"][name] = bytes;
  // manifest.json itself is small; count it approximately before it exists.
  total += 2048;
  report->total_bytes = total;
  manifest["total_bytes"] = total;
  manifest["source"] = data["source"];
  manifest["kept"] = {{"views", n},
                      {"grid", sel.grid ? OJson{sel.grid->rows, sel.grid->cols} : OJson(nullptr)},
                      {"width", w},
                      {"height", h}};
  manifest["image_format"] = ToString(options.format);
  if (options.format == WebImageFormat::kJpeg) manifest["jpeg_quality"] = options.jpeg_quality;
  manifest["atlases"] = {{"count", layout.atlases},
                         {"width", layout.atlas_w},
                         {"height", layout.atlas_h},
                         {"max_texture_size", options.max_texture_size}};
  manifest["dropped_views"] = report->dropped_views;
  manifest["notes"] = report->notes;
  manifest["depth_map"] = depth_map;
  manifest["depth_known"] = data["depth_known"];
  manifest["disparity_range"] = data["disparity_range"];
  manifest["gpu_budget_bytes"] = options.gpu_budget_bytes;
  manifest["gpu_bytes"] = report->gpu_bytes;
  WriteText(out_dir / "manifest.json", manifest.dump(2) + "\n");
}

}  // namespace

WebExportReport ExportWeb(const LightField& lf, const View& view, const fs::path& dir,
                          const WebExportOptions& options) {
  // A session over lf, which it does not own: lf outlives the call.
  ViewSession session(std::shared_ptr<const LightField>(std::shared_ptr<const LightField>(), &lf));
  return ExportWeb(session, view, dir, options);
}

WebExportReport ExportWeb(ViewSession& session, const View& view, const fs::path& dir,
                          const WebExportOptions& options) {
  const LightField& lf = session.light_field();
  CheckExportRequest(lf, view, dir, options);
  const ResolvedView resolved = session.Resolve(view);
  const DesiredCamera default_camera = DesiredCamera::Default(lf);

  WebExportReport report;
  report.budget_bytes = options.budget_bytes;
  report.gpu_budget_bytes = options.gpu_budget_bytes;
  report.source_width = lf.width();
  report.source_height = lf.height();
  report.source_views = static_cast<int>(lf.size());
  report.source_grid = lf.grid();

  // The page's own files first: their weight comes off the budget before the views'.
  const std::vector<WebPageFile> page = WebPageSources();
  int64_t page_bytes = 0;
  for (const auto& f : page) page_bytes += static_cast<int64_t>(f.content.size());

  StagedFolder staged(dir, {options.overwrite, "drlf-data.js"});
  const Atlases atlases = FitBudget(lf, options, page_bytes, staged.path(), &report);
  const LightField web = PageLightField(lf, atlases);
  report.view_width = atlases.layout.tile_w;
  report.view_height = atlases.layout.tile_h;
  report.kept_views = static_cast<int>(atlases.sel.cameras.size());
  report.kept_grid = atlases.sel.grid;
  report.atlases = atlases.layout.atlases;
  report.atlas_width = atlases.layout.atlas_w;
  report.atlas_height = atlases.layout.atlas_h;
  {
    std::vector<uint8_t> kept(lf.size(), 0);
    for (int i : atlases.sel.cameras) kept[i] = 1;
    for (size_t i = 0; i < lf.size(); ++i)
      if (!kept[i]) report.dropped_views.push_back(CameraName(lf, static_cast<int>(i)));
  }

  const OJson depth_json = DepthMapJson(web, options, &report);
  const OJson data = PageData(session, web, atlases, options, view, resolved, default_camera, dir,
                              depth_json, report.dropped_views);
  WritePage(staged.path(), page, data, atlases, options, !depth_json.is_null(), &report);
  staged.Commit();
  return report;
}

}  // namespace drlf
