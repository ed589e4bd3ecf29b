#include "camera_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "drlf/render/desired_camera.h"
#include "drlf/synth/synthetic.h"
#include "drlf/testing/testing.h"
#include "drlf/util/error.h"
#include "viewer_testing.h"

namespace drlf::viewer {
namespace {

const LightField& Sample() { return TestSample(); }
std::shared_ptr<const LightField> SharedSample() {
  static const auto lf = std::make_shared<const LightField>(TestSample());
  return lf;
}

KeyView Key(const Vec3& move, double yaw_deg, double disparity, double aperture) {
  KeyView k;
  k.camera = NavCamera(DesiredCamera::Default(Sample()));
  k.camera.MoveInCameraFrame(move, 1.0);
  k.camera.Rotate(yaw_deg, 0);
  k.view.focus = FocusDisparity{disparity};
  k.view.aperture.shape = ApertureShape::kDisc;
  k.view.aperture.size = aperture;
  return k;
}

double YawDeg(const NavCamera& c) {
  const Vec3 f = c.rotation().row(2);  // forward in world
  return std::atan2(f.x(), f.z()) * 180 / M_PI;
}

TEST(CameraPath, InterpolatesPositionTurnFocusAndApertureBetweenKeys) {
  const KeyView a = Key(Vec3(0, 0, 0), 0, 2.0, 4.0), b = Key(Vec3(0, 0, 4), 30, 6.0, 8.0);
  const KeyView m = InterpolateKeys(a, b, 0.25);
  EXPECT_NEAR(
      (m.camera.centre() - a.camera.centre() - 0.25 * (b.camera.centre() - a.camera.centre()))
          .norm(),
      0, 1e-12);
  EXPECT_NEAR(YawDeg(m.camera), 7.5, 1e-9);  // slerp: a quarter of the turn
  EXPECT_NEAR(std::get<FocusDisparity>(m.view.focus).disparity, 3.0, 1e-12);
  EXPECT_NEAR(m.view.aperture.size, 5.0, 1e-12);
  // Ends are the keys themselves.
  EXPECT_NEAR((InterpolateKeys(a, b, 1).camera.centre() - b.camera.centre()).norm(), 0, 1e-12);
  // Another shape does not blend: a's until the end.
  KeyView c = b;
  c.view.aperture.shape = ApertureShape::kBox;
  EXPECT_EQ(InterpolateKeys(a, c, 0.9).view.aperture.shape, ApertureShape::kDisc);
  EXPECT_DOUBLE_EQ(InterpolateKeys(a, c, 0.9).view.aperture.size, 4.0);
  EXPECT_EQ(InterpolateKeys(a, c, 1).view.aperture.shape, ApertureShape::kBox);
}

TEST(CameraPath, TimesFramesAndSegments) {
  const std::vector<KeyView> keys = {Key(Vec3(0, 0, 0), 0, 1, 2), Key(Vec3(1, 0, 0), 0, 2, 2),
                                     Key(Vec3(1, 0, 2), 0, 4, 2)};
  EXPECT_DOUBLE_EQ(PathDuration(keys.size(), 1.5), 3.0);
  EXPECT_EQ(PathFrameCount(keys.size(), 1.5, 4), 13);  // t = 0, 0.25, ..., 3
  EXPECT_EQ(PathFrameCount(1, 1.5, 4), 1);
  // Half way through the second segment.
  EXPECT_NEAR(std::get<FocusDisparity>(PathAt(keys, 1.5, 2.25).view.focus).disparity, 3.0, 1e-12);
  // Clamped at both ends.
  EXPECT_NEAR(std::get<FocusDisparity>(PathAt(keys, 1.5, 99).view.focus).disparity, 4.0, 1e-12);
  EXPECT_NEAR(std::get<FocusDisparity>(PathAt(keys, 1.5, -1).view.focus).disparity, 1.0, 1e-12);
  EXPECT_THROW(PathAt({}, 1, 0), std::invalid_argument);
  EXPECT_THROW(PathAt(keys, 0, 0), std::invalid_argument);
}

TEST(CameraPath, AFileKeepsTheKeysAndNamesWhatIsWrong) {
  testing::TempDir dir;
  const std::vector<KeyView> keys = {Key(Vec3(0, 0, 0), 0, 1, 2), Key(Vec3(1, 0, 2), 10, 4, 3)};
  const auto file = dir.path() / "p.json";
  WriteCameraPath(file, keys, 1.5, 64, 48, false);
  EXPECT_THROW(WriteCameraPath(file, keys, 1.5, 64, 48, false), OutputExistsError);
  double spk = 0;
  const std::vector<KeyView> back = ReadCameraPath(file, Sample(), &spk);
  EXPECT_DOUBLE_EQ(spk, 1.5);
  ASSERT_EQ(back.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR((back[i].camera.centre() - keys[i].camera.centre()).norm(), 0, 1e-9);
    EXPECT_NEAR((back[i].camera.rotation() - keys[i].camera.rotation()).norm(), 0, 1e-9);
    EXPECT_NEAR(back[i].camera.fov_deg(), keys[i].camera.fov_deg(), 1e-9);
    EXPECT_DOUBLE_EQ(std::get<FocusDisparity>(back[i].view.focus).disparity,
                     std::get<FocusDisparity>(keys[i].view.focus).disparity);
    EXPECT_DOUBLE_EQ(back[i].view.aperture.size, keys[i].view.aperture.size);
  }
  // A bad field names the file, the key and the field.
  std::ofstream(dir.path() / "bad.json") << R"({"drlf_camera_path": 1, "keys": [{"drlf_view": 1},
                                             {"drlf_view": 1, "aperture": {"size": -1}}]})";
  try {
    ReadCameraPath(dir.path() / "bad.json", Sample(), &spk);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("keys[1]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("aperture.size"), std::string::npos) << e.what();
  }
  std::ofstream(dir.path() / "none.json") << R"({"keys": []})";
  EXPECT_THROW(ReadCameraPath(dir.path() / "none.json", Sample(), &spk), InputError);
}

