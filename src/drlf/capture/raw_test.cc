// Raw correction and demosaicing against independent ground truth: the built-in sample's exact
// linear views, passed through a simulated sensor (Bayer filter, dark offset, vignetting and
// dye gains, hot pixels, read noise), must come back.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "drlf/capture/demosaic.h"
#include "drlf/capture/raw.h"
#include "drlf/image/image_io.h"
#include "drlf/image/metrics.h"
#include "drlf/image/resample.h"
#include "drlf/synth/synthetic.h"
#include "drlf/testing/testing.h"
#include "drlf/util/error.h"

namespace drlf {
namespace {

constexpr int kW = 160, kH = 120;

// Exact linear view of the built-in sample's centre camera.
Image TruthView(int w = kW, int h = kH) {
  SyntheticOptions o;
  o.width = w;
  o.height = h;
  o.supersample = 3;
  return SyntheticScene::Default().RenderView(SyntheticCamera(o, Vec3(0, 0, 0)), w, h, 3);
}

Image Constant(int w, int h, const Vec3f& c) {
  Image im = MakeRgbImage(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < 3; ++k) im.at(x, y, k) = c[k];
  return im;
}

const BayerPattern kPatterns[] = {BayerPattern::kRGGB, BayerPattern::kBGGR, BayerPattern::kGRBG,
                                  BayerPattern::kGBRG};

TEST(Demosaic, LayoutsPutEachColourInItsPlace) {
  // gRBG of the thesis: row 0 is G R, row 1 is B G.
  EXPECT_EQ(BayerColorAt(BayerPattern::kGRBG, 0, 0), 1);
  EXPECT_EQ(BayerColorAt(BayerPattern::kGRBG, 1, 0), 0);
  EXPECT_EQ(BayerColorAt(BayerPattern::kGRBG, 0, 1), 2);
  EXPECT_EQ(BayerColorAt(BayerPattern::kGRBG, 1, 1), 1);
  EXPECT_EQ(ParseBayerPattern("gRBG"), BayerPattern::kGRBG);
  EXPECT_FALSE(ParseBayerPattern("rgbg"));
  for (BayerPattern p : kPatterns) {
    int count[3] = {0, 0, 0};
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x) ++count[BayerColorAt(p, x, y)];
    EXPECT_EQ(count[0], 1);
    EXPECT_EQ(count[1], 2);
    EXPECT_EQ(count[2], 1);
  }
}

// A constant colour must come back everywhere, for every layout and method: this pins the
// colour order of each layout (including OpenCV's naming).
TEST(Demosaic, ConstantColourComesBackForEveryLayoutAndMethod) {
  const Vec3f colour(0.2f, 0.5f, 0.8f);
  const Image rgb = Constant(21, 18, colour);
  for (BayerPattern p : kPatterns)
    for (DemosaicMethod m : AllDemosaicMethods()) {
      const Image out = Demosaic(MosaicFromRgb(rgb, p), p, m);
      ASSERT_EQ(out.width(), 21);
      double worst = 0;
      int wx = 0, wy = 0;
      for (int y = 0; y < out.height(); ++y)
        for (int x = 0; x < out.width(); ++x)
          for (int k = 0; k < 3; ++k) {
            const double e = std::abs(static_cast<double>(out.at(x, y, k)) - colour[k]);
            if (e > worst) {
              worst = e;
              wx = x;
              wy = y;
            }
          }
      EXPECT_LT(worst, 1e-4) << ToString(p) << " " << ToString(m) << " at " << wx << "," << wy;
    }
}

// Bilinear interpolation is exact on a linear ramp, and Malvar-He-Cutler's and Hamilton-Adams'
// gradient corrections (discrete second differences of the known channel) vanish there, as do
// the directional method's colour-difference variations, so all three reproduce the ramp away
// from the border.
TEST(Demosaic, LinearRampIsExactInTheInterior) {
  Image rgb = MakeRgbImage(24, 20);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 24; ++x) {
      rgb.at(x, y, 0) = 0.1f + 0.02f * x;
      rgb.at(x, y, 1) = 0.2f + 0.01f * x + 0.015f * y;
      rgb.at(x, y, 2) = 0.7f - 0.01f * y;
    }
  for (BayerPattern p : kPatterns)
    for (DemosaicMethod m :
         {DemosaicMethod::kBilinear, DemosaicMethod::kMalvar, DemosaicMethod::kDirectional}) {
      const Image out = Demosaic(MosaicFromRgb(rgb, p), p, m);
      double worst = 0;
      for (int y = 3; y < 17; ++y)
        for (int x = 3; x < 21; ++x)
          for (int k = 0; k < 3; ++k)
            worst =
                std::max(worst, static_cast<double>(std::abs(out.at(x, y, k) - rgb.at(x, y, k))));
      // The directional method's local fits of red and blue to green are regularised (and their
      // windows hold 6 or 9 samples in turn), so on a ramp it is close but not exact.
      EXPECT_LT(worst, m == DemosaicMethod::kDirectional ? 1e-2 : 2e-4)
          << ToString(p) << " " << ToString(m);
    }
}

