#pragma once
// SIMD inner loops of the memory-coherent renderer (thesis Section 7.2), written once with Highway
// and compiled for every x86-64 / Arm target; the best one for the running CPU is picked at run
// time. Internal to drlf::render: coherent.cc is the only caller.
//
// Buffers are float accumulators (planar RGB for the general kernel, interleaved RGB rows for the
// shift-and-add) plus one float per pixel for the weights used and the lattice normaliser.
// Kernels may touch up to kPadPixels pixels past the end of a span (adding exactly zero there),
// so callers pad their buffers by that much.

#include <cstdint>

namespace drlf::coherent {

inline constexpr int kPadPixels = 64;

// The aperture kernels with a SIMD form (Aperture::Weight mirrored lane by lane).
enum class WeightShape : int { kBox, kTent, kGaussian, kDisc, kBilinear };

// One data camera (or one unpopulated lattice cell) applied to a span of a desired-image row.
struct SpanJob {
  // 8-bit views with at least 3 interleaved channels; null for a cell that only adds to the
  // normaliser.
  const uint8_t* pixels = nullptr;
  int width = 0, height = 0, channels = 3;
  int64_t size_bytes = 0;
  const float* lut = nullptr;  // code -> linear light, 256 entries
  // camera_pixel_from_desired_pixel, homogeneous, row-major: M(F->D) H(K->F) of Section 7.3.
  float H[9] = {};
  // Constant aperture weight (desired camera on the camera surface: every ray crosses C at the
  // same point), or per pixel from st_from_desired_pixel S and the camera's (s, t).
  bool constant_weight = false;
  float weight = 0.0f;
  float S[9] = {};
  float cam_s = 0.0f, cam_t = 0.0f;
  WeightShape shape = WeightShape::kBox;
  float half = 1.0f;             // half the support width
  float neg_inv_two_var = 0.0f;  // Gaussian: -1 / (2 sigma^2)
  // An elliptical aperture (Aperture::Elliptical): offsets (dx, dy) are first mapped to the round
  // filter's (frame_u . d, frame_v . d).
  bool elliptical = false;
  float frame_u[2] = {1, 0}, frame_v[2] = {0, 1};
  bool accumulate_norm = true;  // add the weight to norm (every lattice cell, sampled or not)
  // A focal point per pixel (SpanOut::q): the camera pixel is H (x, y, 1) + q E dehomogenised,
  // H the homography at infinity and E the desired centre's image (the plane-plus-parallax form
  // of P_i X for X on the ray through (x, y)). Unused when SpanOut::q is null.
  float E[3] = {};
};

// Where a block's results go, each pointer at its first pixel: planar linear RGB
// accumulators, the weights used and the lattice normaliser; s and t, when not null, hold the
// aperture centre (s, t) on C of each pixel (StSpan), shared by all cameras of a tile.
struct SpanOut {
  float* r = nullptr;
  float* g = nullptr;
  float* b = nullptr;
  float* used = nullptr;
  float* norm = nullptr;
  const float* s = nullptr;
  const float* t = nullptr;
  // When not null, each pixel's parallax q (SpanJob::E; NaN: no focal point, no sample) and its
  // aperture's half width (the shape's support; 0: the degenerate bilinear kernel, half width 1),
  // instead of the job's.
  const float* q = nullptr;
  const float* half = nullptr;
};

// Adds job's weighted bilinear samples for pixels [x0, x1) x [y0, y1) of the desired image:
// r/g/b += w rgb, used += w where the sample lies on the view, norm += w (when accumulate_norm and
// out.norm is not null).
// out points at pixel (x0, y0); row y's values are (y - y0) * pitch floats further on.
void AccumulateBlock(const SpanJob& job, int x0, int x1, int y0, int y1, const SpanOut& out,
                     int64_t pitch);

// The aperture centres of pixels x in [x0, x1) of row y: (s, t) = S (x, y, 1) dehomogenised, with
// S the row-major float st_from_desired_pixel (SpanJob::S).
void StSpan(const float* S, int y, int x0, int x1, float* s, float* t);

// Decodes n 8-bit codes through lut and adds them, times coeff, to dst: dst[j] += coeff
// lut[src[j]] for j in [0, n) (the shift-and-add's clamped rows).
void DecodeAddRow(const uint8_t* src, int64_t n, const float* lut, float coeff, float* dst);

// The sources of DecodeAddRowsMulti: up to kMaxSources 8-bit rows, each with its coefficients
// for the two accumulator rows. When shared, every source adds to the two rows in one ratio
// (c0[s] = a w[s], c1[s] = b w[s]: the cameras share the vertical fraction), and the sum over
// the sources, sum_s w[s] x_s, is formed first and added once with a and b, which saves two
// multiplies per value and source; the result differs from the unshared form by float
// rounding only.
inline constexpr int kMaxSources = 12;
struct RowSources {
  const uint8_t* src[kMaxSources] = {};
  float c0[kMaxSources] = {}, c1[kMaxSources] = {};
  int count = 0;
  bool shared = false;
  float w[kMaxSources] = {};
  float a = 0.0f, b = 0.0f;
};

// The multi-camera form of DecodeAddRow into two rows, for the shift-and-add: for j in [0, n),
//   dst0[j] = (set0 ? 0 : dst0[j]) + sum_s c0[s] lut[src[s][j]],
//   dst1[j] += sum_s c1[s] lut[src[s][j]],
// over s < rs.count (1 <= count <= kMaxSources), adding the sources in order. Each code is
// decoded once and the two rows are read and written once per 64 values for all the sources,
// instead of once per source, and the sources' 64 bytes are asked for together, so that the
// memory system works on many views at once. A source whose coefficients are 0 adds exactly
// zero (its pointer must still be readable for n bytes). Both rows are padded by kPadPixels RGB
// pixels, which may be written (with zeros added). When ahead is not 0, the bytes that far past
// each source's are asked for along the way (the sources' next rows), a cache line at a time.
void DecodeAddRowsMulti(const RowSources& rs, int64_t n, const float* lut, float* dst0, float* dst1,
                        bool set0, int64_t ahead);

// Section 4.1's normalisation of n finished pixels: colour = acc / (renormalize ? used : norm)
// and weight = used / norm, where norm[i] (or norm_const when norm is null) is the lattice
// normaliser; pixels with !(norm > 0) or !(used > 1e-7 norm) (no sample) get zeros. acc is
// interleaved RGB (planar_stride 0) or three planes planar_stride floats apart; rgb is
// interleaved.
void FinishRow(const float* acc, int64_t planar_stride, const float* used, const float* norm,
               float norm_const, bool renormalize, int n, float* rgb, float* weight);

// dst[j] = (1 - f[j]) src[idx0[j]] + f[j] src[idx1[j]] for j in [0, n): a row resampled with
// per-value taps (the scaled shift-and-add's horizontal pass, idx over interleaved RGB values).
// Value j is channel j % 3 of its pixel: idx0[j] and idx1[j] are 3 p + j % 3 for source pixels p
// non-decreasing along the row (a resampled row), and src is readable for one vector (16 floats)
// past the largest tap.
void ResampleRow(const float* src, const int32_t* idx0, const int32_t* idx1, const float* f,
                 int64_t n, float* dst);

// acc[j] += a A[j] + b B[j] for j in [0, n): one direction of a separable bilinear interpolation.
void AddLerp(const float* A, const float* B, int64_t n, float a, float b, float* acc);

}  // namespace drlf::coherent
