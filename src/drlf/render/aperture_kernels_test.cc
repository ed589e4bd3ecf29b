// The aperture weights of the coherent renderer's SIMD kernels (coherent_kernels.cc, their own
// float evaluation of w(x, y)) against the C++ reference, Aperture::Weight, for every shape: at
// sizes below and above one camera spacing (the degenerate bilinear tent included), at offsets
// inside, on and outside the support and off the lattice, on every SIMD target this CPU runs.
// The kernels have no per-weight entry point: a cell without a view makes AccumulateBlock add
// exactly its weights to the normaliser, and given the aperture centres per pixel its offsets
// are the test's. A whole frame (RenderCoherent's weight image) then checks the weights the
// renderer gives the kernels, and those of the image aperture, which has no SIMD form.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <cmath>
#include <random>
#include <vector>

#include "drlf/aperture/aperture.h"
#include "drlf/render/aperture_testing.h"
#include "drlf/render/coherent.h"
#include "drlf/render/coherent_kernels.h"

namespace drlf {
namespace {

constexpr ApertureShape kAnalytic[] = {ApertureShape::kBox, ApertureShape::kTent,
                                       ApertureShape::kGaussian, ApertureShape::kDisc};

// Sizes whose halves, quarters and squares are exact in float (so that offsets on the support's
// edge are on it for both sides); 0.25 to 1.25 degenerate for some shapes (Aperture::MinSize).
constexpr double kExactSizes[] = {0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 2.5, 3.75, 5.0, 7.0, 10.0};

// The float weights of Section 4.1 at the same tolerance for every shape: the kernels' tent is a
// fused multiply-add with 1 / h, their Gaussian Highway's Exp.
constexpr double kWeightTolerance = 2e-6;

// The kernels' parameters of an aperture, from its definition (Aperture::Weight): half the
// support, the Gaussian's -1 / (2 sigma^2) with sigma = delta / 6, and the bilinear form where
// the aperture degenerates.
coherent::SpanJob JobFor(const Aperture& a) {
  coherent::SpanJob job;
  job.half = static_cast<float>(a.half_width());
  if (a.degenerate()) {
    job.shape = coherent::WeightShape::kBilinear;
    return job;
  }
  switch (a.shape()) {
    case ApertureShape::kBox: job.shape = coherent::WeightShape::kBox; break;
    case ApertureShape::kTent: job.shape = coherent::WeightShape::kTent; break;
    case ApertureShape::kDisc: job.shape = coherent::WeightShape::kDisc; break;
    case ApertureShape::kGaussian: {
      job.shape = coherent::WeightShape::kGaussian;
      const double sigma = a.size() / 6.0;
      job.neg_inv_two_var = static_cast<float>(-1.0 / (2 * sigma * sigma));
      break;
    }
    case ApertureShape::kImage: ADD_FAILURE() << "the kernels have no image aperture"; break;
  }
  return job;
}

// The weights AccumulateBlock applies at offsets (dx[i], dy[i]) from the aperture centre: one row
// of dx.size() pixels whose aperture centres are (-dx, -dy), a cell at (0, 0) without a view, so
// each pixel's normaliser gets exactly w(0 - (-dx), 0 - (-dy)).
std::vector<float> KernelWeights(coherent::SpanJob job, const std::vector<float>& dx,
                                 const std::vector<float>& dy) {
  const int n = static_cast<int>(dx.size());
  const size_t padded = dx.size() + coherent::kPadPixels;
  std::vector<float> s(padded, 0.0f), t(padded, 0.0f), norm(padded, 0.0f);
  std::vector<float> r(padded, 0.0f), g(padded, 0.0f), b(padded, 0.0f), used(padded, 0.0f);
  for (int i = 0; i < n; ++i) {
    s[i] = -dx[i];
    t[i] = -dy[i];
  }
  job.pixels = nullptr;
  job.constant_weight = false;
  job.accumulate_norm = true;
  job.cam_s = job.cam_t = 0.0f;
  const coherent::SpanOut out{r.data(),    g.data(), b.data(), used.data(),
                              norm.data(), s.data(), t.data()};
  coherent::AccumulateBlock(job, 0, n, 0, 1, out, static_cast<int64_t>(padded));
  for (size_t i = 0; i < padded; ++i) EXPECT_EQ(used[i], 0.0f) << "a cell without a view";
  norm.resize(dx.size());
  return norm;
}

// Offsets for an aperture of half-width h: the lattice of quarter half-widths over 1.5 times the
// support (the centre, the edges +-h of the half-open box, beyond them), the four corners of the
// support, points on the disc's rim where they are exact (3-4-5 triangles), and off-lattice
// points, seeded, that stay clear of the box's edges and the disc's rim (where float and double
// may round to different sides).
void Offsets(double h, bool exact, std::vector<float>* dx, std::vector<float>* dy) {
  if (exact) {
    for (int j = -6; j <= 6; ++j)
      for (int i = -6; i <= 6; ++i) {
        dx->push_back(static_cast<float>(i * h / 4));
        dy->push_back(static_cast<float>(j * h / 4));
      }
    for (const auto& [x, y] : {std::pair{0.6, 0.8}, std::pair{-0.8, 0.6}, std::pair{0.8, -0.6}}) {
      if (static_cast<float>(x * h) != x * h || static_cast<float>(y * h) != y * h) continue;
      dx->push_back(static_cast<float>(x * h));
      dy->push_back(static_cast<float>(y * h));
    }
  }
  std::mt19937 rng(static_cast<uint32_t>(1000 * h));
  std::uniform_real_distribution<double> u(-1.3 * h, 1.3 * h);
  while (dx->size() < (exact ? 169u : 0u) + 300u) {
    const double x = u(rng), y = u(rng);
    const double clear = 1e-4 * std::max(1.0, h);
    if (std::abs(std::abs(x) - h) < clear || std::abs(std::abs(y) - h) < clear ||
        std::abs(std::hypot(x, y) - h) < clear)
      continue;
    dx->push_back(static_cast<float>(x));
    dy->push_back(static_cast<float>(y));
  }
}

void ExpectKernelMatchesReference(const Aperture& a, bool exact) {
  std::vector<float> dx, dy;
  Offsets(a.half_width(), exact, &dx, &dy);
  const std::vector<float> w = KernelWeights(JobFor(a), dx, dy);
  int inside = 0, outside = 0;
  for (size_t i = 0; i < dx.size(); ++i) {
    const double ref = a.Weight(dx[i], dy[i]);
    inside += ref > 0;
    outside += ref == 0;
    EXPECT_NEAR(w[i], ref, kWeightTolerance)
        << ToString(a.shape()) << " " << a.size() << " at (" << dx[i] << ", " << dy[i] << ")";
  }
  // Both sides of the support are sampled.
  EXPECT_GT(inside, 50) << ToString(a.shape()) << " " << a.size();
  EXPECT_GT(outside, 50) << ToString(a.shape()) << " " << a.size();
}

void ExpectEveryAnalyticShapeMatches() {
  for (ApertureShape shape : kAnalytic) {
    for (double size : kExactSizes) ExpectKernelMatchesReference(Aperture(shape, size), true);
    // Sizes whose half-width float does not hold exactly: off-lattice points only.
    for (double size : {0.7, 1.3, 3.7, 8.3})
      ExpectKernelMatchesReference(Aperture(shape, size), false);
  }
}

TEST(ApertureKernels, SimdWeightsMatchApertureWeightForEveryShape) {
  ExpectEveryAnalyticShapeMatches();
}

TEST(ApertureKernels, EverySimdTargetAppliesTheReferenceWeights) {
  for (int64_t target : hwy::SupportedAndGeneratedTargets()) {
    SCOPED_TRACE(hwy::TargetName(target));
    hwy::SetSupportedTargetsForTest(target);
    hwy::GetChosenTarget().DeInit();
    ExpectEveryAnalyticShapeMatches();
  }
  hwy::SetSupportedTargetsForTest(0);
  hwy::GetChosenTarget().DeInit();
}

// The edges are where a changed formula shows first: the half-open box, the disc's strict rim.
TEST(ApertureKernels, SupportEdgesAgreeExactly) {
  struct Case {
    Aperture a;
    float dx, dy;
    double w;
  };
  const Aperture box(ApertureShape::kBox, 3.0), disc(ApertureShape::kDisc, 5.0);
  const Case cases[] = {{box, -1.5f, 0.0f, 1.0},       {box, 1.5f, 0.0f, 0.0},
                        {box, 1.4999999f, -1.5f, 1.0}, {box, -1.5f, 1.5f, 0.0},
                        {disc, 1.5f, 2.0f, 0.0},       {disc, 2.0f, -1.5f, 0.0},
                        {disc, 1.4999999f, 2.0f, 1.0}, {disc, 0.0f, -2.5f, 0.0}};
  for (const Case& c : cases) {
    EXPECT_EQ(c.a.Weight(c.dx, c.dy), c.w) << ToString(c.a.shape()) << " " << c.dx << "," << c.dy;
    EXPECT_EQ(KernelWeights(JobFor(c.a), {c.dx}, {c.dy})[0], c.w)
        << ToString(c.a.shape()) << " " << c.dx << "," << c.dy;
  }
}

// A whole frame (aperture_testing.h): analytic shapes go through the SIMD kernels with the
// renderer's own parameters (FillSimdJob), the image aperture through Aperture::Weight per pixel.
void ExpectFrameWeights(const Aperture& a) {
  const testing::ApertureFrame f(a);
  ASSERT_EQ(CoherentPathFor(f.lf, f.camera, f.settings), CoherentPath::kHomography);
  testing::ExpectFrameWeights(f, RenderCoherent(f.lf, f.camera, f.settings), 1e-5,
                              fmt::format("{} {}", ToString(a.shape()), a.size()));
}

TEST(ApertureKernels, CoherentFramesApplyTheReferenceWeightsForEveryShape) {
  for (ApertureShape shape : kAnalytic)
    for (double size : {0.5, 1.0, 1.3, 2.5, 3.7, 6.0}) ExpectFrameWeights(Aperture(shape, size));
  // An image filter that is not symmetric in x, in y, or about the diagonal.
  Image filter(5, 3, 1);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) filter.at(x, y, 0) = 1.0f + x + 0.37f * y * y;
  for (double size : {0.6, 2.5, 4.4}) ExpectFrameWeights(Aperture::FromImage(filter, size));
}

}  // namespace
}  // namespace drlf