TEST(Demosaic, BetterMethodsBeatTheThesisTwoByTwo) {
  const Image truth = TruthView();
  const Image mosaic = MosaicFromRgb(truth, BayerPattern::kGRBG);
  const double p2 = Psnr(Demosaic(mosaic, BayerPattern::kGRBG, DemosaicMethod::kTwoByTwo), truth);
  const double pb = Psnr(Demosaic(mosaic, BayerPattern::kGRBG, DemosaicMethod::kBilinear), truth);
  const double pm = Psnr(Demosaic(mosaic, BayerPattern::kGRBG, DemosaicMethod::kMalvar), truth);
  RecordProperty("psnr_2x2", std::to_string(p2));
  RecordProperty("psnr_bilinear", std::to_string(pb));
  RecordProperty("psnr_malvar", std::to_string(pm));
  std::printf("demosaic PSNR (sRGB) 2x2 %.2f dB, bilinear %.2f dB, malvar %.2f dB\n", p2, pb, pm);
  // The sample's albedos have nearly independent colour channels, where Malvar-He-Cutler's
  // colour-difference correction helps little: both better methods beat 2x2, bilinear the most.
  EXPECT_GT(pb, p2 + 3.0);
  EXPECT_GT(pm, p2 + 0.5);
  EXPECT_GT(pb, 29.0);

  // With fully correlated channels (a grey scene, as real photos are closer to) the gradient
  // correction pays: Malvar beats bilinear by far.
  Image grey = truth;
  for (int y = 0; y < grey.height(); ++y)
    for (int x = 0; x < grey.width(); ++x) {
      const float g = (grey.at(x, y, 0) + grey.at(x, y, 1) + grey.at(x, y, 2)) / 3;
      for (int k = 0; k < 3; ++k) grey.at(x, y, k) = g;
    }
  const Image gm = MosaicFromRgb(grey, BayerPattern::kGRBG);
  const double g2 = Psnr(Demosaic(gm, BayerPattern::kGRBG, DemosaicMethod::kTwoByTwo), grey);
  const double gb = Psnr(Demosaic(gm, BayerPattern::kGRBG, DemosaicMethod::kBilinear), grey);
  const double gmv = Psnr(Demosaic(gm, BayerPattern::kGRBG, DemosaicMethod::kMalvar), grey);
  std::printf("grey scene: 2x2 %.2f dB, bilinear %.2f dB, malvar %.2f dB\n", g2, gb, gmv);
  EXPECT_GT(gb, g2 + 3.0);
  EXPECT_GT(gmv, gb + 5.0);
  EXPECT_GT(gmv, 38.0);
}

