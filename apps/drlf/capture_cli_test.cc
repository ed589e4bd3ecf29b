// End-to-end tests of `drlf capture-correct` and `drlf rectify`: simulated raw frames and rotated
// views of the built-in sample go through the binary; outputs are checked against the truth, bad
// input must fail with one line and leave nothing behind.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "drlf/capture/demosaic.h"
#include "drlf/capture/rectify.h"
#include "drlf/image/image_io.h"
#include "drlf/image/metrics.h"
#include "drlf/synth/synthetic.h"
#include "drlf/testing/dng.h"
#include "drlf/testing/testing.h"

namespace drlf {
namespace {

namespace fs = std::filesystem;

using Result = testing::CommandResult;

class CaptureCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    SyntheticOptions o;
    o.width = 64;
    o.height = 48;
    truth_ = new Image(
        SyntheticScene::Default().RenderView(SyntheticCamera(o, Vec3::Zero()), 64, 48, 3));
    // Raw frames: dark offset 0.05 plus a gradient, vignetted, dye gains, one hot pixel.
    const Image mosaic = MosaicFromRgb(*truth_, BayerPattern::kGRBG);
    const float gains[3] = {0.8f, 1.0f, 0.6f};
    auto frame = [&](const Image* scene, float level, float noise_seed) {
      std::mt19937 rng(static_cast<uint32_t>(noise_seed));
      std::normal_distribution<float> n(0.0f, 0.001f);
      Image f(64, 48, 1);
      for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x) {
          const float vig =
              1.0f - 0.3f * (std::pow((x - 31.5f) / 40, 2) + std::pow((y - 23.5f) / 40, 2));
          const float s = scene ? scene->at(x, y, 0) : 1.0f;
          float v = 0.05f + 0.0005f * x +
                    vig * gains[BayerColorAt(BayerPattern::kGRBG, x, y)] * level * s + n(rng);
          if (x == 20 && y == 17) v = 1.0f;  // hot
          f.at(x, y, 0) = std::clamp(v, 0.0f, 1.0f);
        }
      return f;
    };
    WriteOptions wo;
    wo.bits = 16;
    wo.encoding = ColorEncoding::kLinear;
    fs::create_directories(Path("raw"));
    fs::create_directories(Path("darks"));
    for (int i = 0; i < 2; ++i)
      WriteImage(Path("raw") / ("frame" + std::to_string(i) + ".png"), frame(&mosaic, 0.7f, i), wo);
    for (int i = 0; i < 4; ++i)
      WriteImage(Path("darks") / ("dark" + std::to_string(i) + ".png"),
                 frame(nullptr, 0.0f, 10 + i), wo);
    WriteImage(Path("flat.png"), frame(nullptr, 0.8f, 20), wo);
    WriteImage(Path("small.png"), Image(32, 24, 1), wo);
    WriteDngCapture();
  }
  // The same capture as camera raw DNGs of a camera that mixes the colours (camera RGB =
  // kCamFromSrgb * linear sRGB; white records as (0.5, 1, 0.7)), black levels 512-524 of white
  // 15000, vignetting, dark current, one hot pixel.
  static void WriteDngCapture() {
    const Mat3 cam_from_srgb = (Mat3() << 0.35, 0.12, 0.03,  //
                                0.15, 0.75, 0.10,            //
                                0.04, 0.14, 0.52)
                                   .finished();
    const Mat3 xyz_from_srgb = (Mat3() << 0.4124564, 0.3575761, 0.1804375,  //
                                0.2126729, 0.7151522, 0.0721750,            //
                                0.0193339, 0.1191920, 0.9503041)
                                   .finished();
    const uint32_t black[4] = {512, 520, 516, 524};
    constexpr uint32_t kWhite = 15000;
    const BayerPattern p = BayerPattern::kGRBG;
    auto frame = [&](const Image* scene, float level, int seed) {
      std::mt19937 rng(static_cast<uint32_t>(seed));
      std::normal_distribution<double> n(0.0, 0.0008);
      testing::DngSpec d;
      d.width = 64;
      d.height = 48;
      for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x) {
          const double vig =
              1.0 - 0.3 * (std::pow((x - 31.5) / 40, 2) + std::pow((y - 23.5) / 40, 2));
          const Vec3 rgb = scene ? Vec3(scene->at(x, y, 0), scene->at(x, y, 1), scene->at(x, y, 2))
                                 : Vec3::Ones();
          double v = 0.01 + 0.0002 * x +
                     vig * level * (cam_from_srgb * rgb)[BayerColorAt(p, x, y)] + n(rng);
          if (x == 20 && y == 17) v = 0.9;  // hot
          const double b = black[(y & 1) * 2 + (x & 1)];
          d.codes.push_back(static_cast<uint16_t>(std::lround(b + v * (kWhite - b))));
        }
      for (int k = 0; k < 4; ++k) {
        d.cfa[k] = static_cast<uint8_t>(BayerColorAt(p, k % 2, k / 2));
        d.black[k] = black[k];
      }
      d.white = kWhite;
      const Mat3 cam_from_xyz = cam_from_srgb * xyz_from_srgb.inverse();
      std::array<double, 9> cm;
      for (int i = 0; i < 9; ++i) cm[i] = cam_from_xyz(i / 3, i % 3);
      d.color_matrix = cm;
      const Vec3 neutral = cam_from_srgb * Vec3::Ones();
      d.as_shot_neutral = std::array<double, 3>{neutral[0], neutral[1], neutral[2]};
      return d;
    };
    fs::create_directories(Path("dng"));
    fs::create_directories(Path("dngdarks"));
    for (int i = 0; i < 2; ++i)
      testing::WriteDng(Path("dng") / ("frame" + std::to_string(i) + ".dng"),
                        frame(truth_, 0.7f, 30 + i));
    for (int i = 0; i < 4; ++i)
      testing::WriteDng(Path("dngdarks") / ("dark" + std::to_string(i) + ".dng"),
                        frame(nullptr, 0.0f, 40 + i));
    testing::WriteDng(Path("flat.dng"), frame(nullptr, 0.8f, 50));
    // A folder whose second frame is cut short.
    fs::create_directories(Path("dngcut"));
    fs::copy_file(Path("dng") / "frame0.dng", Path("dngcut") / "a.dng");
    fs::copy_file(Path("dng") / "frame1.dng", Path("dngcut") / "b.dng");
    fs::resize_file(Path("dngcut") / "b.dng", fs::file_size(Path("dngcut") / "b.dng") - 3000);
  }
  static void MakeGrid() {
    // A 3x3 grid of views of the sample, each turned by its own rotation of up to 2 degrees.
    SyntheticOptions g;
    g.width = 240;
    g.height = 180;
    const Mat3 K = SyntheticIntrinsics(g);
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    fs::create_directories(Path("grid"));
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        const Mat3 R = RotationFromVector(Vec3(u(rng), u(rng), u(rng)) * (1.15 * M_PI / 180));
        const Vec3 centre(c - 1.0, r - 1.0, 0);
        const Image v = SyntheticScene::Default().RenderView(Projection::FromKRt(K, R, -R * centre),
                                                             240, 180, 2);
        WriteImage(Path("grid") / ("view" + std::to_string(r * 3 + c) + ".png"), v);
      }
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete truth_;
  }
  static fs::path Path(const std::string& name) { return dir_->path() / name; }
  static Result Run(const std::string& args) {
    return testing::RunCommand(dir_->path(), DRLF_CLI_BINARY, "-q " + args);
  }
  static int Lines(const std::string& s) {
    return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
  }
  static testing::TempDir* dir_;
  static Image* truth_;
};
testing::TempDir* CaptureCliTest::dir_ = nullptr;
Image* CaptureCliTest::truth_ = nullptr;