TEST(CameraPath, AnExportThatFailsOrExistsLeavesNothingNew) {
  testing::TempDir dir;
  const std::vector<KeyView> keys = {Key(Vec3(0, 0, 0), 0, 1, 2), Key(Vec3(1, 0, 2), 0, 4, 2)};
  PathExportOptions o;
  o.seconds_per_key = 1;
  o.fps = 2;
  o.width = 32;
  o.height = 24;
  std::atomic<int> done{0};
  o.done = &done;
  EXPECT_EQ(ExportCameraPath(SharedSample(), keys, dir.path() / "frames", o), 3);
  EXPECT_EQ(done, 3);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "frames" / "frame_0002.json"));
  // An existing target without overwrite: refused, untouched.
  EXPECT_THROW(ExportCameraPath(SharedSample(), keys, dir.path() / "frames", o), OutputExistsError);
  // Cancelled (as when the window closes): no target, no temporary.
  std::atomic<bool> cancel{true};
  o.cancel = &cancel;
  EXPECT_THROW(ExportCameraPath(SharedSample(), keys, dir.path() / "other", o), InputError);
  size_t entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "frames");
  }
  EXPECT_EQ(entries, 1u);
  // With overwrite the folder is replaced.
  cancel = false;
  o.overwrite = true;
  o.seconds_per_key = 0.5;
  EXPECT_EQ(ExportCameraPath(SharedSample(), keys, dir.path() / "frames", o), 2);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "frames" / "frame_0002.png"));
}

TEST(CameraPath, KeepsTheHandednessOfALeftHandedPose) {
  // A reflected pose (det R = -1), as left-handed data sets have.
  DesiredCamera c = DesiredCamera::Default(Sample());
  Mat3 K, R;
  Vec3 t;
  c.projection().Decompose(&K, &R, &t);
  Mat3 flip = Mat3::Identity();
  flip(0, 0) = -1;
  const DesiredCamera mirrored(Projection::FromKRt(K, flip * R, flip * t), c.width(), c.height());
  KeyView a, b;
  a.camera = NavCamera(mirrored);
  b.camera = a.camera;
  b.camera.Rotate(20, 0);
  const NavCamera m = InterpolateKeys(a, b, 0.5).camera;
  EXPECT_NEAR(m.rotation().determinant(), -1, 1e-9);
  EXPECT_NEAR((m.rotation() * m.rotation().transpose() - Mat3::Identity()).norm(), 0, 1e-9);
  // Half the turn: the forward axis half way between the keys'.
  const Vec3 fa = a.camera.rotation().row(2), fb = b.camera.rotation().row(2),
             fm = m.rotation().row(2);
  EXPECT_NEAR(std::acos(std::clamp(fa.dot(fm), -1.0, 1.0)),
              0.5 * std::acos(std::clamp(fa.dot(fb), -1.0, 1.0)), 1e-9);
}

}  // namespace
}  // namespace drlf::viewer