TEST(Raw, MasterDarkAveragesAwayTheNoise) {
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  std::uniform_real_distribution<float> offset(0.02f, 0.08f);
  Image truth(64, 48, 1);
  for (size_t i = 0; i < truth.num_values(); ++i) truth.data<float>()[i] = offset(rng);
  std::vector<Image> darks(16, truth);
  for (Image& d : darks)
    for (size_t i = 0; i < d.num_values(); ++i) d.data<float>()[i] += noise(rng);
  const Image master = MasterDark(darks);
  double sq = 0;
  for (size_t i = 0; i < truth.num_values(); ++i)
    sq += std::pow(master.data<float>()[i] - truth.data<float>()[i], 2);
  const double rms = std::sqrt(sq / truth.num_values());
  // The mean of 16 frames has sigma 0.01 / 4.
  EXPECT_NEAR(rms, 0.0025, 0.0003);
  EXPECT_THROW(MasterDark({}), std::invalid_argument);
  EXPECT_THROW(MasterDark({truth, Image(10, 10, 1)}), std::invalid_argument);
}

// The simulated sensor of the must-show test.
struct Sensor {
  BayerPattern pattern = BayerPattern::kGRBG;
  float gains[3] = {0.8f, 1.0f, 0.6f};  // dye transmission of R, G, B
  float exposure = 0.7f;                // scene exposure
  float flat_level = 0.8f;              // exposure of the white flat-field target
  float read_noise = 0.002f;
  Image dark;  // fixed-pattern offset
  Image hot;   // extra dark current of hot pixels (0 elsewhere)
  std::vector<uint8_t> is_hot;
  Image vignetting;
  std::mt19937 rng{11};

  Sensor(int w, int h) : dark(w, h, 1), hot(w, h, 1), vignetting(w, h, 1) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    is_hot.assign(static_cast<size_t>(w) * h, 0);
    const double rmax = std::hypot(0.5 * w, 0.5 * h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        dark.at(x, y, 0) = 0.04f + 0.02f * u(rng);
        if (u(rng) < 0.003f) {
          hot.at(x, y, 0) = 0.2f + 0.8f * u(rng);
          is_hot[static_cast<size_t>(y) * w + x] = 1;
        }
        const double r = std::hypot(x - 0.5 * (w - 1), y - 0.5 * (h - 1)) / rmax;
        vignetting.at(x, y, 0) = static_cast<float>(1.0 - 0.35 * r * r);
      }
  }
  // One 12-bit frame of a scene mosaic (values of the CFA channel), light level `level`.
  Image Capture(const Image* mosaic, float level) {
    std::normal_distribution<float> n(0.0f, read_noise);
    Image out(dark.width(), dark.height(), 1);
    for (int y = 0; y < out.height(); ++y)
      for (int x = 0; x < out.width(); ++x) {
        const float scene = mosaic ? mosaic->at(x, y, 0) : 1.0f;
        const float signal =
            vignetting.at(x, y, 0) * gains[BayerColorAt(pattern, x, y)] * level * scene;
        float v = dark.at(x, y, 0) + hot.at(x, y, 0) + signal + n(rng);
        v = std::clamp(v, 0.0f, 1.0f);
        out.at(x, y, 0) = std::round(v * 4095.0f) / 4095.0f;
      }
    return out;
  }
};

