// The OpenGL renderer (Section 7.3), both methods, against the reference ray tracer (Section 7.1)
// on the built-in sample and on a real set. Runs on whatever EGL gives (Mesa's llvmpipe here);
// skips, saying so, only when no EGL display or OpenGL 4.3 context can be made.

#include "drlf/render/gl/gl_renderer.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "drlf/lightfield/loaders.h"
#include "drlf/render/aperture_testing.h"
#include "drlf/render/per_ray_testing.h"
#include "drlf/render/render_testing.h"
#include "drlf/testing/testing.h"

namespace drlf {
namespace {

// The headless context, made once for the whole test program; null when there is none.
GlContext* Context() {
  static std::unique_ptr<GlContext> ctx = [] {
    try {
      auto c = GlContext::CreateHeadless();
      std::printf("OpenGL: %s\n", c->description().c_str());
      return c;
    } catch (const GlError& e) {
      std::printf("no OpenGL context: %s\n", e.what());
      return std::unique_ptr<GlContext>();
    }
  }();
  return ctx.get();
}

#define DRLF_REQUIRE_GL()                                                                  \
  if (!Context())                                                                          \
    DRLF_SKIP_OR_FAIL("DRLF_REQUIRE_GL", "no EGL display / OpenGL 4.3 core context here"); \
  Context()->MakeCurrent()

// The built-in sample at 9x9 views of 128x96.
const SyntheticLightField& Sample() {
  static const SyntheticLightField s = testing::MakeRenderSample(9, 9, 128, 96);
  return s;
}

// Tolerance: testing::ExpectWithinTolerance (render_testing.h; float arithmetic and float
// homographies on the GPU against double on the CPU), with a PSNR of at least 110 dB over the
// pixels within 1e-4. Measured on llvmpipe: no pixel off by more than that, largest difference
// 9e-6, PSNR 130 to 144 dB (docs/gl.md).
constexpr double kMinPsnr = 110.0;  // dB, sRGB-encoded values in [0, 1]

// Renders with both methods and checks each against the reference.
void ExpectMatchesReference(const LightField& lf, const DesiredCamera& cam, const RenderSettings& s,
                            const char* what) {
  const RenderOutput ref = RenderRayTraced(lf, cam, s);
  ASSERT_NO_FATAL_FAILURE(testing::ExpectMostlyCovered(ref));
  const GlRenderer gl(lf);
  for (GlMethod m : {GlMethod::kSinglePass, GlMethod::kAccumulate})
    testing::ExpectWithinTolerance(gl.Render(cam, s, m), ref, kMinPsnr,
                                   std::string(what) + ", " + ToString(m));
}

// The per-ray pass (focal points and aperture sizes from the CPU, gl_per_ray.h) against the
// reference's RenderPerRay: float against double as for the planar passes; issue 29 asks for 60 dB.
constexpr double kMinPerRayPsnr = 100.0;

// Renders with both methods (the accumulation takes the single pass for these frames) and checks
// each against the reference, with the same plane and aperture size per ray where the settings
// choose per ray.
void ExpectPerRayMatchesReference(const LightField& lf, const DesiredCamera& cam,
                                  const RenderSettings& s, const std::string& what) {
  SCOPED_TRACE(what);
  const RenderOutput ref = RenderRayTraced(lf, cam, s);
  ASSERT_NO_FATAL_FAILURE(testing::ExpectMostlyCovered(ref));
  const GlRenderer gl(lf);
  for (GlMethod m : {GlMethod::kSinglePass, GlMethod::kAccumulate}) {
    EXPECT_EQ(GlRenderer::MethodFor(s, m), GlMethod::kSinglePass);
    const RenderOutput out = gl.Render(cam, s, m);
    testing::ExpectWithinTolerance(out, ref, kMinPerRayPsnr, what + ", " + ToString(m));
    ASSERT_EQ(out.surface_index.empty(), ref.surface_index.empty());
    if (ref.surface_index.empty()) continue;
    EXPECT_EQ(testing::DifferentFraction(out.surface_index, ref.surface_index), 0.0);
    EXPECT_EQ(testing::DifferentFraction(out.aperture_size, ref.aperture_size), 0.0);
  }
}

using testing::GeneralTestCamera;
using testing::PlaneSettings;
using testing::TiltedTestPlane;

TEST(GlRenderer, ShiftAndAddWithBoxDiscAndGaussianMatchesReference) {
  DRLF_REQUIRE_GL();
  const LightField& lf = Sample().lf;
  const DesiredCamera cam = DesiredCamera::Default(lf);
  ExpectMatchesReference(lf, cam, PlaneSettings(lf, 343.0 / 40, ApertureShape::kBox, 9), "box 9");
  ExpectMatchesReference(lf, cam, PlaneSettings(lf, 3.1, ApertureShape::kDisc, 4.2), "disc 4.2");
  ExpectMatchesReference(lf, cam, PlaneSettings(lf, 6.0, ApertureShape::kGaussian, 5),
                         "gaussian 5");
}

TEST(GlRenderer, OffCentreRawVignettingAndExcludedCameraMatchReference) {
  DRLF_REQUIRE_GL();
  const LightField& lf = Sample().lf;
  const DesiredCamera cam = testing::OffCentreTestCamera(lf);
  const RenderSettings s = testing::RawSettingsWithoutOneCamera(lf, 5.1, ApertureShape::kTent, 6);
  ExpectMatchesReference(lf, cam, s, "off-centre raw tent 6");
  // Raw vignetting darkens: the weight image must show it (the aperture hangs off the grid).
  const RenderOutput out = GlRenderer(lf).Render(cam, s, GlMethod::kSinglePass);
  EXPECT_LT(out.weight.at(cam.width() / 2, cam.height() / 2, 0), 0.95);
}

TEST(GlRenderer, RotatedCameraOnSurfaceMatchesReference) {
  DRLF_REQUIRE_GL();
  const LightField& lf = Sample().lf;
  DesiredCameraEdit e;
  e.rotate_deg = Vec3(4, -3, 2);
  const DesiredCamera cam = MakeDesiredCamera(lf, DesiredCamera::Default(lf), e);
  ExpectMatchesReference(lf, cam, PlaneSettings(lf, 8.0, ApertureShape::kBox, 4), "rotated on C");
}

TEST(GlRenderer, GeneralCaseMatchesReference) {
  DRLF_REQUIRE_GL();
  const LightField& lf = Sample().lf;
  RenderSettings s;
  s.focal = TiltedTestPlane(lf, 40);
  s.aperture = Aperture(ApertureShape::kTent, 5);
  ExpectMatchesReference(lf, GeneralTestCamera(lf), s, "general tent 5");
  s.aperture = Aperture(ApertureShape::kDisc, 5);
  s.vignetting = Vignetting::kRaw;
  ExpectMatchesReference(lf, GeneralTestCamera(lf), s, "general disc 5 raw");
  s.aperture = Aperture(ApertureShape::kBox, 0.5);  // degenerate: bilinear between 4 cameras
  s.vignetting = Vignetting::kRenormalize;
  ExpectMatchesReference(lf, GeneralTestCamera(lf), s, "general bilinear");
}

// An elliptical, turned aperture (Aperture::Elliptical) through aperture.glsl's ap_frame and
// ap_reach: off C (per-pixel weights) and on C (constant weights), both methods.
TEST(GlRenderer, EllipticalTurnedAperturesMatchReference) {
  DRLF_REQUIRE_GL();
  const LightField& lf = Sample().lf;
  RenderSettings s;
  s.focal = TiltedTestPlane(lf, 40);
  s.aperture = Aperture(ApertureShape::kDisc, 6).Elliptical(0.4, 30);
  ExpectMatchesReference(lf, GeneralTestCamera(lf), s, "general elliptical disc");
  s.aperture = Aperture(ApertureShape::kBox, 6).Elliptical(0.5, -60);
  s.vignetting = Vignetting::kRaw;
  ExpectMatchesReference(lf, GeneralTestCamera(lf), s, "general elliptical box raw");
  RenderSettings p = PlaneSettings(lf, 3.1, ApertureShape::kGaussian, 6);
  p.aperture = p.aperture.Elliptical(0.3, 45);
  ExpectMatchesReference(lf, DesiredCamera::Default(lf), p, "on C elliptical gaussian");
}

TEST(GlRenderer, ImageApertureFloatViewsAndUnstructuredCamerasMatchReference) {
  DRLF_REQUIRE_GL();
  const LightField& lf = Sample().lf;
  // Float views (uploaded as RGB32F), an image aperture (a texture), and the same cameras without
  // grid indices (every camera tried per pixel, normalised by the kernel's integral).
  std::vector<DataCamera> cams = lf.cameras();
  for (auto& c : cams) c.image = c.image.ToLinearFloat();
  const LightField flf(cams, lf.grid(), lf.surface());
  RenderSettings s;
  s.focal = TiltedTestPlane(flf, 30);
  Image filter(5, 5, 1);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) filter.at(x, y, 0) = 1.0f + x;  // a ramp
  s.aperture = Aperture::FromImage(filter, 4);
  ExpectMatchesReference(flf, GeneralTestCamera(flf), s, "float views, image aperture");
  for (auto& c : cams) c.grid.reset();
  const LightField unstructured(std::move(cams), std::nullopt, lf.surface());
  s.aperture = Aperture(ApertureShape::kGaussian, 4);
  ExpectMatchesReference(unstructured, GeneralTestCamera(unstructured), s, "unstructured");
}

// The weights of aperture.glsl (the GLSL the web page shares) against Aperture::Weight for every
// shape, at sizes below and above one camera spacing, with both methods: one camera seen from
// behind C, each pixel's weight its aperture weight (aperture_testing.h). The single pass takes
// the camera list, the accumulation its per-pixel weights; the image aperture goes through GL's
// filter (kAuto, where the probe passed) and the shader's four taps (kExact).
TEST(GlRenderer, ApertureWeightsMatchApertureWeightForEveryShape) {
  DRLF_REQUIRE_GL();
  Image filter(5, 3, 1);  // symmetric in neither axis nor about the diagonal
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) filter.at(x, y, 0) = 1.0f + x + 0.37f * y * y;
  std::vector<Aperture> apertures;
  for (ApertureShape shape :
       {ApertureShape::kBox, ApertureShape::kTent, ApertureShape::kGaussian, ApertureShape::kDisc})
    for (double size : {0.5, 1.3, 2.5, 6.0}) apertures.emplace_back(shape, size);
  for (double size : {0.6, 4.4}) apertures.push_back(Aperture::FromImage(filter, size));
  for (const Aperture& a : apertures) {
    const testing::ApertureFrame f(a);
    for (GlViewStorage st : {GlViewStorage::kAuto, GlViewStorage::kExact}) {
      if (st == GlViewStorage::kExact && a.shape() != ApertureShape::kImage) continue;
      const GlRenderer gl(f.lf, st);
      for (GlMethod m : {GlMethod::kSinglePass, GlMethod::kAccumulate})
        testing::ExpectFrameWeights(f, gl.Render(f.camera, f.settings, m), 1e-5,
                                    fmt::format("{} {}, {}, {}", ToString(a.shape()), a.size(),
                                                ToString(gl.storage()), ToString(m)));
    }
  }
}

