#pragma once
// Synthetic apertures (thesis Section 4.1): a weighting function w(x, y) on the camera surface in
// units of camera spacing, centred where each desired ray crosses C, with support width delta.

#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "drlf/image/image.h"
#include "drlf/math/math.h"
#include "drlf/util/enum_names.h"

namespace drlf {

enum class ApertureShape { kBox, kTent, kGaussian, kDisc, kImage };

// Behaviour where the aperture reaches past the populated camera surface (Fig. 4-4).
enum class Vignetting {
  kRaw,          // weights normalised over the ideal, unbounded camera lattice: the image darkens
  kRenormalize,  // weights renormalised per pixel over the samples actually used (the fix)
};

// The names of the shapes and modes, for every reader and writer (util/enum_names.h). kImage is
// named "image" in view files; elsewhere an image aperture is given by its file.
inline constexpr EnumNames<ApertureShape, 6> kApertureShapeNames{
    "aperture shape",
    {{{ApertureShape::kBox, "box"},
      {ApertureShape::kTent, "tent"},
      {ApertureShape::kGaussian, "gaussian"},
      {ApertureShape::kDisc, "disc"},
      {ApertureShape::kDisc, "disk"},
      {ApertureShape::kImage, "image"}}}};
inline constexpr EnumNames<Vignetting, 3> kVignettingNames{
    "vignetting mode",
    {{{Vignetting::kRaw, "raw"},
      {Vignetting::kRenormalize, "renormalize"},
      {Vignetting::kRenormalize, "renormalise"}}}};
// The shapes a name gives (every shape but kImage): "box", "Disc", "disk"; nullopt otherwise.
std::optional<ApertureShape> NamedApertureShape(std::string_view name);
// "box, tent, gaussian or disc".
std::string NamedApertureShapeChoices();

std::string ToString(ApertureShape s);
std::string ToString(Vignetting v);

class Aperture {
 public:
  // Apertures too small to hold a camera for every ray (narrower than one camera spacing; a disc
  // narrower than sqrt 2) degenerate to the classic light field: bilinear interpolation between
  // the four nearest cameras (a tent of width 2).
  static double MinSize(ApertureShape shape) {
    return shape == ApertureShape::kDisc ? std::sqrt(2.0) : 1.0;
  }

  Aperture() = default;
  // Throws std::invalid_argument for a non-finite or non-positive size, or kImage (use FromImage).
  Aperture(ApertureShape shape, double size);
  // A custom filter: the image's first channel (linear) stretched over the support square of
  // width size, its centre at the aperture centre. Throws std::invalid_argument for an empty or
  // all-zero image.
  static Aperture FromImage(const Image& filter, double size);

  // An elliptical, turned copy of this filter (Section 4.1's filters need not be round): its
  // height is `aspect` times its width, aspect in (0, 1], and its width runs at angle_deg from the
  // camera surface's s axis towards t. The weight at offset (x, y) is the round filter's at
  // (u, v / aspect), (u, v) being (x, y) turned by -angle_deg; the integral scales by aspect.
  // aspect 1 and angle 0 give this filter unchanged. A degenerate aperture stays bilinear. Throws
  // std::invalid_argument for an aspect outside (0, 1] or a non-finite angle.
  Aperture Elliptical(double aspect, double angle_deg) const;

  ApertureShape shape() const { return shape_; }
  double aspect() const { return aspect_; }
  double angle_deg() const { return angle_deg_; }
  // Whether the filter is turned or squashed (and not degenerate): Weight transforms its offsets.
  bool elliptical() const { return elliptical_ && !degenerate(); }
  // The rows of the map from an offset (x, y) to the round filter's (u, v / aspect):
  // u = frame_u . (x, y), v / aspect = frame_v . (x, y). For renderers that mirror Weight.
  Vec2 frame_u() const { return Vec2(cos_, sin_); }
  Vec2 frame_v() const { return Vec2(-sin_ / aspect_, cos_ / aspect_); }
  // The size asked for (delta, in camera spacings; the disc's diameter).
  double size() const { return size_; }
  // The support actually used: size(), or 2 for the degenerate bilinear case.
  double support() const { return degenerate() ? 2.0 : size_; }
  bool degenerate() const { return size_ < MinSize(shape_); }
  double half_width() const { return 0.5 * support(); }
  // Half the side of the axis-aligned square that holds the support: half_width(), or for an
  // elliptical box, tent, Gaussian or image filter the reach of its turned rectangle. The walks
  // over the cameras under an aperture use it.
  double reach() const;

  // Kernel value at offset (x, y) from the aperture centre, unnormalised; 0 outside the support.
  // The box is half-open, [-d/2, d/2), so an integer width covers exactly that many cameras.
  double Weight(double x, double y) const {
    if (elliptical()) {
      const double u = cos_ * x + sin_ * y, v = (cos_ * y - sin_ * x) / aspect_;
      x = u;
      y = v;
    }
    const double h = half_width();
    if (!(x >= -h && x < h && y >= -h && y < h)) return 0.0;
    if (degenerate()) return (1.0 - std::abs(x)) * (1.0 - std::abs(y));
    switch (shape_) {
      case ApertureShape::kBox: return 1.0;
      case ApertureShape::kTent: return (1.0 - std::abs(x) / h) * (1.0 - std::abs(y) / h);
      case ApertureShape::kGaussian: {
        // sigma = delta / 6: the support holds +-3 sigma.
        const double s = size_ / 6.0;
        return std::exp(-(x * x + y * y) / (2.0 * s * s));
      }
      case ApertureShape::kDisc: return x * x + y * y < h * h ? 1.0 : 0.0;
      case ApertureShape::kImage: return ImageWeight(x, y);
    }
    return 0.0;
  }

  // Sum of the kernel over the unit lattice offset by (ox, oy): sum_ij w(ox + i, oy + j). Raw
  // normalisation divides by it, so weights of a fully populated lattice sum to exactly 1 for
  // every sub-camera offset (Section 4.1).
  double LatticeSum(double ox, double oy) const;
  // Integral of the kernel over the plane (normalisation for cameras off any lattice).
  double Integral() const { return integral_; }
  // The filter of an image aperture (FromImage), null for the analytic shapes. For renderers that
  // mirror Weight elsewhere (the OpenGL renderer's shader).
  const Image* filter_image() const { return filter_.get(); }

 private:
  double ImageWeight(double x, double y) const;

  ApertureShape shape_ = ApertureShape::kTent;
  double size_ = 2.0;
  double integral_ = 4.0;
  double aspect_ = 1.0, angle_deg_ = 0.0, cos_ = 1.0, sin_ = 0.0;
  bool elliptical_ = false;
  std::shared_ptr<const Image> filter_;
};

}  // namespace drlf