TEST(Raw, SimulatedCaptureComesBackWithinTheStatedBound) {
  const Image truth = TruthView();
  const Image mosaic = MosaicFromRgb(truth, BayerPattern::kGRBG);
  Sensor sensor(kW, kH);
  std::vector<Image> darks;
  for (int i = 0; i < 10; ++i) darks.push_back(sensor.Capture(nullptr, 0.0f));  // lens capped
  const Image flat = sensor.Capture(nullptr, sensor.flat_level);
  const Image raw = sensor.Capture(&mosaic, sensor.exposure);

  const Image master = MasterDark(darks);
  const std::vector<uint8_t> hot = DetectHotPixels(master);
  int found = 0, false_alarms = 0, total_hot = 0;
  for (size_t i = 0; i < hot.size(); ++i) {
    total_hot += sensor.is_hot[i];
    found += hot[i] && sensor.is_hot[i];
    false_alarms += hot[i] && !sensor.is_hot[i];
  }
  EXPECT_GT(total_hot, 20);
  EXPECT_EQ(found, total_hot);
  EXPECT_LE(false_alarms, 2);

  // Flat target: the white target's level relative to the scene's exposure, so a white scene
  // point maps to 1 (the thesis' "arbitrary color value").
  std::vector<uint8_t> dead;
  const Image gain =
      FlatFieldGain(SubtractDark(flat, master), sensor.flat_level / sensor.exposure, 0.05, &dead);
  Image corrected = ApplyFlatField(SubtractDark(raw, master), gain);
  Image unrepaired = corrected;
  std::vector<uint8_t> defects = hot;
  for (size_t i = 0; i < defects.size(); ++i) defects[i] |= dead[i];
  EXPECT_EQ(RepairPixels(&corrected, defects), std::count(defects.begin(), defects.end(), 1));
  ClampValues(&corrected);
  ClampValues(&unrepaired);

  // Only dark-subtracted, globally scaled (no flat field): vignetting and dye gains remain.
  Image no_flat = SubtractDark(raw, master);
  for (size_t i = 0; i < no_flat.num_values(); ++i) no_flat.data<float>()[i] /= sensor.exposure;
  RepairPixels(&no_flat, hot);
  ClampValues(&no_flat);

  const double p_mosaic = Psnr(corrected, mosaic, nullptr, false);
  const double p_unrepaired = Psnr(unrepaired, mosaic, nullptr, false);
  const double p_no_flat = Psnr(no_flat, mosaic, nullptr, false);
  const double p_raw = Psnr(raw, mosaic, nullptr, false);
  std::printf("mosaic PSNR (linear): raw %.2f, no flat %.2f, unrepaired %.2f, corrected %.2f dB\n",
              p_raw, p_no_flat, p_unrepaired, p_mosaic);
  // Stated bound: the corrected mosaic is within 40 dB (linear) of the true one; the read noise
  // alone (0.002 through gains up to 1 / (0.65 * 0.6 * 0.7 / 0.8)) allows about 48 dB.
  EXPECT_GT(p_mosaic, 40.0);
  EXPECT_GT(p_mosaic, p_unrepaired + 10.0);
  EXPECT_GT(p_mosaic, p_no_flat + 15.0);

  const Image rgb = Demosaic(corrected, BayerPattern::kGRBG, DemosaicMethod::kBilinear);
  const Image rgb2 = Demosaic(corrected, BayerPattern::kGRBG, DemosaicMethod::kTwoByTwo);
  const Image clean = Demosaic(mosaic, BayerPattern::kGRBG, DemosaicMethod::kBilinear);
  const double p_rgb = Psnr(rgb, truth), p_rgb2 = Psnr(rgb2, truth), p_clean = Psnr(clean, truth);
  std::printf("corrected + demosaic PSNR (sRGB): bilinear %.2f dB (clean mosaic %.2f), 2x2 %.2f\n",
              p_rgb, p_clean, p_rgb2);
  // Stated bound for the whole chain: 29.5 dB on sRGB values, within 0.5 dB of demosaicing the
  // sensor-free mosaic; the thesis' 2x2 stays 3 dB below.
  EXPECT_GT(p_rgb, 29.5);
  EXPECT_GT(p_rgb, p_clean - 0.5);
  EXPECT_GT(p_rgb, p_rgb2 + 3.0);
}

