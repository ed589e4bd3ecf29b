#pragma once
// Shared pieces of the analysis layer: the cameras that vote for a reference camera, crops of a
// camera, and views in encoded values.

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

#include "drlf/aperture/aperture.h"
#include "drlf/image/image.h"
#include "drlf/lightfield/lightfield.h"
#include "drlf/render/desired_camera.h"

namespace drlf {

// The desired camera that sees only `region` of `camera`: same centre and orientation, the
// principal point moved so that its pixel (0, 0) is the region's (x, y). Throws
// std::invalid_argument for an empty region.
DesiredCamera CropCamera(const DesiredCamera& camera, const PixelRegion& region);

// Indices of the cameras that vote for the reference camera: those under the aperture centred at
// the foot of its centre on C (all cameras when aperture is nullopt), minus the excluded ones.
// Throws InputError when none is left.
std::vector<int> VotingCameras(const LightField& lf, const DesiredCamera& reference,
                               const std::optional<Aperture>& aperture,
                               const std::vector<uint8_t>& excluded);

// A view as packed float RGB, in linear light or in encoded (sRGB) values in [0, 1], for the
// plane sweep's inner loop: bilinear samples without per-sample decoding. Follows the conventions
// of Image::Bilerp (pixel centres at integers; off the image: no sample; the outer half pixel
// repeats the edge).
class RgbView {
 public:
  RgbView(const Image& image, bool encoded);
  int width() const { return width_; }
  int height() const { return height_; }
  Vec3f At(int x, int y) const {
    const float* p = &rgb_[(static_cast<size_t>(y) * width_ + x) * 3];
    return Vec3f(p[0], p[1], p[2]);
  }
  bool Bilerp(double x, double y, Vec3f* rgb) const {
    if (!(x >= -0.5 && y >= -0.5 && x <= width_ - 0.5 && y <= height_ - 0.5)) return false;
    const float cx = std::clamp(static_cast<float>(x), 0.0f, static_cast<float>(width_ - 1));
    const float cy = std::clamp(static_cast<float>(y), 0.0f, static_cast<float>(height_ - 1));
    const int x0 = std::min(static_cast<int>(cx), width_ - 2 < 0 ? 0 : width_ - 2);
    const int y0 = std::min(static_cast<int>(cy), height_ - 2 < 0 ? 0 : height_ - 2);
    const float fx = cx - x0, fy = cy - y0;
    const size_t stride = static_cast<size_t>(width_) * 3;
    const float* a = &rgb_[static_cast<size_t>(y0) * stride + x0 * 3];
    const size_t dx = width_ > 1 ? 3 : 0, dy = height_ > 1 ? stride : 0;
    for (int c = 0; c < 3; ++c) {
      const float top = a[c] + fx * (a[c + dx] - a[c]);
      const float bottom = a[c + dy] + fx * (a[c + dy + dx] - a[c + dy]);
      (*rgb)[c] = top + fy * (bottom - top);
    }
    return true;
  }
  // Catmull-Rom (a = -1/2) where the 4x4 taps lie on the image, Bilerp otherwise.
  bool Bicubic(double x, double y, Vec3f* rgb) const {
    if (!(x >= -0.5 && y >= -0.5 && x <= width_ - 0.5 && y <= height_ - 0.5)) return false;
    const float cx = std::clamp(static_cast<float>(x), 0.0f, static_cast<float>(width_ - 1));
    const float cy = std::clamp(static_cast<float>(y), 0.0f, static_cast<float>(height_ - 1));
    const int x0 = static_cast<int>(cx), y0 = static_cast<int>(cy);
    if (x0 < 1 || y0 < 1 || x0 + 2 > width_ - 1 || y0 + 2 > height_ - 1) return Bilerp(x, y, rgb);
    float wx[4], wy[4];
    CubicWeights(cx - x0, wx);
    CubicWeights(cy - y0, wy);
    const size_t stride = static_cast<size_t>(width_) * 3;
    const float* a = &rgb_[static_cast<size_t>(y0 - 1) * stride + (x0 - 1) * 3];
    for (int c = 0; c < 3; ++c) {
      float sum = 0;
      for (int j = 0; j < 4; ++j) {
        float row = 0;
        for (int i = 0; i < 4; ++i) row += wx[i] * a[j * stride + i * 3 + c];
        sum += wy[j] * row;
      }
      (*rgb)[c] = sum;
    }
    return true;
  }
  // Catmull-Rom weights of the taps at -1, 0, 1, 2 for a fraction t in [0, 1].
  static void CubicWeights(float t, float w[4]) {
    const float t2 = t * t, t3 = t2 * t;
    w[0] = 0.5f * (-t3 + 2 * t2 - t);
    w[1] = 0.5f * (3 * t3 - 5 * t2 + 2);
    w[2] = 0.5f * (-3 * t3 + 4 * t2 + t);
    w[3] = 0.5f * (t3 - t2);
  }

 private:
  int width_ = 0, height_ = 0;
  std::vector<float> rgb_;
};

// An image as a CV_32FC3 matrix of sRGB-encoded values in [0, 1] (OpenCV's channel order is not
// used by the edge-aware filters, so RGB is kept).
cv::Mat EncodedRgbMat(const Image& image);

// Grey sRGB-encoded luminance (Rec. 709 weights on linear light, then encoded), CV_32F in [0, 1].
cv::Mat EncodedLumaMat(const Image& image);

}  // namespace drlf
