#include "drlf/image/metrics.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>

namespace drlf {

double MeanSquaredError(const Image& a, const Image& b, const std::vector<uint8_t>* mask,
                        bool compare_encoded) {
  if (a.width() != b.width() || a.height() != b.height())
    ThrowInvalidArgument("MeanSquaredError: sizes differ ({}x{} vs {}x{})", a.width(), a.height(),
                         b.width(), b.height());
  if (mask && mask->size() != static_cast<size_t>(a.width()) * a.height())
    ThrowInvalidArgument("MeanSquaredError: mask size does not match image");
  double sum = 0;
  size_t n = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      if (mask && !(*mask)[static_cast<size_t>(y) * a.width() + x]) continue;
      Vec3f pa = a.LinearRgbAt(x, y), pb = b.LinearRgbAt(x, y);
      for (int c = 0; c < 3; ++c) {
        double va = pa[c], vb = pb[c];
        if (compare_encoded) {
          va = LinearToSrgb(static_cast<float>(va));
          vb = LinearToSrgb(static_cast<float>(vb));
        }
        sum += (va - vb) * (va - vb);
      }
      ++n;
    }
  if (n == 0) ThrowInvalidArgument("MeanSquaredError: mask selects no pixel");
  return sum / (3.0 * n);
}

double Psnr(const Image& a, const Image& b, const std::vector<uint8_t>* mask,
            bool compare_encoded) {
  const double mse = MeanSquaredError(a, b, mask, compare_encoded);
  if (mse == 0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(1.0 / mse);
}

Vec3f MeanColor(const Image& a, const std::vector<uint8_t>* mask) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  size_t n = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      if (mask && !(*mask)[static_cast<size_t>(y) * a.width() + x]) continue;
      sum += a.LinearRgbAt(x, y).cast<double>();
      ++n;
    }
  if (n == 0) return Vec3f::Zero();
  return (sum / static_cast<double>(n)).cast<float>();
}

double GradientEnergy(const Image& image, const std::optional<PixelRegion>& region,
                      const Image* weight, GradientStencil stencil) {
  const PixelRegion r =
      ClipRegion(region.value_or(PixelRegion{0, 0, image.width(), image.height()}), image.width(),
                 image.height());
  if (r.width < 3 || r.height < 3) return 0.0;
  if (weight && (weight->width() != image.width() || weight->height() != image.height()))
    ThrowInvalidArgument("GradientEnergy: weight image size differs");
  cv::Mat luma(r.height, r.width, CV_32F);
  for (int y = 0; y < r.height; ++y) {
    float* row = luma.ptr<float>(y);
    for (int x = 0; x < r.width; ++x)
      row[x] = EncodedLuminance(image.LinearRgbAt(r.x + x, r.y + y));
  }
  cv::Mat gx, gy;
  if (stencil == GradientStencil::kSobel) {
    // OpenCV's float Sobel sums the taps in an order of its own (and another in the SIMD lanes
    // than in a row's tail): kept, so that the energies stay the ones it gave.
    cv::Sobel(luma, gx, CV_32F, 1, 0, 3);
    cv::Sobel(luma, gy, CV_32F, 0, 1, 3);
  }
  double sum = 0;
  size_t count = 0;
  for (int y = 1; y < r.height - 1; ++y)
    for (int x = 1; x < r.width - 1; ++x) {
      if (weight && !(weight->at(r.x + x, r.y + y, 0) > 0)) continue;
      if (stencil == GradientStencil::kSobel) {
        const float a = gx.at<float>(y, x), b = gy.at<float>(y, x);
        sum += static_cast<double>(a) * a + static_cast<double>(b) * b;
      } else {
        const double a = 0.5 * (luma.at<float>(y, x + 1) - luma.at<float>(y, x - 1));
        const double b = 0.5 * (luma.at<float>(y + 1, x) - luma.at<float>(y - 1, x));
        sum += a * a + b * b;
      }
      ++count;
    }
  return count ? sum / count : 0.0;
}

}  // namespace drlf