// The must-show chain on 12 frames of the deep built-in sample (views spread over its 16x16
// grid at 320x240, each through the simulated sensor with its own noise): every demosaic after
// the same dark, flat and hot-pixel correction, PSNR against the exact view.
TEST(Raw, EveryDemosaicOnTwelveCorrectedFrames) {
  constexpr int kFw = 320, kFh = 240;
  SyntheticOptions o;
  o.width = kFw;
  o.height = kFh;
  o.supersample = 3;
  const SyntheticScene scene = SyntheticScene::Default();
  Sensor sensor(kFw, kFh);
  std::vector<Image> darks;
  for (int i = 0; i < 10; ++i) darks.push_back(sensor.Capture(nullptr, 0.0f));
  const Image flat = sensor.Capture(nullptr, sensor.flat_level);
  const Image master = MasterDark(darks);
  std::vector<uint8_t> defects = DetectHotPixels(master), dead;
  const Image gain =
      FlatFieldGain(SubtractDark(flat, master), sensor.flat_level / sensor.exposure, 0.05, &dead);
  for (size_t i = 0; i < defects.size(); ++i) defects[i] |= dead[i];
  const std::vector<DemosaicMethod>& methods = AllDemosaicMethods();
  std::vector<double> sum(methods.size(), 0.0);
  constexpr int kFrames = 12;
  for (int f = 0; f < kFrames; ++f) {
    // Camera (col, row) of the 16x16 grid: a 4x3 spread over it.
    const double cx = -7.5 + 5.0 * (f % 4), cy = -7.5 + 7.5 * (f / 4);
    const Image truth = scene.RenderView(SyntheticCamera(o, Vec3(cx, cy, 0)), kFw, kFh, 3);
    const Image scene_mosaic = MosaicFromRgb(truth, sensor.pattern);
    const Image raw = sensor.Capture(&scene_mosaic, sensor.exposure);
    Image corrected = ApplyFlatField(SubtractDark(raw, master), gain);
    RepairPixels(&corrected, defects);
    ClampValues(&corrected, 0.0f, std::numeric_limits<float>::max());
    for (size_t m = 0; m < methods.size(); ++m) {
      Image rgb = Demosaic(corrected, sensor.pattern, methods[m]);
      ClampValues(&rgb);
      sum[m] += Psnr(rgb, truth);
    }
  }
  std::map<DemosaicMethod, double> mean;
  std::printf("12 corrected frames, mean PSNR (sRGB):");
  for (size_t m = 0; m < methods.size(); ++m) {
    mean[methods[m]] = sum[m] / kFrames;
    std::printf(" %s %.2f", ToString(methods[m]).c_str(), mean[methods[m]]);
    RecordProperty("psnr_" + ToString(methods[m]), std::to_string(mean[methods[m]]));
  }
  std::printf(" dB\n");
  EXPECT_GT(mean[DemosaicMethod::kDirectional], 34.0);
}

TEST(Raw, ImpulsesAreFoundWithoutADarkFrame) {
  const Image mosaic = MosaicFromRgb(TruthView(), BayerPattern::kGRBG);
  Image spoiled = mosaic;
  std::vector<uint8_t> truth(mosaic.num_values(), 0);
  for (int k = 0; k < 40; ++k) {
    const int x = 3 + (k * 37) % (kW - 6), y = 3 + (k * 53) % (kH - 6);
    spoiled.at(x, y, 0) = k % 2 ? 1.0f : 0.0f;
    truth[static_cast<size_t>(y) * kW + x] = 1;
  }
  const auto found = DetectImpulses(spoiled, 0.25);
  int hits = 0, false_alarms = 0;
  for (size_t i = 0; i < found.size(); ++i) {
    hits += found[i] && truth[i];
    false_alarms += found[i] && !truth[i];
  }
  // Dark pixels on dark texture cannot be seen as impulses; bright ones all are.
  EXPECT_GE(hits, 30);
  EXPECT_LE(false_alarms, 5);
  const double before = Psnr(spoiled, mosaic, nullptr, false);
  RepairPixels(&spoiled, found);
  const double after = Psnr(spoiled, mosaic, nullptr, false);
  EXPECT_GT(after, before + 10.0);
}

