#include "drlf/capture/raw.h"

#include <algorithm>
#include <cmath>

#include "drlf/image/image_io.h"
#include "drlf/util/error.h"
#include "drlf/util/parallel.h"

namespace drlf {
namespace {

void RequireRaw(const Image& im, const char* what) {
  if (im.empty() || im.channels() != 1 || im.format() != PixelFormat::kF32)
    ThrowInvalidArgument("{}: expected a one-channel float raw frame", what);
}

void RequireSameSize(const Image& a, const Image& b, const char* what) {
  if (a.width() != b.width() || a.height() != b.height())
    ThrowInvalidArgument("{}: sizes differ ({}x{} vs {}x{})", what, a.width(), a.height(),
                         b.width(), b.height());
}

double MedianOf(std::vector<float> v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  return v[mid];
}

// Same-colour neighbours of a Bayer mosaic: every offset whose components are 0 or +-step.
template <typename Fn>
void ForSameColourNeighbours(const Image& im, int x, int y, int step, Fn&& fn) {
  for (int dy = -step; dy <= step; dy += step)
    for (int dx = -step; dx <= step; dx += step) {
      if (dx == 0 && dy == 0) continue;
      const int nx = x + dx, ny = y + dy;
      if (nx < 0 || ny < 0 || nx >= im.width() || ny >= im.height()) continue;
      fn(nx, ny);
    }
}

}  // namespace

Image ReadRawFrame(const std::filesystem::path& path) {
  ReadOptions ro;
  ro.encoding = ColorEncoding::kLinear;  // raw sensor values, not sRGB
  ro.force_rgb = false;
  const Image im = ReadImage(path, ro);
  Image out(im.width(), im.height(), 1);
  for (int y = 0; y < im.height(); ++y)
    for (int x = 0; x < im.width(); ++x) {
      const float v = im.LinearAt(x, y, 0);
      for (int c = 1; c < std::min(im.channels(), 3); ++c)
        if (im.LinearAt(x, y, c) != v)
          ThrowInputError("{}: expected a one-channel raw mosaic, got a colour image",
                          path.string());
      out.at(x, y, 0) = v;
    }
  return out;
}

Image MasterDark(const std::vector<Image>& darks) {
  if (darks.empty()) ThrowInvalidArgument("MasterDark: no dark frames");
  for (const Image& d : darks) {
    RequireRaw(d, "MasterDark");
    RequireSameSize(d, darks[0], "MasterDark");
  }
  Image out(darks[0].width(), darks[0].height(), 1);
  const size_t n = out.num_values();
  float* o = out.data<float>();
  // Fixed summation order per pixel: the result does not depend on the thread count.
  ParallelFor(0, static_cast<int64_t>(n),
              [&](int64_t i) {
                double s = 0;
                for (const Image& d : darks) s += d.data<float>()[i];
                o[i] = static_cast<float>(s / darks.size());
              },
              {4096});
  return out;
}

namespace {
// op(a[i], b[i]) for two raw frames of the same size.
template <typename Op>
Image Combine(const Image& a, const Image& b, const char* what, Op op) {
  RequireRaw(a, what);
  RequireRaw(b, what);
  RequireSameSize(a, b, what);
  Image out = a;
  float* o = out.data<float>();
  const float* v = b.data<float>();
  for (size_t i = 0; i < out.num_values(); ++i) o[i] = op(o[i], v[i]);
  return out;
}
}  // namespace

Image SubtractDark(const Image& raw, const Image& dark) {
  return Combine(raw, dark, "SubtractDark", [](float r, float d) { return r - d; });
}

double MedianValue(const Image& raw) {
  RequireRaw(raw, "MedianValue");
  return MedianOf(std::vector<float>(raw.data<float>(), raw.data<float>() + raw.num_values()));
}

Image FlatFieldGain(const Image& flat, double target, double min_fraction,
                    std::vector<uint8_t>* dead) {
  RequireRaw(flat, "FlatFieldGain");
  if (!(target > 0) || !std::isfinite(target))
    ThrowInvalidArgument("FlatFieldGain: target must be positive, got {}", target);
  const double median = MedianValue(flat);
  if (!(median > 0)) ThrowInvalidArgument("FlatFieldGain: the flat field is black");
  const double floor = min_fraction * median;
  Image gain(flat.width(), flat.height(), 1);
  if (dead) dead->assign(flat.num_values(), 0);
  const float* f = flat.data<float>();
  float* g = gain.data<float>();
  for (size_t i = 0; i < flat.num_values(); ++i) {
    // Section 9.1: "each pixel ... scaled by the arbitrary color value divided by the value
    // stored in the flat field image for that pixel".
    if (f[i] > floor) {
      g[i] = static_cast<float>(target / f[i]);
    } else if (dead) {
      (*dead)[i] = 1;
    }
  }
  return gain;
}

double ColourMedian(const Image& raw, BayerPattern pattern, int colour) {
  RequireRaw(raw, "ColourMedian");
  std::vector<float> v;
  v.reserve(raw.num_values() / 2);
  for (int y = 0; y < raw.height(); ++y)
    for (int x = 0; x < raw.width(); ++x)
      if (BayerColorAt(pattern, x, y) == colour) v.push_back(raw.at(x, y, 0));
  return MedianOf(std::move(v));
}

void KeepColourBalance(Image* gain, const Image& flat, BayerPattern pattern) {
  RequireRaw(*gain, "KeepColourBalance");
  RequireRaw(flat, "KeepColourBalance");
  RequireSameSize(*gain, flat, "KeepColourBalance");
  const double green = ColourMedian(flat, pattern, 1);
  if (!(green > 0)) ThrowInvalidArgument("KeepColourBalance: the flat field is black");
  float scale[3];
  for (int c = 0; c < 3; ++c) scale[c] = static_cast<float>(ColourMedian(flat, pattern, c) / green);
  for (int y = 0; y < flat.height(); ++y)
    for (int x = 0; x < flat.width(); ++x) gain->at(x, y, 0) *= scale[BayerColorAt(pattern, x, y)];
}

Image ApplyFlatField(const Image& raw, const Image& gain) {
  return Combine(raw, gain, "ApplyFlatField", [](float r, float g) { return r * g; });
}

std::vector<uint8_t> DetectHotPixels(const Image& master_dark, double sigmas, double min_excess) {
  RequireRaw(master_dark, "DetectHotPixels");
  const float* d = master_dark.data<float>();
  const size_t n = master_dark.num_values();
  const double median = MedianOf(std::vector<float>(d, d + n));
  std::vector<float> dev(n);
  for (size_t i = 0; i < n; ++i) dev[i] = static_cast<float>(std::abs(d[i] - median));
  const double sigma = 1.4826 * MedianOf(dev);
  const double limit = median + std::max(sigmas * sigma, min_excess);
  std::vector<uint8_t> mask(n, 0);
  for (size_t i = 0; i < n; ++i) mask[i] = d[i] > limit;
  return mask;
}

std::vector<uint8_t> DetectImpulses(const Image& raw, double threshold) {
  RequireRaw(raw, "DetectImpulses");
  std::vector<uint8_t> mask(raw.num_values(), 0);
  ParallelFor(0, raw.height(), [&](int64_t y64) {
    const int y = static_cast<int>(y64);
    std::vector<float> nb;
    for (int x = 0; x < raw.width(); ++x) {
      nb.clear();
      ForSameColourNeighbours(raw, x, y, 2,
                              [&](int nx, int ny) { nb.push_back(raw.at(nx, ny, 0)); });
      if (nb.size() < 3) continue;
      // Beyond every same-colour neighbour by more than threshold: an edge pixel lies between
      // its neighbours' values, an impulse outside them all.
      const auto [lo, hi] = std::minmax_element(nb.begin(), nb.end());
      const float v = raw.at(x, y, 0);
      mask[static_cast<size_t>(y) * raw.width() + x] = v > *hi + threshold || v < *lo - threshold;
    }
  });
  return mask;
}

int RepairPixels(Image* raw, const std::vector<uint8_t>& mask) {
  RequireRaw(*raw, "RepairPixels");
  if (mask.size() != raw->num_values())
    ThrowInvalidArgument("RepairPixels: mask has {} entries for {} pixels", mask.size(),
                         raw->num_values());
  const Image src = *raw;  // read from the unrepaired frame so the order does not matter
  int repaired = 0;
  std::vector<float> nb;
  for (int y = 0; y < src.height(); ++y)
    for (int x = 0; x < src.width(); ++x) {
      if (!mask[static_cast<size_t>(y) * src.width() + x]) continue;
      for (int step = 2; step <= 4; step += 2) {
        nb.clear();
        ForSameColourNeighbours(src, x, y, step, [&](int nx, int ny) {
          if (!mask[static_cast<size_t>(ny) * src.width() + nx]) nb.push_back(src.at(nx, ny, 0));
        });
        if (!nb.empty()) break;
      }
      if (nb.empty()) continue;
      raw->at(x, y, 0) = static_cast<float>(MedianOf(nb));
      ++repaired;
    }
  return repaired;
}

void ClampValues(Image* image, float lo, float hi) {
  if (image->format() != PixelFormat::kF32) ThrowInvalidArgument("ClampValues: expected float");
  float* v = image->data<float>();
  for (size_t i = 0; i < image->num_values(); ++i) v[i] = std::clamp(v[i], lo, hi);
}

}  // namespace drlf
