#include "drlf/capture/demosaic.h"

#include <libraw/libraw.h>
#include <algorithm>
#include <array>
#include <cctype>

#include <memory>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "drlf/util/error.h"
#include "drlf/util/parallel.h"

namespace drlf {
namespace {

void RequireMosaic(const Image& m) {
  if (m.empty() || m.channels() != 1 || m.format() != PixelFormat::kF32)
    ThrowInvalidArgument("Demosaic: expected a one-channel float mosaic");
  if (m.width() < 2 || m.height() < 2) ThrowInvalidArgument("Demosaic: mosaic smaller than 2x2");
}

// Reflect-101 index: keeps the parity of the index, so the Bayer colour of a mirrored pixel is
// the colour the missing one would have had.
int Reflect(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * (n - 1) - i;
  return i;
}

Image DemosaicTwoByTwo(const Image& m, BayerPattern p) {
  Image out = MakeRgbImage(m.width(), m.height());
  ParallelFor(0, m.height(), [&](int64_t y64) {
    const int y = static_cast<int>(y64);
    const int y0 = std::min(y, m.height() - 2);
    for (int x = 0; x < m.width(); ++x) {
      const int x0 = std::min(x, m.width() - 2);
      float sum[3] = {0, 0, 0};
      int count[3] = {0, 0, 0};
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const int c = BayerColorAt(p, x0 + dx, y0 + dy);
          sum[c] += m.at(x0 + dx, y0 + dy, 0);
          ++count[c];
        }
      for (int c = 0; c < 3; ++c) out.at(x, y, c) = sum[c] / count[c];
    }
  });
  return out;
}

// OpenCV names a layout by the second row's second and third pixels, so RGGB is "BG"; its
// "2RGB" codes follow the same naming with R and B swapped relative to the pattern name, which
// the test with constant colours pins down.
int OpenCvBayerCode(BayerPattern p) {
  switch (p) {
    case BayerPattern::kRGGB: return cv::COLOR_BayerBG2BGR;
    case BayerPattern::kBGGR: return cv::COLOR_BayerRG2BGR;
    case BayerPattern::kGRBG: return cv::COLOR_BayerGB2BGR;
    case BayerPattern::kGBRG: return cv::COLOR_BayerGR2BGR;
  }
  return cv::COLOR_BayerBG2BGR;
}

// cv::demosaicing with the given conversion code (bilinear or edge-aware).
Image DemosaicOpenCv(const Image& m, int code) {
  // cv::demosaicing takes 8- or 16-bit input: 16-bit codes over a headroom range keep values
  // above 1 (after flat-fielding) and resolve 1/16384 of full scale.
  float hi = 1.0f;
  for (size_t i = 0; i < m.num_values(); ++i) hi = std::max(hi, m.data<float>()[i]);
  const double scale = 65535.0 / hi;
  cv::Mat in(m.height(), m.width(), CV_16UC1);
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x)
      in.at<uint16_t>(y, x) = cv::saturate_cast<uint16_t>(std::max(0.0f, m.at(x, y, 0)) * scale);
  cv::Mat bgr;
  cv::demosaicing(in, bgr, code);
  Image out = MakeRgbImage(m.width(), m.height());
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      const cv::Vec3w v = bgr.at<cv::Vec3w>(y, x);
      for (int c = 0; c < 3; ++c) out.at(x, y, c) = static_cast<float>(v[2 - c] / scale);
    }
  return out;
}

Image DemosaicBilinear(const Image& m, BayerPattern p) {
  return DemosaicOpenCv(m, OpenCvBayerCode(p));
}

// The edge-aware codes follow the bilinear ones' naming.
Image DemosaicEdgeAware(const Image& m, BayerPattern p) {
  int code = cv::COLOR_BayerBG2BGR_EA;
  switch (p) {
    case BayerPattern::kRGGB: code = cv::COLOR_BayerBG2BGR_EA; break;
    case BayerPattern::kBGGR: code = cv::COLOR_BayerRG2BGR_EA; break;
    case BayerPattern::kGRBG: code = cv::COLOR_BayerGB2BGR_EA; break;
    case BayerPattern::kGBRG: code = cv::COLOR_BayerGR2BGR_EA; break;
  }
  return DemosaicOpenCv(m, code);
}

