#include "drlf/analysis/sampling.h"

#include "drlf/image/color.h"
#include "drlf/render/render.h"
#include "drlf/util/error.h"

namespace drlf {

DesiredCamera CropCamera(const DesiredCamera& camera, const PixelRegion& region) {
  if (region.width <= 0 || region.height <= 0)
    ThrowInvalidArgument("CropCamera: empty region {}x{}", region.width, region.height);
  Mat3 shift = Mat3::Identity();
  shift(0, 2) = -region.x;
  shift(1, 2) = -region.y;
  const Mat34 P = shift * camera.projection().pixel_from_world();
  return DesiredCamera(Projection(P), region.width, region.height);
}

std::vector<int> VotingCameras(const LightField& lf, const DesiredCamera& reference,
                               const std::optional<Aperture>& aperture,
                               const std::vector<uint8_t>& excluded) {
  std::vector<int> voters;
  if (aperture) {
    const Vec2 st0 = lf.surface().st_from_world(reference.projection().centre());
    ForEachApertureCamera(lf, st0, *aperture, excluded,
                          [&](int i, double) { voters.push_back(i); });
  } else {
    for (size_t i = 0; i < lf.size(); ++i)
      if (excluded.empty() || !excluded[i]) voters.push_back(static_cast<int>(i));
  }
  if (voters.empty())
    ThrowInputError("no data camera lies under the aperture of the reference camera");
  return voters;
}

RgbView::RgbView(const Image& image, bool encoded)
    : width_(image.width()),
      height_(image.height()),
      rgb_(static_cast<size_t>(width_) * height_ * 3) {
  // Integer sRGB views in encoded space are their codes / max: no transfer function needed.
  const bool codes =
      encoded && image.format() != PixelFormat::kF32 && image.encoding() == ColorEncoding::kSRGB;
  const float scale = image.format() == PixelFormat::kU8 ? 1.0f / 255 : 1.0f / 65535;
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x)
      for (int c = 0; c < 3; ++c) {
        const int src = image.channels() < 3 ? 0 : c;
        const size_t i = (static_cast<size_t>(y) * width_ + x) * image.channels() + src;
        float v;
        if (codes)
          v = image.format() == PixelFormat::kU8 ? image.data<uint8_t>()[i] * scale
                                                 : image.data<uint16_t>()[i] * scale;
        else
          v = image.LinearAt(x, y, src);
        if (encoded && !codes) v = LinearToSrgb(std::clamp(v, 0.0f, 1.0f));
        rgb_[(static_cast<size_t>(y) * width_ + x) * 3 + c] = v;
      }
}

cv::Mat EncodedRgbMat(const Image& image) {
  cv::Mat m(image.height(), image.width(), CV_32FC3);
  for (int y = 0; y < image.height(); ++y) {
    auto* row = m.ptr<cv::Vec3f>(y);
    for (int x = 0; x < image.width(); ++x) {
      const Vec3f c = image.LinearRgbAt(x, y);
      for (int k = 0; k < 3; ++k) row[x][k] = LinearToSrgb(std::clamp(c[k], 0.0f, 1.0f));
    }
  }
  return m;
}

cv::Mat EncodedLumaMat(const Image& image) {
  cv::Mat m(image.height(), image.width(), CV_32F);
  for (int y = 0; y < image.height(); ++y) {
    auto* row = m.ptr<float>(y);
    for (int x = 0; x < image.width(); ++x) {
      const Vec3f c = image.LinearRgbAt(x, y);
      const float luma = 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2];
      row[x] = LinearToSrgb(std::clamp(luma, 0.0f, 1.0f));
    }
  }
  return m;
}

}  // namespace drlf
