#pragma once
// Image comparison in linear light: MSE and PSNR (peak 1), optionally over a mask; and the
// sharpness of one image (gradient energy).

#include <optional>
#include <vector>

#include "drlf/image/image.h"

namespace drlf {

// Mean squared error over the RGB channels of two same-sized images, in linear light (or in the
// encoded values when compare_encoded is set, e.g. sRGB codes / 255 as image metrics usually do).
// mask (optional, width*height) selects the pixels that count. Throws std::invalid_argument for
// mismatched sizes or an empty mask.
double MeanSquaredError(const Image& a, const Image& b, const std::vector<uint8_t>* mask = nullptr,
                        bool compare_encoded = true);

// PSNR in dB for a peak of 1: 10 log10(1 / MSE); +inf for identical images.
double Psnr(const Image& a, const Image& b, const std::vector<uint8_t>* mask = nullptr,
            bool compare_encoded = true);

// Mean linear RGB over the masked pixels (all when mask is null).
Vec3f MeanColor(const Image& a, const std::vector<uint8_t>* mask = nullptr);

// How GradientEnergy differentiates the luminance.
enum class GradientStencil {
  kSobel,              // the 3x3 Sobel operator (OpenCV's cv::Sobel, in float)
  kCentralDifference,  // (l[x + 1] - l[x - 1]) / 2 along each axis
};

// Sharpness of an image: the mean squared gradient magnitude of its sRGB-encoded luminance
// (EncodedLuminance) over the region (the whole image when nullopt; clipped to the image). The
// stencils read only pixels of the region, so its outermost pixel ring is left out, and so are
// the pixels whose `weight` (when given: one channel, float, the image's size) is <= 0. Returns 0
// when the clipped region is smaller than 3x3 or no pixel is left. Throws std::invalid_argument
// when the weight image's size differs from the image's.
double GradientEnergy(const Image& image, const std::optional<PixelRegion>& region = std::nullopt,
                      const Image* weight = nullptr,
                      GradientStencil stencil = GradientStencil::kSobel);

}  // namespace drlf