TEST(GlRenderer, FramesAreIndependentAndTheUploadIsKept) {
  DRLF_REQUIRE_GL();
  const LightField& lf = Sample().lf;
  const GlRenderer gl(lf);
  RenderSettings general;
  general.focal = TiltedTestPlane(lf, 50);
  general.aperture = Aperture(ApertureShape::kTent, 5);
  const RenderSettings shift = PlaneSettings(lf, 4.0, ApertureShape::kBox, 7);
  const DesiredCamera on = DesiredCamera::Default(lf), off = GeneralTestCamera(lf);
  // A frame of another size and setting in between must not change the next one.
  for (GlMethod m : {GlMethod::kSinglePass, GlMethod::kAccumulate}) {
    const RenderOutput a = gl.Render(off, general, m);
    DesiredCameraEdit e;
    e.size = std::pair{40, 30};
    gl.Render(MakeDesiredCamera(lf, on, e), shift, m);
    const RenderOutput b = gl.Render(off, general, m);
    EXPECT_EQ(0, std::memcmp(a.color.raw(), b.color.raw(), a.color.size_bytes()));
    EXPECT_EQ(0, std::memcmp(a.weight.raw(), b.weight.raw(), a.weight.size_bytes()));
  }
}

TEST(GlRenderer, RendererInterfaceAndBadInput) {
  DRLF_REQUIRE_GL();
  const LightField& lf = Sample().lf;
  // The Renderer made by MakeGlRenderer owns its own headless context.
  const auto r = MakeGlRenderer(GlMethod::kAccumulate);
  EXPECT_EQ(r->kind(), RendererKind::kGl);
  const DesiredCamera cam = DesiredCamera::Default(lf);
  RenderSettings s = PlaneSettings(lf, 4.0, ApertureShape::kTent, 3);
  testing::ExpectWithinTolerance(r->Render(lf, cam, s), RenderRayTraced(lf, cam, s), kMinPsnr,
                                 "MakeGlRenderer");
  s.excluded.assign(3, 0);
  EXPECT_THROW(r->Render(lf, cam, s), std::invalid_argument);
  s.excluded.clear();
  const SyntheticLightField& smp = Sample();
  const int ref = lf.CentreCamera();
  s.focal = std::make_shared<const DepthMapSurface>(lf.camera(ref).projection, smp.depth[ref]);
  // A depth map renders (the per-ray pass) through the interface too.
  testing::ExpectWithinTolerance(r->Render(lf, cam, s), RenderRayTraced(lf, cam, s), kMinPerRayPsnr,
                                 "MakeGlRenderer, depth map");
  s.n_best = 0;
  EXPECT_THROW(r->Render(lf, cam, s), std::invalid_argument);
  s.n_best = 1;
  s.aperture_scale = Image(3, 3, 1);
  EXPECT_THROW(r->Render(lf, cam, s), std::invalid_argument);
  Context()->MakeCurrent();
}

