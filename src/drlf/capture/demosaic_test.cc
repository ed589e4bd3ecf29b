// Every demosaic against known images of several kinds: the built-in sample (rendered exactly)
// and, where ../shared/data is present, real photographs and a rendered benchmark scene, each
// re-mosaicked through a Bayer filter. None of these is used to choose the methods' parameters
// (the directional method has none beyond its fixed window): they are all held-out data.

#include <gtest/gtest.h>

#include <map>
#include <string>

#include "drlf/capture/demosaic.h"
#include "drlf/image/image_io.h"
#include "drlf/image/metrics.h"
#include "drlf/synth/synthetic.h"
#include "drlf/testing/testing.h"

namespace drlf {
namespace {

// PSNR (sRGB) of every method on one image, each demosaiced result clipped to [0, 1]; also
// printed as one line.
std::map<DemosaicMethod, double> EveryMethod(const std::string& name, const Image& truth,
                                             BayerPattern pattern) {
  const Image linear = truth.ToLinearFloat();
  const Image mosaic = MosaicFromRgb(linear, pattern);
  std::map<DemosaicMethod, double> psnr;
  std::printf("%s (%dx%d, %s):", name.c_str(), truth.width(), truth.height(),
              ToString(pattern).c_str());
  for (DemosaicMethod m : AllDemosaicMethods()) {
    Image rgb = Demosaic(mosaic, pattern, m);
    for (size_t i = 0; i < rgb.num_values(); ++i)
      rgb.data<float>()[i] = std::clamp(rgb.data<float>()[i], 0.0f, 1.0f);
    psnr[m] = Psnr(rgb, linear);
    std::printf(" %s %.2f", ToString(m).c_str(), psnr[m]);
  }
  std::printf(" dB\n");
  return psnr;
}

double BestLibRaw(const std::map<DemosaicMethod, double>& p) {
  double best = 0;
  for (const auto& [m, v] : p)
    if (IsLibRawMethod(m)) best = std::max(best, v);
  return best;
}

TEST(Demosaic, NamesRoundTrip) {
  for (DemosaicMethod m : AllDemosaicMethods()) EXPECT_EQ(ParseDemosaicMethod(ToString(m)), m);
  EXPECT_EQ(ParseDemosaicMethod("AHD"), DemosaicMethod::kAhd);
  EXPECT_FALSE(ParseDemosaicMethod("amaze"));
  EXPECT_TRUE(IsLibRawMethod(DemosaicMethod::kDht));
  EXPECT_FALSE(IsLibRawMethod(DemosaicMethod::kDirectional));
  EXPECT_THROW(Demosaic(Image(8, 8, 3), BayerPattern::kRGGB, DemosaicMethod::kAhd),
               std::invalid_argument);
}

// Views of the built-in sample at its default size, from the corners of the grid (the 12-frame
// test of raw_test.cc uses other cameras), all four layouts.
TEST(Demosaic, BuiltInSampleViews) {
  SyntheticOptions o;
  o.supersample = 3;
  const SyntheticScene scene = SyntheticScene::Default();
  const BayerPattern patterns[] = {BayerPattern::kRGGB, BayerPattern::kBGGR, BayerPattern::kGRBG,
                                   BayerPattern::kGBRG};
  for (int k = 0; k < 4; ++k) {
    const Vec3 c(k % 2 ? 6.5 : -6.5, k / 2 ? 6.5 : -6.5, 0);
    const Image truth = scene.RenderView(SyntheticCamera(o, c), o.width, o.height, 3);
    const auto p = EveryMethod("sample view " + std::to_string(k), truth, patterns[k]);
    // Channels of different contrast (each albedo is c0 + t (c1 - c0)) defeat Malvar's
    // colour-difference assumption; the residual interpolation of the directional method fits
    // them and beats every linear method, OpenCV's edge-aware one included.
    EXPECT_GT(p.at(DemosaicMethod::kDirectional), p.at(DemosaicMethod::kMalvar) + 3.0);
    EXPECT_GT(p.at(DemosaicMethod::kDirectional), p.at(DemosaicMethod::kBilinear));
    EXPECT_GT(p.at(DemosaicMethod::kDirectional), p.at(DemosaicMethod::kEdgeAware));
    EXPECT_GT(BestLibRaw(p), p.at(DemosaicMethod::kBilinear));
  }
}

// Real photographs and a rendered benchmark scene (skipped without ../shared/data).
TEST(Demosaic, SharedDataViews) {
  struct Case {
    const char* set;
    const char* file;
    bool photograph;
  };
  const Case cases[] = {{"hci-backgammon", "input_Cam040.png", false},
                        {"stanford-lego-knights-17x17", nullptr, true},
                        {"toys-16x16", "lowtoys120.png", true},
                        {"lytro-illum-2067-9x9", "2067_05_05.png", true}};
  int done = 0;
  for (const Case& c : cases) {
    const auto dir = testing::SharedData(c.set);
    if (!dir) continue;
    std::filesystem::path file;
    if (c.file) {
      file = *dir / c.file;
    } else {
      for (const auto& e : std::filesystem::directory_iterator(*dir))
        if (e.path().filename().string().rfind("out_08_08_", 0) == 0) file = e.path();
    }
    if (file.empty() || !std::filesystem::exists(file)) continue;
    const Image truth = ReadImage(file);
    const auto p = EveryMethod(c.set, truth, BayerPattern::kRGGB);
    EXPECT_GT(p.at(DemosaicMethod::kDirectional), p.at(DemosaicMethod::kMalvar) + 1.0) << c.set;
    // On photographs the channels share their detail and the directional method beats every
    // per-channel method by a clear margin. The rendered backgammon board (saturated sRGB
    // colours, little shared detail) is the one case where OpenCV's bilinear stays ahead.
    if (c.photograph) {
      EXPECT_GT(p.at(DemosaicMethod::kDirectional), p.at(DemosaicMethod::kBilinear) + 2.0) << c.set;
    }
    ++done;
  }
  if (done < 4) DRLF_SKIP_OR_FAIL("DRLF_REQUIRE_DATA", done << " of the 4 shared data sets found");
}

}  // namespace
}  // namespace drlf
