// The no-reference ghosting measure (analysis/ghosting.h):
//  - analytic signals: the staircase of an edge's copies scores 1/2, a comb of a line's copies
//    nearly 1, the smooth ramp of the same width nearly 0; scaling and constants change nothing;
//    pixels whose copies merge are not measured;
//  - the copy displacement of a synthetic scene is the analytic d_Y - d_F;
//  - on a synthetic scene, the exact refocus through a wide aperture ghosts and the true thin lens
//    does not.

#include "drlf/analysis/ghosting.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

#include "drlf/aperture/aperture.h"
#include "drlf/render/aperture_sampling.h"
#include "drlf/render/render.h"
#include "drlf/synth/synth_testing.h"
#include "drlf/synth/synthetic.h"
#include "drlf/util/error.h"

namespace drlf {
namespace {

constexpr int kW = 240, kH = 24;
constexpr int kCopies = 8;
constexpr double kTau = 4;

// A grey image constant along y with value fn(x).
Image Signal(const std::function<double(int)>& fn) {
  Image im(kW, kH, 1);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) im.at(x, y, 0) = static_cast<float>(fn(x));
  return im;
}
// Copy displacements (sx, sy) along s and (tx, ty) along t at every pixel.
Image Displacements(int w, int h, float sx, float ty) {
  Image d(w, h, 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      d.at(x, y, 0) = sx;
      d.at(x, y, 3) = ty;
    }
  return d;
}
// The exact sum of kCopies copies of an edge at x = 80, kTau apart, and its thin-lens blur: the
// ramp over the same width.
double Staircase(int x) {
  double v = 0;
  for (int k = 0; k < kCopies; ++k) v += x >= 80 + k * kTau ? 1.0 / kCopies : 0.0;
  return 0.1 + v;
}
double Ramp(int x) { return 0.1 + std::clamp((x - 80 + 0.5) / (kCopies * kTau), 0.0, 1.0); }
// Copies of a thin line: a comb.
double Comb(int x) {
  return 0.1 + ((x - 80) % static_cast<int>(kTau) == 0 && x >= 80 && x < 80 + kCopies * kTau);
}

TEST(Ghosting, StaircaseOfCopiesScoresAHalfAndTheSmoothRampNearlyNothing) {
  const Image d = Displacements(kW, kH, kTau, kTau);
  const GhostingResult stair = MeasureGhosting(Signal(Staircase), d);
  const GhostingResult ramp = MeasureGhosting(Signal(Ramp), d);
  const GhostingResult comb = MeasureGhosting(Signal(Comb), d);
  std::printf("G: staircase %.4f, comb %.4f, ramp %.4f over %.0f%% of the pixels\n", stair.energy,
              comb.energy, ramp.energy, 100 * stair.fraction);
  EXPECT_NEAR(stair.energy, 0.5, 0.1);  // a sawtooth of variance step^2 / 12 beside its slope
  EXPECT_GT(comb.energy, 0.8);          // ripple without slope
  EXPECT_LT(ramp.energy, 0.05);         // only the ramp's two kinks
  EXPECT_GT(stair.energy, 10 * ramp.energy);
  // Within one displacement (4 pixels) of the border the copies before or after are not known.
  EXPECT_EQ(stair.pixels, static_cast<size_t>((kW - 8) * (kH - 8)));
  // The map's mean over the measured pixels is G.
  double sum = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      if (std::isfinite(stair.map.at(x, y, 0))) sum += stair.map.at(x, y, 0);
  EXPECT_NEAR(sum / stair.pixels, stair.energy, 1e-6);
  EXPECT_TRUE(std::isnan(stair.map.at(0, 0, 0)));
}

TEST(Ghosting, InvariantToScaleAndZeroForAConstant) {
  const Image d = Displacements(kW, kH, kTau, kTau);
  const double g = MeasureGhosting(Signal(Staircase), d).energy;
  const double g3 = MeasureGhosting(Signal([](int x) { return 3 * Staircase(x); }), d).energy;
  EXPECT_NEAR(g3, g, 1e-6 * g);
  const GhostingResult flat = MeasureGhosting(Signal([](int) { return 0.4; }), d);
  EXPECT_EQ(flat.energy, 0.0);
  EXPECT_GT(flat.pixels, 0u);
  // An RGB image is measured on its luminance.
  Image rgb(kW, kH, 3);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      for (int c = 0; c < 3; ++c) rgb.at(x, y, c) = static_cast<float>(Staircase(x));
  EXPECT_NEAR(MeasureGhosting(rgb, d).energy, g, 1e-5);
}

TEST(Ghosting, PixelsWhoseCopiesMergeAreLeftOut) {
  // Copies 0.6 pixels apart on the left half (below the threshold), 4 on the right.
  Image d = Displacements(kW, kH, kTau, kTau);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW / 2; ++x) d.at(x, y, 0) = d.at(x, y, 3) = 0.6f;
  const GhostingResult r = MeasureGhosting(Signal(Staircase), d);
  // The right half, less 4 pixels at its edges: there the copies before or after lie off the
  // image or in the other half, 4 pixels apart against 0.6.
  const size_t right = static_cast<size_t>((kW / 2 - 8) * (kH - 8));
  EXPECT_EQ(r.pixels, right);
  EXPECT_TRUE(std::isnan(r.map.at(60, 6, 0)));
  // The staircase lies on the left, where nothing is measured: only the flat right half is.
  const GhostingResult shifted =
      MeasureGhosting(Signal([](int x) { return Staircase(x + 40); }), d);
  EXPECT_LT(shifted.energy, 1e-6);
  // A lower threshold measures them.
  GhostingOptions o;
  o.threshold = 0.5;
  // The left half too, less its first column and row and its last (a box end or a neighbour
  // off the image) and its column beside the right half.
  EXPECT_EQ(MeasureGhosting(Signal(Staircase), d, o).pixels,
            right + static_cast<size_t>((kW / 2 - 2) * (kH - 2)));
  // A displacement that is not known is not measured.
  d.at(200, 6, 0) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(std::isnan(MeasureGhosting(Signal(Staircase), d).map.at(200, 6, 0)));
}