TEST(GlPerRay, DepthMapsMatchReference) {
  DRLF_REQUIRE_GL();
  const SyntheticLightField& smp = Sample();
  const LightField& lf = smp.lf;
  const int ref = lf.CentreCamera();
  RenderSettings s;
  s.focal = std::make_shared<const DepthMapSurface>(lf.camera(ref).projection, smp.depth[ref]);
  for (const auto& [name, cam] : testing::PerRayCameras(lf)) {
    s.aperture = Aperture(ApertureShape::kTent, 3);
    ExpectPerRayMatchesReference(lf, cam, s, "sample, depth map, tent 3, " + name);
    s.aperture = Aperture(ApertureShape::kDisc, 5.8);
    ExpectPerRayMatchesReference(lf, cam, s, "sample, depth map, disc 5.8, " + name);
  }
  // Noise views focused on a disparity map (Box 4.6: boxes of integer width have cameras exactly
  // on their edge at these desired cameras, where float and double disagree by design).
  const LightField& noise = testing::PerRayNoise();
  s.focal = testing::WavyDisparityMap(noise, -0.5, 1.5);
  for (const auto& [name, cam] : testing::PerRayCameras(noise)) {
    s.aperture = Aperture(ApertureShape::kBox, 4.6);
    s.vignetting = Vignetting::kRenormalize;
    ExpectPerRayMatchesReference(noise, cam, s, "noise, disparity map, box 4.6, " + name);
    s.aperture = Aperture(ApertureShape::kGaussian, 5).Elliptical(0.6, 30);
    s.vignetting = Vignetting::kRaw;
    ExpectPerRayMatchesReference(noise, cam, s,
                                 "noise, disparity map, turned Gaussian, raw, " + name);
  }
}

