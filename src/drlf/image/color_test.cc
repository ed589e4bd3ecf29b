#include "drlf/image/color.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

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
