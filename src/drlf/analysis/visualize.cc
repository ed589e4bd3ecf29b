#include "drlf/analysis/visualize.h"

#include <cairo.h>
#include <fmt/format.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "drlf/image/color.h"
#include "drlf/util/error.h"

namespace drlf {

namespace {

// One colour-map lookup table: 256 sRGB triples.
std::vector<cv::Vec3b> Lut(ColorMapKind kind) {
  cv::Mat ramp(1, 256, CV_8U);
  for (int i = 0; i < 256; ++i) ramp.at<uint8_t>(0, i) = static_cast<uint8_t>(i);
  std::vector<cv::Vec3b> lut(256);
  if (kind == ColorMapKind::kGrey) {
    for (int i = 0; i < 256; ++i) lut[i] = cv::Vec3b(i, i, i);
    return lut;
  }
  cv::Mat bgr;
  cv::applyColorMap(ramp, bgr,
                    kind == ColorMapKind::kTurbo ? cv::COLORMAP_TURBO : cv::COLORMAP_VIRIDIS);
  for (int i = 0; i < 256; ++i) {
    const cv::Vec3b c = bgr.at<cv::Vec3b>(0, i);
    lut[i] = cv::Vec3b(c[2], c[1], c[0]);  // OpenCV is BGR
  }
  return lut;
}

Image NewSrgb(int width, int height) {
  return Image(width, height, 3, PixelFormat::kU8, ColorEncoding::kSRGB);
}

// Copies a Cairo ARGB32 surface (premultiplied, opaque here) into an 8-bit sRGB image.
Image FromCairo(cairo_surface_t* surface) {
  cairo_surface_flush(surface);
  const int w = cairo_image_surface_get_width(surface), h = cairo_image_surface_get_height(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  Image out = NewSrgb(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint32_t p;
      std::memcpy(&p, data + static_cast<size_t>(y) * stride + 4 * x, 4);
      uint8_t* o = out.data<uint8_t>() + (static_cast<size_t>(y) * w + x) * 3;
      o[0] = (p >> 16) & 0xff;
      o[1] = (p >> 8) & 0xff;
      o[2] = p & 0xff;
    }
  return out;
}

// Draws an 8-bit sRGB image onto a Cairo context at (x, y).
void PaintImage(cairo_t* cr, const Image& srgb8, double x, double y) {
  cairo_surface_t* s =
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, srgb8.width(), srgb8.height());
  cairo_surface_flush(s);
  unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int j = 0; j < srgb8.height(); ++j)
    for (int i = 0; i < srgb8.width(); ++i) {
      const uint8_t* p = srgb8.data<uint8_t>() + (static_cast<size_t>(j) * srgb8.width() + i) * 3;
      const uint32_t v = (0xffu << 24) | (p[0] << 16) | (p[1] << 8) | p[2];
      std::memcpy(data + static_cast<size_t>(j) * stride + 4 * i, &v, 4);
    }
  cairo_surface_mark_dirty(s);
  cairo_set_source_surface(cr, s, x, y);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_paint(cr);
  cairo_surface_destroy(s);
}

}  // namespace

Image ColorMapped(const Image& scalar, double lo, double hi, ColorMapKind kind) {
  if (!(lo != hi) || !std::isfinite(lo) || !std::isfinite(hi))
    ThrowInvalidArgument("ColorMapped: empty or non-finite range [{}, {}]", lo, hi);
  const std::vector<cv::Vec3b> lut = Lut(kind);
  Image out = NewSrgb(scalar.width(), scalar.height());
  for (int y = 0; y < scalar.height(); ++y)
    for (int x = 0; x < scalar.width(); ++x) {
      const double v = scalar.LinearAt(x, y, 0);
      uint8_t* o = out.data<uint8_t>() + (static_cast<size_t>(y) * scalar.width() + x) * 3;
      if (!std::isfinite(v)) {
        o[0] = o[1] = o[2] = 0;
        continue;
      }
      const int i = std::clamp(static_cast<int>(std::lround(255.0 * (v - lo) / (hi - lo))), 0, 255);
      for (int k = 0; k < 3; ++k) o[k] = lut[i][k];
    }
  return out;
}

