#include "drlf/integral/simulate.h"

#include <OpenImageIO/imageio.h>

#include <cmath>

#include "drlf/image/color.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/error.h"
#include "drlf/util/parallel.h"

namespace drlf {
namespace fs = std::filesystem;

Vec2 PrintPointSeen(const LensArray& array, int i, const Eye& eye) {
  const Vec2 c = array.Centre(i);
  const double f = array.focal_mm();
  // The line through the principal point (z = 0) parallel to the viewing direction meets the
  // print (z = -f) at c + (c - e) f / e_z (Section 8's paraxial lens).
  if (eye.at_infinity) return c - eye.v.head<2>() * (f / eye.v.z());
  return c + (c - eye.v.head<2>()) * (f / eye.v.z());
}

LensletView SimulateView(const Image& print, const LensArray& array, const Eye& eye,
                         const SimulateOptions& options) {
  if (print.width() != array.print_width() || print.height() != array.print_height())
    ThrowInputError(
        "the print is {}x{} pixels, but lens array {} at {:g} dpi needs {}x{} (a {:g} x {:g} mm "
        "sheet)",
        print.width(), print.height(), array.spec().name, array.spec().dpi, array.print_width(),
        array.print_height(), array.spec().width_mm, array.spec().height_mm);
  if (!(eye.v.allFinite() && eye.v.z() > 0))
    ThrowInvalidArgument("eye must be in front of the sheet (z > 0), got ({}, {}, {})", eye.v.x(),
                         eye.v.y(), eye.v.z());
  const int n = array.size();
  LensletView view;
  view.color.assign(n, Vec3f::Zero());
  view.seen.assign(n, 0);
  view.zoned.assign(n, 0);
  ParallelFor(0, n, [&](int64_t i) {
    const Vec2 x_mm = PrintPointSeen(array, static_cast<int>(i), eye);
    // A printed pixel is a square of ink: the lens sees the one pixel under the point (no
    // interpolation, which would blend neighbouring cells at their borders). The eye is in the
    // zone of another lenslet when that pixel belongs to another cell.
    const Vec2 p = array.PixelFromSheet(x_mm);
    const int px = static_cast<int>(std::floor(p.x() + 0.5));
    const int py = static_cast<int>(std::floor(p.y() + 0.5));
    const bool on_paper = px >= 0 && py >= 0 && px < print.width() && py < print.height();
    const bool zoned =
        on_paper ? array.LensletAt(array.SheetFromPixel(px, py)) != i : array.LensletAt(x_mm) != i;
    view.zoned[i] = zoned;
    if (zoned && options.blockers) {
      view.seen[i] = 1;  // the blocker is seen: black
      return;
    }
    if (!on_paper) return;
    view.color[i] = print.LinearRgbAt(px, py);
    view.seen[i] = 1;
  });
  return view;
}

Image LensletImage(const LensletView& view, const LensArray& array) {
  Image out = MakeRgbImage(array.cols(), array.rows());
  for (int r = 0; r < array.rows(); ++r)
    for (int c = 0; c < array.cols(); ++c)
      for (int k = 0; k < 3; ++k) out.at(c, r, k) = view.color[r * array.cols() + c][k];
  return out;
}

Image PaintLensletView(const LensletView& view, const LensArray& array, double px_per_mm) {
  if (!(px_per_mm > 0 && std::isfinite(px_per_mm)))
    ThrowInvalidArgument("PaintLensletView: scale must be positive");
  const int w = std::max(1, static_cast<int>(std::lround(array.spec().width_mm * px_per_mm)));
  const int h = std::max(1, static_cast<int>(std::lround(array.spec().height_mm * px_per_mm)));
  Image out = MakeRgbImage(w, h);
  ParallelFor2D(w, h, [&](int x, int y) {
    const Vec2 p((x + 0.5 - 0.5 * w) / px_per_mm, (y + 0.5 - 0.5 * h) / px_per_mm);
    const int i = array.LensletAt(p);
    if (i < 0) return;
    for (int k = 0; k < 3; ++k) out.at(x, y, k) = view.color[i][k];
  });
  return out;
}

void WriteAnimatedGif(const fs::path& path, const std::vector<Image>& frames, int frames_per_second,
                      bool overwrite) {
  if (frames.empty()) ThrowInvalidArgument("WriteAnimatedGif: no frames");
  AtomicFile file(path, overwrite);
  const std::string tmp = file.temp_path().string();
  const int w = frames[0].width(), h = frames[0].height();
  auto out = OIIO::ImageOutput::create("gif");
  if (!out) ThrowInputError("{}: OpenImageIO has no GIF writer", path.string());
  std::vector<OIIO::ImageSpec> specs(frames.size(),
                                     OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::UINT8));
  for (auto& s : specs) {
    s.attribute("FramesPerSecond", OIIO::TypeRational,
                std::array<int, 2>{frames_per_second, 1}.data());
    s.attribute("gif:LoopCount", 0);
  }
  auto fail = [&](const std::string& why) {
    ThrowInputError("{}: cannot write GIF: {}", path.string(), file.InTargetTerms(why));
  };
  if (!out->open(tmp, static_cast<int>(specs.size()), specs.data())) fail(out->geterror());
  std::vector<uint8_t> buffer(static_cast<size_t>(w) * h * 3);
  for (size_t f = 0; f < frames.size(); ++f) {
    if (frames[f].width() != w || frames[f].height() != h)
      ThrowInvalidArgument("WriteAnimatedGif: frames differ in size");
    if (f > 0 && !out->open(tmp, specs[f], OIIO::ImageOutput::AppendSubimage))
      fail(out->geterror());
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int k = 0; k < 3; ++k)
          buffer[(static_cast<size_t>(y) * w + x) * 3 + k] = static_cast<uint8_t>(
              EncodeToCode(frames[f].LinearAt(x, y, k), ColorEncoding::kSRGB, 255));
    if (!out->write_image(OIIO::TypeDesc::UINT8, buffer.data())) fail(out->geterror());
  }
  if (!out->close()) fail(out->geterror());
  file.Commit();
}

}  // namespace drlf
