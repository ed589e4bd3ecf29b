#include "drlf/aperture/aperture.h"

#include <gtest/gtest.h>

#include <random>

namespace drlf {
namespace {

// Normalised weights over the camera lattice offset by (ox, oy), as the renderer uses them.
double NormalisedSum(const Aperture& a, double ox, double oy, int* count) {
  const double norm = a.LatticeSum(ox, oy);
  double s = 0;
  *count = 0;
  for (int j = -20; j <= 20; ++j)
    for (int i = -20; i <= 20; ++i) {
      const double w = a.Weight(ox + i, oy + j);
      if (w > 0) ++*count;
      s += w / norm;
    }
  return s;
}

TEST(Aperture, NormalisedWeightsSumToOneForEverySubCameraOffset) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (ApertureShape shape :
       {ApertureShape::kBox, ApertureShape::kTent, ApertureShape::kGaussian, ApertureShape::kDisc})
    for (double size : {0.5, 1.0, 2.0, 2.7, 4.0, 7.3, 17.0})
      for (int k = 0; k < 50; ++k) {
        const Aperture a(shape, size);
        int n = 0;
        EXPECT_NEAR(NormalisedSum(a, u(rng), u(rng), &n), 1.0, 1e-12)
            << ToString(shape) << " " << size;
        EXPECT_GT(n, 0);
      }
}

TEST(Aperture, TentOfWidthTwoIsBilinearAndAPartitionOfUnity) {
  const Aperture a(ApertureShape::kTent, 2.0);
  // Its lattice sum is 1 without normalisation: bilinear interpolation between 4 cameras.
  for (double ox : {-0.49, -0.2, 0.0, 0.13, 0.37})
    for (double oy : {-0.3, 0.0, 0.45}) EXPECT_NEAR(a.LatticeSum(ox, oy), 1.0, 1e-12);
  EXPECT_NEAR(a.Weight(0.25, -0.5), 0.75 * 0.5, 1e-12);
  EXPECT_EQ(a.Weight(1.0, 0), 0.0);
}

TEST(Aperture, VerySmallApertureDegeneratesToBilinear) {
  const Aperture tiny(ApertureShape::kBox, 0.1), tent(ApertureShape::kTent, 2.0);
  EXPECT_TRUE(tiny.degenerate());
  for (double x : {-0.7, -0.2, 0.4})
    for (double y : {-0.9, 0.1}) EXPECT_DOUBLE_EQ(tiny.Weight(x, y), tent.Weight(x, y));
}

// Fig. 4-3: in one dimension, box filters w1, w2, w3 of widths 6, 4 and 2 combine 6, 4 and 2 rays
// for a desired ray between two cameras.
TEST(Aperture, BoxWidthsPickTheCamerasOfFigure4_3) {
  for (auto [width, rays] : {std::pair{6.0, 6}, std::pair{4.0, 4}, std::pair{2.0, 2}}) {
    const Aperture a(ApertureShape::kBox, width);
    for (double offset : {-0.4, -0.1, 0.3}) {
      int n = 0;
      for (int i = -10; i <= 10; ++i) n += a.Weight(offset + i, 0.0) > 0;
      EXPECT_EQ(n, rays) << "width " << width << " offset " << offset;
      // In 2-D a box of integer width covers width^2 cameras, each weighted 1 / width^2.
      EXPECT_NEAR(a.LatticeSum(offset, offset), width * width, 1e-12);
    }
  }
}

TEST(Aperture, DiscIsRoundAndGaussianPeaksAtCentre) {
  const Aperture disc(ApertureShape::kDisc, 4.0);
  EXPECT_GT(disc.Weight(1.9, 0), 0);
  EXPECT_EQ(disc.Weight(1.5, 1.5), 0);  // inside the square, outside the disc
  const Aperture g(ApertureShape::kGaussian, 6.0);
  EXPECT_GT(g.Weight(0, 0), g.Weight(1, 0));
  EXPECT_NEAR(g.Weight(1, 0) / g.Weight(0, 0), std::exp(-0.5), 1e-12);  // sigma = 6 / 6
  // Truncated at +-3 sigma per axis: 2 pi sigma^2 erf(3 / sqrt 2)^2.
  EXPECT_NEAR(g.Integral(), 2 * kPi * 0.9973 * 0.9973, 0.02);
}

TEST(Aperture, ImageFilterFollowsItsPixels) {
  // A 2x1 filter: left half dark, right half bright.
  Image f(2, 1, 1);
  f.at(0, 0, 0) = 0.0f;
  f.at(1, 0, 0) = 1.0f;
  const Aperture a = Aperture::FromImage(f, 4.0);
  EXPECT_NEAR(a.Weight(-1.9, 0), 0.0, 1e-12);
  EXPECT_NEAR(a.Weight(1.9, 0), 1.0, 1e-12);
  EXPECT_NEAR(a.Weight(0.0, 0), 0.5, 1e-12);
  EXPECT_THROW(Aperture::FromImage(Image(2, 2, 1), 3.0), std::invalid_argument);
}

// The image filter's formula, written out: its pixels stretched over the support square (pixel
// centres at ((i + 0.5) / W - 1/2) delta), bilinear between them, the edge repeated in the outer
// half pixel, nothing outside the half-open square. The SIMD kernels have no image form (the
// coherent renderer calls Weight), so this is what pins it; the GL shaders are checked against it.
TEST(Aperture, ImageWeightIsItsFilterBilinearOverTheSupport) {
  Image f(5, 3, 1);  // symmetric in neither axis nor about the diagonal
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) f.at(x, y, 0) = 1.0f + x + 0.37f * y * y;
  for (double size : {2.5, 4.4}) {
    const Aperture a = Aperture::FromImage(f, size);
    const auto xc = [&](double i) { return ((i + 0.5) / 5 - 0.5) * size; };
    const auto yc = [&](double j) { return ((j + 0.5) / 3 - 0.5) * size; };
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 5; ++i) EXPECT_NEAR(a.Weight(xc(i), yc(j)), f.at(i, j, 0), 1e-6);
    // A quarter of the way from pixel (1, 0) to (2, 1), bilinear.
    const double bilinear = 0.75 * 0.75 * f.at(1, 0, 0) + 0.25 * 0.75 * f.at(2, 0, 0) +
                            0.75 * 0.25 * f.at(1, 1, 0) + 0.25 * 0.25 * f.at(2, 1, 0);
    EXPECT_NEAR(a.Weight(xc(1.25), yc(0.25)), bilinear, 1e-6);
    // The outer half pixel repeats the edge; the square is half-open.
    EXPECT_NEAR(a.Weight(xc(-0.4), yc(2.3)), f.at(0, 2, 0), 1e-6);
    EXPECT_NEAR(a.Weight(-0.5 * size, yc(1)), f.at(0, 1, 0), 1e-6);
    EXPECT_EQ(a.Weight(0.5 * size, yc(1)), 0.0);
    EXPECT_EQ(a.Weight(xc(2), -0.5 * size - 1e-9), 0.0);
  }
  // Narrower than one camera spacing it degenerates to the bilinear tent, as every shape does.
  const Aperture tiny = Aperture::FromImage(f, 0.6);
  EXPECT_TRUE(tiny.degenerate());
  EXPECT_DOUBLE_EQ(tiny.Weight(0.25, -0.5), 0.75 * 0.5);
}