Image ColorMappedWithLegend(const Image& scalar, double lo, double hi, ColorMapKind kind,
                            const std::string& label) {
  const Image map = ColorMapped(scalar, lo, hi, kind);
  const int bar_w = 18, margin = 10, text_w = 70;
  const int w = map.width() + margin + bar_w + text_w, h = std::max(map.height(), 120);
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  PaintImage(cr, map, 0, 0);
  // The bar: top is hi, bottom is lo.
  const std::vector<cv::Vec3b> lut = Lut(kind);
  const double top = 20, bottom = h - 12, x0 = map.width() + margin;
  for (int j = 0; j < 256; ++j) {
    const double y1 = bottom - (bottom - top) * (j + 1) / 256.0;
    cairo_set_source_rgb(cr, lut[j][0] / 255.0, lut[j][1] / 255.0, lut[j][2] / 255.0);
    cairo_rectangle(cr, x0, y1, bar_w, (bottom - top) / 256.0 + 0.5);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x0 + 0.5, top + 0.5, bar_w - 1, bottom - top - 1);
  cairo_stroke(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11);
  cairo_move_to(cr, x0 - 4, 13);
  cairo_show_text(cr, label.c_str());
  for (int t = 0; t <= 4; ++t) {
    const double v = lo + (hi - lo) * t / 4.0, y = bottom - (bottom - top) * t / 4.0;
    cairo_move_to(cr, x0 + bar_w, y);
    cairo_line_to(cr, x0 + bar_w + 4, y);
    cairo_stroke(cr);
    const std::string text = fmt::format("{:.3g}", v);
    cairo_move_to(cr, x0 + bar_w + 6, y + 4);
    cairo_show_text(cr, text.c_str());
  }
  cairo_destroy(cr);
  Image out = FromCairo(surface);
  cairo_surface_destroy(surface);
  return out;
}

Image ColorCubeScatter(const std::vector<Vec3f>& colors, int size) {
  if (size < 32) ThrowInvalidArgument("ColorCubeScatter: size {} is below 32", size);
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, size, size);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 0.12, 0.12, 0.12);
  cairo_paint(cr);
  // Oblique projection: r to the right, g up, b receding up-right at half length.
  const double s = size * 0.6, ox = size * 0.12, oy = size * 0.88;
  auto project = [&](double r, double g, double b) {
    return std::pair(ox + s * r + 0.45 * s * b, oy - s * g - 0.3 * s * b);
  };
  cairo_set_line_width(cr, 1);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  const int corners[12][6] = {{0, 0, 0, 1, 0, 0}, {0, 0, 0, 0, 1, 0}, {0, 0, 0, 0, 0, 1},
                              {1, 0, 0, 1, 1, 0}, {1, 0, 0, 1, 0, 1}, {0, 1, 0, 1, 1, 0},
                              {0, 1, 0, 0, 1, 1}, {0, 0, 1, 1, 0, 1}, {0, 0, 1, 0, 1, 1},
                              {1, 1, 0, 1, 1, 1}, {1, 0, 1, 1, 1, 1}, {0, 1, 1, 1, 1, 1}};
  for (const auto& e : corners) {
    const auto [x0, y0] = project(e[0], e[1], e[2]);
    const auto [x1, y1] = project(e[3], e[4], e[5]);
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x1, y1);
    cairo_stroke(cr);
  }
  const double radius = std::max(2.0, size / 80.0);
  for (const Vec3f& c : colors) {
    Vec3f e;
    for (int k = 0; k < 3; ++k) e[k] = LinearToSrgb(std::clamp(c[k], 0.0f, 1.0f));
    const auto [x, y] = project(e[0], e[1], e[2]);
    cairo_arc(cr, x, y, radius, 0, 2 * M_PI);
    cairo_set_source_rgb(cr, e[0], e[1], e[2]);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_set_line_width(cr, 0.5);
    cairo_stroke(cr);
  }
  cairo_destroy(cr);
  Image out = FromCairo(surface);
  cairo_surface_destroy(surface);
  return out;
}

Image EnlargeCells(const Image& radiance, const std::vector<uint8_t>& valid, int scale) {
  if (scale < 1) ThrowInvalidArgument("EnlargeCells: scale must be >= 1");
  const Image src = ToSrgb8(radiance);
  Image out = NewSrgb(radiance.width() * scale, radiance.height() * scale);
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x) {
      const int cx = x / scale, cy = y / scale;
      const size_t cell = static_cast<size_t>(cy) * radiance.width() + cx;
      uint8_t* o = out.data<uint8_t>() + (static_cast<size_t>(y) * out.width() + x) * 3;
      const bool ok = valid.empty() || valid[cell];
      for (int k = 0; k < 3; ++k)
        o[k] = ok ? src.data<uint8_t>()[cell * 3 + k] : (((x + y) / 3) % 2 ? 90 : 140);
    }
  return out;
}

Image Montage(const std::vector<Image>& images, bool horizontal, int gap) {
  if (images.empty()) ThrowInvalidArgument("Montage: no images");
  int w = 0, h = 0;
  for (const Image& im : images) {
    if (horizontal) {
      w += im.width() + gap;
      h = std::max(h, im.height());
    } else {
      h += im.height() + gap;
      w = std::max(w, im.width());
    }
  }
  (horizontal ? w : h) -= gap;
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_paint(cr);
  int at = 0;
  for (const Image& im : images) {
    const Image srgb = ToSrgb8(im);
    if (horizontal) {
      PaintImage(cr, srgb, at, (h - im.height()) / 2);
      at += im.width() + gap;
    } else {
      PaintImage(cr, srgb, (w - im.width()) / 2, at);
      at += im.height() + gap;
    }
  }
  cairo_destroy(cr);
  Image out = FromCairo(surface);
  cairo_surface_destroy(surface);
  return out;
}

}  // namespace drlf