TEST(GlPerRay, PlaneSetsWithOneAndTwoBestMatchReference) {
  DRLF_REQUIRE_GL();
  for (const LightField* lf : {&Sample().lf, &testing::PerRayNoise()}) {
    const bool noise = lf != &Sample().lf;
    RenderSettings s;
    s.focal = noise ? testing::WavyPlaneSet(*lf, {-0.5, 0.25, 0.8, 1.5})
                    : testing::WavyPlaneSet(*lf, {2.1, 3.4, 4.7, 6.3});
    s.aperture = Aperture(ApertureShape::kDisc, 4.2);
    for (int n_best : {1, 2, 4}) {
      s.n_best = n_best;
      for (const auto& [name, cam] : testing::PerRayCameras(*lf))
        ExpectPerRayMatchesReference(
            *lf, cam, s,
            fmt::format("{}, plane set, n_best {}, {}", noise ? "noise" : "sample", n_best, name));
    }
  }
}

TEST(GlPerRay, ShrinkingAndPerPixelAperturesMatchReference) {
  DRLF_REQUIRE_GL();
  const LightField& lf = testing::PerRayNoise();
  for (const auto& [name, cam] : testing::PerRayCameras(lf)) {
    // (Tent 8: at the centre camera of the 7x7 grid it shrinks to 7.)
    RenderSettings s = PlaneSettings(lf, 0.6, ApertureShape::kTent, 8);
    s.shrink_aperture = true;
    ExpectPerRayMatchesReference(lf, cam, s, "plane, shrink at edge, tent 8, " + name);
    // Per-region apertures: degenerate (bilinear), 0.7 and 1.3 times a disc of 4.3, with a camera
    // left out.
    s = testing::RawSettingsWithoutOneCamera(lf, 0.55, ApertureShape::kDisc, 4.3);
    s.vignetting = Vignetting::kRenormalize;
    s.aperture_scale = testing::RegionApertureScale(cam);
    ExpectPerRayMatchesReference(lf, cam, s, "plane, per-pixel disc, " + name);
    // Both with a plane set, and with a disparity map and raw vignetting.
    s.focal = testing::WavyPlaneSet(lf, {-0.5, 0.25, 0.8, 1.5});
    s.shrink_aperture = true;
    s.n_best = 2;
    ExpectPerRayMatchesReference(lf, cam, s, "plane set, shrink and per-pixel disc, " + name);
    s.focal = testing::WavyDisparityMap(lf, -0.5, 1.5);
    s.aperture = Aperture(ApertureShape::kGaussian, 5.3);
    s.vignetting = Vignetting::kRaw;
    ExpectPerRayMatchesReference(lf, cam, s,
                                 "disparity map, shrink and per-pixel Gaussian, " + name);
  }
}

