#pragma once
// Lens arrays for autostereoscopic prints (thesis Ch. 8, Section 9.3): hexagonal and square
// fly's-eye lenslet grids and lenticular sheets, in real units (mm, dpi, lenses per inch), and
// their placement in a light field's scene.
//
// Sheet coordinates: millimetres from the sheet's centre, x to the right and y downwards as the
// viewer sees the sheet; z towards the viewer, 0 on the lenses' principal plane. The print lies
// behind the lenses at z = -focal_mm (the focal length equals the sheet's thickness). Print pixel
// (x, y) has its centre at sheet point ((x + 0.5 - W/2) / ppm, (y + 0.5 - H/2) / ppm) for a print
// of W x H pixels at ppm = dpi / 25.4 pixels per mm.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "drlf/math/math.h"
#include "drlf/util/enum_names.h"
#include "drlf/util/parameter.h"

namespace drlf {

enum class LensLayout {
  kHex,         // hexagonal packing, rows horizontal, odd rows shifted by half a pitch
  kSquare,      // square packing
  kLenticular,  // vertical cylindrical lenses: parallax along x only
};
inline constexpr EnumNames<LensLayout, 3> kLensLayoutNames{
    "lens layout",
    {{{LensLayout::kHex, "hex"},
      {LensLayout::kSquare, "square"},
      {LensLayout::kLenticular, "lenticular"}}}};
std::string ToString(LensLayout layout);  // its name in kLensLayoutNames

// What a lens array is, in real units.
struct LensArraySpec {
  std::string name = "custom";
  std::string description;
  LensLayout layout = LensLayout::kHex;
  double pitch_mm = 0;  // centre-to-centre distance of neighbouring lenses (lenticular: lens width)
  double focal_mm = 0;  // lens focal length = sheet thickness
  double width_mm = 0;  // sheet size
  double height_mm = 0;
  double dpi = 300;  // print resolution
  // A spec from its figures (name "custom"); validated only when a LensArray is made from it.
  static LensArraySpec Custom(LensLayout layout, double pitch_mm, double focal_mm, double width_mm,
                              double height_mm, double dpi);
};

// The ranges of a lens array's figures. LensArray checks them, and the front ends read them
// (view/schema.h, Schema::kIntegral) for their help texts and messages.
inline constexpr ParameterSpec kLensPitchSpec{
    "lens.pitch_mm", {0, 1000, kOpen, kClosed}, "a pitch", "mm"};
inline constexpr ParameterSpec kLensFocalSpec{
    "lens.focal_mm", {0, 1000, kOpen, kClosed}, "a focal length", "mm"};
inline constexpr ParameterSpec kLensSheetSpec{
    "lens.sheet_mm", {0, 5000, kOpen, kClosed}, "a side", "mm"};
inline constexpr ParameterSpec kLensDpiSpec{
    "lens.dpi", {0, 20000, kOpen, kClosed}, "a print resolution", "dpi"};

// A preset and what a caller changes of it (drlf integral's lens flags, Python's lens keywords).
struct LensArrayRequest {
  std::string preset = "hex300";
  std::optional<std::string> layout;  // a name of kLensLayoutNames; the array is then "custom"
  std::optional<double> pitch_mm, focal_mm, dpi;
  std::optional<std::pair<double, double>> sheet_mm;  // width, height
};

// The presets: "hex300" (the thesis' Fresnel Technologies #300), a few fly's-eye arrays and common
// lenticular sheets. Sheet sizes are defaults that a caller may change.
const std::vector<LensArraySpec>& LensArrayPresets();
// The preset of that name (case-insensitive), or nullopt.
std::optional<LensArraySpec> FindLensArrayPreset(const std::string& name);

// The spec a request asks for: ParameterError naming "lens" (no such preset; the message lists
// them), "lens.layout" (a name not in kLensLayoutNames), or the spec of a figure outside its range
// (kLensPitchSpec, ...). The array's own checks (a sheet without a whole lens) are LensArray's.
LensArraySpec ResolveLensArray(const LensArrayRequest& request);

// A validated lens array with its lenslet lattice, centred on the sheet. Lenslets are those whose
// whole cell lies on the sheet, indexed row-major (row 0 at the top). Lenticular arrays have one
// "lenslet" per lens and print row: cells one lens wide and one print pixel tall.
class LensArray {
 public:
  LensArray() = default;
  // Throws InputError naming the bad field for a figure outside its range (kLensPitchSpec, ...),
  // a sheet smaller than one lens, a pitch under two print pixels, or more than 50 million
  // lenslets.
  explicit LensArray(const LensArraySpec& spec);