TEST(Ghosting, BadInputIsRefusedNamingIt) {
  const Image im = Signal(Staircase);
  try {
    MeasureGhosting(im, Displacements(kW - 1, kH, kTau, kTau));
    ADD_FAILURE() << "a displacement map of another size was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("displacements"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MeasureGhosting(im, Image(kW, kH, 2)), InputError);
  for (const double t : {std::nan(""), -1.0, 0.0}) {
    GhostingOptions o;
    o.threshold = t;
    try {
      MeasureGhosting(im, Displacements(kW, kH, kTau, kTau), o);
      ADD_FAILURE() << "threshold " << t << " was accepted";
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.parameter(), "threshold");
    }
  }
}

// The built-in sample (a back wall near z = 110, a panel at 40, near objects) at 9x9 views.
const SyntheticLightField& Sample() {
  static const SyntheticLightField s = testing::MakeSample(9, 9, 128, 96, 2);
  return s;
}
FocalSurface TrueScene(const SyntheticLightField& s, int view) {
  return std::make_shared<const DepthMapSurface>(s.lf.camera(view).projection, s.depth[view]);
}

TEST(Ghosting, CopyDisplacementIsTheDisparityDifference) {
  const SyntheticLightField& s = Sample();
  const DesiredCamera cam = DesiredCamera::Default(s.lf);
  const int view = NearestDataCamera(s.lf, cam);
  ASSERT_EQ(view, s.lf.CentreCamera());
  const FocalPlane focus = FocalPlane::ParallelToSurface(s.lf.surface(), 40.0);
  const Image d = CopyDisplacements(s.lf, cam, focus, TrueScene(s, view));
  const DisparityModel& m = s.lf.disparity_model();
  int checked = 0;
  for (int y = 4; y < cam.height(); y += 9)
    for (int x = 4; x < cam.width(); x += 11) {
      const double z = s.depth[view].at(x, y, 0);
      const double expected = m.DisparityFromDepth(z) - m.DisparityFromDepth(40.0);
      // s runs along image x and t along image y, each step one disparity difference.
      EXPECT_NEAR(std::abs(d.at(x, y, 0)), std::abs(expected), 1e-3 + 1e-3 * std::abs(expected));
      EXPECT_NEAR(d.at(x, y, 1), 0.0, 1e-6);
      EXPECT_NEAR(d.at(x, y, 2), 0.0, 1e-6);
      EXPECT_NEAR(std::abs(d.at(x, y, 3)), std::abs(expected), 1e-3 + 1e-3 * std::abs(expected));
      ++checked;
    }
  EXPECT_GT(checked, 50);
}