// Off a lattice (every camera tried per pixel, normalised by each resized aperture's integral)
// and with an image aperture (kept at its size per ray), on a depth map.
TEST(GlPerRay, UnstructuredCamerasAndImageAperturesMatchReference) {
  DRLF_REQUIRE_GL();
  const SyntheticLightField& smp = Sample();
  std::vector<DataCamera> cams = smp.lf.cameras();
  for (auto& c : cams) c.grid.reset();
  const LightField lf(std::move(cams), std::nullopt, smp.lf.surface());
  const int ref = lf.CentreCamera();
  RenderSettings s;
  s.focal = std::make_shared<const DepthMapSurface>(lf.camera(ref).projection, smp.depth[ref]);
  s.aperture = Aperture(ApertureShape::kDisc, 4.4);
  const DesiredCamera cam = GeneralTestCamera(lf);
  ExpectPerRayMatchesReference(lf, cam, s, "unstructured, depth map, disc 4.4");
  s.shrink_aperture = true;
  s.aperture_scale = testing::RegionApertureScale(cam);
  ExpectPerRayMatchesReference(lf, cam, s, "unstructured, depth map, per-pixel disc");
  Image filter(5, 5, 1);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) filter.at(x, y, 0) = 1.0f + x * (4 - y);
  s.aperture = Aperture::FromImage(filter, 4);
  s.shrink_aperture = false;
  s.aperture_scale = Image();
  ExpectPerRayMatchesReference(smp.lf, GeneralTestCamera(smp.lf), s, "depth map, image aperture");
}

