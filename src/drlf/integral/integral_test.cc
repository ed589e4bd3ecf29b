// Integral photographs of the built-in sample, seen through the simulated lens array: each view
// matches drlf's direct render from that eye at lenslet resolution, the parallax between two eyes
// is the one the scene's depths predict, moving the array from in front of the object to behind
// it flips the parallax, zoning starts at the paraxial angle, and prints carry their dpi.

#include "drlf/integral/integral.h"

#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include "drlf/image/color.h"
#include "drlf/image/image_io.h"
#include "drlf/image/metrics.h"
#include "drlf/integral/integral_testing.h"
#include "drlf/integral/simulate.h"
#include "drlf/synth/synthetic.h"
#include "drlf/testing/testing.h"
#include "drlf/util/error.h"
#include "drlf/util/parallel.h"

namespace drlf {
namespace {

const SyntheticLightField& Sample() { return testing::IntegralSample(); }

LensArraySpec Spec(LensLayout layout, double pitch, double focal, double w, double h, double dpi) {
  return LensArraySpec::Custom(layout, pitch, focal, w, h, dpi);
}

RenderSettings FocusAt(double z) {
  RenderSettings s;
  s.focal = FocalPlane::ParallelToSurface(Sample().lf.surface(), z);
  s.aperture = Aperture(ApertureShape::kTent, 2);
  return s;
}

// A placement facing the cameras (identity rotation: sheet x = world x, into the sheet = +z).
ArrayPlacement PlaceAt(const Vec3& centre, double world_per_mm) {
  ArrayPlacement p;
  p.centre = centre;
  p.world_per_mm = world_per_mm;
  return p;
}

Image RenderPrint(const LensArray& array, const ArrayPlacement& place, double focus,
                  IntegralStats* stats = nullptr) {
  const auto renderer = MakeRenderer(RendererKind::kRayTrace);
  IntegralOptions o;
  o.show_progress = false;
  return RenderIntegral(Sample().lf, array, place, FocusAt(focus), *renderer, o, stats);
}

// drlf's direct render from the eye, built independently of the lenslet cameras: a pinhole at the
// eye with the sheet's orientation whose pixel grid is the sheet at 4 px/mm, sampled (bilinearly)
// at each lenslet's centre: the ray from the eye through that principal point.
std::vector<Vec3f> DirectLensletView(const LensArray& array, const ArrayPlacement& place,
                                     const Vec3& eye, double focus) {
  const double s = 4.0;  // px per mm
  const int w = static_cast<int>(array.spec().width_mm * s),
            h = static_cast<int>(array.spec().height_mm * s);
  const Vec3 d = place.centre - eye;  // identity rotation: camera frame = world frame
  Mat3 K = Mat3::Identity();
  K(0, 0) = K(1, 1) = s * d.z() / place.world_per_mm;
  // Sheet point (x, y) mm -> pixel (x s + w/2 - 0.5, y s + h/2 - 0.5).
  K(0, 2) = 0.5 * w - 0.5 - K(0, 0) * d.x() / d.z();
  K(1, 2) = 0.5 * h - 0.5 - K(1, 1) * d.y() / d.z();
  const DesiredCamera cam(Projection::FromKRt(K, Mat3::Identity(), -eye), w, h);
  const RenderOutput out = RenderRayTraced(Sample().lf, cam, FocusAt(focus));
  std::vector<Vec3f> v(array.size(), Vec3f::Zero());
  for (int i = 0; i < array.size(); ++i) {
    const Vec2 c = array.Centre(i);
    out.color.Bilerp(c.x() * s + 0.5 * w - 0.5, c.y() * s + 0.5 * h - 0.5, &v[i]);
  }
  return v;
}

// PSNR (sRGB values, peak 1) over lenslets both views see, outside zoning.
double LensletPsnr(const LensletView& sim, const std::vector<Vec3f>& direct) {
  double se = 0;
  int n = 0;
  for (size_t i = 0; i < direct.size(); ++i) {
    if (!sim.seen[i] || sim.zoned[i]) continue;
    for (int k = 0; k < 3; ++k) {
      const double e = LinearToSrgb(sim.color[i][k]) - LinearToSrgb(direct[i][k]);
      se += e * e;
    }
    n += 3;
  }
  EXPECT_GT(n, 0);
  return 10 * std::log10(1.0 / (se / n));
}

// Object ids the eye sees through each lenslet centre, ray cast in the exact scene (ground truth
// used only to choose which lenslets to match).
std::vector<int> TruthIds(const LensArray& array, const ArrayPlacement& place, const Vec3& eye) {
  std::vector<int> ids(array.size(), 0);
  for (int i = 0; i < array.size(); ++i) {
    const Vec2 c = array.Centre(i);
    const Vec3 p = place.WorldFromSheet(Vec3(c.x(), c.y(), 0));
    Sample().scene.Trace(Ray{eye, p - eye}, nullptr, nullptr, &ids[i]);
  }
  return ids;
}

// The horizontal shift (in lenslets, sub-lenslet by a parabola through the best three) that best
// moves the lenslets of view a selected by mask onto view b, searched over [-range, range].
double MeasureShift(const LensArray& array, const LensletView& a, const LensletView& b,
                    const std::vector<uint8_t>& mask, int range) {
  std::vector<double> cost(2 * range + 1, 1e300);
  for (int s = -range; s <= range; ++s) {
    double se = 0;
    int n = 0;
    for (int r = 0; r < array.rows(); ++r)
      for (int c = 0; c < array.cols(); ++c) {
        const int i = r * array.cols() + c;
        if (!mask[i] || c + s < 0 || c + s >= array.cols()) continue;
        const int j = i + s;
        if (!a.seen[i] || !b.seen[j]) continue;
        se += (a.color[i] - b.color[j]).squaredNorm();
        ++n;
      }
    if (n > 20) cost[s + range] = se / n;
  }
  int best = 0;
  for (int k = 1; k < static_cast<int>(cost.size()); ++k)
    if (cost[k] < cost[best]) best = k;
  double frac = 0;
  if (best > 0 && best + 1 < static_cast<int>(cost.size())) {
    const double l = cost[best - 1], m = cost[best], r = cost[best + 1];
    if (l + r - 2 * m > 0) frac = 0.5 * (l - r) / (l + r - 2 * m);
  }
  return best - range + frac;
}

std::vector<uint8_t> MaskOf(const std::vector<int>& ids, int id) {
  std::vector<uint8_t> m(ids.size());
  for (size_t i = 0; i < ids.size(); ++i) m[i] = ids[i] == id;
  return m;
}

// PSNR over the lenslets of a mask.
double MaskedPsnr(const LensletView& sim, const std::vector<Vec3f>& direct,
                  const std::vector<uint8_t>& mask) {
  LensletView masked = sim;
  for (size_t i = 0; i < mask.size(); ++i)
    if (!mask[i]) masked.seen[i] = 0;
  return LensletPsnr(masked, direct);
}

TEST(Integral, SimulatedViewsMatchDirectRendersAndShowTheParallax) {
  // A hex array (1 mm pitch, f 4 mm: +-7 degrees, 20 px per lens at 508 dpi), 40 x 30 mm, placed
  // at the middle panel's depth (z = 40, the focal plane), 9 world units wide, centred. The post
  // (z = 15) lies between the eyes and the sheet: it floats in front.
  const LensArray array(Spec(LensLayout::kHex, 1.0, 4.0, 40, 30, 508));
  const ArrayPlacement place = PlaceAt(Vec3(0, 0.5, 40), 9.0 / 40);
  IntegralStats stats;
  const Image print = RenderPrint(array, place, 40, &stats);
  EXPECT_EQ(stats.lenslets, array.size());

  const Vec3 eye1(-0.5, 0.5, 0), eye2(0.5, 0.5, 0);
  const auto sim1 = SimulateView(print, array, Eye::At(place.SheetFromWorld(eye1)));
  const auto sim2 = SimulateView(print, array, Eye::At(place.SheetFromWorld(eye2)));
  const auto direct1 = DirectLensletView(array, place, eye1, 40);
  const auto direct2 = DirectLensletView(array, place, eye2, 40);
  const int post = Sample().scene.Object("occluder").id;
  const int panel = Sample().scene.Object("middle panel").id;
  const auto ids1 = TruthIds(array, place, eye1), ids2 = TruthIds(array, place, eye2);
  // The panel where every camera under either eye's aperture (the tent spans one spacing each
  // way) sees it rather than the post: there the light field itself is unambiguous.
  std::vector<uint8_t> panel_mask(array.size(), 1);
  for (const double dx : {-1.0, 0.0, 1.0})
    for (const Vec3& eye : {eye1, eye2}) {
      const auto ids = TruthIds(array, place, eye + Vec3(dx, 0, 0));
      for (int i = 0; i < array.size(); ++i) panel_mask[i] &= ids[i] == panel;
    }
  EXPECT_GT(std::count(panel_mask.begin(), panel_mask.end(), 1), array.size() / 5);
  const double p11 = LensletPsnr(sim1, direct1), p22 = LensletPsnr(sim2, direct2);
  const double p12 = LensletPsnr(sim1, direct2), p21 = LensletPsnr(sim2, direct1);
  const double q11 = MaskedPsnr(sim1, direct1, panel_mask),
               q22 = MaskedPsnr(sim2, direct2, panel_mask);
  std::printf("PSNR sim/direct, all lenslets: same eye %.2f %.2f dB, crossed %.2f %.2f dB\n", p11,
              p22, p12, p21);
  std::printf("PSNR sim/direct on the panel (display plane): %.2f %.2f dB\n", q11, q22);
  // On the display plane the print reproduces the direct view closely. Off it (the post, 25
  // units in front) each lenslet shows the print pixel nearest the eye's direction, whose line
  // meets the camera surface up to a quarter spacing from the eye (one print pixel is 0.0125 rad
  // at 40 units), so the tent aperture mixes other cameras, and their ghosts of the post, than
  // the direct view from the eye (here exactly at a data camera) does.
  EXPECT_GT(q11, 45.0);
  EXPECT_GT(q22, 45.0);
  EXPECT_GT(p11, 28.0);
  EXPECT_GT(p22, 28.0);
  // The two views differ (parallax), far beyond the match.
  EXPECT_LT(p12, p11 - 10);
  EXPECT_LT(p21, p22 - 10);

  // Parallax: on the sheet plane (z_a = 40), a point at depth z moves by dE (z - z_a) / z for an
  // eye step dE: the post (z = 15) by -1.667 world units = -7.4 lenslets, against the eye (in
  // front of the display); the panel (z = 40, on the display) not at all.
  const double post_shift = MeasureShift(array, sim1, sim2, MaskOf(ids1, post), 20);
  const double panel_shift = MeasureShift(array, sim1, sim2, panel_mask, 8);
  const double predicted = 1.0 * (15.0 - 40.0) / 15.0 / place.world_per_mm / array.pitch_mm();
  std::printf("post shift %.2f lenslets (predicted %.2f), panel shift %.2f (predicted 0)\n",
              post_shift, predicted, panel_shift);
  // The post is blurred and ghosted over about two lenslets (above), hence the tolerance.
  EXPECT_NEAR(post_shift, predicted, 2.5);
  EXPECT_NEAR(panel_shift, 0.0, 0.5);
  EXPECT_LT(post_shift, panel_shift - 5);  // the foreground moves against the background
}

TEST(Integral, ArrayInFrontOrBehindTheObjectFlipsItsDepth) {
  // Section 8: with the array in front of the object the object appears behind the display; with
  // the array behind it, it floats in front. The panel (z = 40) seen through a square array at
  // z = 20 and at z = 60: its image on the sheet moves with the eye by dE (40 - z_a) / 40, +10
  // lenslets for z_a = 20, -10 for z_a = 60, for an eye step of 1 (0.05 world units per lenslet).
  const LensArray array(Spec(LensLayout::kSquare, 1.0, 4.0, 32, 20, 508));
  const Vec3 eye1(-0.5, 0.5, 0), eye2(0.5, 0.5, 0);
  const int panel = Sample().scene.Object("middle panel").id;
  for (double z_a : {20.0, 60.0}) {
    const ArrayPlacement place = PlaceAt(Vec3(1.0, 0.5, z_a), 0.05);
    IntegralStats stats;
    const Image print = RenderPrint(array, place, 40, &stats);
    EXPECT_EQ(stats.side, z_a < 40 ? SceneSide::kBehind : SceneSide::kInFront);
    const auto sim1 = SimulateView(print, array, Eye::At(place.SheetFromWorld(eye1)));
    const auto sim2 = SimulateView(print, array, Eye::At(place.SheetFromWorld(eye2)));
    const auto ids = TruthIds(array, place, eye1);
    const auto mask = MaskOf(ids, panel);
    EXPECT_GT(std::count(mask.begin(), mask.end(), 1), array.size() * 9 / 10);
    const double shift = MeasureShift(array, sim1, sim2, mask, 16);
    const double predicted = (40 - z_a) / 40 / place.world_per_mm / array.pitch_mm();
    const double psnr = LensletPsnr(sim1, DirectLensletView(array, place, eye1, 40));
    std::printf("array at z = %g: panel shift %.2f lenslets (predicted %.2f), PSNR %.2f dB\n", z_a,
                shift, predicted, psnr);
    EXPECT_NEAR(shift, predicted, 1.0);
    EXPECT_GT(shift * predicted, 0);  // the sign: behind (with the eye) or in front (against)
    // The panel is 20 units off the display plane: the print's angular step (0.0125 rad) blurs
    // it over 0.25 world units (5 lenslets) against the pinhole view.
    EXPECT_GT(psnr, z_a < 40 ? 28.0 : 21.0);
  }
}

// A print whose every cell is one colour, unique to its lenslet.
Image CellIdPrint(const LensArray& a) {
  Image print = MakeRgbImage(a.print_width(), a.print_height());
  for (int y = 0; y < a.print_height(); ++y)
    for (int x = 0; x < a.print_width(); ++x) {
      const int i = a.LensletAt(a.SheetFromPixel(x, y));
      if (i < 0) continue;
      print.at(x, y, 0) = 0.1f + 0.8f * (i % a.cols()) / a.cols();
      print.at(x, y, 1) = 0.1f + 0.8f * (i / a.cols()) / a.rows();
      print.at(x, y, 2) = 0.5f;
    }
  return print;
}

TEST(Integral, ZoningStartsAtTheParaxialAngle) {
  // Section 8: the line through the principal point leaves the cell when f tan(a) passes the
  // cell's half width: p/2 across (hex and square), p / sqrt 3 up for hex (to the vertex).
  for (LensLayout layout : {LensLayout::kHex, LensLayout::kSquare}) {
    const double p = 1.2, f = 3.0;
    const LensArray a(Spec(layout, p, f, 24, 24, 508));
    const Image print = CellIdPrint(a);
    const int i = a.rows() / 2 * a.cols() + a.cols() / 2;
    const double tx = p / 2 / f, ty = (layout == LensLayout::kHex ? p / std::sqrt(3.0) : p / 2) / f;
    // Several pixels inside the cell's edge: bilinear sampling blends the last half pixel.
    const double eps = 2.0 / a.px_per_mm() / f;
    struct Case {
      Vec3 dir;
      bool zoned;
    };
    for (const Case& k : {Case{Vec3(tx - eps, 0, 1), false}, Case{Vec3(tx + eps, 0, 1), true},
                          Case{Vec3(-(tx - eps), 0, 1), false}, Case{Vec3(-(tx + eps), 0, 1), true},
                          Case{Vec3(0, ty - eps, 1), false}, Case{Vec3(0, ty + eps, 1), true}}) {
      const auto view = SimulateView(print, a, Eye::InDirection(k.dir));
      const Vec3f own = print.LinearRgbAt(static_cast<int>(a.PixelFromSheet(a.Centre(i)).x()),
                                          static_cast<int>(a.PixelFromSheet(a.Centre(i)).y()));
      EXPECT_EQ(view.zoned[i], k.zoned) << ToString(layout) << " " << k.dir.transpose();
      EXPECT_EQ((view.color[i] - own).norm() < 1e-5, !k.zoned)
          << ToString(layout) << " " << k.dir.transpose();
      const auto blocked = SimulateView(print, a, Eye::InDirection(k.dir), {.blockers = true});
      EXPECT_EQ(blocked.color[i].norm() == 0, k.zoned);
    }
  }
}

TEST(Integral, ZonesRepeatTheViewOneLensletOver) {
  // Past the viewing range the eye sees the neighbour's sub-image: for parallel viewing the view
  // at tan(a) + p / f is the view at tan(a) moved by one lenslet.
  const LensArray array(Spec(LensLayout::kSquare, 1.0, 2.0, 30, 20, 254));
  const ArrayPlacement place = PlaceAt(Vec3(2.0, 0.5, 20), 0.1);
  const Image print = RenderPrint(array, place, 40);
  const double t = 0.1, p_over_f = 0.5;
  const auto in_range = SimulateView(print, array, Eye::InDirection(Vec3(t, 0, 1)));
  const auto zoned = SimulateView(print, array, Eye::InDirection(Vec3(t + p_over_f, 0, 1)));
  double max_err = 0;
  int n = 0;
  for (int r = 0; r < array.rows(); ++r)
    for (int c = 1; c < array.cols(); ++c) {
      const int i = r * array.cols() + c;
      EXPECT_TRUE(zoned.zoned[i]);
      max_err = std::max<double>(max_err, (zoned.color[i] - in_range.color[i - 1]).norm());
      ++n;
    }
  EXPECT_GT(n, 500);
  EXPECT_LT(max_err, 1e-4);
}

TEST(Integral, PrintsCarryTheirDpiAndTrueSize) {
  const LensArray array(Spec(LensLayout::kHex, 1.0, 3.0, 20, 12, 300));
  const Image print = RenderPrint(array, PlaceAt(Vec3(0, 0, 40), 0.2), 40);
  EXPECT_EQ(print.width(), 236);  // 20 mm at 300 dpi
  EXPECT_EQ(print.height(), 142);
  testing::TempDir dir;
  for (const char* name : {"print.png", "print.tif"}) {
    WriteOptions w;
    w.dpi = array.spec().dpi;
    WriteImage(dir.path() / name, print, w);
    const auto dpi = ReadImageDpi(dir.path() / name);
    ASSERT_TRUE(dpi) << name;
    EXPECT_NEAR(*dpi, 300, 0.01) << name;
    const ImageSpecInfo spec = ReadImageSpec(dir.path() / name);
    EXPECT_NEAR(spec.width / *dpi * 25.4, 20.0, 25.4 / 300) << name;
  }
  // The PDF page is the sheet at true size: 20 x 12 mm = 56.69 x 34.02 points (to the pixel).
  WritePrintPdf(dir.path() / "print.pdf", print, 300, false);
  std::smatch m;
  const std::string pdf = testing::ReadTextFile(dir.path() / "print.pdf");
  ASSERT_TRUE(
      std::regex_search(pdf, m, std::regex(R"(/MediaBox \[ *0 0 ([0-9.]+) ([0-9.]+) *\])")));
  EXPECT_NEAR(std::stod(m[1].str()), 236 * 72.0 / 300, 0.01);
  EXPECT_NEAR(std::stod(m[2].str()), 142 * 72.0 / 300, 0.01);
  EXPECT_THROW(WritePrintPdf(dir.path() / "print.pdf", print, 300, false), OutputExistsError);

  // The sidecar round-trips the lens and the placement.
  PrintInfo info{array.spec(), PlaceAt(Vec3(1, 2, 3), 0.25), SceneSide::kInFront};
  WritePrintInfo(dir.path() / "print.png.json", info, false);
  const PrintInfo back = ReadPrintInfo(dir.path() / "print.png.json");
  EXPECT_EQ(back.lens.layout, LensLayout::kHex);
  EXPECT_EQ(back.lens.dpi, 300);
  EXPECT_EQ(back.side, SceneSide::kInFront);
  EXPECT_NEAR((back.placement.centre - Vec3(1, 2, 3)).norm(), 0, 1e-12);
  EXPECT_EQ(back.placement.world_per_mm, 0.25);
}

TEST(Integral, ResultDoesNotDependOnThreads) {
  const LensArray array(Spec(LensLayout::kHex, 1.0, 3.0, 12, 10, 254));
  const ArrayPlacement place = PlaceAt(Vec3(0, 0, 30), 0.2);
  const Image a = RenderPrint(array, place, 40);
  Image b;
  {
    const ThreadLimit one(1);
    b = RenderPrint(array, place, 40);
  }
  EXPECT_TRUE(std::isinf(Psnr(a, b, nullptr, false)));
}

TEST(Integral, BadInput) {
  const auto renderer = MakeRenderer(RendererKind::kRayTrace);
  const LensArray lenticular(*FindLensArrayPreset("lpi40"));
  EXPECT_THROW(
      RenderIntegral(Sample().lf, lenticular, PlaceAt(Vec3(0, 0, 40), 0.1), FocusAt(40), *renderer),
      InputError);
  const LensArray array(Spec(LensLayout::kHex, 1.0, 3.0, 12, 10, 254));
  EXPECT_THROW(SimulateView(MakeRgbImage(10, 10), array, Eye::At(Vec3(0, 0, 300))), InputError);
  EXPECT_THROW(SimulateView(MakeRgbImage(array.print_width(), array.print_height()), array,
                            Eye::At(Vec3(0, 0, -300))),
               std::invalid_argument);
  EXPECT_THROW(DefaultPlacement(Sample().lf, array, Vec3(0, 0, 0), std::nullopt), InputError);
  EXPECT_THROW(DefaultPlacement(Sample().lf, array, Vec3(0, 0, 40), -2.0), InputError);
  testing::TempDir dir;
  std::ofstream(dir.path() / "bad.json") << "{\"lens\": {\"name\": \"x\"}}";
  EXPECT_THROW(ReadPrintInfo(dir.path() / "bad.json"), InputError);
  EXPECT_THROW(ReadPrintInfo(dir.path() / "missing.json"), InputError);
  EXPECT_THROW(ReadImageDpi(dir.path() / "missing.png"), InputError);
}

TEST(Integral, DefaultPlacementFillsTheCentreView) {
  // At depth 40 the default camera (f = 171.6 px, 160 x 120) sees 37.3 x 28.0 world units; a
  // 100 x 75 mm sheet fills it exactly.
  const LensArray array(*FindLensArrayPreset("hex300"));
  const ArrayPlacement p = DefaultPlacement(Sample().lf, array, Vec3(0, 0, 40), std::nullopt);
  const double f = 80 / std::tan(Radians(25));
  EXPECT_NEAR(p.world_per_mm * 100, 40 * 160 / f, 1e-6);
  EXPECT_NEAR((p.centre - Vec3(0, 0, 40)).norm(), 0, 1e-9);
  EXPECT_NEAR(p.rotation.row(2).dot(Vec3::UnitZ()), 1, 1e-9);
}

TEST(Integral, PlacementForViewFollowsTheFocusAndTheViewsCamera) {
  const LightField& lf = Sample().lf;
  const LensArray array(*FindLensArrayPreset("hex300"));
  const FocalSurface plane = FocalPlane::ParallelToSurface(lf.surface(), 40);
  // No view camera: on the focal plane, centred on C (the default placement at depth 40).
  const ArrayPlacement p = PlacementForView(lf, array, plane, nullptr, std::nullopt, std::nullopt);
  EXPECT_NEAR((p.centre - Vec3(0, 0, 40)).norm(), 0, 1e-9);
  // A given position wins.
  const ArrayPlacement q =
      PlacementForView(lf, array, plane, nullptr, Vec3(1, 0, 60), std::optional<double>(12));
  EXPECT_NEAR((q.centre - Vec3(1, 0, 60)).norm(), 0, 1e-9);
  EXPECT_NEAR(q.world_per_mm * array.spec().width_mm, 12, 1e-9);
  // A view's camera at (2, 1, -10) looking along z: centred on its axis where it meets the plane,
  // 50 units of depth in front of it.
  DesiredCameraEdit edit;
  edit.position_stz = Vec3(2, 1, -10);
  const DesiredCamera cam = MakeDesiredCamera(lf, DesiredCamera::Default(lf), edit);
  const ArrayPlacement r = PlacementForView(lf, array, plane, &cam, std::nullopt, std::nullopt);
  EXPECT_NEAR((r.centre - Vec3(2, 1, 40)).norm(), 0, 1e-6);
  // A focus at infinity places no sheet: the parameter is named.
  const FocalSurface far =
      FocalPlane::ParallelToSurface(lf.surface(), std::numeric_limits<double>::infinity());
  for (const DesiredCamera* c : {static_cast<const DesiredCamera*>(nullptr), &cam}) {
    try {
      PlacementForView(lf, array, far, c, std::nullopt, std::nullopt);
      FAIL() << "expected a ParameterError";
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.parameter(), "focus");
    }
  }
}

}  // namespace
}  // namespace drlf
