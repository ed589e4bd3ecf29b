#include "drlf/integral/lens_array.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

#include "drlf/integral/presets_internal.h"
#include "drlf/util/error.h"

namespace drlf {
namespace {

constexpr double kMmPerInch = 25.4;

// Pitch of a hexagonal array with `density` lenslets per square inch: density = 2 / (sqrt 3 p^2).
double HexPitchMmFromDensity(double density) {
  return std::sqrt(2.0 / (std::sqrt(3.0) * density)) * kMmPerInch;
}

LensArraySpec Preset(std::string name, std::string description, LensLayout layout, double pitch,
                     double focal, double width, double height, double dpi) {
  LensArraySpec s = LensArraySpec::Custom(layout, pitch, focal, width, height, dpi);
  s.name = std::move(name);
  s.description = std::move(description);
  return s;
}

void RequireInRange(const std::string& array, const char* field, const ParameterSpec& spec,
                    double v) {
  if (!spec.Accepts(v)) ThrowInputError("lens array {}: {}: {}", array, field, spec.Refusal(v));
}

}  // namespace

LensArraySpec LensArraySpec::Custom(LensLayout layout, double pitch_mm, double focal_mm,
                                    double width_mm, double height_mm, double dpi) {
  LensArraySpec s;
  s.layout = layout;
  s.pitch_mm = pitch_mm;
  s.focal_mm = focal_mm;
  s.width_mm = width_mm;
  s.height_mm = height_mm;
  s.dpi = dpi;
  return s;
}

std::string ToString(LensLayout layout) { return std::string(kLensLayoutNames.Name(layout)); }

const std::vector<LensArraySpec>& LensArrayPresets() {
  // The thesis (Section 9.3) prints at 300 dpi for a Fresnel Technologies #300 hexagonal array of
  // about 134 lenses per square inch, so p = 2.358 mm (about 28 printed pixels per lenslet). The
  // thesis does not give the lenses' focal length; 3 mm (a lens about as thick as it is wide,
  // +-21 degrees of view) is our assumption. Lenticular thicknesses are typical catalogue values.
  static const std::vector<LensArraySpec> presets = {
      Preset("hex300",
             "Fresnel Technologies #300 hexagonal fly's-eye array as used in the thesis (134 "
             "lenses/in^2, printed at 300 dpi)",
             LensLayout::kHex, HexPitchMmFromDensity(134.0), 3.0, 100, 75, 300),
      Preset("hex1mm", "hexagonal fly's-eye array, 1 mm pitch, f 3 mm, printed at 600 dpi",
             LensLayout::kHex, 1.0, 3.0, 100, 75, 600),
      Preset("hex2mm", "hexagonal fly's-eye array, 2 mm pitch, f 4 mm, printed at 300 dpi",
             LensLayout::kHex, 2.0, 4.0, 100, 75, 300),
      Preset("square1mm", "square microlens array, 1 mm pitch, f 2 mm, printed at 600 dpi",
             LensLayout::kSquare, 1.0, 2.0, 100, 75, 600),
      Preset("square2mm", "square microlens array, 2 mm pitch, f 3 mm, printed at 300 dpi",
             LensLayout::kSquare, 2.0, 3.0, 100, 75, 300),
      Preset("lpi20", "20 lenses per inch lenticular sheet, 3.2 mm thick (large format)",
             LensLayout::kLenticular, kMmPerInch / 20, 3.2, 100, 75, 300),
      Preset("lpi40", "40 lenses per inch lenticular sheet, 2 mm thick", LensLayout::kLenticular,
             kMmPerInch / 40, 2.0, 100, 75, 600),
      Preset("lpi60", "60 lenses per inch lenticular sheet, 0.6 mm thick", LensLayout::kLenticular,
             kMmPerInch / 60, 0.6, 100, 75, 600),
      Preset("lpi75", "75 lenses per inch lenticular sheet, 0.46 mm thick", LensLayout::kLenticular,
             kMmPerInch / 75, 0.46, 100, 75, 600),
      Preset("lpi100", "100 lenses per inch lenticular sheet, 0.36 mm thick",
             LensLayout::kLenticular, kMmPerInch / 100, 0.36, 100, 75, 1200),
  };
  return presets;
}

std::optional<LensArraySpec> FindLensArrayPreset(const std::string& name) {
  return internal::FindPresetNamed(LensArrayPresets(), name);
}

LensArraySpec ResolveLensArray(const LensArrayRequest& request) {
  std::optional<LensArraySpec> spec = FindLensArrayPreset(request.preset);
  if (!spec) {
    std::string names;
    for (const auto& p : LensArrayPresets()) names += (names.empty() ? "" : ", ") + p.name;
    ThrowParameterError("lens", "unknown lens array '{}' (presets: {})", request.preset, names);
  }
  if (request.layout) {
    spec->layout = kLensLayoutNames.Parse(*request.layout, "lens.layout");
    spec->name = "custom";
  }
  const auto set = [](const std::optional<double>& v, const ParameterSpec& range, double* to) {
    if (!v) return;
    range.Check(*v);
    *to = *v;
  };
  set(request.pitch_mm, kLensPitchSpec, &spec->pitch_mm);
  set(request.focal_mm, kLensFocalSpec, &spec->focal_mm);
  set(request.dpi, kLensDpiSpec, &spec->dpi);
  if (request.sheet_mm) {
    set(request.sheet_mm->first, kLensSheetSpec, &spec->width_mm);
    set(request.sheet_mm->second, kLensSheetSpec, &spec->height_mm);
  }
  return *spec;
}

LensArray::LensArray(const LensArraySpec& spec) : spec_(spec) {
  const std::string& n = spec.name;
  RequireInRange(n, "pitch", kLensPitchSpec, spec.pitch_mm);
  RequireInRange(n, "focal length", kLensFocalSpec, spec.focal_mm);
  RequireInRange(n, "sheet width", kLensSheetSpec, spec.width_mm);
  RequireInRange(n, "sheet height", kLensSheetSpec, spec.height_mm);
  RequireInRange(n, "dpi", kLensDpiSpec, spec.dpi);
  const double ppm = px_per_mm();
  if (spec.pitch_mm * ppm < 2)
    ThrowInputError(
        "lens array {}: pitch {:.4g} mm is {:.3g} print pixels at {} dpi; a lens needs at least 2",
        n, spec.pitch_mm, spec.pitch_mm * ppm, spec.dpi);
  print_width_ = static_cast<int>(std::lround(spec.width_mm * ppm));
  print_height_ = static_cast<int>(std::lround(spec.height_mm * ppm));
  if (static_cast<double>(print_width_) * print_height_ > 2e9)
    ThrowInputError("lens array {}: a {} x {} pixel print is too large", n, print_width_,
                    print_height_);
  const double p = spec.pitch_mm;
  switch (spec.layout) {
    case LensLayout::kHex: {
      row_pitch_ = p * std::sqrt(3.0) / 2;
      const double vertex = p / std::sqrt(3.0);  // circumradius: cells reach that far up and down
      cols_ = static_cast<int>(std::floor((spec.width_mm - 0.5 * p) / p));
      rows_ = spec.height_mm >= 2 * vertex
                  ? static_cast<int>(std::floor((spec.height_mm - 2 * vertex) / row_pitch_)) + 1
                  : 0;
      const double extent_x = cols_ * p + (rows_ > 1 ? 0.5 * p : 0.0);
      x0_ = -0.5 * extent_x + 0.5 * p;
      y0_ = -0.5 * (rows_ - 1) * row_pitch_;
      break;
    }
    case LensLayout::kSquare:
      row_pitch_ = p;
      cols_ = static_cast<int>(std::floor(spec.width_mm / p));
      rows_ = static_cast<int>(std::floor(spec.height_mm / p));
      x0_ = -0.5 * (cols_ - 1) * p;
      y0_ = -0.5 * (rows_ - 1) * p;
      break;
    case LensLayout::kLenticular:
      row_pitch_ = 1.0 / ppm;
      cols_ = static_cast<int>(std::floor(spec.width_mm / p));
      rows_ = print_height_;
      x0_ = -0.5 * (cols_ - 1) * p;
      y0_ = SheetFromPixel(0, 0).y();
      break;
  }
  if (cols_ < 1 || rows_ < 1)
    ThrowInputError("lens array {}: the {} x {} mm sheet holds no whole lens of pitch {:.4g} mm", n,
                    spec.width_mm, spec.height_mm, p);
  if (static_cast<double>(cols_) * rows_ > 5e7)
    ThrowInputError("lens array {}: {} x {} lenslets are too many", n, cols_, rows_);
}

double LensArray::LensletsPerSquareInch() const {
  const double p_in = spec_.pitch_mm / kMmPerInch;
  switch (spec_.layout) {
    case LensLayout::kHex: return 2.0 / (std::sqrt(3.0) * p_in * p_in);
    case LensLayout::kSquare: return 1.0 / (p_in * p_in);
    case LensLayout::kLenticular: return 1.0 / p_in;  // lenses per inch: no cells along y
  }
  return 0;
}

int LensArray::LensletAt(const Vec2& p_mm) const {
  const double p = spec_.pitch_mm;
  int row = 0, col = 0;
  if (spec_.layout == LensLayout::kHex) {
    // The nearest lattice point lies in one of the two rows around p (cells reach p/sqrt 3 up and
    // down, less than one row pitch); in each row the nearest column is a rounding.
    const double fr = (p_mm.y() - y0_) / row_pitch_;
    const int r0 = static_cast<int>(std::floor(fr));
    double best = std::numeric_limits<double>::infinity();
    for (int r = r0; r <= r0 + 1; ++r) {
      const double shift = (r & 1) ? 0.5 * p : 0.0;
      const int c = static_cast<int>(std::lround((p_mm.x() - x0_ - shift) / p));
      const Vec2 centre(x0_ + c * p + shift, y0_ + r * row_pitch_);
      const double d = (p_mm - centre).squaredNorm();
      if (d < best) {
        best = d;
        row = r;
        col = c;
      }
    }
  } else {
    col = static_cast<int>(std::lround((p_mm.x() - x0_) / p));
    row = static_cast<int>(std::lround((p_mm.y() - y0_) / row_pitch_));
  }
  if (row < 0 || row >= rows_ || col < 0 || col >= cols_) return -1;
  return row * cols_ + col;
}

Vec2 LensArray::CellHalfExtent() const {
  const double p = spec_.pitch_mm;
  switch (spec_.layout) {
    case LensLayout::kHex: return Vec2(0.5 * p, p / std::sqrt(3.0));
    case LensLayout::kSquare: return Vec2(0.5 * p, 0.5 * p);
    case LensLayout::kLenticular: return Vec2(0.5 * p, 0.5 * row_pitch_);
  }
  return Vec2::Zero();
}

Vec2 LensArray::ZoningTangents() const {
  const double f = spec_.focal_mm;
  const Vec2 half = CellHalfExtent();
  if (spec_.layout == LensLayout::kLenticular)
    return Vec2(half.x() / f, std::numeric_limits<double>::infinity());
  return half / f;
}

std::string LensArray::Describe() const {
  std::string density = spec_.layout == LensLayout::kLenticular
                            ? fmt::format("{:.4g} lenses/in", LensesPerInch())
                            : fmt::format("{:.4g} lenslets/in^2", LensletsPerSquareInch());
  return fmt::format(
      "{}: {}, pitch {:.4g} mm ({}), f {:.4g} mm (viewing range +-{:.1f} deg), sheet {:.4g} x "
      "{:.4g} mm, {} x {} lenses, print {} x {} px at {:g} dpi ({:.1f} px per lens)",
      spec_.name, ToString(spec_.layout), spec_.pitch_mm, density, spec_.focal_mm,
      Degrees(std::atan(ZoningTangents().x())), spec_.width_mm, spec_.height_mm, cols_,
      spec_.layout == LensLayout::kLenticular ? 1 : rows_, print_width_, print_height_, spec_.dpi,
      spec_.pitch_mm * px_per_mm());
}

}  // namespace drlf