// Per-ray frames between planar ones and of other sizes: each frame's own inputs, and the
// aperture sizes made once are reused, not mixed up between base apertures.
TEST(GlPerRay, FramesAreIndependent) {
  DRLF_REQUIRE_GL();
  const LightField& lf = testing::PerRayNoise();
  const GlRenderer gl(lf);
  const DesiredCamera cam = GeneralTestCamera(lf);
  RenderSettings s = PlaneSettings(lf, 0.6, ApertureShape::kDisc, 5.1);
  s.focal = testing::WavyPlaneSet(lf, {-0.5, 0.25, 0.8, 1.5});
  s.n_best = 2;
  s.shrink_aperture = true;
  const RenderOutput a = gl.Render(cam, s, GlMethod::kSinglePass);
  RenderSettings other = PlaneSettings(lf, 0.3, ApertureShape::kTent, 4.7);
  other.shrink_aperture = true;
  DesiredCameraEdit e;
  e.size = std::pair{40, 30};
  gl.Render(MakeDesiredCamera(lf, cam, e), other, GlMethod::kSinglePass);
  gl.Render(cam, PlaneSettings(lf, 0.3, ApertureShape::kTent, 4.7), GlMethod::kAccumulate);
  const RenderOutput b = gl.Render(cam, s, GlMethod::kSinglePass);
  for (const auto& [x, y] : {std::pair{&a.color, &b.color},
                             {&a.weight, &b.weight},
                             {&a.surface_index, &b.surface_index},
                             {&a.aperture_size, &b.aperture_size}})
    EXPECT_EQ(0, std::memcmp(x->raw(), y->raw(), x->size_bytes()));
  testing::ExpectWithinTolerance(b, RenderRayTraced(lf, cam, s), kMinPerRayPsnr, "after others");
}

// Every storage the driver can hold keeps the tolerance when kAuto picks it; kExact and kFloat
// always hold it (their filter is float arithmetic), and kAuto says what its probe measured.
TEST(GlRenderer, ViewStoragesMatchReference) {
  DRLF_REQUIRE_GL();
  const LightField& lf = Sample().lf;
  RenderSettings s;
  s.focal = TiltedTestPlane(lf, 40);
  s.aperture = Aperture(ApertureShape::kTent, 5);
  const DesiredCamera cam = GeneralTestCamera(lf);
  const RenderOutput ref = RenderRayTraced(lf, cam, s);
  const GlRenderer automatic(lf);
  std::printf("views: %s (%s)\n", ToString(automatic.storage()).c_str(),
              automatic.storage_note().c_str());
  EXPECT_NE(automatic.storage(), GlViewStorage::kAuto);
  EXPECT_NE(automatic.storage_note().find("srgb8: filter off by"), std::string::npos);
  // An image aperture too: its filter goes through GL's filter where the probe passed (kAuto
  // here), through the shader's four taps otherwise (a storage given).
  RenderSettings image = s;
  Image filter(5, 5, 1);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) filter.at(x, y, 0) = 1.0f + x * (4 - y);
  image.aperture = Aperture::FromImage(filter, 4);
  const RenderOutput image_ref = RenderRayTraced(lf, cam, image);
  for (GlViewStorage st : {GlViewStorage::kAuto, GlViewStorage::kExact, GlViewStorage::kFloat}) {
    const GlRenderer gl(lf, st);
    for (GlMethod m : {GlMethod::kSinglePass, GlMethod::kAccumulate}) {
      const std::string what = "storage " + ToString(gl.storage()) + ", " + ToString(m);
      testing::ExpectWithinTolerance(gl.Render(cam, s, m), ref, kMinPsnr, what);
      testing::ExpectWithinTolerance(gl.Render(cam, image, m), image_ref, kMinPsnr,
                                     what + ", image aperture");
    }
  }
  // The 8-bit storage of the other encoding is refused.
  EXPECT_THROW(GlRenderer(lf, GlViewStorage::kLinear8), std::invalid_argument);
}

