#include "drlf/image/color.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include "drlf/image/image.h"

namespace drlf {

TEST(Color, SrgbRoundTripsAndMatchesKnownValues) {
  EXPECT_NEAR(SrgbToLinear(0.5f), 0.214041f, 1e-5);  // IEC 61966-2-1
  EXPECT_NEAR(LinearToSrgb(0.214041f), 0.5f, 1e-5);
  for (int i = 0; i < 256; ++i) {
    EXPECT_EQ(EncodeToCode(SrgbU8ToLinearTable()[i], ColorEncoding::kSRGB, 255),
              static_cast<uint32_t>(i));
  }
  EXPECT_EQ(EncodeToCode(0.5f, ColorEncoding::kLinear, 255), 128u);
}

TEST(Color, RoundTo16SignificantBitsRoundsToNearestEven) {
  // Floats near 1 are spaced 2^-23 apart; 16 significant bits space them 2^-15 apart.
  const float u = std::ldexp(1.0f, -16);  // half a 16-bit step at 1
  EXPECT_EQ(RoundTo16SignificantBits(1.0f), 1.0f);
  EXPECT_EQ(RoundTo16SignificantBits(1.0f + 2 * u), 1.0f + 2 * u);  // representable
  EXPECT_EQ(RoundTo16SignificantBits(1.0f + u), 1.0f);              // tie, to even
  EXPECT_EQ(RoundTo16SignificantBits(1.0f + 3 * u), 1.0f + 4 * u);  // tie, to even
  EXPECT_EQ(RoundTo16SignificantBits(1.0f + u + std::ldexp(1.0f, -23)), 1.0f + 2 * u);
  EXPECT_EQ(RoundTo16SignificantBits(1.0f + u - std::ldexp(1.0f, -23)), 1.0f);
  EXPECT_EQ(RoundTo16SignificantBits(std::nextafter(2.0f, 0.0f)), 2.0f);  // carries into exponent
  EXPECT_EQ(RoundTo16SignificantBits(0.0f), 0.0f);
  EXPECT_TRUE(std::isnan(RoundTo16SignificantBits(std::numeric_limits<float>::quiet_NaN())));
  EXPECT_EQ(RoundTo16SignificantBits(std::numeric_limits<float>::infinity()),
            std::numeric_limits<float>::infinity());
}

// The 8-bit tables against the transfer function in double precision: 16 significant bits
// (byte 0 zero), within half a 16-bit step (2^-16 relative) plus the float evaluation's rounding,
// and every entry encodes back to its code.
TEST(Color, U8TablesHold16SignificantBitsOfTheTransferFunction) {
  for (const bool srgb : {true, false}) {
    const float* table = srgb ? SrgbU8ToLinearTable() : LinearU8ToLinearTable();
    for (int i = 0; i < 256; ++i) {
      SCOPED_TRACE(testing::Message() << (srgb ? "sRGB" : "linear") << " code " << i);
      const double v = i / 255.0;
      const double exact = !srgb          ? v
                           : v <= 0.04045 ? v / 12.92
                                          : std::pow((v + 0.055) / 1.055, 2.4);
      EXPECT_EQ(std::bit_cast<uint32_t>(table[i]) & 0xFFu, 0u);
      EXPECT_LE(std::abs(table[i] - exact), (std::ldexp(1.0, -16) + 4e-7) * exact);
      EXPECT_EQ(EncodeToCode(table[i], srgb ? ColorEncoding::kSRGB : ColorEncoding::kLinear, 255),
                static_cast<uint32_t>(i));
    }
    EXPECT_EQ(table[0], 0.0f);
    EXPECT_EQ(table[255], 1.0f);
  }
}

}  // namespace drlf

