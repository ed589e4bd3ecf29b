// Looking Glass quilts (FORMATS.md): one image of cols x rows views, view 0 at the bottom left.

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <regex>

#include "drlf/image/image_io.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/lightfield/loaders_internal.h"
#include "drlf/util/error.h"

namespace drlf {
namespace fs = std::filesystem;

std::optional<QuiltName> ParseQuiltName(const fs::path& path) {
  if (!internal::IsImageFile(path)) return std::nullopt;
  static const std::regex kName(R"((.*)_qs(\d{1,4})x(\d{1,4})a(\d+(?:\.\d*)?|\.\d+))");
  const std::string stem = path.stem().string();
  std::smatch m;
  if (!std::regex_match(stem, m, kName)) return std::nullopt;
  QuiltName q;
  q.stem = m[1].str();
  q.cols = std::stoi(m[2].str());
  q.rows = std::stoi(m[3].str());
  try {
    q.aspect = std::stod(m[4].str());  // out_of_range for hundreds of digits
  } catch (const std::out_of_range&) {
    return std::nullopt;
  }
  if (!std::isfinite(q.aspect)) return std::nullopt;
  return q;
}

std::string QuiltFileStem(const std::string& stem, int cols, int rows, double aspect) {
  return fmt::format("{}_qs{}x{}a{:.4g}", stem, cols, rows, aspect);
}

LightField LoadQuilt(const fs::path& file, const LoadOptions& options) {
  const auto name = ParseQuiltName(file);
  if (!name)
    ThrowInputError("{}: not a quilt name (expected <stem>_qs<cols>x<rows>a<aspect>.png)",
                    file.string());
  if (name->cols < 1 || name->rows < 1 || !(name->aspect > 0))
    ThrowInputError("{}: quilt grid {}x{} with aspect {} is not valid", file.string(), name->cols,
                    name->rows, name->aspect);
  const Image quilt = ReadImage(file);
  const int tw = quilt.width() / name->cols, th = quilt.height() / name->rows;
  if (tw < 2 || th < 2)
    ThrowInputError("{}: a {}x{} image is too small for {}x{} views", file.string(), quilt.width(),
                    quilt.height(), name->cols, name->rows);
  const int n = name->cols * name->rows;
  const int bpp = BytesPerChannel(quilt.format()) * quilt.channels();
  // The display shows a tile stretched to the aspect: a pixel is aspect * th / tw as wide as tall,
  // so the vertical focal length in pixels is that much larger than the horizontal one.
  const double pixel_aspect = name->aspect * th / tw;
  Mat3 K = internal::ShiftOnlyIntrinsics(tw, th);
  K(1, 1) = K(0, 0) * pixel_aspect;
  std::vector<DataCamera> cameras(n);
  for (int k = 0; k < n; ++k) {
    const auto [x0, y0] = QuiltTileOrigin(k, name->cols, name->rows, quilt.width(), quilt.height());
    Image tile(tw, th, quilt.channels(), quilt.format(), quilt.encoding());
    for (int y = 0; y < th; ++y)
      std::memcpy(static_cast<uint8_t*>(tile.raw()) + static_cast<size_t>(y) * tw * bpp,
                  static_cast<const uint8_t*>(quilt.raw()) +
                      (static_cast<size_t>(y0 + y) * quilt.width() + x0) * bpp,
                  static_cast<size_t>(tw) * bpp);
    DataCamera& cam = cameras[k];
    cam.image = std::move(tile);
    cam.grid = GridIndex{0, k};
    // Shift-only: identity rotation, centre one unit per view along x (view 0 leftmost).
    cam.projection = Projection::FromKRt(K, Mat3::Identity(), -Vec3(k - 0.5 * (n - 1), 0, 0));
    cam.name = fmt::format("{} view {}", file.filename().string(), k);
  }
  (void)options;
  LightField lf(std::move(cameras), GridShape{1, n});
  lf.set_calibrated(false);
  lf.set_source_format("quilt");
  return lf;
}

}  // namespace drlf