// G of the exact refocus and of the true thin lens, a disc of `width` spacings focused at z.
struct Pair {
  double exact = 0, thin = 0, fraction = 0;
  double virtual_cameras = 0;  // the exact sum over the aperture sampled 4 times as densely
};
Pair ExactAndThinLens(double z, double width, bool virtual_cameras = false) {
  const SyntheticLightField& s = Sample();
  const DesiredCamera cam = DesiredCamera::Default(s.lf);
  RenderSettings settings;
  settings.focal = FocalPlane::ParallelToSurface(s.lf.surface(), z);
  settings.aperture = Aperture(ApertureShape::kDisc, width);
  SyntheticScene::ThinLens lens;
  lens.surface = s.lf.surface();
  lens.focus = std::get<FocalPlane>(settings.focal).plane();
  lens.weight = [&](double ds, double dt) { return settings.aperture.Weight(ds, dt); };
  lens.half_width = 0.5 * width;
  lens.samples = 32;
  const Image thin = s.scene.RenderThinLens(cam.projection(), cam.width(), cam.height(), lens);
  const Image exact = RenderRayTraced(s.lf, cam, settings).color;
  const Image d =
      CopyDisplacements(s.lf, cam, settings.focal, TrueScene(s, NearestDataCamera(s.lf, cam)));
  Pair p;
  if (virtual_cameras) {
    // Virtual cameras (render/aperture_sampling.h) from every camera's true depth.
    RenderSettings dense = settings;
    auto depths = std::make_shared<CameraDepthMaps>();
    depths->z = s.depth;
    depths->source = "the true depth";
    dense.sampling.density = 4;
    dense.sampling.depths = depths;
    p.virtual_cameras = MeasureGhosting(RenderRayTraced(s.lf, cam, dense).color, d).energy;
  }
  const GhostingResult e = MeasureGhosting(exact, d), t = MeasureGhosting(thin, d);
  std::printf("disc %.0f spacings focused at z = %.0f: G exact %.4f, thin lens %.4f", width, z,
              e.energy, t.energy);
  if (virtual_cameras) std::printf(", 4 virtual cameras per spacing %.4f", p.virtual_cameras);
  std::printf(" over %.0f%%\n", 100 * e.fraction);
  p.exact = e.energy;
  p.thin = t.energy;
  p.fraction = e.fraction;
  return p;
}

TEST(Ghosting, TheExactRefocusGhostsWhereTheThinLensBlurs) {
  // Focused far behind the scene through a disc 8 spacings wide: every object's copies lie
  // pixels apart.
  const Pair wide = ExactAndThinLens(400.0, 8.0);
  EXPECT_GT(wide.fraction, 0.25);
  EXPECT_GT(wide.exact, 2 * wide.thin);
  EXPECT_GT(wide.exact, 0.15);
  // Focused on the panel through a small disc: few copies a few pixels apart, both low.
  const Pair small = ExactAndThinLens(40.0, 2.0);
  EXPECT_GT(small.fraction, 0.25);
  EXPECT_LT(small.exact, 0.5 * wide.exact);
  EXPECT_LT(small.thin, 0.5 * wide.exact);
}

// The measure sees what the virtual cameras of issue 32 do: sampling the aperture 4 times as
// densely (from the true depth) brings G down to the thin lens's.
TEST(Ghosting, VirtualCamerasScoreLikeTheThinLens) {
  const Pair wide = ExactAndThinLens(400.0, 8.0, true);
  EXPECT_LT(wide.virtual_cameras, 0.5 * wide.exact);
  EXPECT_LT(wide.virtual_cameras, 1.3 * wide.thin);
}

}  // namespace
}  // namespace drlf
