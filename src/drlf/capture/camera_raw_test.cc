// Camera raw files through LibRaw: a DNG written here (a minimal TIFF writer below) with known
// content, black levels, white level, CFA layout, colour matrix and as-shot neutral must read
// back with those values, and develop to the known image through every demosaic.

#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "drlf/capture/camera_raw.h"
#include "drlf/capture/demosaic.h"
#include "drlf/image/metrics.h"
#include "drlf/synth/synthetic.h"
#include "drlf/testing/dng.h"
#include "drlf/testing/testing.h"
#include "drlf/util/error.h"

namespace drlf {
namespace {

namespace fs = std::filesystem;

// The test camera: camera RGB = kCamFromSrgb * linear sRGB, rows summing to 0.5, 1 and 0.7 (so
// the neutral is (0.5, 1, 0.7) and white balance matters), colour filters in the given layout.
const Mat3 kCamFromSrgb = (Mat3() << 0.35, 0.12, 0.03,  //
                           0.15, 0.75, 0.10,            //
                           0.04, 0.14, 0.52)
                              .finished();
// Linear sRGB (D65) to CIE XYZ, IEC 61966-2-1.
const Mat3 kXyzFromSrgb = (Mat3() << 0.4124564, 0.3575761, 0.1804375,  //
                           0.2126729, 0.7151522, 0.0721750,            //
                           0.0193339, 0.1191920, 0.9503041)
                              .finished();
const uint16_t kBlack[4] = {512, 520, 516, 524};  // per 2x2 position, row-major
constexpr uint16_t kWhite = 15000;

Image Truth(int w, int h) {
  SyntheticOptions o;
  o.width = w;
  o.height = h;
  return SyntheticScene::Default().RenderView(SyntheticCamera(o, Vec3(1.5, -0.5, 0)), w, h, 3);
}

// A DNG of the truth as this camera would record it: codes black + cam * (white - black), with
// a little read noise.
void WriteTestDng(const fs::path& path, const Image& truth, BayerPattern p) {
  const int w = truth.width(), h = truth.height();
  std::vector<uint16_t> codes(static_cast<size_t>(w) * h);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.5);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Vec3 rgb(truth.at(x, y, 0), truth.at(x, y, 1), truth.at(x, y, 2));
      const double cam = (kCamFromSrgb * rgb)[BayerColorAt(p, x, y)];
      const double b = kBlack[(y & 1) * 2 + (x & 1)];
      codes[static_cast<size_t>(y) * w + x] = static_cast<uint16_t>(
          std::clamp(std::lround(b + cam * (kWhite - b) + noise(rng)), 0L, 65535L));
    }
  testing::DngSpec d;
  d.width = w;
  d.height = h;
  d.codes = std::move(codes);
  for (int k = 0; k < 4; ++k) {
    d.cfa[k] = static_cast<uint8_t>(BayerColorAt(p, k % 2, k / 2));
    d.black[k] = kBlack[k];
  }
  d.white = kWhite;
  const Mat3 cam_from_xyz = kCamFromSrgb * kXyzFromSrgb.inverse();
  std::array<double, 9> cm;
  for (int i = 0; i < 9; ++i) cm[i] = cam_from_xyz(i / 3, i % 3);
  d.color_matrix = cm;
  const Vec3 neutral = kCamFromSrgb * Vec3::Ones();
  d.as_shot_neutral = std::array<double, 3>{neutral[0], neutral[1], neutral[2]};
  testing::WriteDng(path, d);
}

