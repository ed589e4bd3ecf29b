// Highway kernels of the memory-coherent renderer; see coherent_kernels.h. Compiled once per SIMD
// target (foreach_target), dispatched at run time to the best target of the CPU.

// AVX3_DL (Ice Lake, Zen 4 and later: VBMI byte permutes) is opt-in in Highway 1.0.
#ifndef HWY_WANT_AVX3_DL
#define HWY_WANT_AVX3_DL
#endif
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "drlf/render/coherent_kernels.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <optional>

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include "drlf/render/coherent_kernels.h"

HWY_BEFORE_NAMESPACE();
namespace drlf::coherent {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Aperture::Weight for a vector of offsets (dx, dy) from the aperture centre, in camera spacings.
template <class D, class V>
HWY_INLINE V ApertureWeight(D d, const SpanJob& job, V dx, V dy) {
  if (job.elliptical) {
    const V u = hn::MulAdd(hn::Set(d, job.frame_u[0]), dx, hn::Mul(hn::Set(d, job.frame_u[1]), dy));
    const V v = hn::MulAdd(hn::Set(d, job.frame_v[0]), dx, hn::Mul(hn::Set(d, job.frame_v[1]), dy));
    dx = u;
    dy = v;
  }
  const V h = hn::Set(d, job.half);
  const V nh = hn::Neg(h);
  const auto inside = hn::And(hn::And(dx >= nh, dx < h), hn::And(dy >= nh, dy < h));
  const V one = hn::Set(d, 1.0f);
  V w;
  switch (job.shape) {
    case WeightShape::kBox: w = one; break;
    case WeightShape::kTent: {
      const V inv_h = hn::Set(d, 1.0f / job.half);
      w = hn::Mul(hn::NegMulAdd(hn::Abs(dx), inv_h, one), hn::NegMulAdd(hn::Abs(dy), inv_h, one));
      break;
    }
    case WeightShape::kBilinear:
      w = hn::Mul(hn::Sub(one, hn::Abs(dx)), hn::Sub(one, hn::Abs(dy)));
      break;
    case WeightShape::kGaussian: {
      const V r2 = hn::MulAdd(dx, dx, hn::Mul(dy, dy));
      w = hn::Exp(d, hn::Mul(r2, hn::Set(d, job.neg_inv_two_var)));
      break;
    }
    case WeightShape::kDisc: {
      const V r2 = hn::MulAdd(dx, dx, hn::Mul(dy, dy));
      w = hn::IfThenElseZero(r2 < hn::Mul(h, h), one);
      break;
    }
  }
  // NaN offsets (rays parallel to C) fail every comparison and get no weight.
  return hn::IfThenElseZero(hn::And(inside, w > hn::Zero(d)), w);
}

// ApertureWeight with a half width per lane (SpanOut::half): the job's shape (never kBilinear)
// where hv > 0, the degenerate bilinear kernel (half width 1, never turned) where hv is 0.
template <class D, class V>
HWY_INLINE V ApertureWeightPerPixel(D d, const SpanJob& job, V dx, V dy, V hv) {
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  const auto degenerate = hv == zero;
  if (job.elliptical) {
    const V u = hn::MulAdd(hn::Set(d, job.frame_u[0]), dx, hn::Mul(hn::Set(d, job.frame_u[1]), dy));
    const V v = hn::MulAdd(hn::Set(d, job.frame_v[0]), dx, hn::Mul(hn::Set(d, job.frame_v[1]), dy));
    dx = hn::IfThenElse(degenerate, dx, u);
    dy = hn::IfThenElse(degenerate, dy, v);
  }
  const V h = hn::IfThenElse(degenerate, one, hv);
  const V nh = hn::Neg(h);
  const auto inside = hn::And(hn::And(dx >= nh, dx < h), hn::And(dy >= nh, dy < h));
  const V bilinear = hn::Mul(hn::Sub(one, hn::Abs(dx)), hn::Sub(one, hn::Abs(dy)));
  V w;
  switch (job.shape) {
    case WeightShape::kBox: w = one; break;
    case WeightShape::kBilinear:  // not used with per-pixel sizes
    case WeightShape::kTent: {
      const V inv_h = hn::Div(one, h);
      w = hn::Mul(hn::NegMulAdd(hn::Abs(dx), inv_h, one), hn::NegMulAdd(hn::Abs(dy), inv_h, one));
      break;
    }
    case WeightShape::kGaussian: {
      // sigma = size / 6 = h / 3: -1 / (2 sigma^2) = -4.5 / h^2.
      const V r2 = hn::MulAdd(dx, dx, hn::Mul(dy, dy));
      w = hn::Exp(d, hn::Mul(r2, hn::Div(hn::Set(d, -4.5f), hn::Mul(h, h))));
      break;
    }
    case WeightShape::kDisc: {
      const V r2 = hn::MulAdd(dx, dx, hn::Mul(dy, dy));
      w = hn::IfThenElseZero(r2 < hn::Mul(h, h), one);
      break;
    }
  }
  w = hn::IfThenElse(degenerate, bilinear, w);
  return hn::IfThenElseZero(hn::And(inside, w > zero), w);
}

#if HWY_TARGET == HWY_AVX3_DL
// The 256-entry float table split into byte planes, so that two VBMI byte permutes (vpermi2b,
// 128 entries each) look up one byte of 64 codes at once: an exact table lookup without gathers.
// The tables hold 16 significant bits (image/color.h), so byte 0 of every entry is zero and
// only bytes 1-3 are looked up.
struct BytePlanes {
  const float* lut = nullptr;
  alignas(64) uint8_t plane[3][256];  // bytes 1, 2 and 3 of each entry
};

const BytePlanes& PlanesOf(const float* lut) {
  thread_local BytePlanes cache;
  if (cache.lut != lut) {
    for (int code = 0; code < 256; ++code) {
      uint8_t bytes[4];
      std::memcpy(bytes, &lut[code], 4);
      HWY_ASSERT(bytes[0] == 0);  // a table of color.h: 16 significant bits
      for (int k = 0; k < 3; ++k) cache.plane[k][code] = bytes[k + 1];
    }
    cache.lut = lut;
  }
  return cache;
}

// The unpacks of DecodeOrdered interleave within 128-bit lanes: register r, lane L, position p
// receives byte 16 L + 4 r + p. Codes placed in this order first (a 4x4 transpose of (L, r)) come
// out as consecutive floats.
struct DecodeOrder {
  alignas(64) uint8_t order[64];
  DecodeOrder() {
    for (int L = 0; L < 4; ++L)
      for (int r = 0; r < 4; ++r)
        for (int p = 0; p < 4; ++p)
          order[16 * L + 4 * r + p] = static_cast<uint8_t>(16 * r + 4 * L + p);
  }
};
const DecodeOrder kDecodeOrder;

// The byte planes of one table in registers.
struct DecodeTables {
  __m512i t[3][4];
  __m512i order;
  explicit DecodeTables(const float* lut) {
    const BytePlanes& p = PlanesOf(lut);
    for (int k = 0; k < 3; ++k)
      for (int q = 0; q < 4; ++q) t[k][q] = _mm512_load_si512(p.plane[k] + 64 * q);
    order = _mm512_load_si512(kDecodeOrder.order);
  }
};

// Looks up 64 codes placed in DecodeOrder (byte j holds code order[j]): out[q] holds the floats
// of codes 16 q .. 16 q + 15.
HWY_INLINE void DecodeOrdered(const DecodeTables& d, __m512i idx, __m512i out[4]) {
  const __mmask64 upper = _mm512_movepi8_mask(idx);
  __m512i b[3];
  // Two merge-masked permutes per plane and no blend: the codes >= 128 look up the upper half
  // (vpermi2b keeps the other bytes, which still hold their codes), then the codes < 128 look up
  // the lower half, keeping the upper results (5% fewer cycles than two permutes and a blend).
  for (int k = 0; k < 3; ++k)
    b[k] = _mm512_mask2_permutex2var_epi8(
        d.t[k][0], _mm512_mask2_permutex2var_epi8(d.t[k][2], idx, upper, d.t[k][3]),
        _knot_mask64(upper), d.t[k][1]);
  const __m512i zero = _mm512_setzero_si512();
  const __m512i lo01 = _mm512_unpacklo_epi8(zero, b[0]), hi01 = _mm512_unpackhi_epi8(zero, b[0]);
  const __m512i lo23 = _mm512_unpacklo_epi8(b[1], b[2]), hi23 = _mm512_unpackhi_epi8(b[1], b[2]);
  out[0] = _mm512_unpacklo_epi16(lo01, lo23);
  out[1] = _mm512_unpackhi_epi16(lo01, lo23);
  out[2] = _mm512_unpacklo_epi16(hi01, hi23);
  out[3] = _mm512_unpackhi_epi16(hi01, hi23);
}

template <int S, bool kShared>
HWY_INLINE void DecodeAddRowsMultiS(const DecodeTables& d, const RowSources& rs, int64_t n,
                                    float* HWY_RESTRICT dst0, float* HWY_RESTRICT dst1, bool set0,
                                    int64_t ahead) {
  __m512 a[S], b[S];
  const uint8_t* p[S];
  for (int s = 0; s < S; ++s) {
    a[s] = _mm512_set1_ps(kShared ? rs.w[s] : rs.c0[s]);
    b[s] = _mm512_set1_ps(rs.c1[s]);
    p[s] = rs.src[s];
  }
  const __m512 sa = _mm512_set1_ps(rs.a), sb = _mm512_set1_ps(rs.b);
  // One block of 64 values (codes past n read as 0, which decodes to 0): the accumulators are
  // loaded once and every source is added in order.
  const auto block = [&](int64_t i, __mmask64 live) {
    // Shared: the weighted sum of the sources first, then the two rows (fewer live registers).
    __m512 u[4], v[4], e[4];
    for (int q = 0; q < 4; ++q) {
      if (kShared) {
        e[q] = _mm512_setzero_ps();
      } else {
        u[q] = set0 ? _mm512_setzero_ps() : _mm512_loadu_ps(dst0 + i + 16 * q);
        v[q] = _mm512_loadu_ps(dst1 + i + 16 * q);
      }
    }
    for (int s = 0; s < S; ++s) {
      __m512i f[4];
      // A plain load in the full blocks (the masked form is ~10% slower here).
      const __m512i raw = live == ~__mmask64{0} ? _mm512_loadu_si512(p[s] + i)
                                                : _mm512_maskz_loadu_epi8(live, p[s] + i);
      DecodeOrdered(d, _mm512_permutexvar_epi8(d.order, raw), f);
      for (int q = 0; q < 4; ++q) {
        const __m512 x = _mm512_castsi512_ps(f[q]);
        if (kShared) {
          e[q] = _mm512_fmadd_ps(a[s], x, e[q]);
        } else {
          u[q] = _mm512_fmadd_ps(a[s], x, u[q]);
          v[q] = _mm512_fmadd_ps(b[s], x, v[q]);
        }
      }
    }
    for (int q = 0; q < 4; ++q) {
      if (kShared) {
        const __m512 u0 = set0 ? _mm512_setzero_ps() : _mm512_loadu_ps(dst0 + i + 16 * q);
        u[q] = _mm512_fmadd_ps(sa, e[q], u0);
        v[q] = _mm512_fmadd_ps(sb, e[q], _mm512_loadu_ps(dst1 + i + 16 * q));
      }
      _mm512_storeu_ps(dst0 + i + 16 * q, u[q]);
      _mm512_storeu_ps(dst1 + i + 16 * q, v[q]);
    }
  };
  int64_t i = 0;
  for (; i + 64 <= n; i += 64) {
    if (ahead)
      for (int s = 0; s < S; ++s)
        _mm_prefetch(reinterpret_cast<const char*>(p[s] + i + ahead), _MM_HINT_T0);
    block(i, ~__mmask64{0});
  }
  if (i < n) block(i, _bzhi_u64(~uint64_t{0}, static_cast<unsigned>(n - i)));
}

template <bool kShared>
void DecodeAddRowsMultiT(const DecodeTables& d, const RowSources& rs, int64_t n, float* dst0,
                         float* dst1, bool set0, int64_t ahead) {
  static_assert(kMaxSources == 12, "one case per source count");
  switch (rs.count) {
    case 1: DecodeAddRowsMultiS<1, kShared>(d, rs, n, dst0, dst1, set0, ahead); break;
    case 2: DecodeAddRowsMultiS<2, kShared>(d, rs, n, dst0, dst1, set0, ahead); break;
    case 3: DecodeAddRowsMultiS<3, kShared>(d, rs, n, dst0, dst1, set0, ahead); break;
    case 4: DecodeAddRowsMultiS<4, kShared>(d, rs, n, dst0, dst1, set0, ahead); break;
    case 5: DecodeAddRowsMultiS<5, kShared>(d, rs, n, dst0, dst1, set0, ahead); break;
    case 6: DecodeAddRowsMultiS<6, kShared>(d, rs, n, dst0, dst1, set0, ahead); break;
    case 7: DecodeAddRowsMultiS<7, kShared>(d, rs, n, dst0, dst1, set0, ahead); break;
    case 8: DecodeAddRowsMultiS<8, kShared>(d, rs, n, dst0, dst1, set0, ahead); break;
    case 9: DecodeAddRowsMultiS<9, kShared>(d, rs, n, dst0, dst1, set0, ahead); break;
    case 10: DecodeAddRowsMultiS<10, kShared>(d, rs, n, dst0, dst1, set0, ahead); break;
    case 11: DecodeAddRowsMultiS<11, kShared>(d, rs, n, dst0, dst1, set0, ahead); break;
    default: DecodeAddRowsMultiS<12, kShared>(d, rs, n, dst0, dst1, set0, ahead); break;
  }
}

void DecodeAddRowsMulti(const RowSources& rs, int64_t n, const float* HWY_RESTRICT lut, float* dst0,
                        float* dst1, bool set0, int64_t ahead) {
  const DecodeTables d(lut);
  if (rs.shared) {
    DecodeAddRowsMultiT<true>(d, rs, n, dst0, dst1, set0, ahead);
  } else {
    DecodeAddRowsMultiT<false>(d, rs, n, dst0, dst1, set0, ahead);
  }
}

void DecodeAddRow(const uint8_t* HWY_RESTRICT src, int64_t n, const float* HWY_RESTRICT lut,
                  float coeff, float* HWY_RESTRICT dst) {
  const DecodeTables d(lut);
  const __m512 c = _mm512_set1_ps(coeff);
  for (int64_t i = 0; i < n; i += 64) {
    // Masked past n: those codes read as 0 and those floats are neither read nor written.
    const __mmask64 live =
        n - i >= 64 ? ~__mmask64{0} : _bzhi_u64(~uint64_t{0}, static_cast<unsigned>(n - i));
    __m512i f[4];
    DecodeOrdered(d, _mm512_permutexvar_epi8(d.order, _mm512_maskz_loadu_epi8(live, src + i)), f);
    for (int q = 0; q < 4; ++q) {
      const __mmask16 m = static_cast<__mmask16>(live >> (16 * q));
      float* p = dst + i + 16 * q;
      _mm512_mask_storeu_ps(
          p, m, _mm512_fmadd_ps(c, _mm512_castsi512_ps(f[q]), _mm512_maskz_loadu_ps(m, p)));
    }
  }
}

// Bilinear samples of 16 pixels without gathers, when their top-left pixels lie in two adjacent
// rows and within 20 columns: then three 64-byte loads (rows y, y + 1, y + 2 from the leftmost
// column) hold every byte needed, and byte permutes pick the 12 codes per pixel, placed for
// DecodeOrdered. Byte index of pixel i's top-left red code in the pair (row y, row y + 1):
// 3 (x_i - x_min) + 64 (y_i - y_min) < 128.
struct WindowConstants {
  alignas(64) uint8_t offset[3][64];  // per vector: channel offsets of its four 16-code groups
  uint64_t second_pair = 0;           // vector 1: bytes taken from (row y + 1, row y + 2)
  WindowConstants() {
    // Vector 0: top R0 G0 B0 R1; vector 1: top G1 B1, bottom R0 G0; vector 2: bottom B0 R1 G1 B1
    // (0 = the top-left pixel, 1 = its right neighbour, 3 bytes on).
    const int groups[3][4] = {{0, 1, 2, 3}, {4, 5, 0, 1}, {2, 3, 4, 5}};
    for (int v = 0; v < 3; ++v)
      for (int j = 0; j < 64; ++j)
        offset[v][j] = static_cast<uint8_t>(groups[v][kDecodeOrder.order[j] / 16]);
    for (int j = 0; j < 64; ++j)
      if (kDecodeOrder.order[j] / 16 >= 2) second_pair |= uint64_t{1} << j;
  }
};
const WindowConstants kWindow;

// 64 bytes of the view from byte offset off, bytes past its end read as zero.
HWY_INLINE __m512i LoadWindow(const uint8_t* pixels, int64_t size, int64_t off) {
  const int64_t avail = size - off;
  if (avail >= 64) return _mm512_loadu_si512(pixels + off);
  return _mm512_maskz_loadu_epi8(_bzhi_u64(~uint64_t{0}, static_cast<unsigned>(avail)),
                                 pixels + off);
}

// Tries the window sampling for the active lanes; out: top-left, top-right, bottom-left,
// bottom-right linear R, then G, then B (out[4 c + corner]).
HWY_INLINE bool SampleWindow(const SpanJob& job, const DecodeTables& d, __mmask16 active,
                             __m512i ix0, __m512i iy0, __m512 out[12]) {
  const int minx = _mm512_mask_reduce_min_epi32(active, ix0);
  const int maxx = _mm512_mask_reduce_max_epi32(active, ix0);
  const int miny = _mm512_mask_reduce_min_epi32(active, iy0);
  const int maxy = _mm512_mask_reduce_max_epi32(active, iy0);
  if (maxy - miny > 1 || maxx - minx > 19) return false;
  const __m512i dx = _mm512_sub_epi32(_mm512_mask_mov_epi32(_mm512_set1_epi32(minx), active, ix0),
                                      _mm512_set1_epi32(minx));
  const __m512i dy = _mm512_sub_epi32(_mm512_mask_mov_epi32(_mm512_set1_epi32(miny), active, iy0),
                                      _mm512_set1_epi32(miny));
  const __m512i base =
      _mm512_add_epi32(_mm512_add_epi32(dx, _mm512_slli_epi32(dx, 1)), _mm512_slli_epi32(dy, 6));
  const __m512i bb =
      _mm512_permutexvar_epi8(d.order, _mm512_broadcast_i32x4(_mm512_cvtepi32_epi8(base)));
  const int64_t row_bytes = static_cast<int64_t>(job.width) * job.channels;
  const int64_t col = static_cast<int64_t>(minx) * job.channels;
  const int rb = std::min(miny + 1, job.height - 1), rc = std::min(miny + 2, job.height - 1);
  const __m512i A = LoadWindow(job.pixels, job.size_bytes, miny * row_bytes + col);
  const __m512i B = LoadWindow(job.pixels, job.size_bytes, rb * row_bytes + col);
  const __m512i C = LoadWindow(job.pixels, job.size_bytes, rc * row_bytes + col);
  const __m512i i0 = _mm512_add_epi8(bb, _mm512_load_si512(kWindow.offset[0]));
  const __m512i i1 = _mm512_add_epi8(bb, _mm512_load_si512(kWindow.offset[1]));
  const __m512i i2 = _mm512_add_epi8(bb, _mm512_load_si512(kWindow.offset[2]));
  __m512i f[12];
  DecodeOrdered(d, _mm512_permutex2var_epi8(A, i0, B), f);
  DecodeOrdered(d,
                _mm512_mask_blend_epi8(kWindow.second_pair, _mm512_permutex2var_epi8(A, i1, B),
                                       _mm512_permutex2var_epi8(B, i1, C)),
                f + 4);
  DecodeOrdered(d, _mm512_permutex2var_epi8(B, i2, C), f + 8);
  // f: tR0 tG0 tB0 tR1 | tG1 tB1 bR0 bG0 | bB0 bR1 bG1 bB1.
  const int where[12] = {0, 3, 6, 9, 1, 4, 7, 10, 2, 5, 8, 11};
  for (int k = 0; k < 12; ++k) out[k] = _mm512_castsi512_ps(f[where[k]]);
  return true;
}
#else
void DecodeAddRow(const uint8_t* HWY_RESTRICT src, int64_t n, const float* HWY_RESTRICT lut,
                  float coeff, float* HWY_RESTRICT dst) {
  const hn::ScalableTag<float> df;
  const hn::RebindToSigned<decltype(df)> di;
  const hn::Rebind<uint8_t, decltype(di)> d8;
  const int64_t N = static_cast<int64_t>(hn::Lanes(df));
  const auto c = hn::Set(df, coeff);
  int64_t i = 0;
  for (; i + N <= n; i += N) {
    const auto idx = hn::BitCast(
        di, hn::PromoteTo(hn::RebindToUnsigned<decltype(di)>(), hn::LoadU(d8, src + i)));
    hn::StoreU(hn::MulAdd(c, hn::GatherIndex(df, lut, idx), hn::LoadU(df, dst + i)), df, dst + i);
  }
  for (; i < n; ++i) dst[i] = std::fma(coeff, lut[src[i]], dst[i]);
}
void DecodeAddRowsMulti(const RowSources& rs, int64_t n, const float* HWY_RESTRICT lut,
                        float* HWY_RESTRICT dst0, float* HWY_RESTRICT dst1, bool set0,
                        int64_t ahead) {
  const hn::ScalableTag<float> df;
  const hn::RebindToSigned<decltype(df)> di;
  const hn::Rebind<uint8_t, decltype(di)> d8;
  const int64_t N = static_cast<int64_t>(hn::Lanes(df));
  const int m = rs.count;
  int64_t i = 0;
  for (; i + N <= n; i += N) {
    if (ahead && i % 64 == 0)
      for (int s = 0; s < m; ++s) __builtin_prefetch(rs.src[s] + i + ahead);
    auto x = set0 ? hn::Zero(df) : hn::LoadU(df, dst0 + i), y = hn::LoadU(df, dst1 + i);
    auto e = hn::Zero(df);
    for (int s = 0; s < m; ++s) {
      const auto idx = hn::BitCast(
          di, hn::PromoteTo(hn::RebindToUnsigned<decltype(di)>(), hn::LoadU(d8, rs.src[s] + i)));
      const auto v = hn::GatherIndex(df, lut, idx);
      if (rs.shared) {
        e = hn::MulAdd(hn::Set(df, rs.w[s]), v, e);
      } else {
        x = hn::MulAdd(hn::Set(df, rs.c0[s]), v, x);
        y = hn::MulAdd(hn::Set(df, rs.c1[s]), v, y);
      }
    }
    if (rs.shared) {
      x = hn::MulAdd(hn::Set(df, rs.a), e, x);
      y = hn::MulAdd(hn::Set(df, rs.b), e, y);
    }
    hn::StoreU(x, df, dst0 + i);
    hn::StoreU(y, df, dst1 + i);
  }
  for (; i < n; ++i) {
    float x = set0 ? 0.0f : dst0[i], y = dst1[i], e = 0.0f;
    for (int s = 0; s < m; ++s) {
      const float v = lut[rs.src[s][i]];
      if (rs.shared) {
        e = std::fma(rs.w[s], v, e);
      } else {
        x = std::fma(rs.c0[s], v, x);
        y = std::fma(rs.c1[s], v, y);
      }
    }
    if (rs.shared) {
      x = std::fma(rs.a, e, x);
      y = std::fma(rs.b, e, y);
    }
    dst0[i] = x;
    dst1[i] = y;
  }
}
#endif

void StSpan(const float* HWY_RESTRICT S, int y, int x0, int x1, float* HWY_RESTRICT s,
            float* HWY_RESTRICT t) {
  const hn::ScalableTag<float> df;
  const int N = static_cast<int>(hn::Lanes(df));
  const float fy = static_cast<float>(y);
  const auto sx0 = hn::Set(df, S[0]), sy0 = hn::Set(df, S[3]), sz0 = hn::Set(df, S[6]);
  const auto sx1 = hn::Set(df, S[1] * fy + S[2]), sy1 = hn::Set(df, S[4] * fy + S[5]);
  const auto sz1 = hn::Set(df, S[7] * fy + S[8]);
  const auto iota = hn::Iota(df, 0.0f);
  for (int x = x0; x < x1; x += N) {
    const auto xv = hn::Add(iota, hn::Set(df, static_cast<float>(x)));
    const auto inv = hn::Div(hn::Set(df, 1.0f), hn::MulAdd(sz0, xv, sz1));
    hn::StoreU(hn::Mul(hn::MulAdd(sx0, xv, sx1), inv), df, s + (x - x0));
    hn::StoreU(hn::Mul(hn::MulAdd(sy0, xv, sy1), inv), df, t + (x - x0));
  }
}

void AccumulateBlock(const SpanJob& job, int x0, int x1, int y0, int y1, const SpanOut& block,
                     int64_t pitch) {
  const hn::ScalableTag<float> df;
  const hn::RebindToSigned<decltype(df)> di;
  const hn::RebindToUnsigned<decltype(df)> du;
  const int N = static_cast<int>(hn::Lanes(df));
  const auto hx0 = hn::Set(df, job.H[0]), hy0 = hn::Set(df, job.H[3]), hz0 = hn::Set(df, job.H[6]);
  const auto sx0 = hn::Set(df, job.S[0]), sy0 = hn::Set(df, job.S[3]), sz0 = hn::Set(df, job.S[6]);
  const auto ex = hn::Set(df, job.E[0]), ey = hn::Set(df, job.E[1]), ez = hn::Set(df, job.E[2]);
  const auto cam_s = hn::Set(df, job.cam_s), cam_t = hn::Set(df, job.cam_t);
  const auto zero = hn::Zero(df), half = hn::Set(df, 0.5f);
  const auto wmax = hn::Set(df, static_cast<float>(job.width - 1));
  const auto hmax = hn::Set(df, static_cast<float>(job.height - 1));
  const auto wlim = hn::Set(df, job.width - 0.5f), hlim = hn::Set(df, job.height - 0.5f);
  const auto iwmax = hn::Set(di, job.width - 1), ihmax = hn::Set(di, job.height - 1);
  const auto ione = hn::Set(di, 1);
  const auto stride = hn::Set(di, job.width * job.channels);
  const auto chans = hn::Set(di, job.channels);
  const auto last_word = hn::Set(di, static_cast<int32_t>(job.size_bytes - 4));
  const auto byte_mask = hn::Set(du, 0xFFu);
  const auto* words = reinterpret_cast<const int32_t*>(job.pixels);
  const auto iota = hn::Iota(df, 0.0f);
  const auto limit = hn::Set(df, static_cast<float>(x1));
  const bool add_norm = job.accumulate_norm && block.norm;
#if HWY_TARGET == HWY_AVX3_DL
  std::optional<DecodeTables> tables;
  if (job.pixels) tables.emplace(job.lut);
#endif

  // Adds wc times the linear RGB of the pixels at byte offsets off to (r, g, b): one 32-bit
  // gather reads R, G, B (and one more byte); offsets are capped so the last pixel's read stays
  // inside the view.
  const auto corner = [&](const auto off, const auto wc, auto& r, auto& g, auto& b) {
    const auto capped = hn::Min(off, last_word);
    const auto shift = hn::BitCast(du, hn::ShiftLeft<3>(hn::Sub(off, capped)));
    const auto word = hn::BitCast(du, hn::GatherOffset(di, words, capped)) >> shift;
    const auto cr = hn::BitCast(di, hn::And(word, byte_mask));
    const auto cg = hn::BitCast(di, hn::And(hn::ShiftRight<8>(word), byte_mask));
    const auto cb = hn::BitCast(di, hn::And(hn::ShiftRight<16>(word), byte_mask));
    r = hn::MulAdd(wc, hn::GatherIndex(df, job.lut, cr), r);
    g = hn::MulAdd(wc, hn::GatherIndex(df, job.lut, cg), g);
    b = hn::MulAdd(wc, hn::GatherIndex(df, job.lut, cb), b);
  };

  for (int y = y0; y < y1; ++y) {
    const float fy = static_cast<float>(y);
    const auto row = [&](const float* M, int r) {
      return hn::Set(df, M[3 * r + 1] * fy + M[3 * r + 2]);
    };
    const auto hx1 = row(job.H, 0), hy1 = row(job.H, 1), hz1 = row(job.H, 2);
    const auto sx1 = row(job.S, 0), sy1 = row(job.S, 1), sz1 = row(job.S, 2);
    const int64_t o = (y - y0) * pitch;
    SpanOut out = block;
    for (float** p : {&out.r, &out.g, &out.b, &out.used, &out.norm})
      if (*p) *p += o;  // a job without an output keeps its null pointer (no offset on null)
    if (out.s) {
      out.s += o;
      out.t += o;
    }
    if (out.q) out.q += o;
    if (out.half) out.half += o;
    for (int x = x0; x < x1; x += N) {
      const auto xv = hn::Add(iota, hn::Set(df, static_cast<float>(x)));
      const auto in_span = xv < limit;
      const int i = x - x0;
      auto w = hn::Set(df, job.weight);
      if (!job.constant_weight) {
        // st of the ray through the pixel, from the homography of C into the desired image.
        decltype(w) s, t;
        if (out.s) {
          s = hn::LoadU(df, out.s + i);
          t = hn::LoadU(df, out.t + i);
        } else {
          const auto sz = hn::MulAdd(sz0, xv, sz1);
          const auto inv = hn::Div(hn::Set(df, 1.0f), sz);
          s = hn::Mul(hn::MulAdd(sx0, xv, sx1), inv);
          t = hn::Mul(hn::MulAdd(sy0, xv, sy1), inv);
        }
        w = out.half ? ApertureWeightPerPixel(df, job, hn::Sub(cam_s, s), hn::Sub(cam_t, t),
                                              hn::LoadU(df, out.half + i))
                     : ApertureWeight(df, job, hn::Sub(cam_s, s), hn::Sub(cam_t, t));
      }
      w = hn::IfThenElseZero(in_span, w);
      if (add_norm) hn::StoreU(hn::Add(hn::LoadU(df, out.norm + i), w), df, out.norm + i);
      if (!job.pixels || hn::AllTrue(df, w == zero)) continue;

      // Camera pixel of the focal point seen through the desired pixel (Section 7.3's M(C->D)).
      auto hx = hn::MulAdd(hx0, xv, hx1), hy = hn::MulAdd(hy0, xv, hy1);
      auto hz = hn::MulAdd(hz0, xv, hz1);
      if (out.q) {
        // A focal point per pixel: + q E (NaN where the ray has none: no sample).
        const auto q = hn::LoadU(df, out.q + i);
        hx = hn::MulAdd(q, ex, hx);
        hy = hn::MulAdd(q, ey, hy);
        hz = hn::MulAdd(q, ez, hz);
      }
      const auto inv = hn::Div(hn::Set(df, 1.0f), hz);
      auto u = hn::Mul(hx, inv);
      auto v = hn::Mul(hy, inv);
      // Image::Contains: samples off the view carry no weight.
      const auto on =
          hn::And(hn::And(u >= hn::Neg(half), u <= wlim), hn::And(v >= hn::Neg(half), v <= hlim));
      w = hn::IfThenElseZero(on, w);
      if (hn::AllTrue(df, w == zero)) continue;
      u = hn::IfThenElseZero(on, u);
      v = hn::IfThenElseZero(on, v);
      // Image::Bilerp: clamp to the pixel centres, repeat the edge within the outer half pixel.
      const auto cx = hn::Min(hn::Max(u, zero), wmax), cy = hn::Min(hn::Max(v, zero), hmax);
      const auto ix0 = hn::Min(hn::ConvertTo(di, cx), iwmax);
      const auto iy0 = hn::Min(hn::ConvertTo(di, cy), ihmax);
      const auto fx = hn::Sub(cx, hn::ConvertTo(df, ix0));
      const auto fy_v = hn::Sub(cy, hn::ConvertTo(df, iy0));
      const auto one = hn::Set(df, 1.0f);
      const auto gx = hn::Sub(one, fx), gy = hn::Sub(one, fy_v);
      const auto w00 = hn::Mul(w, hn::Mul(gx, gy)), w01 = hn::Mul(w, hn::Mul(fx, gy));
      const auto w10 = hn::Mul(w, hn::Mul(gx, fy_v)), w11 = hn::Mul(w, hn::Mul(fx, fy_v));
      auto r = zero, g = zero, b = zero;
      bool sampled = false;
#if HWY_TARGET == HWY_AVX3_DL
      // A right or lower neighbour clamped at the view's edge has weight zero (fx or fy is 0), so
      // the window may read the next pixel there instead.
      __m512 c[12];
      if (job.channels == 3 && SampleWindow(job, *tables, (w != zero).raw, ix0.raw, iy0.raw, c)) {
        auto ch = [&](int k) { return decltype(r){c[k]}; };
        r = hn::MulAdd(w11, ch(3),
                       hn::MulAdd(w10, ch(2), hn::MulAdd(w01, ch(1), hn::Mul(w00, ch(0)))));
        g = hn::MulAdd(w11, ch(7),
                       hn::MulAdd(w10, ch(6), hn::MulAdd(w01, ch(5), hn::Mul(w00, ch(4)))));
        b = hn::MulAdd(w11, ch(11),
                       hn::MulAdd(w10, ch(10), hn::MulAdd(w01, ch(9), hn::Mul(w00, ch(8)))));
        sampled = true;
      }
#endif
      if (!sampled) {
        const auto ix1 = hn::Min(hn::Add(ix0, ione), iwmax);
        const auto iy1 = hn::Min(hn::Add(iy0, ione), ihmax);
        const auto row0 = hn::Mul(iy0, stride), row1 = hn::Mul(iy1, stride);
        const auto col0 = hn::Mul(ix0, chans), col1 = hn::Mul(ix1, chans);
        corner(hn::Add(row0, col0), w00, r, g, b);
        corner(hn::Add(row0, col1), w01, r, g, b);
        corner(hn::Add(row1, col0), w10, r, g, b);
        corner(hn::Add(row1, col1), w11, r, g, b);
      }
      hn::StoreU(hn::Add(hn::LoadU(df, out.r + i), r), df, out.r + i);
      hn::StoreU(hn::Add(hn::LoadU(df, out.g + i), g), df, out.g + i);
      hn::StoreU(hn::Add(hn::LoadU(df, out.b + i), b), df, out.b + i);
      hn::StoreU(hn::Add(hn::LoadU(df, out.used + i), w), df, out.used + i);
    }
  }
}

void ResampleRow(const float* HWY_RESTRICT src, const int32_t* HWY_RESTRICT idx0,
                 const int32_t* HWY_RESTRICT idx1, const float* HWY_RESTRICT f, int64_t n,
                 float* HWY_RESTRICT dst) {
  const hn::ScalableTag<float> df;
  const hn::RebindToSigned<decltype(df)> di;
  const int64_t N = static_cast<int64_t>(hn::Lanes(df));
  int64_t j = 0;
  for (; j + N <= n; j += N) {
    const auto i0 = hn::LoadU(di, idx0 + j), i1 = hn::LoadU(di, idx1 + j);
    // The taps of N consecutive values (at most a few pixels, fewer source pixels when the row is
    // upsampled) mostly lie within N values of the first pixel's: one load and two in-register
    // lookups then replace two gathers. Value j is channel j % 3 (interleaved RGB), so the
    // smallest tap is the first pixel's channel 0 (the next pixel may share its source pixel) and
    // the largest is among the last three values (one per channel).
    const int32_t base = idx0[j] - static_cast<int32_t>(j % 3);
    const int32_t top =
        N >= 4 ? std::max({idx1[j + N - 1], idx1[j + N - 2], idx1[j + N - 3]}) : INT32_MAX;
    hn::Vec<decltype(df)> p, q;
    if (top - base < N) {
      const auto window = hn::LoadU(df, src + base);
      const auto b = hn::Set(di, base);
      p = hn::TableLookupLanes(window, hn::IndicesFromVec(df, hn::Sub(i0, b)));
      q = hn::TableLookupLanes(window, hn::IndicesFromVec(df, hn::Sub(i1, b)));
    } else {
      p = hn::GatherIndex(df, src, i0);
      q = hn::GatherIndex(df, src, i1);
    }
    // e p + f q, as the scalar form computes it: (1 - f) p + f q.
    const auto fv = hn::LoadU(df, f + j);
    const auto e = hn::Sub(hn::Set(df, 1.0f), fv);
    hn::StoreU(hn::MulAdd(fv, q, hn::Mul(e, p)), df, dst + j);
  }
  for (; j < n; ++j) dst[j] = (1 - f[j]) * src[idx0[j]] + f[j] * src[idx1[j]];
}

void AddLerp(const float* HWY_RESTRICT A, const float* HWY_RESTRICT B, int64_t n, float a, float b,
             float* HWY_RESTRICT acc) {
  const hn::ScalableTag<float> df;
  const int64_t N = static_cast<int64_t>(hn::Lanes(df));
  const auto va = hn::Set(df, a), vb = hn::Set(df, b);
  int64_t j = 0;
  for (; j + N <= n; j += N) {
    const auto s = hn::MulAdd(va, hn::LoadU(df, A + j), hn::LoadU(df, acc + j));
    hn::StoreU(hn::MulAdd(vb, hn::LoadU(df, B + j), s), df, acc + j);
  }
  for (; j < n; ++j) acc[j] += a * A[j] + b * B[j];
}

void FinishRow(const float* HWY_RESTRICT acc, int64_t planar_stride, const float* HWY_RESTRICT used,
               const float* HWY_RESTRICT norm, float norm_const, bool renormalize, int n,
               float* HWY_RESTRICT rgb, float* HWY_RESTRICT weight) {
  const hn::ScalableTag<float> df;
  const int N = static_cast<int>(hn::Lanes(df));
  const auto tiny = hn::Set(df, 1e-7f), zero = hn::Zero(df);
  int i = 0;
  for (; i + N <= n; i += N) {
    const auto u = hn::LoadU(df, used + i);
    const auto nv = norm ? hn::LoadU(df, norm + i) : hn::Set(df, norm_const);
    // Sums of positive weights: anything at rounding level of zero is no sample.
    const auto ok = hn::And(nv > zero, u > hn::Mul(tiny, nv));
    const auto divisor = hn::IfThenElse(ok, renormalize ? u : nv, hn::Set(df, 1.0f));
    auto r = zero, g = zero, b = zero;
    if (planar_stride == 0) {
      hn::LoadInterleaved3(df, acc + 3 * i, r, g, b);
    } else {
      r = hn::LoadU(df, acc + i);
      g = hn::LoadU(df, acc + planar_stride + i);
      b = hn::LoadU(df, acc + 2 * planar_stride + i);
    }
    hn::StoreInterleaved3(hn::IfThenElseZero(ok, hn::Div(r, divisor)),
                          hn::IfThenElseZero(ok, hn::Div(g, divisor)),
                          hn::IfThenElseZero(ok, hn::Div(b, divisor)), df, rgb + 3 * i);
    hn::StoreU(hn::IfThenElseZero(ok, hn::Div(u, hn::IfThenElse(ok, nv, hn::Set(df, 1.0f)))), df,
               weight + i);
  }
  for (; i < n; ++i) {
    const float u = used[i], nv = norm ? norm[i] : norm_const;
    const bool ok = nv > 0 && u > 1e-7f * nv;
    const float divisor = renormalize ? u : nv;
    for (int c = 0; c < 3; ++c) {
      const float a = planar_stride == 0 ? acc[3 * i + c] : acc[c * planar_stride + i];
      rgb[3 * i + c] = ok ? a / divisor : 0.0f;
    }
    weight[i] = ok ? u / nv : 0.0f;
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace drlf::coherent
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace drlf::coherent {

HWY_EXPORT(AccumulateBlock);
HWY_EXPORT(StSpan);
HWY_EXPORT(AddLerp);
HWY_EXPORT(ResampleRow);
HWY_EXPORT(DecodeAddRow);
HWY_EXPORT(DecodeAddRowsMulti);
HWY_EXPORT(FinishRow);

void AccumulateBlock(const SpanJob& job, int x0, int x1, int y0, int y1, const SpanOut& out,
                     int64_t pitch) {
  HWY_DYNAMIC_DISPATCH(AccumulateBlock)(job, x0, x1, y0, y1, out, pitch);
}

void StSpan(const float* S, int y, int x0, int x1, float* s, float* t) {
  HWY_DYNAMIC_DISPATCH(StSpan)(S, y, x0, x1, s, t);
}

void AddLerp(const float* A, const float* B, int64_t n, float a, float b, float* acc) {
  HWY_DYNAMIC_DISPATCH(AddLerp)(A, B, n, a, b, acc);
}

void ResampleRow(const float* src, const int32_t* idx0, const int32_t* idx1, const float* f,
                 int64_t n, float* dst) {
  HWY_DYNAMIC_DISPATCH(ResampleRow)(src, idx0, idx1, f, n, dst);
}

void DecodeAddRow(const uint8_t* src, int64_t n, const float* lut, float coeff, float* dst) {
  HWY_DYNAMIC_DISPATCH(DecodeAddRow)(src, n, lut, coeff, dst);
}

void DecodeAddRowsMulti(const RowSources& rs, int64_t n, const float* lut, float* dst0, float* dst1,
                        bool set0, int64_t ahead) {
  HWY_DYNAMIC_DISPATCH(DecodeAddRowsMulti)(rs, n, lut, dst0, dst1, set0, ahead);
}

void FinishRow(const float* acc, int64_t planar_stride, const float* used, const float* norm,
               float norm_const, bool renormalize, int n, float* rgb, float* weight) {
  HWY_DYNAMIC_DISPATCH(FinishRow)
  (acc, planar_stride, used, norm, norm_const, renormalize, n, rgb, weight);
}

}  // namespace drlf::coherent
#endif  // HWY_ONCE
