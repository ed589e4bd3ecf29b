// The memory-coherent renderer against the reference ray tracer (Section 7.1), path by path, on
// the built-in sample and on a real set; and independence of the thread count.

#include "drlf/render/coherent.h"
#include "drlf/render/coherent_kernels.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "drlf/image/metrics.h"
#include "drlf/lightfield/focus_range.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/math/homography.h"
#include "drlf/render/render_testing.h"
#include "drlf/synth/synthetic.h"
#include "drlf/testing/testing.h"
#include "drlf/util/parallel.h"

namespace drlf {
namespace {

// The built-in sample at 9x9 views of 160x120.
const SyntheticLightField& Sample() {
  static const SyntheticLightField s = testing::MakeRenderSample(9, 9, 160, 120);
  return s;
}

// Tolerance: testing::ExpectWithinTolerance (render_testing.h), with a PSNR of at least 100 dB
// over the pixels within 1e-4 (measured: 130 to 150 dB).
constexpr double kMinPsnr = 100.0;  // dB, sRGB-encoded values in [0, 1]

void ExpectMatchesReference(const LightField& lf, const DesiredCamera& cam, const RenderSettings& s,
                            CoherentPath expected_path) {
  ASSERT_EQ(CoherentPathFor(lf, cam, s), expected_path);
  const RenderOutput ref = RenderRayTraced(lf, cam, s);
  ASSERT_NO_FATAL_FAILURE(testing::ExpectMostlyCovered(ref));
  testing::ExpectWithinTolerance(RenderCoherent(lf, cam, s), ref, kMinPsnr,
                                 ToString(expected_path));
}

RenderSettings Settings(const LightField& lf, double disparity, ApertureShape shape, double size) {
  return testing::PlaneSettings(lf, disparity, shape, size);
}

// A focal plane at disparity and an analytic aperture, rendered by shift-and-add.
void ExpectShiftAddMatches(const LightField& lf, const DesiredCamera& cam, double disparity,
                           ApertureShape shape, double size) {
  ExpectMatchesReference(lf, cam, Settings(lf, disparity, shape, size), CoherentPath::kShiftAdd);
}

TEST(Coherent, ShiftAddFullApertureMatchesReference) {
  const LightField& lf = Sample().lf;
  const DesiredCamera cam = DesiredCamera::Default(lf);
  ExpectShiftAddMatches(lf, cam, 343.0 / 40, ApertureShape::kBox, 9);
}

TEST(Coherent, ShiftAddDiscAndGaussianMatchReference) {
  const LightField& lf = Sample().lf;
  const DesiredCamera cam = DesiredCamera::Default(lf);
  ExpectShiftAddMatches(lf, cam, 3.1, ApertureShape::kDisc, 4.2);
  ExpectShiftAddMatches(lf, cam, 6.0, ApertureShape::kGaussian, 5);
}

TEST(Coherent, ShiftAddOffCentreRawVignettingAndExclusionMatchReference) {
  const LightField& lf = Sample().lf;
  ExpectMatchesReference(lf, testing::OffCentreTestCamera(lf),
                         testing::RawSettingsWithoutOneCamera(lf, 5.1, ApertureShape::kTent, 6),
                         CoherentPath::kShiftAdd);
}

TEST(Coherent, ShiftAddIntegerShiftsMatchReference) {
  // Integer shifts: every vertical and horizontal fraction is 0, so each tile row takes one source
  // row (zero weights are skipped). (Half-pixel shifts put whole columns of samples exactly on a
  // view's border, u = W - 0.5, where float and double disagree by design: see the tolerance.)
  const LightField& lf = Sample().lf;
  const DesiredCamera cam = DesiredCamera::Default(lf);
  ExpectShiftAddMatches(lf, cam, 2.0, ApertureShape::kBox, 5);
  ExpectShiftAddMatches(lf, cam, 3.0, ApertureShape::kTent, 7);
  // Every camera of a grid column with one vertical fraction: one class, whose sum is
  // interpolated once (DecodeAddRowsMulti's shared form).
  ExpectShiftAddMatches(lf, cam, 2.0, ApertureShape::kBox, 9);
}

TEST(Coherent, ShiftAddTallColumnsMatchReference) {
  // 16 cameras per grid column: more than one DecodeAddRowsMulti takes (kMaxSources), so each
  // tile row is split into balanced calls; with integer disparity the first 12 form one class
  // and the other 4 a call of their own. Noise views, so that every sample matters.
  static_assert(coherent::kMaxSources < 16);
  const LightField lf = MakeNoiseLightField(16, 3, 70, 50, 7);
  const DesiredCamera cam = DesiredCamera::Default(lf);
  for (double disparity : {0.75, 1.0, 0.3})
    ExpectShiftAddMatches(lf, cam, disparity, ApertureShape::kBox, 17);
  ExpectShiftAddMatches(lf, cam, 0.6, ApertureShape::kTent, 9);
}

// The desired camera on C at another size or focal length than the views (the viewer's window):
// every homography is a scale and a shift, and the frame is a scaled shift-and-add.
TEST(Coherent, ScaledShiftAddUpsampledAndMinifiedMatchReference) {
  const LightField& lf = Sample().lf;
  const std::pair<int, int> sizes[] = {{320, 240}, {251, 187}, {100, 75}};
  for (const auto& [w, h] : sizes) {
    SCOPED_TRACE(fmt::format("{}x{}", w, h));
    DesiredCameraEdit e;
    e.size = std::pair(w, h);
    const DesiredCamera cam = MakeDesiredCamera(lf, DesiredCamera::Default(lf), e);
    ExpectMatchesReference(lf, cam, Settings(lf, 3.1, ApertureShape::kTent, 2),
                           CoherentPath::kScaledShiftAdd);
    // (Disparity 5.7: at 6.0 the 100x75 frame puts a column of samples exactly on a view's border,
    // u = -0.5, where float and double disagree by design: see the tolerance.)
    ExpectMatchesReference(lf, cam, Settings(lf, 5.7, ApertureShape::kDisc, 5.8),
                           CoherentPath::kScaledShiftAdd);
  }
  // Off the centre of C near the grid's edge, another field of view, raw vignetting, a camera
  // left out, a Gaussian.
  DesiredCameraEdit e;
  e.fov_deg = 41;
  e.size = std::pair(300, 200);
  ExpectMatchesReference(lf, testing::OffCentreTestCamera(lf, e),
                         testing::RawSettingsWithoutOneCamera(lf, 5.1, ApertureShape::kGaussian, 6),
                         CoherentPath::kScaledShiftAdd);
  // Noise views, where every sample matters; a column taller than one buffer pass.
  const LightField noise = MakeNoiseLightField(16, 3, 70, 50, 7);
  DesiredCameraEdit big;
  big.size = std::pair(157, 113);
  const DesiredCamera ncam = MakeDesiredCamera(noise, DesiredCamera::Default(noise), big);
  for (double disparity : {0.75, 1.0})
    ExpectMatchesReference(noise, ncam, Settings(noise, disparity, ApertureShape::kBox, 17),
                           CoherentPath::kScaledShiftAdd);
}

TEST(Coherent, RotatedCameraOnSurfaceUsesGeneralKernelWithConstantWeights) {
  const LightField& lf = Sample().lf;
  DesiredCameraEdit e;
  e.rotate_deg = Vec3(4, -3, 2);
  const DesiredCamera cam = MakeDesiredCamera(lf, DesiredCamera::Default(lf), e);
  ExpectShiftAddMatches(lf, cam, 8.0, ApertureShape::kBox, 4);
}

// The general case of the issue: desired camera behind C and rotated, tilted focal plane, tent.
DesiredCamera GeneralCamera(const LightField& lf) { return testing::GeneralTestCamera(lf); }
FocalPlane TiltedPlane(const LightField& lf, double depth) {
  return testing::TiltedTestPlane(lf, depth);
}

TEST(Coherent, GeneralCaseMatchesReference) {
  const LightField& lf = Sample().lf;
  RenderSettings s;
  s.focal = TiltedPlane(lf, 40);
  s.aperture = Aperture(ApertureShape::kTent, 5);
  ExpectMatchesReference(lf, GeneralCamera(lf), s, CoherentPath::kHomography);
  s.aperture = Aperture(ApertureShape::kDisc, 5);
  s.vignetting = Vignetting::kRaw;
  ExpectMatchesReference(lf, GeneralCamera(lf), s, CoherentPath::kHomography);
  s.aperture = Aperture(ApertureShape::kBox, 0.5);  // degenerate: bilinear between 4 cameras
  ExpectMatchesReference(lf, GeneralCamera(lf), s, CoherentPath::kHomography);
}

TEST(Coherent, GeneralCaseMinifiedUsesGathersAndMatchesReference) {
  // A small desired image: 16 neighbouring pixels then span more source columns than the
  // gather-free window holds (20), so the kernel gathers.
  const LightField& lf = Sample().lf;
  DesiredCameraEdit e;
  e.position_stz = Vec3(0.4, -0.3, -6);
  e.rotate_deg = Vec3(3, -2, 1.5);
  e.size = std::pair{40, 30};
  const DesiredCamera cam = MakeDesiredCamera(lf, DesiredCamera::Default(lf), e);
  RenderSettings s;
  s.focal = TiltedPlane(lf, 40);
  s.aperture = Aperture(ApertureShape::kTent, 5);
  ExpectMatchesReference(lf, cam, s, CoherentPath::kHomography);
}

TEST(Coherent, ImageApertureAndFloatViewsUseScalarSamplingAndMatch) {
  const LightField& lf = Sample().lf;
  // A float copy of the light field: views without a SIMD form.
  std::vector<DataCamera> cams = lf.cameras();
  for (auto& c : cams) c.image = c.image.ToLinearFloat();
  const LightField flf(std::move(cams), lf.grid(), lf.surface());
  RenderSettings s;
  s.focal = TiltedPlane(flf, 30);
  Image filter(5, 5, 1);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) filter.at(x, y, 0) = 1.0f + x;  // a ramp: not separable-looking
  s.aperture = Aperture::FromImage(filter, 4);
  ExpectMatchesReference(flf, GeneralCamera(flf), s, CoherentPath::kHomography);
}

// The kernels are compiled per SIMD target (window sampling and the byte-permute decode only for
// AVX-512 VBMI): every target this CPU runs must match the reference, not only the best one.
TEST(Coherent, EverySimdTargetMatchesReference) {
  const LightField& lf = Sample().lf;
  RenderSettings general;
  general.focal = TiltedPlane(lf, 40);
  general.aperture = Aperture(ApertureShape::kTent, 5);
  DesiredCameraEdit larger;
  larger.size = std::pair(333, 250);  // upsampled: the scaled shift-and-add
  const DesiredCamera scaled = MakeDesiredCamera(lf, DesiredCamera::Default(lf), larger);
  const std::vector<int64_t> targets = hwy::SupportedAndGeneratedTargets();
  for (int64_t target : targets) {
    SCOPED_TRACE(hwy::TargetName(target));
    hwy::SetSupportedTargetsForTest(target);
    hwy::GetChosenTarget().DeInit();
    ExpectMatchesReference(lf, DesiredCamera::Default(lf),
                           Settings(lf, 3.1, ApertureShape::kDisc, 4.2), CoherentPath::kShiftAdd);
    ExpectMatchesReference(lf, scaled, Settings(lf, 3.1, ApertureShape::kDisc, 4.2),
                           CoherentPath::kScaledShiftAdd);
    ExpectMatchesReference(lf, GeneralCamera(lf), general, CoherentPath::kHomography);
  }
  hwy::SetSupportedTargetsForTest(0);
  hwy::GetChosenTarget().DeInit();
}

TEST(Coherent, DepthMapFocusTakesThePerRayPath) {
  const SyntheticLightField& smp = Sample();
  const LightField& lf = smp.lf;
  const int ref = lf.CentreCamera();
  RenderSettings s;
  s.focal = std::make_shared<const DepthMapSurface>(lf.camera(ref).projection, smp.depth[ref]);
  s.aperture = Aperture(ApertureShape::kTent, 3);
  const DesiredCamera cam = DesiredCamera::OfDataCamera(lf, ref);
  ASSERT_EQ(CoherentPathFor(lf, cam, s), CoherentPath::kPerRay);
  const RenderOutput a = RenderCoherent(lf, cam, s), b = RenderRayTraced(lf, cam, s);
  testing::ExpectWithinTolerance(a, b, kMinPsnr, "depth map");
  // The path renders the depth map's focus, not some other surface: focused on the scene's
  // true depth, the neighbours the tent reaches agree with the data camera's own view (all but
  // occlusion edges), better than a single plane through the deep scene.
  const double on_depth = Psnr(a.color, lf.camera(ref).image);
  RenderSettings plane = s;
  plane.focal = FocalPlane::AtDisparity(lf, SuggestFocusRange(lf).MiddleDisparity());
  const double on_plane = Psnr(RenderCoherent(lf, cam, plane).color, lf.camera(ref).image);
  std::printf("depth-map focus %.1f dB, middle plane %.1f dB against the data view\n", on_depth,
              on_plane);
  EXPECT_GT(on_depth, 28.0);  // measured 29.7 dB, the middle plane 25.5 dB (tent 3 at (4, 4))
  EXPECT_GT(on_depth, on_plane + 3.0);
}

TEST(Coherent, ResultDoesNotDependOnThreadCount) {
  const LightField& lf = Sample().lf;
  const DesiredCamera on = DesiredCamera::Default(lf), off = GeneralCamera(lf);
  RenderSettings shift = Settings(lf, 4.0, ApertureShape::kBox, 7);
  RenderSettings general;
  general.focal = TiltedPlane(lf, 50);
  general.aperture = Aperture(ApertureShape::kTent, 5);
  for (const auto& [cam, s] : {std::pair{on, shift}, std::pair{off, general}}) {
    RenderOutput one, two;
    {
      const ThreadLimit limit(1);
      one = RenderCoherent(lf, cam, s);
    }
    {
      const ThreadLimit limit(2);
      two = RenderCoherent(lf, cam, s);
    }
    EXPECT_EQ(0, std::memcmp(one.color.raw(), two.color.raw(), one.color.size_bytes()));
    EXPECT_EQ(0, std::memcmp(one.weight.raw(), two.weight.raw(), one.weight.size_bytes()));
  }
}

// Rendering into an output: one of the frame's shape is reused (same pixel storage) and every
// pixel overwritten, so a frame filled with NaN first renders exactly as a fresh one; an output
// of another shape is replaced.
TEST(Coherent, RenderIntoReusesTheOutputAndOverwritesEveryPixel) {
  const LightField& lf = Sample().lf;
  const DesiredCamera on = DesiredCamera::Default(lf), off = GeneralCamera(lf);
  RenderSettings general;
  general.focal = TiltedPlane(lf, 50);
  general.aperture = Aperture(ApertureShape::kTent, 5);
  for (const auto& [cam, s] :
       {std::pair{on, Settings(lf, 4.0, ApertureShape::kBox, 7)}, std::pair{off, general}}) {
    const RenderOutput fresh = RenderCoherent(lf, cam, s);
    RenderOutput out;
    out.color = MakeRgbImage(cam.width(), cam.height());
    out.weight = Image(cam.width(), cam.height(), 1);
    for (Image* im : {&out.color, &out.weight})
      std::fill_n(im->data<float>(), im->num_values(), std::nanf(""));
    const void* storage = out.color.raw();
    RenderCoherent(lf, cam, s, &out);
    EXPECT_EQ(out.color.raw(), storage);
    EXPECT_EQ(0, std::memcmp(out.color.raw(), fresh.color.raw(), fresh.color.size_bytes()));
    EXPECT_EQ(0, std::memcmp(out.weight.raw(), fresh.weight.raw(), fresh.weight.size_bytes()));

    RenderOutput wrong;
    wrong.color = MakeRgbImage(7, 5);
    wrong.weight = Image(cam.width(), cam.height(), 3);
    RenderCoherent(lf, cam, s, &wrong);
    ASSERT_EQ(wrong.color.width(), cam.width());
    ASSERT_EQ(wrong.weight.channels(), 1);
    EXPECT_EQ(0, std::memcmp(wrong.color.raw(), fresh.color.raw(), fresh.color.size_bytes()));
    EXPECT_EQ(0, std::memcmp(wrong.weight.raw(), fresh.weight.raw(), fresh.weight.size_bytes()));
  }
}

// ResampleRow against its definition, for upsampled rows (the in-register lookups), a same-size
// and a minified one (gathers where the taps spread wider than a vector).
TEST(Coherent, ResampleRowIsTheLerpOfItsTaps) {
  std::vector<float> src(3 * 400 + 64);
  for (size_t i = 0; i < src.size(); ++i) src[i] = static_cast<float>((i * 7919) % 1000) / 999;
  for (double a : {0.25, 0.502, 1.0, 1.9}) {
    SCOPED_TRACE(a);
    const int pixels = static_cast<int>(380 / a);
    std::vector<int32_t> i0, i1;
    std::vector<float> f;
    for (int x = 0; x < pixels; ++x) {
      const double sx = a * x + 0.37;
      const int p = static_cast<int>(std::floor(sx));
      for (int c = 0; c < 3; ++c) {
        i0.push_back(3 * p + c);
        i1.push_back(3 * (p + 1) + c);
        f.push_back(static_cast<float>(sx - p));
      }
    }
    std::vector<float> out(i0.size());
    coherent::ResampleRow(src.data(), i0.data(), i1.data(), f.data(),
                          static_cast<int64_t>(i0.size()), out.data());
    for (size_t j = 0; j < out.size(); ++j)
      ASSERT_NEAR(out[j], (1 - f[j]) * src[i0[j]] + f[j] * src[i1[j]], 1e-6) << j;
  }
}

TEST(Coherent, DecodeAddRowAddsTheExactTableLookup) {
  // Every code (53 is odd), at every alignment and tail length the SIMD paths take; the floats
  // past n are left alone.
  std::vector<uint8_t> codes(700);
  for (size_t i = 0; i < codes.size(); ++i)
    codes[i] = static_cast<uint8_t>((i * 53 + i / 256) & 255);
  const float* lut = SrgbU8ToLinearTable();
  for (const float coeff : {0.5f, -0.25f, 3.0f, 1e-3f})
    for (int64_t n : {1, 63, 64, 65, 200, 699}) {
      std::vector<float> row(n + 64);
      for (int64_t i = 0; i < n + 64; ++i) row[i] = 0.1f * coeff + 1e-3f * i;
      coherent::DecodeAddRow(codes.data() + 1, n, lut, coeff, row.data());
      for (int64_t i = 0; i < n + 64; ++i) {
        const float before = 0.1f * coeff + 1e-3f * i;
        ASSERT_EQ(row[i], i < n ? std::fma(coeff, lut[codes[i + 1]], before) : before)
            << "coeff " << coeff << " n " << n << " i " << i;
      }
    }
}

TEST(Coherent, DecodeAddRowsMultiAddsTheExactTableLookups) {
  // Every source count, both forms (a coefficient pair per source; classes sharing one pair),
  // setting or adding to the first row, at every tail length: the same fused multiply-adds in the
  // same order as this scalar loop, so the results are equal bit for bit.
  std::vector<uint8_t> codes(coherent::kMaxSources * 701 + 64);
  for (size_t i = 0; i < codes.size(); ++i)
    codes[i] = static_cast<uint8_t>((i * 53 + i / 256) & 255);
  const float* lut = SrgbU8ToLinearTable();
  for (int count = 1; count <= coherent::kMaxSources; ++count)
    for (bool shared : {false, true})
      for (bool set0 : {false, true})
        for (int64_t n : {1, 63, 64, 65, 200, 699}) {
          coherent::RowSources rs;
          rs.count = count;
          rs.shared = shared;
          rs.a = 0.75f;
          rs.b = 0.25f;
          for (int s = 0; s < count; ++s) {
            rs.src[s] = codes.data() + 701 * s + s % 3;
            rs.c0[s] = 0.5f + 0.1f * s;
            rs.c1[s] = 0.25f - 0.03f * s;
            rs.w[s] = 1.0f + 0.2f * s;
          }
          const size_t padded = static_cast<size_t>(n) + 3 * coherent::kPadPixels;
          std::vector<float> row0(padded), row1(padded);
          for (size_t i = 0; i < padded; ++i) {
            row0[i] = 0.1f + 1e-3f * i;
            row1[i] = 0.2f - 1e-3f * i;
          }
          const std::vector<float> before0 = row0, before1 = row1;
          coherent::DecodeAddRowsMulti(rs, n, lut, row0.data(), row1.data(), set0, 128);
          for (int64_t i = 0; i < n; ++i) {
            float x = set0 ? 0.0f : before0[i], y = before1[i], e = 0.0f;
            for (int s = 0; s < count; ++s) {
              const float v = lut[rs.src[s][i]];
              if (shared) {
                e = std::fma(rs.w[s], v, e);
              } else {
                x = std::fma(rs.c0[s], v, x);
                y = std::fma(rs.c1[s], v, y);
              }
            }
            if (shared) {
              x = std::fma(rs.a, e, x);
              y = std::fma(rs.b, e, y);
            }
            ASSERT_EQ(row0[i], x) << "count " << count << " shared " << shared << " n " << n
                                  << " i " << i;
            ASSERT_EQ(row1[i], y) << "count " << count << " shared " << shared << " n " << n
                                  << " i " << i;
          }
        }
}

TEST(Coherent, HomographiesAgreeWithProjectingRayIntersections) {
  const LightField& lf = Sample().lf;
  const DesiredCamera cam = GeneralCamera(lf);
  const FocalPlane plane = TiltedPlane(lf, 35);
  const DataCamera& data = lf.camera(lf.CameraAt(2, 7));
  const Mat3 H = PlaneInducedHomography(data.projection, cam.projection(), plane.plane());
  const Mat3 S = StFromDesiredPixel(cam, lf.surface());
  for (const auto& [x, y] : {std::pair{0, 0}, {159, 0}, {80, 60}, {13, 119}}) {
    const Ray ray = cam.RayThroughPixel(x, y);
    const Vec2 uv = *data.projection.Project(*plane.Intersect(ray));
    const Vec3 h = H * Vec3(x, y, 1);
    EXPECT_NEAR(h.x() / h.z(), uv.x(), 1e-9);
    EXPECT_NEAR(h.y() / h.z(), uv.y(), 1e-9);
    const Vec2 st = *lf.surface().Intersect(ray);
    const Vec3 g = S * Vec3(x, y, 1);
    EXPECT_NEAR(g.x() / g.z(), st.x(), 1e-9);
    EXPECT_NEAR(g.y() / g.z(), st.y(), 1e-9);
  }
}

TEST(Coherent, RealStanfordSetMatchesReference) {
  DRLF_REQUIRE_SHARED_DATA(dir, "stanford-lego-knights-17x17");
  LoadOptions o;
  o.show_progress = false;
  const LightField lf = LoadLightField(dir, o);
  const DesiredCamera cam = DesiredCamera::Default(lf);
  // Full aperture on the camera plane: the shift-and-add path over all 289 views.
  ExpectShiftAddMatches(lf, cam, 1.0, ApertureShape::kBox, 17);
  RenderSettings s;
  s.focal = FocalPlane::AtDisparity(lf, 1.5);
  s.aperture = Aperture(ApertureShape::kTent, 5);
  ExpectMatchesReference(lf, GeneralCamera(lf), s, CoherentPath::kHomography);
}

}  // namespace
}  // namespace drlf

