#pragma once
// Resampling an image to another size through OpenImageIO (ImageBufAlgo::resize), in linear light.

#include <string>

#include "drlf/image/image.h"

namespace drlf {

// Resamples any image to width x height with OpenImageIO's ImageBufAlgo::resize and the named
// filter ("lanczos3", "blackman-harris", "gaussian", "box", "triangle", ... ; OIIO's defaults
// widen the filter when shrinking, so downsampling is anti-aliased). Returns a float image in
// linear light with the input's channels. Throws std::invalid_argument for bad sizes or filter.
Image Resample(const Image& image, int width, int height, const std::string& filter = "lanczos3");

}  // namespace drlf
