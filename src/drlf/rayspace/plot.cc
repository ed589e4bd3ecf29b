// Cairo drawing of PlotFigure: layout, axes, ticks, rasters, series, legends; PNG and PDF.

#include "drlf/rayspace/plot.h"

#include <cairo-pdf.h>
#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "drlf/image/color.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/error.h"

namespace drlf {
namespace fs = std::filesystem;
namespace {

std::string LowerExtension(const fs::path& p) {
  std::string e = p.extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

constexpr double kLeft = 62, kRight = 14, kTop = 30, kBottom = 46, kFigureTitle = 26;

struct Range {
  double lo = 0, hi = 1;
};

void SetColor(cairo_t* cr, const PlotColor& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

// Text anchored at (x, y): ax, ay in [0, 1] pick the anchor within the text's box.
void DrawText(cairo_t* cr, const std::string& text, double x, double y, double ax, double ay,
              double size, bool bold = false, bool vertical = false) {
  if (text.empty()) return;
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  cairo_save(cr);
  cairo_translate(cr, x, y);
  if (vertical) cairo_rotate(cr, -M_PI / 2);
  cairo_move_to(cr, -ext.x_bearing - ax * ext.width, -ext.y_bearing - ay * ext.height);
  cairo_show_text(cr, text.c_str());
  cairo_restore(cr);
}

std::string TickLabel(double v, double step) {
  if (std::abs(v) < 1e-12 * std::max(1.0, step)) v = 0;
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  return fmt::format("{:.{}f}", v, std::clamp(decimals, 0, 6));
}

Range DataRange(const PlotAxes& axes, bool x) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  if (axes.raster) {
    lo = std::min(lo, x ? axes.raster->x_min : axes.raster->y_min);
    hi = std::max(hi, x ? axes.raster->x_max : axes.raster->y_max);
  }
  for (const auto& s : axes.series)
    for (const auto& p : s.points) {
      const double v = x ? p.x() : p.y();
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!(lo <= hi)) return {0, 1};
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(lo))) return {lo - 0.5, hi + 0.5};
  return {lo, hi};
}

// Paints a linear-light image as sRGB into a Cairo image surface.
cairo_surface_t* SurfaceFromImage(const Image& img) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, img.width(), img.height());
  cairo_surface_flush(s);
  unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < img.height(); ++y) {
    auto* row = reinterpret_cast<uint32_t*>(data + static_cast<size_t>(y) * stride);
    for (int x = 0; x < img.width(); ++x) {
      const Vec3f c = img.LinearRgbAt(x, y);
      const uint32_t r = EncodeToCode(c.x(), ColorEncoding::kSRGB, 255);
      const uint32_t g = EncodeToCode(c.y(), ColorEncoding::kSRGB, 255);
      const uint32_t b = EncodeToCode(c.z(), ColorEncoding::kSRGB, 255);
      row[x] = (0xFFu << 24) | (r << 16) | (g << 8) | b;
    }
  }
  cairo_surface_mark_dirty(s);
  return s;
}