TEST_F(CaptureCliTest, CaptureCorrectRecoversTheScene) {
  const Result r =
      Run("capture-correct raw --dark darks --flat flat.png --flat-target 1.142857 --bayer grbg "
          "--demosaic bilinear -o out");
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(fs::exists(Path("out") / "frame0.png"));
  ASSERT_TRUE(fs::exists(Path("out") / "frame1.png"));
  ASSERT_TRUE(fs::exists(Path("out") / "summary.png"));
  // flat target 0.8 / 0.7: white at the scene's exposure maps to 1, so the truth comes back.
  const Image out = ReadImage(Path("out") / "frame0.png");
  const double p = Psnr(out, *truth_);
  std::printf("capture-correct PSNR %.2f dB\n", p);
  EXPECT_GT(p, 24.0);  // 64x48 demosaic of a detailed view; the thesis 2x2 gets less:
  ASSERT_EQ(Run("capture-correct raw --dark darks --flat flat.png --flat-target 1.142857 "
                "--bayer grbg --demosaic 2x2 -o out2x2")
                .status,
            0);
  EXPECT_GT(p, Psnr(ReadImage(Path("out2x2") / "frame0.png"), *truth_) + 2.0);
  const Result half = Run("capture-correct raw --bayer grbg --scale 0.5 --no-summary -o half");
  ASSERT_EQ(half.status, 0) << half.err;
  EXPECT_EQ(ReadImageSpec(Path("half") / "frame0.png").width, 32);
  EXPECT_FALSE(fs::exists(Path("half") / "summary.png"));

  // Bad input: one line naming the input, non-zero status, nothing left behind.
  Result bad = Run("capture-correct nowhere -o bad1");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("nowhere"), std::string::npos) << bad.err;
  EXPECT_EQ(Lines(bad.err), 1) << bad.err;
  bad = Run("capture-correct raw --bayer rgbx -o bad2");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--bayer"), std::string::npos) << bad.err;
  bad = Run("capture-correct raw --flat small.png -o bad3");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("small.png"), std::string::npos) << bad.err;
  EXPECT_EQ(Lines(bad.err), 1) << bad.err;
  bad = Run("capture-correct raw --size 10x10 --scale 2 -o bad4");
  EXPECT_EQ(bad.status, 2);
  bad = Run("capture-correct raw --flat-target -1 --flat flat.png -o bad5");
  EXPECT_EQ(bad.status, 2);
  for (const char* d : {"bad1", "bad2", "bad3", "bad4", "bad5"})
    EXPECT_FALSE(fs::exists(Path(d))) << d;
  // A flat (and a dark) that sit in the raw folder are calibration, never frames: the output has
  // exactly the two frames, the same as with the flat outside.
  fs::create_directories(Path("rawflat"));
  for (const char* f : {"frame0.png", "frame1.png"})
    fs::copy_file(Path("raw") / f, Path("rawflat") / f);
  fs::copy_file(Path("flat.png"), Path("rawflat") / "flat.png");
  fs::copy_file(Path("darks") / "dark0.png", Path("rawflat") / "zdark.png");
  const Result in_raw =
      Run("capture-correct rawflat --dark rawflat/zdark.png --flat rawflat/flat.png --flat-target "
          "1.142857 --bayer grbg --demosaic bilinear --no-summary -o outflat");
  ASSERT_EQ(in_raw.status, 0) << in_raw.err;
  int written = 0;
  for (const auto& e : fs::directory_iterator(Path("outflat")))
    written += e.path().extension() == ".png";
  EXPECT_EQ(written, 2);
  EXPECT_FALSE(fs::exists(Path("outflat") / "flat.png"));
  EXPECT_FALSE(fs::exists(Path("outflat") / "zdark.png"));
  EXPECT_GT(Psnr(ReadImage(Path("outflat") / "frame0.png"), *truth_), 20.0);
  bad = Run("capture-correct rawflat/flat.png --flat rawflat/flat.png -o bad6");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("no frames"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(Path("bad6")));
  // An existing output is not replaced without --force.
  fs::create_directories(Path("taken"));
  std::ofstream(Path("taken") / "keep.txt") << "x";
  EXPECT_EQ(Run("capture-correct raw -o taken").status, 1);
  EXPECT_TRUE(fs::exists(Path("taken") / "keep.txt"));
}