namespace drlf {
namespace {

// An elliptical, turned aperture (Aperture::Elliptical) through every path: the SIMD kernels'
// per-pixel weights (a camera off C), the constant weights of a camera on C, raw and
// renormalised, every shape; each equal to the reference ray tracer.
TEST(Coherent, EllipticalTurnedAperturesMatchReference) {
  const LightField& lf = Sample().lf;
  RenderSettings s;
  s.focal = TiltedPlane(lf, 40);
  for (const ApertureShape shape : {ApertureShape::kBox, ApertureShape::kTent,
                                    ApertureShape::kGaussian, ApertureShape::kDisc}) {
    SCOPED_TRACE(ToString(shape));
    s.aperture = Aperture(shape, 6).Elliptical(0.4, 30);
    s.vignetting = Vignetting::kRenormalize;
    ExpectMatchesReference(lf, GeneralCamera(lf), s, CoherentPath::kHomography);
    s.vignetting = Vignetting::kRaw;
    ExpectMatchesReference(lf, GeneralCamera(lf), s, CoherentPath::kHomography);
  }
  // The ellipse changes the picture (else the test above could not fail).
  s.aperture = Aperture(ApertureShape::kDisc, 6);
  const RenderOutput round = RenderRayTraced(lf, GeneralCamera(lf), s);
  s.aperture = Aperture(ApertureShape::kDisc, 6).Elliptical(0.4, 30);
  const RenderOutput ellipse = RenderRayTraced(lf, GeneralCamera(lf), s);
  EXPECT_LT(Psnr(round.color, ellipse.color), 40.0);
}

}  // namespace
}  // namespace drlf