void DrawAxes(cairo_t* cr, const PlotAxes& axes, double x0, double y0, double w, double h) {
  // The plot area inside the panel's margins.
  double px = x0 + kLeft, py = y0 + kTop, pw = w - kLeft - kRight, ph = h - kTop - kBottom;
  Range xr =
      axes.x_range ? Range{axes.x_range->first, axes.x_range->second} : DataRange(axes, true);
  Range yr =
      axes.y_range ? Range{axes.y_range->first, axes.y_range->second} : DataRange(axes, false);
  if (axes.equal_aspect) {
    const double sx = pw / (xr.hi - xr.lo), sy = ph / (yr.hi - yr.lo);
    if (sx > sy) {
      const double nw = (xr.hi - xr.lo) * sy;
      px += 0.5 * (pw - nw);
      pw = nw;
    } else {
      const double nh = (yr.hi - yr.lo) * sx;
      py += 0.5 * (ph - nh);
      ph = nh;
    }
  }
  const auto X = [&](double v) { return px + (v - xr.lo) / (xr.hi - xr.lo) * pw; };
  const auto Y = [&](double v) {
    const double t = (v - yr.lo) / (yr.hi - yr.lo);
    return axes.y_down ? py + t * ph : py + (1 - t) * ph;
  };

  DrawText(cr, axes.title, x0 + w / 2, y0 + 8, 0.5, 0, 12, true);

  cairo_save(cr);
  cairo_rectangle(cr, px, py, pw, ph);
  cairo_clip(cr);
  if (axes.raster && !axes.raster->image.empty()) {
    const PlotRaster& r = *axes.raster;
    cairo_surface_t* s = SurfaceFromImage(r.image);
    cairo_save(cr);
    const double left = X(r.x_min), right = X(r.x_max);
    // Row 0 goes to the top of the drawn rectangle.
    const double top = axes.y_down ? Y(r.y_min) : Y(r.y_max);
    const double bottom = axes.y_down ? Y(r.y_max) : Y(r.y_min);
    cairo_translate(cr, left, top);
    cairo_scale(cr, (right - left) / r.image.width(), (bottom - top) / r.image.height());
    cairo_set_source_surface(cr, s, 0, 0);
    cairo_pattern_set_filter(cairo_get_source(cr),
                             r.smooth ? CAIRO_FILTER_BILINEAR : CAIRO_FILTER_NEAREST);
    cairo_rectangle(cr, 0, 0, r.image.width(), r.image.height());
    cairo_fill(cr);
    cairo_restore(cr);
    cairo_surface_destroy(s);
  }
  for (const auto& s : axes.series) {
    if (s.points.empty()) continue;
    SetColor(cr, s.color);
    cairo_set_line_width(cr, s.width);
    const double dash[] = {5.0, 3.0};
    cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0);
    bool pen = false;
    for (const auto& p : s.points) {
      if (!std::isfinite(p.x()) || !std::isfinite(p.y())) {
        pen = false;  // a gap
        continue;
      }
      if (pen)
        cairo_line_to(cr, X(p.x()), Y(p.y()));
      else
        cairo_move_to(cr, X(p.x()), Y(p.y()));
      pen = true;
    }
    if (s.closed) cairo_close_path(cr);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    if (s.markers)
      for (const auto& p : s.points) {
        if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
        cairo_arc(cr, X(p.x()), Y(p.y()), 1.5 + s.width, 0, 2 * M_PI);
        cairo_fill(cr);
      }
  }
  cairo_restore(cr);

  // Frame, ticks and labels.
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 0.8);
  cairo_rectangle(cr, px, py, pw, ph);
  cairo_stroke(cr);
  const std::vector<double> xt = NiceTicks(xr.lo, xr.hi, std::max(2, static_cast<int>(pw / 70)));
  const std::vector<double> yt = NiceTicks(yr.lo, yr.hi, std::max(2, static_cast<int>(ph / 45)));
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1, ystep = yt.size() > 1 ? yt[1] - yt[0] : 1;
  for (double v : xt) {
    cairo_move_to(cr, X(v), py + ph);
    cairo_line_to(cr, X(v), py + ph + 4);
    cairo_stroke(cr);
    DrawText(cr, TickLabel(v, xstep), X(v), py + ph + 6, 0.5, 0, 9);
  }
  for (double v : yt) {
    cairo_move_to(cr, px, Y(v));
    cairo_line_to(cr, px - 4, Y(v));
    cairo_stroke(cr);
    DrawText(cr, TickLabel(v, ystep), px - 6, Y(v), 1, 0.5, 9);
  }
  DrawText(cr, axes.x_label, px + pw / 2, py + ph + 22, 0.5, 0, 10);
  DrawText(cr, axes.y_label, x0 + 12, py + ph / 2, 0.5, 0.5, 10, false, true);

  // Legend: top-right inside the plot area.
  if (axes.legend) {
    std::vector<const PlotSeries*> labelled;
    for (const auto& s : axes.series)
      if (!s.label.empty()) labelled.push_back(&s);
    if (!labelled.empty()) {
      cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
      cairo_set_font_size(cr, 9);
      double tw = 0;
      for (const auto* s : labelled) {
        cairo_text_extents_t e;
        cairo_text_extents(cr, s->label.c_str(), &e);
        tw = std::max(tw, e.x_advance);
      }
      const double lh = 13, bw = tw + 34, bh = lh * labelled.size() + 6;
      const double bx = px + pw - bw - 6, by = py + 6;
      cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
      cairo_rectangle(cr, bx, by, bw, bh);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
      cairo_set_line_width(cr, 0.5);
      cairo_stroke(cr);
      for (size_t i = 0; i < labelled.size(); ++i) {
        const double ly = by + 3 + lh * (i + 0.5);
        SetColor(cr, labelled[i]->color);
        cairo_set_line_width(cr, labelled[i]->width);
        const double dash[] = {4.0, 2.0};
        cairo_set_dash(cr, dash, labelled[i]->dashed ? 2 : 0, 0);
        cairo_move_to(cr, bx + 5, ly);
        cairo_line_to(cr, bx + 25, ly);
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0);
        cairo_set_source_rgb(cr, 0, 0, 0);
        DrawText(cr, labelled[i]->label, bx + 29, ly, 0, 0.5, 9);
      }
    }
  }
}