TEST(CameraRaw, DngReadsBackLevelsLayoutAndColour) {
  testing::TempDir dir;
  const Image truth = Truth(96, 72);
  for (BayerPattern p :
       {BayerPattern::kRGGB, BayerPattern::kGRBG, BayerPattern::kBGGR, BayerPattern::kGBRG}) {
    const fs::path file = dir.path() / ("test_" + ToString(p) + ".dng");
    WriteTestDng(file, truth, p);
    ASSERT_TRUE(IsCameraRawPath(file));
    const CameraRawFrame f = ReadCameraRaw(file);
    EXPECT_EQ(f.pattern, p);
    ASSERT_EQ(f.mosaic.width(), 96);
    ASSERT_EQ(f.mosaic.height(), 72);
    for (int k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(f.black[k], kBlack[k]) << ToString(p) << k;
    EXPECT_DOUBLE_EQ(f.white, kWhite);
    const Vec3 neutral = kCamFromSrgb * Vec3::Ones();
    EXPECT_TRUE(f.has_as_shot_white_balance);
    EXPECT_NEAR(f.as_shot_white_balance[0], neutral[1] / neutral[0], 1e-4);
    EXPECT_NEAR(f.as_shot_white_balance[2], neutral[1] / neutral[2], 1e-4);
    EXPECT_TRUE(f.has_color_matrix);
    EXPECT_LT((f.camera_from_xyz - kCamFromSrgb * kXyzFromSrgb.inverse()).cwiseAbs().maxCoeff(),
              1e-4);
    // Balanced camera RGB is kCamFromSrgb with unit row sums; LibRaw's matrix must invert it.
    Mat3 balanced = kCamFromSrgb;
    for (int i = 0; i < 3; ++i) balanced.row(i) /= kCamFromSrgb.row(i).sum();
    EXPECT_LT((f.srgb_from_camera * balanced - Mat3::Identity()).cwiseAbs().maxCoeff(), 2e-3)
        << f.srgb_from_camera;
    // The mosaic is (code - black) / (white - black): the camera's value to the read noise.
    double worst = 0;
    for (int y = 4; y < 68; ++y)
      for (int x = 4; x < 92; ++x) {
        const Vec3 rgb(truth.at(x, y, 0), truth.at(x, y, 1), truth.at(x, y, 2));
        worst = std::max(
            worst, std::abs(f.mosaic.at(x, y, 0) - (kCamFromSrgb * rgb)[BayerColorAt(p, x, y)]));
      }
    EXPECT_LT(worst, 8.0 / (kWhite - 524));
  }
}

// White balance, every demosaic and the camera-to-sRGB matrix in linear light give back the
// known image; skipping the white balance or the matrix does not.
TEST(CameraRaw, DngDevelopsToTheKnownImageThroughEveryDemosaic) {
  testing::TempDir dir;
  const Image truth = Truth(160, 120);
  const fs::path file = dir.path() / "frame.dng";
  WriteTestDng(file, truth, BayerPattern::kGRBG);
  const CameraRawFrame f = ReadCameraRaw(file);
  std::map<DemosaicMethod, double> psnr;
  std::printf("DNG 160x120 developed (and the sRGB mosaic demosaiced directly), PSNR (sRGB):");
  const Image direct_mosaic = MosaicFromRgb(truth, BayerPattern::kGRBG);
  for (DemosaicMethod m : AllDemosaicMethods()) {
    Image mosaic = f.mosaic;
    ApplyWhiteBalance(&mosaic, f.pattern, f.as_shot_white_balance);
    Image rgb = ApplyColorMatrix(Demosaic(mosaic, f.pattern, m), f.srgb_from_camera);
    Image direct = Demosaic(direct_mosaic, BayerPattern::kGRBG, m);
    for (Image* im : {&rgb, &direct})
      for (size_t i = 0; i < im->num_values(); ++i)
        im->data<float>()[i] = std::clamp(im->data<float>()[i], 0.0f, 1.0f);
    psnr[m] = Psnr(rgb, truth);
    const double reference = Psnr(direct, truth);
    std::printf(" %s %.2f (%.2f)", ToString(m).c_str(), psnr[m], reference);
    // The camera's mixing of the channels and its levels cost each method little: the colour
    // decoding (levels, white balance, matrix) is right. The matrix mixes the independent
    // errors of the per-channel methods (2x2, bilinear, edge-aware: about 2 dB), less so those
    // of the methods that interpolate across channels (under 0.7 dB).
    EXPECT_GT(psnr[m], reference - 2.5) << ToString(m);
  }
  std::printf(" dB\n");
  EXPECT_GT(psnr[DemosaicMethod::kDirectional], psnr[DemosaicMethod::kMalvar] + 1.0);
  EXPECT_GT(psnr[DemosaicMethod::kDht], psnr[DemosaicMethod::kMalvar] + 1.0);

  Image unbalanced = ApplyColorMatrix(Demosaic(f.mosaic, f.pattern, DemosaicMethod::kDirectional),
                                      f.srgb_from_camera);
  Image balanced = f.mosaic;
  ApplyWhiteBalance(&balanced, f.pattern, f.as_shot_white_balance);
  Image native = Demosaic(balanced, f.pattern, DemosaicMethod::kDirectional);
  for (Image* im : {&unbalanced, &native})
    for (size_t i = 0; i < im->num_values(); ++i)
      im->data<float>()[i] = std::clamp(im->data<float>()[i], 0.0f, 1.0f);
  EXPECT_LT(Psnr(unbalanced, truth), psnr[DemosaicMethod::kDirectional] - 10.0);
  EXPECT_LT(Psnr(native, truth), psnr[DemosaicMethod::kDirectional] - 3.0);
}

TEST(CameraRaw, CorruptAndTruncatedFilesAreRefusedByName) {
  testing::TempDir dir;
  const fs::path good = dir.path() / "good.dng";
  WriteTestDng(good, Truth(64, 48), BayerPattern::kRGGB);
  const auto size = fs::file_size(good);
  // Truncated in the middle of the strip.
  const fs::path cut = dir.path() / "cut.dng";
  fs::copy_file(good, cut);
  fs::resize_file(cut, size - 64 * 48);
  // Random bytes.
  const fs::path junk = dir.path() / "junk.nef";
  {
    std::ofstream o(junk, std::ios::binary);
    std::mt19937 rng(5);
    for (int i = 0; i < 5000; ++i) o.put(static_cast<char>(rng() & 0xff));
  }
  for (const fs::path& p : {cut, junk, dir.path() / "missing.dng"}) {
    try {
      ReadCameraRaw(p);
      ADD_FAILURE() << p << " was accepted";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(p.string()), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

TEST(CameraRaw, WhiteBalanceAndMatrixRefuseBadArguments) {
  Image m(4, 4, 1);
  EXPECT_THROW(ApplyWhiteBalance(&m, BayerPattern::kRGGB, Vec3(1, 0, 1)), std::invalid_argument);
  Image rgb(4, 4, 3);
  EXPECT_THROW(ApplyWhiteBalance(&rgb, BayerPattern::kRGGB, Vec3::Ones()), std::invalid_argument);
  EXPECT_THROW(ApplyColorMatrix(m, Mat3::Identity()), std::invalid_argument);
  for (size_t i = 0; i < m.num_values(); ++i) m.data<float>()[i] = 0.5f;
  ApplyWhiteBalance(&m, BayerPattern::kRGGB, Vec3(2, 1, 1.5));
  EXPECT_FLOAT_EQ(m.at(0, 0, 0), 1.0f);   // R
  EXPECT_FLOAT_EQ(m.at(1, 0, 0), 0.5f);   // G
  EXPECT_FLOAT_EQ(m.at(1, 1, 0), 0.75f);  // B
}

}  // namespace
}  // namespace drlf