// Camera raw frames: levels, layout, white balance and colour matrix from the files, darks and
// flat as raw files too.
TEST_F(CaptureCliTest, CaptureCorrectDevelopsCameraRawFiles) {
  const Result r =
      Run("capture-correct dng --dark dngdarks --flat flat.dng --flat-target 1.142857 -o outdng");
  ASSERT_EQ(r.status, 0) << r.err;
  const Image out = ReadImage(Path("outdng") / "frame0.png");
  const double p = Psnr(out, *truth_);
  ASSERT_EQ(Run("capture-correct dng --dark dngdarks --flat flat.dng --flat-target 1.142857 "
                "--color camera -o outcam")
                .status,
            0);
  ASSERT_EQ(Run("capture-correct dng --dark dngdarks --flat flat.dng --flat-target 1.142857 "
                "--white-balance none -o outnowb")
                .status,
            0);
  const double p_camera = Psnr(ReadImage(Path("outcam") / "frame0.png"), *truth_);
  const double p_no_wb = Psnr(ReadImage(Path("outnowb") / "frame0.png"), *truth_);
  std::printf("capture-correct DNG PSNR %.2f dB (camera colours %.2f, no white balance %.2f)\n", p,
              p_camera, p_no_wb);
  EXPECT_GT(p, 24.0);
  EXPECT_GT(p, p_camera + 3.0);
  EXPECT_GT(p, p_no_wb + 5.0);
  // A --bayer that contradicts the file is ignored with a warning; the file's layout is used.
  const Result contradict = Run("capture-correct dng --bayer rggb --no-summary -o outbayer");
  EXPECT_EQ(contradict.status, 0) << contradict.err;
  EXPECT_NE(contradict.err.find("grbg"), std::string::npos) << contradict.err;
  // Bad input: a truncated raw file, plain darks for raw frames, as-shot for plain frames.
  Result bad = Run("capture-correct dngcut -o badraw1");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("b.dng"), std::string::npos) << bad.err;
  EXPECT_EQ(Lines(bad.err), 1) << bad.err;
  bad = Run("capture-correct dng --dark darks -o badraw2");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("camera raw"), std::string::npos) << bad.err;
  EXPECT_EQ(Lines(bad.err), 1) << bad.err;
  bad = Run("capture-correct raw --bayer grbg --white-balance as-shot -o badraw3");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--white-balance"), std::string::npos) << bad.err;
  bad = Run("capture-correct dng --color xyz -o badraw4");
  EXPECT_EQ(bad.status, 2);
  for (const char* d : {"badraw1", "badraw2", "badraw3", "badraw4"})
    EXPECT_FALSE(fs::exists(Path(d))) << d;
}