namespace drlf {
namespace {

// The 8-bit sRGB copy of an image: every channel as EncodeToCode gives it (the scalar formula of
// web/web_export.cc's MakeTile, EncodeToCode(max(0, v), kSRGB, 255), is the same code for every
// float, NaN and negatives included), grey for one channel, 8-bit sRGB RGB kept as it is.
TEST(ToSrgb8, IsEncodeToCodeOfEveryChannel) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float special[] = {-1.0f, -0.0f, 0.0f, 1e-30f, 0.0031308f, 0.5f, 1.0f, 2.0f, nan, inf};
  Image im(64, 33, 3);
  uint32_t bits = 0x3a000000u;
  for (size_t i = 0; i < im.num_values(); ++i) {
    bits = bits * 1664525u + 1013904223u;
    im.data<float>()[i] =
        i < 30 ? special[i % 10] : std::bit_cast<float>(0x30000000u + bits % 0x10000000u);
  }
  const Image out = ToSrgb8(im);
  ASSERT_EQ(out.format(), PixelFormat::kU8);
  ASSERT_EQ(out.encoding(), ColorEncoding::kSRGB);
  ASSERT_EQ(out.channels(), 3);
  for (size_t i = 0; i < im.num_values(); ++i) {
    const float v = im.data<float>()[i];
    ASSERT_EQ(out.data<uint8_t>()[i], EncodeToCode(v, ColorEncoding::kSRGB, 255)) << v;
    ASSERT_EQ(out.data<uint8_t>()[i], EncodeToCode(std::max(0.0f, v), ColorEncoding::kSRGB, 255));
  }
  Image grey(5, 4, 1);
  for (size_t i = 0; i < grey.num_values(); ++i) grey.data<float>()[i] = 0.05f * i;
  const Image g = ToSrgb8(grey);
  ASSERT_EQ(g.channels(), 3);
  for (size_t i = 0; i < grey.num_values(); ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(g.data<uint8_t>()[3 * i + k],
                EncodeToCode(grey.data<float>()[i], ColorEncoding::kSRGB, 255));
  const Image same = ToSrgb8(out);
  EXPECT_EQ(std::memcmp(same.data<uint8_t>(), out.data<uint8_t>(), out.size_bytes()), 0);
}

// The table encoder is, for every float, what apps/drlf-view/viewer.cc's SrgbEncodeTable lookup
// gives (EncodeFrame and DisplayCodes: lut[int(clamp(v, 0, 1) * 65535 + 0.5)] over a table of
// EncodeToCode(i / 65535)), NaN aside (black here, undefined there); and within one code of the
// exact encoding, which it misses only next to a rounding boundary.
TEST(LinearToSrgbU8ViaTable, IsTheViewersLookupAndNearlyExact) {
  std::vector<uint8_t> viewer(65536);
  for (int i = 0; i < 65536; ++i)
    viewer[i] = static_cast<uint8_t>(EncodeToCode(i / 65535.0f, ColorEncoding::kSRGB, 255));
  const uint8_t* table = LinearU16ToSrgbU8Table();
  ASSERT_EQ(std::memcmp(table, viewer.data(), viewer.size()), 0);
  auto viewer_code = [&](float v) {
    return viewer[static_cast<int>(std::clamp(v, 0.0f, 1.0f) * 65535.0f + 0.5f)];
  };
  int64_t n = 0, off = 0;
  // Every float in [0, 1] with its 7 low bits dropped (8.3 million), and values around it.
  for (uint32_t b = 0; b <= 0x3f800000u; b += 128) {
    const float v = std::bit_cast<float>(b);
    ASSERT_EQ(LinearToSrgbU8ViaTable(v), viewer_code(v)) << v;
    const uint32_t exact = EncodeToCode(v, ColorEncoding::kSRGB, 255);
    const int d = static_cast<int>(LinearToSrgbU8ViaTable(v)) - static_cast<int>(exact);
    ASSERT_LE(std::abs(d), 1) << v;
    off += d != 0;
    ++n;
  }
  std::printf("table encoding: %lld of %lld floats in [0, 1] one code off the exact encoding\n",
              static_cast<long long>(off), static_cast<long long>(n));
  for (float v : {-1.0f, -0.0f, 1.0f, 1.5f, std::numeric_limits<float>::infinity()})
    EXPECT_EQ(LinearToSrgbU8ViaTable(v), viewer_code(v)) << v;
  EXPECT_EQ(LinearToSrgbU8ViaTable(std::numeric_limits<float>::quiet_NaN()), 0);
}

TEST(Luminance, IsRec709InLinearLight) {
  EXPECT_EQ(Luminance(Vec3f(1, 0, 0)), 0.2126f);
  EXPECT_EQ(Luminance(Vec3f(0, 1, 0)), 0.7152f);
  EXPECT_EQ(Luminance(Vec3f(0, 0, 1)), 0.0722f);
  const Vec3f c(0.3f, 0.6f, 0.1f);
  EXPECT_EQ(Luminance(c), 0.2126f * 0.3f + 0.7152f * 0.6f + 0.0722f * 0.1f);
  EXPECT_EQ(EncodedLuminance(c), LinearToSrgb(Luminance(c)));
  EXPECT_FLOAT_EQ(EncodedLuminance(Vec3f(2, 2, 2)), LinearToSrgb(1.0f));
  EXPECT_EQ(EncodedLuminance(Vec3f(-1, 0, 0)), 0.0f);
}

}  // namespace
}  // namespace drlf
