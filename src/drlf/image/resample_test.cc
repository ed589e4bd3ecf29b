#include "drlf/image/resample.h"

#include <gtest/gtest.h>

namespace drlf {
namespace {

// A constant image stays constant through any filter, up or down; 8-bit sRGB codes come out as
// the linear values they encode.
TEST(Resample, ConstantImageStaysConstantInLinearLight) {
  Image srgb(16, 12, 3, PixelFormat::kU8, ColorEncoding::kSRGB);
  for (size_t i = 0; i < srgb.num_values(); ++i) srgb.data<uint8_t>()[i] = 128;
  const float expect = SrgbU8ToLinearTable()[128];
  for (const char* filter : {"lanczos3", "box", "triangle", "gaussian"})
    for (const auto& [w, h] : {std::pair{8, 6}, std::pair{40, 30}, std::pair{16, 12}}) {
      const Image out = Resample(srgb, w, h, filter);
      ASSERT_EQ(out.width(), w);
      ASSERT_EQ(out.height(), h);
      ASSERT_EQ(out.channels(), 3);
      EXPECT_EQ(out.format(), PixelFormat::kF32);
      EXPECT_EQ(out.encoding(), ColorEncoding::kLinear);
      for (size_t i = 0; i < out.num_values(); ++i)
        ASSERT_NEAR(out.data<float>()[i], expect, 1e-5) << filter << " " << w << "x" << h;
    }
}

// Halving with a box filter averages 2x2 blocks; the channel count is kept.
TEST(Resample, BoxHalvesByAveragingBlocks) {
  Image im(4, 2, 1);
  const float v[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  for (int i = 0; i < 8; ++i) im.data<float>()[i] = v[i];
  const Image out = Resample(im, 2, 1, "box");
  ASSERT_EQ(out.channels(), 1);
  EXPECT_NEAR(out.at(0, 0, 0), (0 + 1 + 4 + 5) / 4.0, 1e-6);
  EXPECT_NEAR(out.at(1, 0, 0), (2 + 3 + 6 + 7) / 4.0, 1e-6);
}

TEST(Resample, RefusesBadSizesAndFilters) {
  const Image im(8, 8, 3);
  EXPECT_THROW(Resample(Image(), 4, 4), std::invalid_argument);
  EXPECT_THROW(Resample(im, 0, 4), std::invalid_argument);
  EXPECT_THROW(Resample(im, 4, (1 << 16) + 1), std::invalid_argument);
  EXPECT_THROW(Resample(im, 4, 4, "no-such-filter"), std::invalid_argument);
}

}  // namespace
}  // namespace drlf
