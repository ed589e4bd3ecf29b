// Lenticular interlace and the pitch test strip, checked by looking through the simulated sheet:
// from the angle of view k every lens shows view k, the strips repeat at the sheet's pitch, and
// on the test strip only the band printed at the sheet's true pitch looks flat.

#include "drlf/integral/lenticular.h"

#include <gtest/gtest.h>

#include "drlf/integral/simulate.h"
#include "drlf/render/render_testing.h"
#include "drlf/synth/synthetic.h"
#include "drlf/util/error.h"

namespace drlf {
namespace {

LensArraySpec Lenticular(double lpi, double focal, double w, double h, double dpi) {
  return LensArraySpec::Custom(LensLayout::kLenticular, 25.4 / lpi, focal, w, h, dpi);
}

std::vector<Image> FlatViews(int n) {
  std::vector<Image> views;
  for (int k = 0; k < n; ++k) {
    Image v = MakeRgbImage(16, 12);
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 16; ++x) {
        v.at(x, y, 0) = static_cast<float>(k) / n;
        v.at(x, y, 1) = 0.5f;
        v.at(x, y, 2) = 1.0f - static_cast<float>(k) / n;
      }
    views.push_back(v);
  }
  return views;
}

int ViewOfColour(const Vec3f& c, int n) { return static_cast<int>(std::lround(c[0] * n)); }

TEST(Lenticular, EachViewIsSeenFromItsAngle) {
  // 60 lpi at 1200 dpi: 20 print columns per lens, 2.5 per view for 8 views; 0.6 mm thick.
  const LensArray sheet(Lenticular(60, 0.6, 50, 10, 1200));
  const int n = 8;
  const Image print = InterlaceLenticular(FlatViews(n), sheet);
  // The strips repeat once per lens: view 0 appears in exactly one run of columns per lens, and
  // the print holds floor(50 mm * 60 / 25.4) = 118 lenses.
  EXPECT_EQ(sheet.cols(), 118);
  int runs = 0;
  bool in = false;
  for (int x = 0; x < print.width(); ++x) {
    const bool v0 = print.at(x, 5, 0) == 0.0f && print.at(x, 5, 1) == 0.5f;
    runs += v0 && !in;
    in = v0;
  }
  EXPECT_EQ(runs, 118);
  // Looking through the sheet from the direction of view k (the line through the principal point
  // meets the strip at u = (n - 1 - k + 0.5) / n across the lens), every lens shows view k; views
  // are in left-to-right camera order, so an eye moving left sees lower views.
  const double p = sheet.pitch_mm(), f = sheet.focal_mm();
  for (int k = 0; k < n; ++k) {
    const double u = (n - 1 - k + 0.5) / n;
    const double tan_a = (0.5 - u) * p / f;  // eye direction (x / z); print point c - f tan_a
    const auto view = SimulateView(print, sheet, Eye::InDirection(Vec3(tan_a, 0, 1)));
    int right = 0;
    for (int i = 0; i < sheet.size(); ++i) right += ViewOfColour(view.color[i], n) == k;
    EXPECT_GT(right, sheet.size() * 99 / 100) << "view " << k;
  }
}

TEST(Lenticular, PitchTestStripIsFlatOnlyAtTheSheetsPitch) {
  PitchTestOptions o;
  o.nominal_lpi = 60;
  o.step_lpi = 0.5;
  o.bands_each_side = 2;
  o.dpi = 600;
  o.width_mm = 150;
  o.band_mm = 3;
  o.gap_mm = 1;
  o.label_mm = 15;
  const PitchTestStrip strip = MakePitchTestStrip(o);
  ASSERT_EQ(strip.lpi.size(), 5u);
  EXPECT_DOUBLE_EQ(strip.lpi[0], 59.0);
  EXPECT_DOUBLE_EQ(strip.lpi[4], 61.0);
  // The label margin holds dark text on white.
  int dark = 0;
  for (int y = strip.band_top[0]; y < strip.band_top[0] + strip.band_rows; ++y)
    for (int x = 0; x < strip.label_px; ++x) dark += strip.image.at(x, y, 0) < 0.5f;
  EXPECT_GT(dark, 20);

  // Seen through a 60 lpi sheet in parallel light (all lenses at the same phase), band b shows
  // beats every 1 / |lpi_b - 60| inches: tone flips twice per beat across the pattern's width.
  const LensArray sheet(Lenticular(60, 1.0, strip.image.width() / (600 / 25.4),
                                   strip.image.height() / (600 / 25.4), 600));
  const auto view = SimulateView(strip.image, sheet, Eye::InDirection(Vec3(0.1, 0, 1)));
  const double pattern_mm = o.width_mm - o.label_mm - 2 * sheet.pitch_mm();
  for (size_t b = 0; b < strip.lpi.size(); ++b) {
    const int row = strip.band_top[b] + strip.band_rows / 2;
    int flips = 0, prev = -1;
    double lo = 1, hi = 0;
    for (int c = 0; c < sheet.cols(); ++c) {
      const int i = row * sheet.cols() + c;
      if (sheet.Centre(i).x() < -0.5 * o.width_mm + o.label_mm + sheet.pitch_mm()) continue;
      const float v = view.color[i][0];
      lo = std::min<double>(lo, v);
      hi = std::max<double>(hi, v);
      const int tone = v > 0.5f;
      if (prev >= 0 && tone != prev) ++flips;
      prev = tone;
    }
    const double beats = pattern_mm / 25.4 * std::abs(strip.lpi[b] - 60);
    std::printf("band %.1f lpi: %d tone flips (predicted %.1f), range %.2f-%.2f\n", strip.lpi[b],
                flips, 2 * beats, lo, hi);
    if (strip.lpi[b] == 60) {
      EXPECT_EQ(flips, 0);
      EXPECT_LT(hi - lo, 0.01);
    } else {
      EXPECT_NEAR(flips, 2 * beats, 1.5);
      EXPECT_GT(hi - lo, 0.9);
    }
  }
}

TEST(Lenticular, BadInput) {
  const LensArray hex(*FindLensArrayPreset("hex300"));
  EXPECT_THROW(InterlaceLenticular(FlatViews(4), hex), InputError);
  const LensArray sheet(Lenticular(60, 0.6, 20, 10, 600));
  EXPECT_THROW(InterlaceLenticular({}, sheet), InputError);
  std::vector<Image> mixed = FlatViews(2);
  mixed.push_back(MakeRgbImage(3, 3));
  EXPECT_THROW(InterlaceLenticular(mixed, sheet), InputError);
  PitchTestOptions o;
  o.nominal_lpi = -3;
  EXPECT_THROW(MakePitchTestStrip(o), InputError);
  o.nominal_lpi = 1;
  o.step_lpi = 0.5;
  o.bands_each_side = 3;
  EXPECT_THROW(MakePitchTestStrip(o), InputError);
}

TEST(Lenticular, DefaultViewsArePrintedPixelsPerLens) {
  // 600 dpi under 60 lpi: 10 printed pixels per lens, so 10 views; 300 dpi under 40 lpi: 7.5 -> 8.
  EXPECT_EQ(DefaultLenticularViews(LensArray(Lenticular(60, 0.6, 20, 10, 600))), 10);
  EXPECT_EQ(DefaultLenticularViews(LensArray(Lenticular(40, 0.6, 20, 10, 300))), 8);
  // One tile per view, one sample per lens across, the print's rows down (at most 2048).
  const LensArray sheet(Lenticular(60, 0.6, 20, 10, 600));
  const QuiltLayout layout = LenticularViewLayout(sheet, 7);
  EXPECT_EQ(layout.cols, 7);
  EXPECT_EQ(layout.rows, 1);
  EXPECT_EQ(layout.tile_width(), sheet.cols());
  EXPECT_EQ(layout.height, sheet.print_height());
  EXPECT_DOUBLE_EQ(layout.aspect, 2.0);
}

TEST(Lenticular, RenderNeedsTwoViewsAndALenticularSheet) {
  const SyntheticLightField s = testing::MakeRenderSample(4, 4, 40, 30);
  RenderSettings settings;
  settings.focal = FocalPlane::ParallelToSurface(s.lf.surface(), 40);
  QuiltCameraOptions co;
  co.focus_depth = 40;
  const auto renderer = MakeRenderer(RendererKind::kCoherent);
  const LensArray sheet(Lenticular(60, 0.6, 10, 5, 300));
  try {
    RenderLenticular(s.lf, sheet, 1, co, settings, *renderer);
    FAIL() << "expected a ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "lenticular.views");
    EXPECT_EQ(e.message(), "expected 2..256 views, got 1");
  }
  EXPECT_THROW(
      RenderLenticular(s.lf, LensArray(*FindLensArrayPreset("hex300")), 4, co, settings, *renderer),
      InputError);
  const Image print = RenderLenticular(s.lf, sheet, 4, co, settings, *renderer);
  EXPECT_EQ(print.width(), sheet.print_width());
  EXPECT_EQ(print.height(), sheet.print_height());
}

}  // namespace
}  // namespace drlf
