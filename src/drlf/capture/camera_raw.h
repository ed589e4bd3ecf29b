#pragma once
// Camera raw files (DNG, CR2/CR3, NEF, ARW, RAF, ...) through LibRaw: the unprocessed Bayer
// mosaic with the levels, the colour filter layout and the colour data the file states, so the
// corrections of thesis Section 9.1 can run on sensor values and the colour is decoded after.

#include <array>
#include <filesystem>
#include <string>

#include "drlf/capture/demosaic.h"
#include "drlf/image/image.h"
#include "drlf/math/math.h"

namespace drlf {

struct CameraRawFrame {
  // One-channel float mosaic of the visible area, in the sensor's orientation (the file's
  // rotation flag is not applied): (code - black) / (white - black) per pixel, so 0 is the
  // black level and 1 the white level. Not clipped (noise below black stays negative).
  Image mosaic;
  BayerPattern pattern = BayerPattern::kRGGB;  // layout of the visible area's top-left 2x2
  // Black level, in raw codes, of each position of the 2x2 cell, index (y & 1) * 2 + (x & 1):
  // LibRaw's common black plus its per-channel and per-position (cblack) parts.
  std::array<double, 4> black = {0, 0, 0, 0};
  double white = 0;  // white (saturation) level in raw codes (LibRaw's maximum)
  // As-shot white balance: multipliers of camera R, G, B, normalised to G = 1 (LibRaw's
  // cam_mul). When the file has none (has_as_shot_white_balance false) it is the daylight one.
  Vec3 as_shot_white_balance = Vec3::Ones();
  bool has_as_shot_white_balance = false;
  // Daylight white balance derived from the colour matrix (LibRaw's pre_mul), G = 1.
  Vec3 daylight_white_balance = Vec3::Ones();
  // Linear sRGB from white-balanced camera RGB (LibRaw's rgb_cam; rows sum to 1, so balanced
  // white stays white); the identity when the file and LibRaw know no colour matrix.
  Mat3 srgb_from_camera = Mat3::Identity();
  // Camera RGB from CIE XYZ (LibRaw's cam_xyz, a DNG's ColorMatrix); zero when unknown.
  Mat3 camera_from_xyz = Mat3::Zero();
  bool has_color_matrix = false;
  std::string make, model;
};

// True when the path's extension names a camera raw format (.dng, .cr2, .cr3, .crw, .nef, .nrw,
// .arw, .srf, .sr2, .raf, .orf, .rw2, .pef, .srw, .raw, .rwl, .3fr, .iiq, .erf, .kdc, .dcr,
// .mrw, .mos, .x3f), any case.
bool IsCameraRawPath(const std::filesystem::path& path);

// Reads a camera raw file through LibRaw (open, unpack; no processing). Throws InputError naming
// the file, on one line, when LibRaw cannot open or decode it (truncated or corrupt data
// included), or when it holds no 2x2 Bayer mosaic (X-Trans, Foveon, linear DNG, 4-colour).
CameraRawFrame ReadCameraRaw(const std::filesystem::path& path);

// Multiplies every pixel of a mosaic by the multiplier of its colour (R, G, B). Throws
// std::invalid_argument for a non-raw image or a non-positive or non-finite multiplier.
void ApplyWhiteBalance(Image* mosaic, BayerPattern pattern, const Vec3& multipliers);

// out = matrix * rgb at every pixel of a float RGB image (linear light). Throws
// std::invalid_argument for an image with fewer than 3 channels.
Image ApplyColorMatrix(const Image& rgb, const Mat3& matrix);

}  // namespace drlf