// Grey (one channel) and RGBA 8-bit views: replicated to grey and the alpha dropped, as
// LinearRgbAt does, in every storage.
TEST(GlRenderer, GreyAndRgbaViewsMatchReference) {
  DRLF_REQUIRE_GL();
  const LightField& base = Sample().lf;
  const int w = base.width(), h = base.height();
  for (int channels : {1, 4}) {
    std::vector<DataCamera> cams = base.cameras();
    for (auto& c : cams) {
      Image img(w, h, channels, PixelFormat::kU8, ColorEncoding::kSRGB);
      const auto* src = c.image.data<uint8_t>();
      uint8_t* dst = img.data<uint8_t>();
      for (size_t p = 0; p < static_cast<size_t>(w) * h; ++p)
        for (int k = 0; k < channels; ++k)
          dst[p * channels + k] = k < 3 ? src[p * 3 + (channels == 1 ? 1 : k)] : 77;
      c.image = std::move(img);
    }
    const LightField lf(cams, base.grid(), base.surface());
    RenderSettings s;
    s.focal = TiltedTestPlane(lf, 40);
    s.aperture = Aperture(ApertureShape::kTent, 5);
    const DesiredCamera cam = GeneralTestCamera(lf);
    const RenderOutput ref = RenderRayTraced(lf, cam, s);
    for (GlViewStorage st : {GlViewStorage::kAuto, GlViewStorage::kExact, GlViewStorage::kFloat}) {
      const GlRenderer gl(lf, st);
      testing::ExpectWithinTolerance(
          gl.Render(cam, s, GlMethod::kAccumulate), ref, kMinPsnr,
          fmt::format("{} channels, storage {}", channels, ToString(gl.storage())));
    }
    // The 8-bit texture itself, where the driver's filter is not exact: grey stays grey.
    const RenderOutput srgb =
        GlRenderer(lf, GlViewStorage::kSrgb8).Render(cam, s, GlMethod::kSinglePass);
    if (channels == 1)
      for (int y = 0; y < h; y += 5)
        for (int x = 0; x < w; x += 5)
          ASSERT_EQ(srgb.color.at(x, y, 0), srgb.color.at(x, y, 2)) << x << "," << y;
    // Within about one 8-bit code (llvmpipe: 1.2e-3 at most, its approximate decode); a wrong
    // repacking of the channels would be off by far more.
    EXPECT_LT(testing::CompareRenders(srgb, ref, 4e-3).outliers, 0.001);
  }
}

