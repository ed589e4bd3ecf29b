#pragma once
// Bayer mosaics and demosaicing (thesis Section 9.1: a gRBG sensor, a 2x2 colour interpolation
// filter, then resampling to the renderer's size: image/resample.h).

#include <optional>
#include <string>
#include <vector>

#include "drlf/image/image.h"

namespace drlf {

// The four Bayer layouts, named by the top-left 2x2 block read row by row: kGRBG is the thesis'
// gRBG (row 0: G R G R ..., row 1: B G B G ...).
enum class BayerPattern { kRGGB, kBGGR, kGRBG, kGBRG };

std::string ToString(BayerPattern p);  // "rggb", "bggr", "grbg", "gbrg"
// Parses a layout name (any case, "gRBG" too); nullopt when it is not one of the four.
std::optional<BayerPattern> ParseBayerPattern(const std::string& text);

// Colour (0 R, 1 G, 2 B) of the sensor element at pixel (x, y).
inline int BayerColorAt(BayerPattern p, int x, int y) {
  static constexpr int kLayouts[4][4] = {
      {0, 1, 1, 2}, {2, 1, 1, 0}, {1, 0, 2, 1}, {1, 2, 0, 1}};  // rows of the 2x2 block
  return kLayouts[static_cast<int>(p)][(y & 1) * 2 + (x & 1)];
}

// Samples a linear RGB image through a colour filter array: a one-channel float mosaic holding
// at each pixel the channel BayerColorAt() names (the forward model used by tests and `synth`).
Image MosaicFromRgb(const Image& rgb, BayerPattern pattern);

enum class DemosaicMethod {
  kTwoByTwo,     // the thesis' 2x2 filter: R, B and the mean of the two G of the 2x2 block whose
                 // top-left is the pixel (so colours sit half a pixel off; fast, soft, fringes)
  kBilinear,     // OpenCV's bilinear interpolation of each colour plane (cv::demosaicing)
  kMalvar,       // Malvar, He and Cutler 2004: gradient-corrected bilinear, 5x5 linear filters
  kEdgeAware,    // OpenCV's edge-aware Bayer conversion (cv::COLOR_Bayer..2BGR_EA)
  kDirectional,  // drlf's edge-directed method: Hamilton-Adams gradient-corrected green along
                 // rows and columns, weighted by the local variation of the colour difference
                 // in each direction (after Menon, Andriani and Calvagno 2007), then red and
                 // blue by directional colour-difference interpolation
  // LibRaw's own algorithms (its user_qual), run on the mosaic through LibRaw::open_bayer:
  kVng,   // variable number of gradients (1)
  kPpg,   // patterned pixel grouping (2)
  kAhd,   // adaptive homogeneity-directed, Hirakawa and Parks 2005 (3)
  kDcb,   // DCB (4)
  kDht,   // DHT (11)
  kAahd,  // modified AHD (12)
};
// "2x2", "bilinear", "malvar", "edge-aware", "directional", "vng", "ppg", "ahd", "dcb", "dht",
// "aahd".
std::string ToString(DemosaicMethod m);
std::optional<DemosaicMethod> ParseDemosaicMethod(const std::string& text);
// Every method, in the order above.
const std::vector<DemosaicMethod>& AllDemosaicMethods();
// True for the methods that run inside LibRaw.
bool IsLibRawMethod(DemosaicMethod m);

// Demosaics a one-channel float mosaic into a float linear RGB image of the same size. Values
// are not clipped, except by the LibRaw methods, which work on 16-bit codes: they keep values
// in [0, max(1, largest value)] to 1/65535 of that range and clip negative values to 0. Throws
// std::invalid_argument for a non-raw image or one smaller than 2x2.
Image Demosaic(const Image& mosaic, BayerPattern pattern, DemosaicMethod method);

}  // namespace drlf