// Malvar, He, Cutler, "High-quality linear interpolation for demosaicing of Bayer-patterned
// color images", ICASSP 2004: the 5x5 filters of their Fig. 2, in eighths.
struct Kernel {
  float w[5][5];
};
constexpr Kernel kGAtRB = {
    {{0, 0, -1, 0, 0}, {0, 0, 2, 0, 0}, {-1, 2, 4, 2, -1}, {0, 0, 2, 0, 0}, {0, 0, -1, 0, 0}}};
// The other colour at a green pixel whose same-row neighbours have that colour.
constexpr Kernel kAtGRow = {{{0, 0, 0.5f, 0, 0},
                             {0, -1, 0, -1, 0},
                             {-1, 4, 5, 4, -1},
                             {0, -1, 0, -1, 0},
                             {0, 0, 0.5f, 0, 0}}};
// ... whose same-column neighbours have it.
constexpr Kernel kAtGCol = {{{0, 0, -1, 0, 0},
                             {0, -1, 4, -1, 0},
                             {0.5f, 0, 5, 0, 0.5f},
                             {0, -1, 4, -1, 0},
                             {0, 0, -1, 0, 0}}};
// R at B and B at R.
constexpr Kernel kRAtB = {{{0, 0, -1.5f, 0, 0},
                           {0, 2, 0, 2, 0},
                           {-1.5f, 0, 6, 0, -1.5f},
                           {0, 2, 0, 2, 0},
                           {0, 0, -1.5f, 0, 0}}};

Image DemosaicMalvar(const Image& m, BayerPattern p) {
  const int w = m.width(), h = m.height();
  Image out = MakeRgbImage(w, h);
  ParallelFor(0, h, [&](int64_t y64) {
    const int y = static_cast<int>(y64);
    int rows[5], cols[5];
    for (int k = 0; k < 5; ++k) rows[k] = Reflect(y + k - 2, h);
    for (int x = 0; x < w; ++x) {
      for (int k = 0; k < 5; ++k) cols[k] = Reflect(x + k - 2, w);
      auto apply = [&](const Kernel& kern) {
        float s = 0;
        for (int j = 0; j < 5; ++j)
          for (int i = 0; i < 5; ++i)
            if (kern.w[j][i] != 0) s += kern.w[j][i] * m.at(cols[i], rows[j], 0);
        return s / 8.0f;
      };
      const int c = BayerColorAt(p, x, y);
      float rgb[3];
      rgb[c] = m.at(x, y, 0);
      if (c == 1) {
        // The colour of the horizontal neighbours comes from kAtGRow, the other from kAtGCol.
        const int row_colour = BayerColorAt(p, x + 1, y);
        rgb[row_colour] = apply(kAtGRow);
        rgb[2 - row_colour] = apply(kAtGCol);
      } else {
        rgb[1] = apply(kGAtRB);
        rgb[2 - c] = apply(kRAtB);
      }
      for (int k = 0; k < 3; ++k) out.at(x, y, k) = rgb[k];
    }
  });
  return out;
}

// drlf's edge-directed method (DemosaicMethod::kDirectional). The mosaic is padded by kPad
// mirrored pixels (an even pad keeps each pixel's Bayer colour), every pass runs on the padded
// planes, and the centre is cut out at the end; kPad covers the stencils of all passes (26).
constexpr int kPad = 28;
constexpr bool kRefineGreen = true;

struct Plane {
  int w = 0, h = 0;
  std::vector<float> v;
  Plane(int width, int height) : w(width), h(height), v(static_cast<size_t>(width) * height) {}
  float& operator()(int x, int y) { return v[static_cast<size_t>(y) * w + x]; }
  float operator()(int x, int y) const { return v[static_cast<size_t>(y) * w + x]; }
};