  const LensArraySpec& spec() const { return spec_; }
  LensLayout layout() const { return spec_.layout; }
  double pitch_mm() const { return spec_.pitch_mm; }
  double focal_mm() const { return spec_.focal_mm; }
  double px_per_mm() const { return spec_.dpi / 25.4; }
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  int size() const { return rows_ * cols_; }
  // Print size in pixels: the sheet at the print resolution, rounded.
  int print_width() const { return print_width_; }
  int print_height() const { return print_height_; }

  // Lenses per inch along a row, and lenslets per square inch (hex: 2 / (sqrt 3 p^2)).
  double LensesPerInch() const { return 25.4 / spec_.pitch_mm; }
  double LensletsPerSquareInch() const;
  // Vertical distance between lenslet rows, mm.
  double row_pitch_mm() const { return row_pitch_; }

  // Centre (principal point) of lenslet i (row-major) or (row, col), in sheet mm.
  Vec2 Centre(int i) const { return Centre(i / cols_, i % cols_); }
  Vec2 Centre(int row, int col) const {
    const double shift = (spec_.layout == LensLayout::kHex && (row & 1)) ? 0.5 * spec_.pitch_mm : 0;
    return Vec2(x0_ + col * spec_.pitch_mm + shift, y0_ + row * row_pitch_);
  }
  // The lenslet whose cell holds sheet point p (the nearest lattice centre: hexagonal cells for
  // kHex, squares for kSquare, strips for kLenticular), or -1 when that lattice site is not on the
  // sheet.
  int LensletAt(const Vec2& p_mm) const;
  // Half extents of a cell's bounding box, mm (hex: p/2 across, p/sqrt 3 to the vertices).
  Vec2 CellHalfExtent() const;
  // Tangent of the viewing angle, along x and along y, at which the line through the centre
  // lenslet's principal point leaves its cell (Section 8: beyond it the eye sees the next cell's
  // sub-image, "zoning"): (p/2) / f across; hex vertically (p / sqrt 3) / f; lenticular
  // vertically: infinity (no cells along y).
  Vec2 ZoningTangents() const;

  // Sheet mm of print pixel (x, y)'s centre, and the continuous print pixel of a sheet point.
  Vec2 SheetFromPixel(double x, double y) const {
    return Vec2((x + 0.5 - 0.5 * print_width_) / px_per_mm(),
                (y + 0.5 - 0.5 * print_height_) / px_per_mm());
  }
  Vec2 PixelFromSheet(const Vec2& p_mm) const {
    return Vec2(p_mm.x() * px_per_mm() + 0.5 * print_width_ - 0.5,
                p_mm.y() * px_per_mm() + 0.5 * print_height_ - 0.5);
  }

  // One line: "hex300: hexagonal, pitch 2.358 mm (134 lenslets/in^2), f 3 mm, 100 x 75 mm, ..."
  std::string Describe() const;

 private:
  LensArraySpec spec_;
  int rows_ = 0, cols_ = 0;
  int print_width_ = 0, print_height_ = 0;
  double row_pitch_ = 0;
  double x0_ = 0, y0_ = 0;  // centre of lenslet (0, 0)
};

// Where the array sits in the light field's scene, like a desired camera (Section 8, Fig. 8-4).
// rotation's rows are the sheet's x (right) and y (down) axes and the direction from the viewer
// into the sheet, in world coordinates (the OpenCV camera convention); the viewer is on the side
// of -rotation.row(2). centre is the sheet centre on the lenses' principal plane.
struct ArrayPlacement {
  Vec3 centre = Vec3::Zero();
  Mat3 rotation = Mat3::Identity();
  double world_per_mm = 1.0;  // scene units per sheet millimetre

  // World point of sheet point (x, y, z) mm (z towards the viewer).
  Vec3 WorldFromSheet(const Vec3& p_mm) const {
    return centre + world_per_mm * (p_mm.x() * rotation.row(0).transpose() +
                                    p_mm.y() * rotation.row(1).transpose() -
                                    p_mm.z() * rotation.row(2).transpose());
  }
  // Sheet mm of a world point (inverse of WorldFromSheet).
  Vec3 SheetFromWorld(const Vec3& p_world) const {
    const Vec3 r = rotation * (p_world - centre) / world_per_mm;
    return Vec3(r.x(), r.y(), -r.z());
  }
};

}  // namespace drlf
