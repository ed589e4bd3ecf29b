#pragma once
// Raw frame correction of thesis Section 9.1: dark frames averaged into a master dark and
// subtracted, a flat field scaled to a chosen value, hot pixels found and repaired.
//
// A raw frame is a one-channel float Image (PixelFormat::kF32, linear) of sensor values as a
// fraction of full scale: code / (2^bits - 1) for integer files. No colour decoding is applied.

#include <filesystem>
#include <vector>

#include "drlf/capture/demosaic.h"
#include "drlf/image/image.h"

namespace drlf {

// Reads a one-channel raw mosaic (8- or 16-bit PGM, PNG, TIFF, or float EXR/PFM) through
// OpenImageIO as values in [0, 1] of full scale. A file with several identical channels is
// accepted as grey. Throws InputError naming the file when it is unreadable or has colour.
Image ReadRawFrame(const std::filesystem::path& path);

// The per-pixel mean of N dark frames (Section 9.1: "captured 10 dark images and then averaged
// them"). Throws std::invalid_argument for no frames, mismatched sizes or non-raw images.
Image MasterDark(const std::vector<Image>& darks);

// raw - dark, per pixel (not clipped, so the noise stays unbiased). Throws std::invalid_argument
// for mismatched sizes.
Image SubtractDark(const Image& raw, const Image& dark);

// Gain image of a flat field (Section 9.1): target / flat, per pixel, for a dark-subtracted flat.
// Pixels whose flat value is below min_fraction of the flat's median cannot be corrected: their
// gain is 0 and they are set in *dead (width*height, may be null) for repair.
Image FlatFieldGain(const Image& flat, double target, double min_fraction = 0.05,
                    std::vector<uint8_t>* dead = nullptr);

// Rescales a flat-field gain (FlatFieldGain of `flat`) per colour of a Bayer mosaic by that
// colour's median in the flat over the green median, so the flat removes vignetting and pixel
// gains but keeps the sensor's balance between colours (the white balance and colour matrix of
// a camera raw file, applied after, expect it); the target then is what the flat's green maps
// to. Zero gains (dead pixels) stay zero. Throws std::invalid_argument for mismatched sizes or
// a black flat.
void KeepColourBalance(Image* gain, const Image& flat, BayerPattern pattern);

// The median of the values of one colour (0 R, 1 G, 2 B) of a Bayer mosaic.
double ColourMedian(const Image& raw, BayerPattern pattern, int colour);

// The median of a raw frame's values (the default flat-field target is the flat's median).
double MedianValue(const Image& raw);

// raw * gain, per pixel.
Image ApplyFlatField(const Image& raw, const Image& gain);

// Hot pixels of a master dark: value above median + max(sigmas * robust sigma, min_excess), the
// robust sigma being 1.4826 * the median absolute deviation. Returns a width*height mask.
std::vector<uint8_t> DetectHotPixels(const Image& master_dark, double sigmas = 6.0,
                                     double min_excess = 0.01);

// Impulses in one frame (hot or dead pixels without a dark frame): a pixel above the largest or
// below the smallest of its 8 same-colour neighbours (offsets of 0 or +-2, valid for every Bayer
// layout) by more than threshold (fraction of full scale). Returns a width*height mask.
std::vector<uint8_t> DetectImpulses(const Image& raw, double threshold = 0.1);

// Replaces every masked pixel of a mosaic by the median of its unmasked same-colour neighbours
// (offsets of 0 or +-2, then +-4 when all of those are masked). Returns how many were repaired.
int RepairPixels(Image* raw, const std::vector<uint8_t>& mask);

// Clamps every value of a float image to [lo, hi].
void ClampValues(Image* image, float lo = 0.0f, float hi = 1.0f);

}  // namespace drlf
