#include "drlf/image/metrics.h"

#include <gtest/gtest.h>

namespace drlf {
namespace {

// A grey image whose sRGB-encoded values are v(x, y) (stored as encoded floats, decoded on read).
template <typename F>
Image EncodedGrey(int w, int h, F v) {
  Image im(w, h, 3, PixelFormat::kF32, ColorEncoding::kSRGB);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) im.at(x, y, c) = v(x, y);
  return im;
}

TEST(GradientEnergy, UnitStepUnderBothStencils) {
  // Black left half, white right half of a 10x10 image. The 3x3 Sobel gives |gx| = 4 on the two
  // columns beside the edge (8 rows each) of the 8x8 interior: 2 * 8 * 16 / 64 = 4. Central
  // differences give 1/2 there: 2 * 8 * 0.25 / 64.
  const Image step = EncodedGrey(10, 10, [](int x, int) { return x >= 5 ? 1.0f : 0.0f; });
  EXPECT_NEAR(GradientEnergy(step), 4.0, 1e-6);
  EXPECT_NEAR(GradientEnergy(step, std::nullopt, nullptr, GradientStencil::kCentralDifference),
              2 * 8 * 0.25 / 64, 1e-6);
  // A region left of the edge sees none of it.
  EXPECT_EQ(GradientEnergy(step, PixelRegion{0, 0, 4, 10}), 0.0);
}

TEST(GradientEnergy, RampHasItsSlope) {
  // Encoded values rising by 0.01 per column: central differences measure the slope exactly
  // (up to the float decode and re-encode), the Sobel operator 8 times it.
  const Image ramp = EncodedGrey(40, 20, [](int x, int) { return 0.2f + 0.01f * x; });
  const double cd =
      GradientEnergy(ramp, std::nullopt, nullptr, GradientStencil::kCentralDifference);
  EXPECT_NEAR(cd, 1e-4, 1e-7);
  EXPECT_NEAR(GradientEnergy(ramp), 64e-4, 1e-5);
}

TEST(GradientEnergy, WeightAndRegionSelectThePixels) {
  // Left half flat, right half a ramp: a weight that keeps only the flat half measures nothing.
  const Image im = EncodedGrey(20, 10, [](int x, int) { return x < 10 ? 0.5f : 0.05f * x - 0.2f; });
  Image weight(20, 10, 1);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) weight.at(x, y, 0) = 1.0f;
  for (GradientStencil s : {GradientStencil::kSobel, GradientStencil::kCentralDifference}) {
    EXPECT_GT(GradientEnergy(im, std::nullopt, nullptr, s), 0.0);
    EXPECT_EQ(GradientEnergy(im, PixelRegion{0, 0, 9, 10}, nullptr, s), 0.0);
    EXPECT_EQ(GradientEnergy(im, PixelRegion{-5, -5, 14, 20}, nullptr, s), 0.0);  // clipped
    EXPECT_EQ(GradientEnergy(im, PixelRegion{0, 0, 9, 10}, &weight, s), 0.0);
    // The same inner pixels through a region or through the weight: the same energy (up to the
    // order in which the Sobel operator sums its taps, which depends on a pixel's column).
    Image right(20, 10, 1);
    for (int y = 1; y < 9; ++y)
      for (int x = 12; x < 19; ++x) right.at(x, y, 0) = 1.0f;
    const double by_region = GradientEnergy(im, PixelRegion{11, 0, 9, 10}, nullptr, s);
    EXPECT_GT(by_region, 0.0);
    EXPECT_NEAR(GradientEnergy(im, std::nullopt, &right, s), by_region, 1e-6 * by_region);
  }
}

TEST(GradientEnergy, SmallRegionsAndBadWeights) {
  const Image im(8, 8, 3);
  EXPECT_EQ(GradientEnergy(im, PixelRegion{0, 0, 2, 8}), 0.0);
  EXPECT_EQ(GradientEnergy(im, PixelRegion{6, 6, 5, 5}), 0.0);  // 2x2 once clipped
  EXPECT_EQ(GradientEnergy(Image(2, 2, 3)), 0.0);
  const Image weight(4, 4, 1);
  EXPECT_THROW(GradientEnergy(im, std::nullopt, &weight), std::invalid_argument);
}

}  // namespace
}  // namespace drlf
