#include "drlf/aperture/aperture.h"

#include <cmath>

#include "drlf/util/error.h"

namespace drlf {

std::string ToString(ApertureShape s) { return std::string(kApertureShapeNames.Name(s)); }

std::string ToString(Vignetting v) { return std::string(kVignettingNames.Name(v)); }

std::optional<ApertureShape> NamedApertureShape(std::string_view name) {
  const auto s = kApertureShapeNames.Find(name);
  if (s == ApertureShape::kImage) return std::nullopt;
  return s;
}

std::string NamedApertureShapeChoices() {
  std::string out;
  for (const ApertureShape s :
       {ApertureShape::kBox, ApertureShape::kTent, ApertureShape::kGaussian, ApertureShape::kDisc})
    out += (out.empty() ? "" : s == ApertureShape::kDisc ? " or " : ", ") + ToString(s);
  return out;
}

namespace {

// Numerical integral of a kernel over its support square (midpoint rule, fine enough for
// normalising weights of irregular camera sets).
double IntegrateKernel(const Aperture& a) {
  const int n = 512;
  const double h = a.half_width();
  const double step = 2 * h / n;
  double sum = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) sum += a.Weight(-h + (i + 0.5) * step, -h + (j + 0.5) * step);
  return sum * step * step;
}

}  // namespace

Aperture::Aperture(ApertureShape shape, double size) : shape_(shape), size_(size) {
  if (!std::isfinite(size) || size <= 0)
    ThrowInvalidArgument("aperture size must be a positive number of camera spacings, got {}",
                         size);
  if (shape == ApertureShape::kImage)
    ThrowInvalidArgument("an image aperture needs its filter: use Aperture::FromImage");
  switch (degenerate() ? ApertureShape::kTent : shape) {
    case ApertureShape::kBox: integral_ = support() * support(); break;
    case ApertureShape::kTent: integral_ = half_width() * half_width(); break;
    default: integral_ = IntegrateKernel(*this); break;
  }
}

Aperture Aperture::FromImage(const Image& filter, double size) {
  if (filter.empty()) ThrowInvalidArgument("aperture filter image is empty");
  if (!std::isfinite(size) || size <= 0)
    ThrowInvalidArgument("aperture size must be a positive number of camera spacings, got {}",
                         size);
  Image grey(filter.width(), filter.height(), 1);
  double total = 0;
  for (int y = 0; y < filter.height(); ++y)
    for (int x = 0; x < filter.width(); ++x) {
      const float v = std::max(0.0f, filter.LinearAt(x, y, 0));
      grey.at(x, y, 0) = v;
      total += v;
    }
  if (!(total > 0))
    ThrowInvalidArgument("aperture filter image is all zero: it would pass no light");
  Aperture a;
  a.shape_ = ApertureShape::kImage;
  a.size_ = size;
  a.filter_ = std::make_shared<const Image>(std::move(grey));
  a.integral_ = IntegrateKernel(a);
  return a;
}

double Aperture::ImageWeight(double x, double y) const {
  // The image spans the support square; pixel centres at integer coordinates, so offset x maps
  // to u = (x / size + 0.5) * W - 0.5.
  const Image& f = *filter_;
  const double u = (x / support() + 0.5) * f.width() - 0.5;
  const double v = (y / support() + 0.5) * f.height() - 0.5;
  Vec3f c;
  if (!f.Bilerp(u, v, &c)) return 0.0;
  return c[0];
}

Aperture Aperture::Elliptical(double aspect, double angle_deg) const {
  if (!(aspect > 0 && aspect <= 1))
    ThrowInvalidArgument("aperture aspect must be in (0, 1], got {}", aspect);
  if (!std::isfinite(angle_deg)) ThrowInvalidArgument("aperture angle must be finite");
  Aperture a = *this;
  a.integral_ = integral_ / aspect_ * aspect;  // the round filter's, times the new aspect
  a.aspect_ = aspect;
  a.angle_deg_ = angle_deg;
  a.cos_ = std::cos(Radians(angle_deg));
  a.sin_ = std::sin(Radians(angle_deg));
  a.elliptical_ = aspect != 1 || angle_deg != 0;
  if (!a.elliptical_) a.cos_ = 1, a.sin_ = 0;
  return a;
}

double Aperture::reach() const {
  const double h = half_width();
  if (!elliptical() || shape_ == ApertureShape::kDisc) return h;  // inside the round disc
  const double c = std::abs(cos_), s = std::abs(sin_);
  return std::max(h * c + aspect_ * h * s, h * s + aspect_ * h * c);
}

double Aperture::LatticeSum(double ox, double oy) const {
  const double h = reach();
  // Lattice points ox + i inside [-h, h): i from ceil(-h - ox) to floor(h - ox).
  const int i0 = static_cast<int>(std::ceil(-h - ox)), i1 = static_cast<int>(std::floor(h - ox));
  const int j0 = static_cast<int>(std::ceil(-h - oy)), j1 = static_cast<int>(std::floor(h - oy));
  double sum = 0;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) sum += Weight(ox + i, oy + j);
  return sum;
}

}  // namespace drlf
