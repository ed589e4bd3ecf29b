// Looking Glass quilts: the file name and tile layout of FORMATS.md, and a quilt of the built-in
// sample read back as a light field whose views equal the views rendered directly.

#include "drlf/integral/quilt.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <limits>

#include "drlf/image/color.h"
#include "drlf/image/image_io.h"
#include "drlf/image/metrics.h"
#include "drlf/lightfield/lightfield_testing.h"
#include "drlf/render/render_testing.h"
#include "drlf/synth/synthetic.h"
#include "drlf/testing/testing.h"
#include "drlf/util/error.h"

namespace drlf {
namespace {

TEST(Quilt, NamesFollowTheLookingGlassConvention) {
  EXPECT_EQ(QuiltFileStem("scene", 8, 6, 0.75), "scene_qs8x6a0.75");
  EXPECT_EQ(QuiltFileStem("a_b", 11, 6, 0.5625), "a_b_qs11x6a0.5625");
  EXPECT_EQ(QuiltFileStem("x", 7, 7, 16.0 / 9.0), "x_qs7x7a1.778");
  const auto q = ParseQuiltName("dir/my_scene_qs8x6a0.75.png");
  ASSERT_TRUE(q);
  EXPECT_EQ(q->stem, "my_scene");
  EXPECT_EQ(q->cols, 8);
  EXPECT_EQ(q->rows, 6);
  EXPECT_EQ(q->aspect, 0.75);
  EXPECT_TRUE(ParseQuiltName("s_qs5x9a1.png"));
  EXPECT_FALSE(ParseQuiltName("scene_qs8x6a0.75.txt"));
  EXPECT_FALSE(ParseQuiltName("scene_qs8x6.png"));
  EXPECT_FALSE(ParseQuiltName("scene.png"));
}

TEST(Quilt, ViewZeroIsBottomLeftAndTheLastTopRight) {
  // Portrait: 8 x 6 tiles of 420 x 560 in 3360 x 3360.
  const auto portrait = FindQuiltPreset("portrait");
  ASSERT_TRUE(portrait);
  EXPECT_EQ(QuiltTileOrigin(0, 8, 6, 3360, 3360), std::make_pair(0, 3360 - 560));
  EXPECT_EQ(QuiltTileOrigin(7, 8, 6, 3360, 3360), std::make_pair(7 * 420, 3360 - 560));
  EXPECT_EQ(QuiltTileOrigin(8, 8, 6, 3360, 3360), std::make_pair(0, 3360 - 2 * 560));
  EXPECT_EQ(QuiltTileOrigin(47, 8, 6, 3360, 3360), std::make_pair(7 * 420, 0));
  // 65": 8 x 9 in 8192 x 8192; tiles of floor(8192 / 9) = 910 rows counted from the bottom, so the
  // top two rows are left over.
  EXPECT_EQ(QuiltTileOrigin(0, 8, 9, 8192, 8192), std::make_pair(0, 8192 - 910));
  EXPECT_EQ(QuiltTileOrigin(71, 8, 9, 8192, 8192), std::make_pair(7 * 1024, 8192 - 9 * 910));
  for (const auto& p : QuiltPresets()) {
    QuiltLayout l{p.cols, p.rows, p.width, p.height, p.aspect};
    EXPECT_NO_THROW(ValidateQuiltLayout(l)) << p.name;
  }
  EXPECT_THROW(ValidateQuiltLayout(QuiltLayout{0, 6, 3360, 3360, 0.75}), InputError);
  EXPECT_THROW(ValidateQuiltLayout(QuiltLayout{8, 6, 10, 3360, 0.75}), InputError);
  EXPECT_THROW(ValidateQuiltLayout(QuiltLayout{8, 6, 3360, 3360, -1}), InputError);
}

TEST(Quilt, QuiltOfTheSampleLoadsBackAsItsViews) {
  const SyntheticLightField s = testing::MakeRenderSample(6, 6, 80, 60);
  // 4 x 2 tiles of 80 x 60 (square pixels at aspect 4/3), converging at z = 40.
  const QuiltLayout layout{4, 2, 320, 120, 4.0 / 3.0};
  const double z = 40;
  QuiltCameraOptions qo;
  qo.focus_depth = z;
  const auto cameras = QuiltCameras(s.lf, layout, qo);
  ASSERT_EQ(cameras.size(), 8u);
  RenderSettings settings;
  settings.focal = FocalPlane::ParallelToSurface(s.lf.surface(), z);
  const auto renderer = MakeRenderer(RendererKind::kRayTrace);
  const Image quilt = RenderQuilt(s.lf, layout, cameras, settings, *renderer, false);
  testing::TempDir dir;
  const auto path = dir.path() / (QuiltFileStem("sample", 4, 2, 4.0 / 3.0) + ".png");
  WriteImage(path, quilt);
  const LightField back = LoadLightField(path, testing::Quiet());
  EXPECT_EQ(DetectFormat(path), LightFieldFormat::kQuilt);
  ASSERT_EQ(back.size(), 8u);
  ASSERT_NO_FATAL_FAILURE(testing::ExpectGrid(back, 1, 8));
  EXPECT_EQ(back.width(), 80);
  EXPECT_EQ(back.height(), 60);

  // The views rendered directly, built independently: the default camera moved along s from
  // -2.5 to 2.5 (the sample's extent), its principal point shifted by f s / z so that the plane
  // z = 40 stays put (an off-axis frustum).
  const double f = 40 / std::tan(Radians(25));
  for (int k = 0; k < 8; ++k) {
    const double sk = -2.5 + 5.0 * k / 7;
    DesiredCameraEdit e;
    e.position_stz = Vec3(sk, 0, 0);
    e.principal_point = Vec2(39.5 + f * sk / z, 29.5);
    const DesiredCamera cam = MakeDesiredCamera(s.lf, DesiredCamera::Default(s.lf), e);
    const RenderOutput direct = RenderRayTraced(s.lf, cam, settings);
    // Compare where the direct view has data two pixels around: at the edge of the data a ray
    // that just misses (or meets) the last camera's image flips a pixel between black and colour.
    std::vector<uint8_t> mask(80 * 60, 1);
    for (int y = 0; y < 60; ++y)
      for (int x = 0; x < 80; ++x)
        for (int dy = -2; dy <= 2; ++dy)
          for (int dx = -2; dx <= 2; ++dx) {
            const int xx = std::clamp(x + dx, 0, 79), yy = std::clamp(y + dy, 0, 59);
            if (direct.weight.at(xx, yy, 0) <= 0) mask[y * 80 + x] = 0;
          }
    EXPECT_GT(std::count(mask.begin(), mask.end(), 1), 80 * 60 * 3 / 4);
    const double psnr = Psnr(back.camera(k).image.ToLinearFloat(), direct.color, &mask);
    EXPECT_GT(psnr, 50.0) << "view " << k;
    if (k == 0) {
      // And not the rightmost camera's view: the order is left to right.
      EXPECT_LT(Psnr(back.camera(7).image.ToLinearFloat(), direct.color, &mask), 30.0);
    }
  }
  // Disparity 0 is the quilt's focal plane: the views agree where the panel at z = 40 is seen.
  EXPECT_FALSE(back.calibrated());
}

TEST(Quilt, BadQuilts) {
  testing::TempDir dir;
  WriteImage(dir.path() / "tiny_qs8x6a0.75.png", MakeRgbImage(10, 10));
  EXPECT_THROW(LoadLightField(dir.path() / "tiny_qs8x6a0.75.png"), InputError);
  std::ofstream(dir.path() / "broken_qs2x2a1.png") << "not a png";
  EXPECT_THROW(LoadLightField(dir.path() / "broken_qs2x2a1.png"), InputError);
  WriteImage(dir.path() / "zero_qs0x2a1.png", MakeRgbImage(10, 10));
  EXPECT_THROW(LoadLightField(dir.path() / "zero_qs0x2a1.png"), InputError);
}

TEST(Quilt, CameraOptionsForAViewConvergeOnItsFocus) {
  // The sample's cameras are one world unit apart on z = 0: a plane parallel to C at depth 40 is
  // 40 camera spacings away; the views lie on the row of the view's camera when it names one.
  const SyntheticLightField s = testing::MakeRenderSample(4, 4, 40, 30);
  const FocalSurface plane = FocalPlane::ParallelToSurface(s.lf.surface(), 40);
  ASSERT_TRUE(FocusDistanceOnAxis(s.lf, plane));
  EXPECT_NEAR(*FocusDistanceOnAxis(s.lf, plane), 40, 1e-9);
  const QuiltCameraOptions middle = QuiltCameraOptionsForView(s.lf, plane, nullptr, -1.0, 2.0);
  EXPECT_NEAR(middle.focus_depth, 40, 1e-9);
  EXPECT_FALSE(middle.t);
  EXPECT_EQ(middle.s_min, -1.0);
  EXPECT_EQ(middle.s_max, 2.0);
  const int i = static_cast<int>(s.lf.size()) - 1;  // the last row
  const DesiredCamera corner = DesiredCamera::OfDataCamera(s.lf, i);
  const QuiltCameraOptions row = QuiltCameraOptionsForView(s.lf, plane, &corner);
  ASSERT_TRUE(row.t);
  EXPECT_NEAR(*row.t, s.lf.camera(i).st.y(), 1e-9);
  EXPECT_FALSE(row.s_min);
  // A focus at infinity meets no finite plane: the parameter is named.
  const FocalSurface far =
      FocalPlane::ParallelToSurface(s.lf.surface(), std::numeric_limits<double>::infinity());
  EXPECT_FALSE(FocusDistanceOnAxis(s.lf, far));
  try {
    QuiltCameraOptionsForView(s.lf, far, nullptr);
    FAIL() << "expected a ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "focus");
  }
  const QuiltLayout go = QuiltLayoutOf(*FindQuiltPreset("go"));
  EXPECT_EQ(go.cols, 11);
  EXPECT_EQ(go.rows, 6);
  EXPECT_EQ(go.width, 4092);
  EXPECT_EQ(go.aspect, 0.5625);
}

}  // namespace
}  // namespace drlf