// fn(x, y) for y in [lo, h - lo), x in [lo, w - lo), rows in parallel.
template <typename Fn>
void ForInterior(int w, int h, int lo, Fn&& fn) {
  ParallelFor(lo, h - lo, [&](int64_t y) {
    for (int x = lo; x < w - lo; ++x) fn(x, static_cast<int>(y));
  });
}

// Sum over the (2r+1)^2 window of every pixel in [lo, size - lo) (separable).
Plane BoxSum(const Plane& in, int r, int lo) {
  Plane t(in.w, in.h), out(in.w, in.h);
  ForInterior(in.w, in.h, lo - r, [&](int x, int y) {
    if (x < lo || x >= in.w - lo) return;
    float s = 0;
    for (int k = -r; k <= r; ++k) s += in(x + k, y);
    t(x, y) = s;
  });
  ForInterior(in.w, in.h, lo, [&](int x, int y) {
    float s = 0;
    for (int k = -r; k <= r; ++k) s += t(x, y + k);
    out(x, y) = s;
  });
  return out;
}

constexpr int kFitRadius = 2;

// The guided filter (He et al. 2010) of a sparse channel: at every pixel, guide * a + b averaged
// over the pixel's window, where (a, b) fit value ~ a guide + b by least squares over the
// pixels of colour c in each (2r+1)^2 window. Valid from lo + 2r where the inputs are from lo.
Plane Tentative(const Plane& value, const Plane& guide, BayerPattern p, int c, int lo) {
  const int W = value.w, H = value.h, r = kFitRadius;
  Plane n(W, H), sg(W, H), sc(W, H), sgg(W, H), sgc(W, H);
  ForInterior(W, H, lo, [&](int x, int y) {
    if (BayerColorAt(p, x, y) != c) return;
    const float gv = guide(x, y), cv = value(x, y);
    n(x, y) = 1;
    sg(x, y) = gv;
    sc(x, y) = cv;
    sgg(x, y) = gv * gv;
    sgc(x, y) = gv * cv;
  });
  const Plane bn = BoxSum(n, r, lo + r), bg = BoxSum(sg, r, lo + r), bc = BoxSum(sc, r, lo + r),
              bgg = BoxSum(sgg, r, lo + r), bgc = BoxSum(sgc, r, lo + r);
  Plane a(W, H), b(W, H);
  ForInterior(W, H, lo + r, [&](int x, int y) {
    // A small regularisation (in squared linear values) keeps flat windows at a ~ 0.
    constexpr float kEps = 1e-5f;
    const float k = bn(x, y), mg = bg(x, y) / k, mc = bc(x, y) / k;
    const float var = bgg(x, y) / k - mg * mg, cov = bgc(x, y) / k - mg * mc;
    a(x, y) = cov / (std::max(var, 0.0f) + kEps);
    b(x, y) = mc - a(x, y) * mg;
  });
  const Plane ma = BoxSum(a, r, lo + 2 * r), mb = BoxSum(b, r, lo + 2 * r);
  Plane t(W, H);
  const float inv = 1.0f / ((2 * r + 1) * (2 * r + 1));
  ForInterior(W, H, lo + 2 * r,
              [&](int x, int y) { t(x, y) = inv * (ma(x, y) * guide(x, y) + mb(x, y)); });
  return t;
}

