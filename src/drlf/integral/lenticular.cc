#include "drlf/integral/lenticular.h"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "drlf/image/color.h"
#include "drlf/util/error.h"
#include "drlf/util/parallel.h"

namespace drlf {

int InterlacedViewAt(const LensArray& array, double x_mm, int n) {
  const int lens = array.LensletAt(Vec2(x_mm, array.Centre(0).y()));
  if (lens < 0) return -1;
  const double u = (x_mm - array.Centre(lens).x()) / array.pitch_mm() + 0.5;  // 0..1 across
  const int k = std::clamp(static_cast<int>(std::floor(u * n)), 0, n - 1);
  return n - 1 - k;
}

Image InterlaceLenticular(const std::vector<Image>& views, const LensArray& array) {
  if (array.layout() != LensLayout::kLenticular)
    ThrowInputError("lens array {} is {}, not lenticular", array.spec().name,
                    ToString(array.layout()));
  if (views.empty()) ThrowInputError("lenticular interlace: no views");
  for (const Image& v : views)
    if (v.width() != views[0].width() || v.height() != views[0].height())
      ThrowInputError("lenticular interlace: views differ in size ({}x{} and {}x{})",
                      views[0].width(), views[0].height(), v.width(), v.height());
  const int n = static_cast<int>(views.size());
  const int W = array.print_width(), H = array.print_height();
  const double vw = views[0].width(), vh = views[0].height();
  const double sheet_w = W / array.px_per_mm();
  Image print = MakeRgbImage(W, H);
  // Per column: the view and the horizontal sample position (its lens's centre) in view pixels.
  std::vector<int> view_of(W);
  std::vector<double> u_of(W);
  for (int x = 0; x < W; ++x) {
    const Vec2 p = array.SheetFromPixel(x, 0);
    view_of[x] = InterlacedViewAt(array, p.x(), n);
    const int lens = array.LensletAt(Vec2(p.x(), array.Centre(0).y()));
    const double cx = lens >= 0 ? array.Centre(lens).x() : p.x();
    u_of[x] = (cx / sheet_w + 0.5) * vw - 0.5;
  }
  ParallelFor2D(W, H, [&](int x, int y) {
    if (view_of[x] < 0) return;
    const double v = (y + 0.5) / H * vh - 0.5;
    Vec3f c;
    if (!views[view_of[x]].Bilerp(u_of[x], v, &c)) return;
    for (int k = 0; k < 3; ++k) print.at(x, y, k) = c[k];
  });
  return print;
}

int DefaultLenticularViews(const LensArray& array) {
  return std::max(2, static_cast<int>(std::lround(array.pitch_mm() * array.px_per_mm())));
}

QuiltLayout LenticularViewLayout(const LensArray& array, int views) {
  return {views, 1, views * array.cols(), std::min(array.print_height(), 2048),
          array.spec().width_mm / array.spec().height_mm};
}

Image RenderLenticular(const LightField& lf, const LensArray& array, int views,
                       const QuiltCameraOptions& options, const RenderSettings& settings,
                       const Renderer& renderer) {
  kLenticularViewsSpec.Check(views);
  if (array.layout() != LensLayout::kLenticular)
    ThrowInputError("lens array {} is {}, not lenticular", array.spec().name,
                    ToString(array.layout()));
  const auto cameras = QuiltCameras(lf, LenticularViewLayout(array, views), options);
  std::vector<Image> rendered;
  rendered.reserve(cameras.size());
  for (const auto& c : cameras) rendered.push_back(renderer.Render(lf, c, settings).color);
  return InterlaceLenticular(rendered, array);
}

PitchTestStrip MakePitchTestStrip(const PitchTestOptions& o) {
  auto positive = [](const char* what, double v, double max) {
    if (!(std::isfinite(v) && v > 0 && v <= max))
      ThrowInputError("pitch test: {} must be in (0, {}], got {}", what, max, v);
  };
  positive("nominal lpi", o.nominal_lpi, 1000);
  positive("lpi step", o.step_lpi, 100);
  positive("dpi", o.dpi, 20000);
  positive("width", o.width_mm, 2000);
  positive("band height", o.band_mm, 500);
  if (!(o.gap_mm >= 0 && o.gap_mm <= 100)) ThrowInputError("pitch test: bad gap {}", o.gap_mm);
  if (!(o.label_mm >= 0 && o.label_mm < o.width_mm))
    ThrowInputError("pitch test: label margin {} mm must be smaller than the width", o.label_mm);
  if (o.bands_each_side < 0 || o.bands_each_side > 50)
    ThrowInputError("pitch test: bands each side must be 0 to 50, got {}", o.bands_each_side);
  if (o.nominal_lpi - o.bands_each_side * o.step_lpi <= 0)
    ThrowInputError("pitch test: nominal {} lpi minus {} steps of {} is not a positive pitch",
                    o.nominal_lpi, o.bands_each_side, o.step_lpi);

  PitchTestStrip strip;
  const double ppm = o.dpi / 25.4;
  const int nb = 2 * o.bands_each_side + 1;
  strip.band_rows = std::max(1, static_cast<int>(std::lround(o.band_mm * ppm)));
  const int gap = static_cast<int>(std::lround(o.gap_mm * ppm));
  const int W = static_cast<int>(std::lround(o.width_mm * ppm));
  const int H = nb * strip.band_rows + (nb + 1) * gap;
  strip.label_px = static_cast<int>(std::lround(o.label_mm * ppm));
  strip.image = MakeRgbImage(W, H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      for (int k = 0; k < 3; ++k) strip.image.at(x, y, k) = 0.2f;  // grey gaps

  for (int b = 0; b < nb; ++b) {
    const double lpi = o.nominal_lpi + (b - o.bands_each_side) * o.step_lpi;
    strip.lpi.push_back(lpi);
    const int top = gap + b * (strip.band_rows + gap);
    strip.band_top.push_back(top);
    // The band's lens lattice, centred on the sheet like every LensArray, two views per lens.
    LensArraySpec spec;
    spec.name = fmt::format("test {:g} lpi", lpi);
    spec.layout = LensLayout::kLenticular;
    spec.pitch_mm = 25.4 / lpi;
    spec.focal_mm = 1;
    spec.width_mm = W / ppm;
    spec.height_mm = strip.band_rows / ppm;
    spec.dpi = o.dpi;
    const LensArray band(spec);
    for (int x = 0; x < W; ++x) {
      const int view = InterlacedViewAt(band, band.SheetFromPixel(x, 0).x(), 2);
      const float v = view == 0 ? 0.0f : view == 1 ? 1.0f : 0.2f;
      for (int y = top; y < top + strip.band_rows; ++y)
        for (int k = 0; k < 3; ++k) strip.image.at(x, y, k) = v;
    }
  }

  if (strip.label_px > 0) {
    // Labels through Cairo: a white margin with each band's pitch.
    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, strip.label_px, H);
    cairo_t* cr = cairo_create(surface);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
    const double size = std::min(0.6 * strip.band_rows, 0.22 * strip.label_px);
    cairo_set_font_size(cr, size);
    for (int b = 0; b < nb; ++b) {
      const std::string text = fmt::format("{:.2f}", strip.lpi[b]);
      cairo_move_to(cr, 0.08 * strip.label_px,
                    strip.band_top[b] + 0.5 * strip.band_rows + 0.35 * size);
      cairo_show_text(cr, text.c_str());
    }
    cairo_surface_flush(surface);
    const unsigned char* data = cairo_image_surface_get_data(surface);
    const int stride = cairo_image_surface_get_stride(surface);
    for (int y = 0; y < H; ++y) {
      const auto* row = reinterpret_cast<const uint32_t*>(data + static_cast<size_t>(y) * stride);
      for (int x = 0; x < strip.label_px && x < W; ++x)
        for (int k = 0; k < 3; ++k)
          strip.image.at(x, y, k) = SrgbToLinear(((row[x] >> (16 - 8 * k)) & 0xff) / 255.0f);
    }
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
  }
  return strip;
}

}  // namespace drlf