void DrawFigure(cairo_t* cr, const PlotFigure& fig, double width, double height) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const double top = fig.title.empty() ? 0 : kFigureTitle;
  if (!fig.title.empty()) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    DrawText(cr, fig.title, width / 2, 7, 0.5, 0, 13, true);
  }
  for (size_t i = 0; i < fig.panels.size(); ++i) {
    if (!fig.panels[i].raster && fig.panels[i].series.empty()) continue;  // a blank panel
    const int c = static_cast<int>(i) % fig.columns, r = static_cast<int>(i) / fig.columns;
    DrawAxes(cr, fig.panels[i], c * fig.panel_width, top + r * fig.panel_height, fig.panel_width,
             fig.panel_height);
  }
}

}  // namespace

bool IsFigureFormat(const fs::path& path) {
  const std::string e = LowerExtension(path);
  return e == ".png" || e == ".pdf";
}

void SaveFigure(const PlotFigure& fig, const fs::path& path, bool overwrite) {
  if (fig.panels.empty()) ThrowInvalidArgument("SaveFigure: no panels for {}", path.string());
  if (fig.columns < 1 || !(fig.panel_width > 0) || !(fig.panel_height > 0) || !(fig.png_scale > 0))
    ThrowInvalidArgument("SaveFigure: bad layout for {}", path.string());
  if (!IsFigureFormat(path))
    ThrowInputError("{}: unsupported figure format '{}' (use .png or .pdf)", path.string(),
                    LowerExtension(path));
  AtomicFile file(path, overwrite);

  const int rows = (static_cast<int>(fig.panels.size()) + fig.columns - 1) / fig.columns;
  const double width = fig.columns * fig.panel_width;
  const double height = rows * fig.panel_height + (fig.title.empty() ? 0 : kFigureTitle);
  const fs::path& tmp = file.temp_path();
  cairo_status_t status;
  if (LowerExtension(path) == ".pdf") {
    cairo_surface_t* s = cairo_pdf_surface_create(tmp.c_str(), width, height);
    cairo_t* cr = cairo_create(s);
    DrawFigure(cr, fig, width, height);
    cairo_show_page(cr);
    cairo_destroy(cr);
    cairo_surface_finish(s);
    status = cairo_surface_status(s);
    cairo_surface_destroy(s);
  } else {
    const int pw = static_cast<int>(std::ceil(width * fig.png_scale));
    const int ph = static_cast<int>(std::ceil(height * fig.png_scale));
    cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, pw, ph);
    cairo_t* cr = cairo_create(s);
    cairo_scale(cr, fig.png_scale, fig.png_scale);
    DrawFigure(cr, fig, width, height);
    cairo_destroy(cr);
    status = cairo_surface_status(s);
    if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_write_to_png(s, tmp.c_str());
    cairo_surface_destroy(s);
  }
  if (status != CAIRO_STATUS_SUCCESS)
    ThrowInputError("{}: cannot write figure: {}", path.string(), cairo_status_to_string(status));
  file.Commit();
}

PlotColor ColorMapAt(ColorMap map, double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  if (map == ColorMap::kGray) return {t, t, t};
  // Heat: black -> red -> yellow -> white, in equal thirds.
  const double r = std::clamp(3 * t, 0.0, 1.0), g = std::clamp(3 * t - 1, 0.0, 1.0),
               b = std::clamp(3 * t - 2, 0.0, 1.0);
  return {r, g, b};
}

Image ApplyColorMap(const Image& scalar, double lo, double hi, ColorMap map) {
  if (!(hi > lo)) ThrowInvalidArgument("ApplyColorMap: range [{}, {}] is empty", lo, hi);
  Image out = MakeRgbImage(scalar.width(), scalar.height());
  for (int y = 0; y < scalar.height(); ++y)
    for (int x = 0; x < scalar.width(); ++x) {
      const PlotColor c = ColorMapAt(map, (scalar.LinearAt(x, y, 0) - lo) / (hi - lo));
      out.at(x, y, 0) = SrgbToLinear(static_cast<float>(c.r));
      out.at(x, y, 1) = SrgbToLinear(static_cast<float>(c.g));
      out.at(x, y, 2) = SrgbToLinear(static_cast<float>(c.b));
    }
  return out;
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {};
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> ticks;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
    ticks.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return ticks;
}

PlotColor SeriesColor(int i) {
  static const PlotColor kColors[] = {{0.12, 0.47, 0.71}, {0.84, 0.15, 0.16}, {0.17, 0.63, 0.17},
                                      {1.0, 0.5, 0.05},   {0.58, 0.4, 0.74},  {0.55, 0.34, 0.29}};
  return kColors[((i % 6) + 6) % 6];
}

}  // namespace drlf