// Red and blue by residual interpolation (Kiku et al. 2013): the tentative estimate of each
// from its local linear fit to green, plus the residual of that fit, which stays smooth where a
// plain colour difference does not (channels of different contrast), interpolated: at a pixel
// of the other of the two from the four diagonal neighbours, then at green pixels from the row
// and column neighbours mixed by the pixel's direction weight wh. Green valid from lo; the
// result is valid from lo + 2 kFitRadius + 2.
std::pair<Plane, Plane> RedBlue(const Plane& mos, const Plane& g, const Plane& wh, BayerPattern p,
                                int lo) {
  const int W = mos.w, H = mos.h;
  Plane t[2] = {Tentative(mos, g, p, 0, lo), Tentative(mos, g, p, 2, lo)};
  Plane k[2] = {Plane(W, H), Plane(W, H)};
  const int l = lo + 2 * kFitRadius;
  ForInterior(W, H, l, [&](int x, int y) {
    const int c = BayerColorAt(p, x, y);
    if (c != 1) k[c / 2](x, y) = mos(x, y) - t[c / 2](x, y);
  });
  ForInterior(W, H, l + 1, [&](int x, int y) {
    const int c = BayerColorAt(p, x, y);
    if (c == 1) return;
    Plane& o = k[1 - c / 2];
    o(x, y) = 0.25f * (o(x - 1, y - 1) + o(x + 1, y - 1) + o(x - 1, y + 1) + o(x + 1, y + 1));
  });
  ForInterior(W, H, l + 2, [&](int x, int y) {
    if (BayerColorAt(p, x, y) != 1) return;
    const float a = wh(x, y);
    for (Plane& o : k)
      o(x, y) =
          a * 0.5f * (o(x - 1, y) + o(x + 1, y)) + (1 - a) * 0.5f * (o(x, y - 1) + o(x, y + 1));
  });
  for (int i = 0; i < 2; ++i)
    for (size_t j = 0; j < k[i].v.size(); ++j) k[i].v[j] += t[i].v[j];
  return {std::move(k[0]), std::move(k[1])};
}

