#include "drlf/image/image.h"

#include <gtest/gtest.h>

#include <cmath>

#include "drlf/image/metrics.h"

namespace drlf {

TEST(Image, BilerpIsExactOnLinearRamp) {
  Image im(8, 6, 3);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 8; ++x)
      for (int c = 0; c < 3; ++c) im.at(x, y, c) = 0.1f * x + 0.01f * y + c;
  Vec3f v;
  ASSERT_TRUE(im.Bilerp(2.25, 3.5, &v));
  EXPECT_NEAR(v[0], 0.225 + 0.035, 1e-6);
  EXPECT_NEAR(v[2], 2.26, 1e-6);
  // Off the image: no sample. The outer half pixel repeats the edge.
  EXPECT_FALSE(im.Bilerp(-0.51, 2, &v));
  EXPECT_FALSE(im.Bilerp(3, 5.6, &v));
  ASSERT_TRUE(im.Bilerp(-0.5, 0, &v));
  EXPECT_NEAR(v[0], 0.0, 1e-6);
}

TEST(Image, U8SrgbDecodesToLinearWhenSampled) {
  Image im(2, 1, 3, PixelFormat::kU8, ColorEncoding::kSRGB);
  im.data<uint8_t>()[0] = 128;
  // Through color.h's tables: 16 significant bits, a relative error of at most 2^-16.
  const float tol = std::ldexp(1.0f, -16);
  EXPECT_NEAR(im.LinearAt(0, 0, 0), SrgbToLinear(128 / 255.0f), tol * 0.216f);
  EXPECT_EQ(im.LinearAt(0, 0, 0), SrgbU8ToLinearTable()[128]);
  im.set_encoding(ColorEncoding::kLinear);
  EXPECT_NEAR(im.LinearAt(0, 0, 0), 128 / 255.0f, tol * 0.502f);
  EXPECT_EQ(im.LinearAt(0, 0, 0), LinearU8ToLinearTable()[128]);
}

TEST(Image, RejectsNonPositiveSizes) {
  EXPECT_THROW(Image(0, 4, 3), std::invalid_argument);
  EXPECT_THROW(Image(4, -1, 3), std::invalid_argument);
}

TEST(Metrics, PsnrOfKnownError) {
  Image a(4, 4, 3), b(4, 4, 3);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      for (int c = 0; c < 3; ++c) b.at(x, y, c) = 0.1f;
  EXPECT_NEAR(Psnr(a, b, nullptr, /*compare_encoded=*/false), 20.0, 1e-4);
  EXPECT_THROW(Psnr(a, Image(3, 4, 3)), std::invalid_argument);
}

}  // namespace drlf
