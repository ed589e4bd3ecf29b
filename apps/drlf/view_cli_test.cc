// End-to-end tests of view files: `--save-view` writes what a command line describes, `--view`
// renders it again bit for bit, flags given with it override its fields, and `drlf integral
// --view` places the lens array where the view's camera looks (thesis Section 9.3).

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_testing.h"
#include "drlf/testing/testing.h"

namespace drlf {
namespace {

namespace fs = std::filesystem;
using Result = testing::CommandResult;
using testing::ReadTextFile;

class ViewCliTest : public testing::CliFixture<ViewCliTest> {
 protected:
  static bool SameBytes(const std::string& a, const std::string& b) {
    const std::string x = ReadTextFile(Path(a)), y = ReadTextFile(Path(b));
    return !x.empty() && x == y;
  }
};

// Every kind of focal surface, and a desired camera off the camera surface.
TEST_F(ViewCliTest, SavedViewRendersTheSameBytes) {
  const std::pair<const char*, const char*> cases[] = {
      {"default", ""},
      {"depth", "--focus-depth 40 --aperture disc --aperture-size 3"},
      {"infinity", "--focus-depth inf --aperture-size 3"},
      {"disparity",
       "--focus-disparity 2 --exclude 1,1 --vignetting raw --aperture gaussian "
       "--aperture-size 4"},
      {"tilted", "--focus-plane 0,0,40 0.3,0,-1 --aperture-size 3"},
      {"points", "--focus-points 0,0,20 0,10,20 10,0,80 --aperture-size 3"},
      {"depthmap",
       "--camera-of 1,2 --focus-depthmap tiny/depth/depth_01_02.pfm "
       "--depthmap-camera 1,2 --aperture-size 3"},
      {"planeset",
       "--focus-planes 14:120:8 --squash-to 3 --n-best 2 --shrink-aperture "
       "--aperture-size 3"},
      {"offsurface",
       "--position 0.7,-0.4,-3 --fov 50 --look-at 0,0,40 --size 100x70 "
       "--focus-depth 30 --aperture disc --aperture-size 2.5"},
      {"datafocal",
       "--data-focal-scale 1.5 --position 0.3,0.2,2 --focus-depth 40 --aperture-size 3"},
  };
  for (const auto& [name, flags] : cases) {
    SCOPED_TRACE(name);
    const std::string n = name;
    const Result a =
        Run("-q render tiny -o " + n + "_a.png --save-view " + n + ".json " + std::string(flags));
    ASSERT_EQ(a.status, 0) << a.err;
    ASSERT_TRUE(fs::exists(Path(n + ".json")));
    const auto j = nlohmann::json::parse(ReadTextFile(Path(n + ".json")));
    EXPECT_EQ(j.at("drlf_view"), 1);
    EXPECT_TRUE(j.at("camera").contains("P"));  // the camera as resolved, exactly
    const Result b = Run("-q render tiny -o " + n + "_b.png --view " + n + ".json");
    ASSERT_EQ(b.status, 0) << b.err;
    EXPECT_TRUE(SameBytes(n + "_a.png", n + "_b.png"));
  }
  // The default focus is saved as the plane it chose.
  const auto j = nlohmann::json::parse(ReadTextFile(Path("default.json")));
  EXPECT_EQ(j["focus"]["type"], "disparity");
  const auto set = nlohmann::json::parse(ReadTextFile(Path("planeset.json")));
  EXPECT_EQ(set["focus"]["type"], "plane_set");
  EXPECT_EQ(set["focus"]["squash_to"], 3);
  EXPECT_EQ(set["focus"]["n_best"], 2);
  EXPECT_EQ(set["aperture"]["shrink_at_edge"], true);
  // Section 9.2's data-camera focal length travels with the view, and changes the picture.
  const auto df = nlohmann::json::parse(ReadTextFile(Path("datafocal.json")));
  EXPECT_EQ(df["data_cameras"]["focal_scale"], 1.5);
  EXPECT_FALSE(j.contains("data_cameras"));
  ASSERT_EQ(Run("-q render tiny -o datafocal_1.png --position 0.3,0.2,2 --focus-depth 40 "
                "--aperture-size 3")
                .status,
            0);
  EXPECT_FALSE(SameBytes("datafocal_a.png", "datafocal_1.png"));
}

// Flags given with --view replace the fields they name and keep the rest.
TEST_F(ViewCliTest, FlagsOverrideTheViewsFields) {
  ASSERT_EQ(Run("-q render tiny -o o_a.png --focus-depth 40 --aperture disc --aperture-size 3 "
                "--position 0.5,0.5,-2 --save-view o.json")
                .status,
            0);
  ASSERT_EQ(Run("-q render tiny -o o_small.png --focus-depth 40 --aperture disc --aperture-size "
                "1.5 --position 0.5,0.5,-2")
                .status,
            0);
  const Result r = Run("-q render tiny -o o_b.png --view o.json --aperture-size 1.5");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(SameBytes("o_small.png", "o_b.png"));
  EXPECT_FALSE(SameBytes("o_a.png", "o_b.png"));
  // A new focus replaces the file's; the plane set's own flags edit the file's set.
  ASSERT_EQ(Run("-q render tiny -o s_a.png --focus-planes 14:120:8 --squash-to 4 --save-view "
                "s.json")
                .status,
            0);
  ASSERT_EQ(Run("-q render tiny -o s_2.png --focus-planes 14:120:8 --squash-to 2").status, 0);
  const Result s = Run("-q render tiny -o s_b.png --view s.json --squash-to 2");
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_TRUE(SameBytes("s_2.png", "s_b.png"));
}

TEST_F(ViewCliTest, BadViewFilesAreOneLineErrors) {
  {
    std::ofstream f(Path("bad.json"));
    f << R"({"drlf_view": 1, "camera": {"fov_deg": 300}})";
  }
  const Result r = Run("render tiny -o bad.png --view bad.json");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("bad.json: camera.fov_deg"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(Path("bad.png")));
  const Result missing = Run("render tiny -o bad.png --view no_such_view.json");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("no_such_view.json"), std::string::npos) << missing.err;
  // A field the file gives that the light field cannot satisfy names the file, not a flag.
  {
    std::ofstream f(Path("nocam.json"));
    f << R"({"drlf_view": 1, "camera": {"of": "9,9"}})";
  }
  const Result nocam = Run("render tiny -o bad.png --view nocam.json");
  EXPECT_EQ(nocam.status, 1);
  EXPECT_NE(nocam.err.find("nocam.json: camera.of"), std::string::npos) << nocam.err;
  EXPECT_EQ(nocam.err.find("--camera-of"), std::string::npos) << nocam.err;
  EXPECT_FALSE(fs::exists(Path("bad.png")));
  // The same range checks on flags name the flag.
  const Result fov = Run("render tiny -o bad.png --fov 300");
  EXPECT_EQ(fov.status, 2);
  EXPECT_NE(fov.err.find("--fov"), std::string::npos) << fov.err;
  // --save-view does not replace a file without --force, and is checked before any work.
  ASSERT_EQ(Run("-q render tiny -o e_a.png --save-view e.json").status, 0);
  const Result again = Run("render tiny -o e_b.png --save-view e.json");
  EXPECT_EQ(again.status, 1);
  EXPECT_NE(again.err.find("e.json: already exists (pass --force"), std::string::npos) << again.err;
  EXPECT_FALSE(fs::exists(Path("e_b.png")));
}

// Section 9.3: the view's camera places the lens array. The sheet faces that camera and is centred
// on its principal axis where the axis meets the focal plane.
TEST_F(ViewCliTest, IntegralPlacesTheSheetWhereTheViewLooks) {
  ASSERT_EQ(Run("-q render tiny -o i_view.png --position 1,0.5,-5 --look-at 1.5,1,40 "
                "--focus-depth 40 --save-view i.json")
                .status,
            0);
  const Result r =
      Run("-q integral tiny -o i_print.png --view i.json --lens hex1mm --sheet 30x20 "
          "--dpi 100");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto view = nlohmann::json::parse(ReadTextFile(Path("i.json")));
  const auto info = nlohmann::json::parse(ReadTextFile(Path("i_print.png.json")));
  Eigen::Matrix<double, 3, 4> P;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k) P(i, k) = view["camera"]["P"][i][k].get<double>();
  Eigen::Vector3d c, forward;
  Eigen::Matrix3d rot;
  for (int k = 0; k < 3; ++k) {
    c[k] = info["placement"]["centre"][k].get<double>();
    for (int m = 0; m < 3; ++m) rot(k, m) = info["placement"]["rotation"][k][m].get<double>();
  }
  const Eigen::Matrix3d M = P.leftCols<3>();
  forward = M.row(2).transpose().normalized();
  // The sheet's normal (its rotation's third row) is the camera's viewing direction.
  EXPECT_NEAR(rot.row(2).dot(forward), 1.0, 1e-9);
  // Its centre projects to the camera's principal point: it lies on the principal axis.
  const Eigen::Vector3d pp = M * M.row(2).transpose();
  const Eigen::Vector3d h = P * c.homogeneous();
  EXPECT_NEAR(h.x() / h.z(), pp.x() / pp.z(), 1e-6);
  EXPECT_NEAR(h.y() / h.z(), pp.y() / pp.z(), 1e-6);
  // And it lies on the focal plane, depth 40 from the camera surface (z = 0 in the sample).
  EXPECT_NEAR(c.z(), 40.0, 1e-6);
  // Without the view, the default placement faces the camera surface at its centre.
  ASSERT_EQ(Run("-q integral tiny -o d_print.png --focus-depth 40 --lens hex1mm --sheet 30x20 "
                "--dpi 100")
                .status,
            0);
  const auto def = nlohmann::json::parse(ReadTextFile(Path("d_print.png.json")));
  EXPECT_GT(std::abs(def["placement"]["centre"][0].get<double>() - c.x()), 0.1);
}

}  // namespace
}  // namespace drlf