TEST_F(CaptureCliTest, RectifyWritesALightFieldWithLessVerticalDisparity) {
  MakeGrid();
  const Result r = Run("rectify grid --grid 3x3 -o rect --report rect.json");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream f(Path("rect.json"));
  const nlohmann::json j = nlohmann::json::parse(f);
  const auto& h = j["horizontal_neighbours_vertical_disparity"];
  const double before = h["before"]["mean_pair_abs_px"], after = h["after"]["mean_pair_abs_px"];
  std::printf("rectify CLI: vertical disparity per pair %.3f -> %.4f px\n", before, after);
  EXPECT_GT(before, 1.0);
  EXPECT_LT(after, 0.1);
  ASSERT_TRUE(fs::exists(Path("rect") / "lightfield.json"));
  ASSERT_TRUE(fs::exists(Path("rect") / "rectification.json"));
  // The written folder loads and renders.
  const Result render = Run("render rect -o rect.png --focus-disparity 5");
  EXPECT_EQ(render.status, 0) << render.err;

  // Bad input.
  Result bad = Run("rectify grid --grid 2x2 -o bad6");
  EXPECT_NE(bad.status, 0);
  EXPECT_EQ(Lines(bad.err), 1) << bad.err;
  bad = Run("rectify grid --grid 3x3 --focal-px -3 -o bad7");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--focal-px"), std::string::npos) << bad.err;
  bad = Run("rectify grid --grid 3x3 --report out.txt -o bad8");
  EXPECT_EQ(bad.status, 2);
  bad = Run("rectify missing --grid 3x3 -o bad9");
  EXPECT_EQ(bad.status, 1);
  for (const char* d : {"bad6", "bad7", "bad8", "bad9"}) EXPECT_FALSE(fs::exists(Path(d))) << d;
}

}  // namespace
}  // namespace drlf
