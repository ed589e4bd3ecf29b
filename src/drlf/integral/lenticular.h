#pragma once
// Lenticular prints: views interlaced in strips under vertical cylindrical lenses, for a sheet's
// lenses per inch and a printer's dpi, and the pitch test strip that lenticular printers use to
// find the pitch at which their printer and sheet actually agree.

#include <string>
#include <vector>

#include "drlf/image/image.h"
#include "drlf/integral/lens_array.h"
#include "drlf/integral/quilt.h"

namespace drlf {

// Interlaces views (ordered left to right camera position, all the same size) for a lenticular
// array: the print column at phase u in [0, 1) across its lens (left to right) shows view
// N - 1 - floor(u N), because the lens sends the left of its strip to the right (an eye on the
// left sees the right of the strip: simulate.h). Each view is stretched over the sheet and sampled
// at its lens's centre and the pixel's row. Returns linear RGB of array.print_width() x
// print_height(). Throws InputError for a non-lenticular array, no views or views of different
// sizes.
Image InterlaceLenticular(const std::vector<Image>& views, const LensArray& array);

// Which view (0..n-1) the interlace puts at sheet x (mm), or -1 off the lenses.
int InterlacedViewAt(const LensArray& array, double x_mm, int n);

// The number of views a lenticular print interlaces (its row in Schema::kIntegral).
inline constexpr ParameterSpec kLenticularViewsSpec{
    "lenticular.views", {2, 256}, "", "views", true};

// The number of views a lenticular print interlaces by default: the printed pixels per lens
// (rounded, at least 2).
int DefaultLenticularViews(const LensArray& array);

// The views of a lenticular print as one quilt row: `views` tiles, each one sample per lens across
// and the print's rows (at most 2048) down, framed for the sheet's aspect.
QuiltLayout LenticularViewLayout(const LensArray& array, int views);

// The lenticular print of a light field (as drlf lenticular makes it): `views` views from
// QuiltCameras(lf, LenticularViewLayout(array, views), options), rendered with renderer and
// settings one after the other, interlaced (InterlaceLenticular). kLenticularViewsSpec's
// ParameterError for a count outside it; InputError as QuiltCameras and InterlaceLenticular.
Image RenderLenticular(const LightField& lf, const LensArray& array, int views,
                       const QuiltCameraOptions& options, const RenderSettings& settings,
                       const Renderer& renderer);

struct PitchTestOptions {
  double nominal_lpi = 75;
  double step_lpi = 0.1;    // pitch step between neighbouring bands
  int bands_each_side = 5;  // bands at nominal +- k * step, k = 1..bands_each_side
  double dpi = 600;
  double width_mm = 100;
  double band_mm = 8;    // height of each band
  double gap_mm = 1;     // grey gap between bands
  double label_mm = 18;  // left margin holding each band's pitch as text
};

struct PitchTestStrip {
  Image image;                // linear RGB at dpi
  std::vector<double> lpi;    // pitch of each band, top to bottom
  std::vector<int> band_top;  // first print row of each band
  int band_rows = 0;          // rows per band
  int label_px = 0;           // columns of the label margin
};

// The calibration strip: one band per trial pitch, each interlacing two views, black and white,
// at that pitch (two strips per lens). Seen through a sheet, the band whose pitch matches the
// sheet looks one flat tone across its width; the others show bands that repeat every
// 1 / |lpi - sheet lpi| inches. Each band is labelled with its pitch (Cairo text). Throws
// InputError for non-positive or absurd values.
PitchTestStrip MakePitchTestStrip(const PitchTestOptions& options);

}  // namespace drlf