Image DemosaicDirectional(const Image& m, BayerPattern p) {
  const int w = m.width(), h = m.height();
  const int W = w + 2 * kPad, H = h + 2 * kPad;
  Plane mos(W, H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) mos(x, y) = m.at(Reflect(x - kPad, w), Reflect(y - kPad, h), 0);
  const auto colour = [p](int x, int y) { return BayerColorAt(p, x, y); };  // kPad is even

  // 1. Along each row and each column, the colour difference (non-green minus green) from the
  // Hamilton-Adams estimate of the missing value: the mean of the two neighbours plus a quarter
  // of the known channel's second difference (exact on quadratics when the channels share their
  // high frequencies). At a green pixel the row and the column hold different colours.
  Plane dh(W, H), dv(W, H);
  ForInterior(W, H, 2, [&](int x, int y) {
    const float c = mos(x, y);
    const float eh =
        0.5f * (mos(x - 1, y) + mos(x + 1, y)) + 0.25f * (2 * c - mos(x - 2, y) - mos(x + 2, y));
    const float ev =
        0.5f * (mos(x, y - 1) + mos(x, y + 1)) + 0.25f * (2 * c - mos(x, y - 2) - mos(x, y + 2));
    const bool green = colour(x, y) == 1;
    dh(x, y) = green ? eh - c : c - eh;
    dv(x, y) = green ? ev - c : c - ev;
  });
  // 2. How much each difference varies along its own direction, summed over a 5x5 window: the
  // colour difference is smooth along an edge and jumps across it (Menon et al. 2007), so the
  // direction whose difference varies less is the one to interpolate along.
  Plane gh(W, H), gv(W, H);
  ForInterior(W, H, 3, [&](int x, int y) {
    gh(x, y) = std::abs(dh(x - 1, y) - dh(x + 1, y)) + 0.5f * std::abs(dh(x, y) - dh(x + 1, y)) +
               0.5f * std::abs(dh(x, y) - dh(x - 1, y));
    gv(x, y) = std::abs(dv(x, y - 1) - dv(x, y + 1)) + 0.5f * std::abs(dv(x, y) - dv(x, y + 1)) +
               0.5f * std::abs(dv(x, y) - dv(x, y - 1));
  });
  Plane sh(W, H), sv(W, H);
  {
    Plane th(W, H), tv(W, H);
    ForInterior(W, H, 3, [&](int x, int y) {
      th(x, y) = tv(x, y) = 0;
      for (int k = -2; k <= 2; ++k) {
        th(x, y) += gh(x + k, y);
        tv(x, y) += gv(x + k, y);
      }
    });
    ForInterior(W, H, 5, [&](int x, int y) {
      sh(x, y) = sv(x, y) = 0;
      for (int k = -2; k <= 2; ++k) {
        sh(x, y) += th(x, y + k);
        sv(x, y) += tv(x, y + k);
      }
    });
  }
  // Weight of the horizontal estimate: inverse squared variations, so a clear edge picks one
  // direction and texture without one mixes both.
  Plane wh(W, H);
  ForInterior(W, H, 5, [&](int x, int y) {
    constexpr float kEps = 1e-6f;
    const float ah = 1.0f / ((sh(x, y) + kEps) * (sh(x, y) + kEps));
    const float av = 1.0f / ((sv(x, y) + kEps) * (sv(x, y) + kEps));
    wh(x, y) = ah / (ah + av);
  });
  // 3. Green at red and blue pixels.
  Plane g(W, H);
  ForInterior(W, H, 5, [&](int x, int y) {
    if (colour(x, y) == 1) {
      g(x, y) = mos(x, y);
      return;
    }
    const float d = wh(x, y) * dh(x, y) + (1 - wh(x, y)) * dv(x, y);
    g(x, y) = mos(x, y) - d;
  });
  // 4. Red and blue from that green.
  constexpr int kGreenLo = 5, kRedBlueLo = kGreenLo + 2 * kFitRadius + 2;
  // Not a structured binding: lambdas below capture the planes (clang 14 cannot capture bindings).
  std::pair<Plane, Plane> red_blue = RedBlue(mos, g, wh, p, kGreenLo);
  Plane& red = red_blue.first;
  Plane& blue = red_blue.second;
  // 5. Green again, by residual interpolation too: its fit to the red (blue) plane over green
  // pixels, and the fit's residual interpolated to the red (blue) pixels from their row and
  // column neighbours with the direction weight; then red and blue from the new green.
  if (kRefineGreen) {
    const Plane tg[2] = {Tentative(mos, red, p, 1, kRedBlueLo),
                         Tentative(mos, blue, p, 1, kRedBlueLo)};
    const int l = kRedBlueLo + 2 * kFitRadius;
    Plane res[2] = {Plane(W, H), Plane(W, H)};
    ForInterior(W, H, l, [&](int x, int y) {
      if (colour(x, y) != 1) return;
      for (int i = 0; i < 2; ++i) res[i](x, y) = mos(x, y) - tg[i](x, y);
    });
    ForInterior(W, H, l + 1, [&](int x, int y) {
      const int c = colour(x, y);
      if (c == 1) return;
      const Plane& o = res[c / 2];
      const float a = wh(x, y);
      g(x, y) = tg[c / 2](x, y) + a * 0.5f * (o(x - 1, y) + o(x + 1, y)) +
                (1 - a) * 0.5f * (o(x, y - 1) + o(x, y + 1));
    });
    std::tie(red, blue) = RedBlue(mos, g, wh, p, l + 1);
  }
  Image out = MakeRgbImage(w, h);
  ParallelFor(0, h, [&](int64_t y64) {
    const int y = static_cast<int>(y64), Y = y + kPad;
    for (int x = 0; x < w; ++x) {
      const int X = x + kPad;
      out.at(x, y, 0) = red(X, Y);
      out.at(x, y, 1) = g(X, Y);
      out.at(x, y, 2) = blue(X, Y);
    }
  });
  return out;
}

int LibRawQuality(DemosaicMethod m) {
  switch (m) {
    case DemosaicMethod::kVng: return 1;
    case DemosaicMethod::kPpg: return 2;
    case DemosaicMethod::kAhd: return 3;
    case DemosaicMethod::kDcb: return 4;
    case DemosaicMethod::kDht: return 11;
    case DemosaicMethod::kAahd: return 12;
    default: return -1;
  }
}