TEST(Raw, SixteenBitFilesReadAsRawValues) {
  testing::TempDir dir;
  Image im(8, 6, 1);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 8; ++x) im.at(x, y, 0) = (x + 8 * y) / 47.0f;
  WriteOptions wo;
  wo.bits = 16;
  wo.encoding = ColorEncoding::kLinear;
  WriteImage(dir.path() / "raw.png", im, wo);
  const Image back = ReadRawFrame(dir.path() / "raw.png");
  ASSERT_EQ(back.channels(), 1);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 8; ++x) EXPECT_NEAR(back.at(x, y, 0), im.at(x, y, 0), 1.0 / 65535);
  WriteImage(dir.path() / "colour.png", Constant(4, 4, Vec3f(0.1f, 0.5f, 0.9f)));
  EXPECT_THROW(ReadRawFrame(dir.path() / "colour.png"), InputError);
  EXPECT_THROW(ReadRawFrame(dir.path() / "missing.png"), InputError);
}

TEST(Raw, FlatFieldGainRefusesBadTargets) {
  Image flat(4, 4, 1);
  for (size_t i = 0; i < flat.num_values(); ++i) flat.data<float>()[i] = 0.5f;
  flat.at(1, 1, 0) = 0.0f;
  std::vector<uint8_t> dead;
  const Image g = FlatFieldGain(flat, 1.0, 0.05, &dead);
  EXPECT_FLOAT_EQ(g.at(0, 0, 0), 2.0f);
  EXPECT_EQ(dead[1 * 4 + 1], 1);
  EXPECT_EQ(std::count(dead.begin(), dead.end(), 1), 1);
  EXPECT_THROW(FlatFieldGain(flat, 0.0), std::invalid_argument);
  EXPECT_THROW(FlatFieldGain(flat, std::nan("")), std::invalid_argument);
}

// A camera raw flat keeps the sensor's colour balance: the gain removes the vignetting of each
// colour and maps the flat's green to the target, red and blue to the target times their
// ratio to green.
TEST(Raw, KeepColourBalanceRemovesOnlyTheVignetting) {
  const BayerPattern p = BayerPattern::kBGGR;
  const float n[3] = {0.5f, 1.0f, 0.7f};
  Image flat(40, 30, 1);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x)
      flat.at(x, y, 0) =
          (1.0f - 0.004f * (std::abs(x - 20) + std::abs(y - 15))) * n[BayerColorAt(p, x, y)] * 0.6f;
  Image gain = FlatFieldGain(flat, 0.8);
  KeepColourBalance(&gain, flat, p);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x)
      EXPECT_NEAR(gain.at(x, y, 0) * flat.at(x, y, 0), 0.8 * n[BayerColorAt(p, x, y)], 5e-3);
  EXPECT_NEAR(ColourMedian(flat, p, 2), 0.6 * 0.7 * (1.0 - 0.004 * 12), 0.01);
  EXPECT_THROW(KeepColourBalance(&gain, Image(4, 4, 1), p), std::invalid_argument);
}

// Downsampling with a proper filter matches the scene rendered directly at the smaller size
// (the thesis resampled 654x496 to 327x248).
TEST(Resample, HalfSizeMatchesTheDirectRender) {
  const Image big = TruthView(kW, kH);
  const Image small = TruthView(kW / 2, kH / 2);
  const Image lanczos = Resample(big, kW / 2, kH / 2, "lanczos3");
  Image point(kW / 2, kH / 2, 3);  // naive decimation: every other pixel
  for (int y = 0; y < kH / 2; ++y)
    for (int x = 0; x < kW / 2; ++x)
      for (int k = 0; k < 3; ++k) point.at(x, y, k) = big.at(2 * x, 2 * y, k);
  const double pl = Psnr(lanczos, small), pp = Psnr(point, small);
  std::printf("half-size PSNR (sRGB): lanczos3 %.2f dB, decimation %.2f dB\n", pl, pp);
  EXPECT_GT(pl, 30.0);
  EXPECT_GT(pl, pp + 3.0);
  EXPECT_THROW(Resample(big, 0, 10), std::invalid_argument);
  EXPECT_THROW(Resample(big, 10, 10, "no-such-filter"), std::invalid_argument);
}

}  // namespace
}  // namespace drlf