TEST(Aperture, RejectsBadSizes) {
  EXPECT_THROW(Aperture(ApertureShape::kBox, 0.0), std::invalid_argument);
  EXPECT_THROW(Aperture(ApertureShape::kBox, -2.0), std::invalid_argument);
  EXPECT_THROW(Aperture(ApertureShape::kDisc, std::nan("")), std::invalid_argument);
  EXPECT_THROW(Aperture(ApertureShape::kTent, INFINITY), std::invalid_argument);
}

}  // namespace
}  // namespace drlf

namespace drlf {
namespace {

// Aperture::Elliptical: the round filter's weight at the offset turned by -angle with its height
// stretched by 1 / aspect; the integral times aspect; every point of the support inside reach().
TEST(Aperture, EllipticalIsTheRoundFilterAtTheTurnedSquashedOffset) {
  for (const ApertureShape shape : {ApertureShape::kBox, ApertureShape::kTent,
                                    ApertureShape::kGaussian, ApertureShape::kDisc}) {
    for (const double angle : {0.0, 30.0, -75.0, 90.0}) {
      SCOPED_TRACE(ToString(shape) + " at " + std::to_string(angle));
      const Aperture round(shape, 5);
      const Aperture e = round.Elliptical(0.3, angle);
      EXPECT_TRUE(e.elliptical());
      EXPECT_NEAR(e.Integral(), 0.3 * round.Integral(), 1e-12 * round.Integral());
      const double c = std::cos(angle * kPi / 180), s = std::sin(angle * kPi / 180);
      double on = 0;
      for (double y = -4; y <= 4; y += 0.37)
        for (double x = -4; x <= 4; x += 0.41) {
          const double u = c * x + s * y, v = (-s * x + c * y) / 0.3;
          EXPECT_DOUBLE_EQ(e.Weight(x, y), round.Weight(u, v)) << x << "," << y;
          if (e.Weight(x, y) > 0) {
            ++on;
            EXPECT_LE(std::max(std::abs(x), std::abs(y)), e.reach() + 1e-12) << x << "," << y;
          }
        }
      EXPECT_GT(on, 10);
    }
  }
  // Its lattice sum and integral are those of the squashed filter: the numeric integral agrees.
  const Aperture e = Aperture(ApertureShape::kGaussian, 6).Elliptical(0.5, 20);
  double sum = 0;
  const double step = 0.02;
  for (double y = -e.reach(); y < e.reach(); y += step)
    for (double x = -e.reach(); x < e.reach(); x += step) sum += e.Weight(x, y) * step * step;
  EXPECT_NEAR(sum, e.Integral(), 0.01 * e.Integral());
  // 1 and 0 are the round filter; the degenerate aperture stays bilinear.
  EXPECT_FALSE(Aperture(ApertureShape::kDisc, 5).Elliptical(1, 0).elliptical());
  EXPECT_FALSE(Aperture(ApertureShape::kDisc, 1).Elliptical(0.5, 10).elliptical());
  EXPECT_THROW(Aperture(ApertureShape::kDisc, 5).Elliptical(0, 0), std::invalid_argument);
  EXPECT_THROW(Aperture(ApertureShape::kDisc, 5).Elliptical(1.5, 0), std::invalid_argument);
}

}  // namespace
}  // namespace drlf