unsigned char LibRawBayer(BayerPattern p) {
  switch (p) {
    case BayerPattern::kRGGB: return LIBRAW_OPENBAYER_RGGB;
    case BayerPattern::kBGGR: return LIBRAW_OPENBAYER_BGGR;
    case BayerPattern::kGRBG: return LIBRAW_OPENBAYER_GRBG;
    case BayerPattern::kGBRG: return LIBRAW_OPENBAYER_GBRG;
  }
  return LIBRAW_OPENBAYER_RGGB;
}

// LibRaw's interpolation of a mosaic handed over as 16-bit codes (LibRaw::open_bayer), with
// everything else LibRaw would do switched off: no black level, unit channel multipliers, no
// maximum adjustment, raw colour (no matrix), linear output.
Image DemosaicLibRaw(const Image& m, BayerPattern p, DemosaicMethod method) {
  // LibRaw leaves a few border pixels of some methods (AAHD) uninterpolated: it gets the mosaic
  // with an even mirrored border (so the layout is unchanged), which is cut off afterwards.
  constexpr int kBorder = 8;
  const int w = m.width() + 2 * kBorder, h = m.height() + 2 * kBorder;
  if (w > 65535 || h > 65535)
    ThrowInvalidArgument("Demosaic: LibRaw's {} takes at most 65519x65519 pixels, got {}x{}",
                         ToString(method), m.width(), m.height());
  float hi = 1.0f;
  for (size_t i = 0; i < m.num_values(); ++i) hi = std::max(hi, m.data<float>()[i]);
  const double scale = 65535.0 / hi;
  std::vector<uint16_t> codes(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float v = m.at(Reflect(x - kBorder, m.width()), Reflect(y - kBorder, m.height()), 0);
      codes[static_cast<size_t>(y) * w + x] =
          static_cast<uint16_t>(std::lround(std::clamp(v * scale, 0.0, 65535.0)));
    }
  auto raw = std::make_unique<LibRaw>(LIBRAW_OPTIONS_NONE);
  const auto check = [&](int rc, const char* step) {
    if (rc != LIBRAW_SUCCESS)
      ThrowInvalidArgument("Demosaic: LibRaw {} failed for {}: {}", step, ToString(method),
                           libraw_strerror(rc));
  };
  // open_bayer reads little-endian 16-bit words, which is how x86 and ARM hold codes.
  check(raw->open_bayer(reinterpret_cast<unsigned char*>(codes.data()),
                        static_cast<unsigned>(codes.size() * sizeof(uint16_t)),
                        static_cast<ushort>(w), static_cast<ushort>(h), 0, 0, 0, 0, 0,
                        LibRawBayer(p), 0, 0, 0),
        "open_bayer");
  libraw_output_params_t& o = raw->imgdata.params;
  o.user_qual = LibRawQuality(method);
  o.output_color = 0;
  o.gamm[0] = o.gamm[1] = 1.0;
  o.no_auto_bright = 1;
  o.output_bps = 16;
  o.use_auto_wb = 0;
  o.use_camera_wb = 0;
  o.adjust_maximum_thr = 0.0f;
  o.highlight = 0;
  o.user_flip = 0;
  o.half_size = 0;
  o.four_color_rgb = 0;
  o.med_passes = 0;
  check(raw->unpack(), "unpack");
  check(raw->dcraw_process(), "dcraw_process");
  const libraw_image_sizes_t& s = raw->imgdata.sizes;
  DRLF_CHECK(s.iwidth == w && s.iheight == h && raw->imgdata.image != nullptr);
  Image out = MakeRgbImage(m.width(), m.height());
  const auto* px = raw->imgdata.image;
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x)
      for (int c = 0; c < 3; ++c)
        out.at(x, y, c) =
            static_cast<float>(px[static_cast<size_t>(y + kBorder) * w + x + kBorder][c] / scale);
  return out;
}