// GL_SRGB8 must decode each texel before the bilinear filter (the GL spec's order), so that the
// blend is in linear light: views of alternating black and white columns sampled half-way
// between two columns give linear 0.5, sRGB code 188. Decoding after filtering would average the
// codes (127.5) and give linear 0.21, code 128. The lower half alternates codes 0 and 128
// (linear 0.2158): half-way gives linear 0.1079 (code 92; 64 decoded after filtering, 137 not
// decoded at all). Checked for every storage, kSrgb8 forced.
TEST(GlRenderer, SrgbViewsAreDecodedBeforeFiltering) {
  DRLF_REQUIRE_GL();
  const LightField& base = Sample().lf;
  std::vector<DataCamera> cams = base.cameras();
  const int w = base.width(), h = base.height();
  for (auto& c : cams) {
    c.image = Image(w, h, 3, PixelFormat::kU8, ColorEncoding::kSRGB);
    uint8_t* px = c.image.data<uint8_t>();
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int k = 0; k < 3; ++k)
          px[(static_cast<size_t>(y) * w + x) * 3 + k] = x % 2 ? (y < h / 2 ? 255 : 128) : 0;
  }
  const LightField lf(cams, base.grid(), base.surface());
  // The centre camera alone (a box of one spacing), its pixels shifted by half a pixel in x:
  // desired pixel x samples the view at x - 0.5, half-way between two columns.
  const int centre = lf.CentreCamera();
  Mat3 shift = Mat3::Identity();
  shift(0, 2) = 0.5;
  const DesiredCamera cam(Projection(shift * lf.camera(centre).projection.pixel_from_world()), w,
                          h);
  RenderSettings s;
  s.focal = FocalPlane::AtDisparity(lf, 1.0);
  s.aperture = Aperture(ApertureShape::kBox, 1);
  for (GlViewStorage st : {GlViewStorage::kSrgb8, GlViewStorage::kAuto, GlViewStorage::kExact}) {
    const GlRenderer gl(lf, st);
    for (GlMethod m : {GlMethod::kSinglePass, GlMethod::kAccumulate}) {
      const RenderOutput out = gl.Render(cam, s, m);
      const std::string what = "storage " + ToString(gl.storage()) + ", " + ToString(m);
      const float grey = SrgbU8ToLinearTable()[128] / 2;
      for (int y = 1; y < h - 1; y += 3) {
        if (y == h / 2 - 1 || y == h / 2) continue;  // the rows between the two halves
        for (int x = 1; x < w - 1; x += 3) {
          const float v = out.color.at(x, y, 0);
          const bool top = y < h / 2;
          ASSERT_NEAR(v, top ? 0.5f : grey, 2e-3) << what << " at " << x << "," << y;
          // llvmpipe's approximate sRGB decode (kSrgb8) gives code 93 for the lower half.
          ASSERT_NEAR(std::lround(255 * LinearToSrgb(v)), top ? 188 : 92, top ? 0 : 1) << what;
        }
      }
    }
  }
}

// GL_RENDERER strings of real drivers (the viewer's default renderer follows this).
TEST(GlContext, IsSoftwareRasterizerTellsSoftwareFromGpus) {
  for (const char* sw :
       {"llvmpipe (LLVM 15.0.6, 256 bits)", "softpipe", "Software Rasterizer", "Mesa X11 swrast",
        "zink Vulkan 1.3(llvmpipe (LLVM 15.0.6, 256 bits))", "zink (lavapipe)",
        "Google SwiftShader", "GDI Generic", "D3D12 (Microsoft Basic Render Driver)",
        "LLVMPIPE (LLVM 11.0.1, 128 bits)"})
    EXPECT_TRUE(IsSoftwareRasterizer(sw)) << sw;
  for (const char* gpu :
       {"NVIDIA H100 80GB HBM3/PCIe/SSE2", "NVIDIA GeForce RTX 3080/PCIe/SSE2",
        "AMD Radeon RX 6800 XT (navi21, LLVM 15.0.6, DRM 3.49, 6.1.0-13-amd64)",
        "AMD Radeon Pro 5500M OpenGL Engine", "Mesa Intel(R) UHD Graphics 630 (CFL GT2)",
        "Apple M1", "Mali-G78", "D3D12 (NVIDIA GeForce RTX 4090)", ""})
    EXPECT_FALSE(IsSoftwareRasterizer(gpu)) << gpu;
  if (Context()) {
    Context()->MakeCurrent();
    EXPECT_FALSE(CurrentGlRenderer().empty());
  }
}

TEST(GlRenderer, RealStanfordSetMatchesReference) {
  DRLF_REQUIRE_GL();
  DRLF_REQUIRE_SHARED_DATA(dir, "stanford-lego-knights-17x17");
  LoadOptions o;
  o.show_progress = false;
  const LightField lf = LoadLightField(dir, o);  // 289 views of 256x256
  // Every camera (box 17) on the camera plane, and the general case with a 5x5 tent.
  ExpectMatchesReference(lf, DesiredCamera::Default(lf),
                         PlaneSettings(lf, 1.0, ApertureShape::kBox, 17), "stanford box 17");
  RenderSettings s;
  s.focal = FocalPlane::AtDisparity(lf, 1.5);
  s.aperture = Aperture(ApertureShape::kTent, 5);
  ExpectMatchesReference(lf, GeneralTestCamera(lf), s, "stanford general");
}

}  // namespace
}  // namespace drlf
