#include "drlf/render/coherent_jobs.h"

#include <algorithm>
#include <cmath>

#include "drlf/image/color.h"

namespace drlf::coherent {

void ToFloat(const Mat3& H, float* out) {
  const double s = H.cwiseAbs().maxCoeff();
  const double k = s > 0 ? 1.0 / s : 1.0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[3 * r + c] = static_cast<float>(H(r, c) * k);
}

bool IsOnSurface(const CameraSurface& surface, const Vec3& p) {
  const double spacing = std::max(surface.s_axis().norm(), surface.t_axis().norm());
  return std::abs(surface.Distance(p)) <= 1e-9 * std::max(1.0, spacing);
}

bool SimdCapable(const Image& image) {
  return image.format() == PixelFormat::kU8 && image.channels() >= 3 && image.size_bytes() >= 4;
}

bool FillAperture(const Aperture& ap, SpanJob* job) {
  job->half = static_cast<float>(ap.half_width());
  job->elliptical = ap.elliptical();
  job->frame_u[0] = static_cast<float>(ap.frame_u().x());
  job->frame_u[1] = static_cast<float>(ap.frame_u().y());
  job->frame_v[0] = static_cast<float>(ap.frame_v().x());
  job->frame_v[1] = static_cast<float>(ap.frame_v().y());
  if (ap.degenerate()) {
    job->shape = WeightShape::kBilinear;
    return true;
  }
  switch (ap.shape()) {
    case ApertureShape::kBox: job->shape = WeightShape::kBox; return true;
    case ApertureShape::kTent: job->shape = WeightShape::kTent; return true;
    case ApertureShape::kDisc: job->shape = WeightShape::kDisc; return true;
    case ApertureShape::kGaussian: {
      job->shape = WeightShape::kGaussian;
      const double s = ap.size() / 6.0;
      job->neg_inv_two_var = static_cast<float>(-1.0 / (2 * s * s));
      return true;
    }
    case ApertureShape::kImage: return false;
  }
  return false;
}

bool FillView(const Image* image, SpanJob* job) {
  if (!image) {
    job->pixels = nullptr;
    return true;
  }
  job->pixels = image->data<uint8_t>();
  job->width = image->width();
  job->height = image->height();
  job->channels = image->channels();
  job->size_bytes = static_cast<int64_t>(image->size_bytes());
  job->lut =
      image->encoding() == ColorEncoding::kSRGB ? SrgbU8ToLinearTable() : LinearU8ToLinearTable();
  return SimdCapable(*image);
}

}  // namespace drlf::coherent