// The value of values whose ToString is text, ignoring case.
template <typename T, typename Values>
std::optional<T> ParseName(const std::string& text, const Values& values) {
  std::string t = text;
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
  for (T v : values)
    if (t == ToString(v)) return v;
  return std::nullopt;
}

}  // namespace

std::string ToString(BayerPattern p) {
  switch (p) {
    case BayerPattern::kRGGB: return "rggb";
    case BayerPattern::kBGGR: return "bggr";
    case BayerPattern::kGRBG: return "grbg";
    case BayerPattern::kGBRG: return "gbrg";
  }
  return "?";
}

std::optional<BayerPattern> ParseBayerPattern(const std::string& text) {
  return ParseName<BayerPattern>(text, std::array{BayerPattern::kRGGB, BayerPattern::kBGGR,
                                                  BayerPattern::kGRBG, BayerPattern::kGBRG});
}

std::string ToString(DemosaicMethod m) {
  switch (m) {
    case DemosaicMethod::kTwoByTwo: return "2x2";
    case DemosaicMethod::kBilinear: return "bilinear";
    case DemosaicMethod::kMalvar: return "malvar";
    case DemosaicMethod::kEdgeAware: return "edge-aware";
    case DemosaicMethod::kDirectional: return "directional";
    case DemosaicMethod::kVng: return "vng";
    case DemosaicMethod::kPpg: return "ppg";
    case DemosaicMethod::kAhd: return "ahd";
    case DemosaicMethod::kDcb: return "dcb";
    case DemosaicMethod::kDht: return "dht";
    case DemosaicMethod::kAahd: return "aahd";
  }
  return "?";
}

std::optional<DemosaicMethod> ParseDemosaicMethod(const std::string& text) {
  return ParseName<DemosaicMethod>(text, AllDemosaicMethods());
}

const std::vector<DemosaicMethod>& AllDemosaicMethods() {
  static const std::vector<DemosaicMethod> kAll = {
      DemosaicMethod::kTwoByTwo,  DemosaicMethod::kBilinear,    DemosaicMethod::kMalvar,
      DemosaicMethod::kEdgeAware, DemosaicMethod::kDirectional, DemosaicMethod::kVng,
      DemosaicMethod::kPpg,       DemosaicMethod::kAhd,         DemosaicMethod::kDcb,
      DemosaicMethod::kDht,       DemosaicMethod::kAahd};
  return kAll;
}

bool IsLibRawMethod(DemosaicMethod m) { return LibRawQuality(m) > 0; }

Image MosaicFromRgb(const Image& rgb, BayerPattern pattern) {
  if (rgb.empty() || rgb.channels() < 3) ThrowInvalidArgument("MosaicFromRgb: expected RGB");
  Image out(rgb.width(), rgb.height(), 1);
  for (int y = 0; y < rgb.height(); ++y)
    for (int x = 0; x < rgb.width(); ++x)
      out.at(x, y, 0) = rgb.LinearAt(x, y, BayerColorAt(pattern, x, y));
  return out;
}

Image Demosaic(const Image& mosaic, BayerPattern pattern, DemosaicMethod method) {
  RequireMosaic(mosaic);
  switch (method) {
    case DemosaicMethod::kTwoByTwo: return DemosaicTwoByTwo(mosaic, pattern);
    case DemosaicMethod::kBilinear: return DemosaicBilinear(mosaic, pattern);
    case DemosaicMethod::kMalvar: return DemosaicMalvar(mosaic, pattern);
    case DemosaicMethod::kEdgeAware: return DemosaicEdgeAware(mosaic, pattern);
    case DemosaicMethod::kDirectional: return DemosaicDirectional(mosaic, pattern);
    case DemosaicMethod::kVng:
    case DemosaicMethod::kPpg:
    case DemosaicMethod::kAhd:
    case DemosaicMethod::kDcb:
    case DemosaicMethod::kDht:
    case DemosaicMethod::kAahd: return DemosaicLibRaw(mosaic, pattern, method);
  }
  return {};
}

}  // namespace drlf
