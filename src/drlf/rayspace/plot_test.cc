// The Cairo plotting layer: rasters land where their data coordinates say, series are drawn in
// their colours, PDF output is a PDF, and bad paths are refused without leaving files.

#include "drlf/rayspace/plot.h"

#include <gtest/gtest.h>

#include <fstream>

#include "drlf/image/image_io.h"
#include "drlf/testing/testing.h"
#include "drlf/util/error.h"

namespace drlf {
namespace {

PlotFigure TestFigure() {
  PlotAxes ax;
  ax.title = "test";
  ax.x_label = "u (pixels)";
  ax.y_label = "s (cameras)";
  ax.x_range = {{0.0, 10.0}};
  ax.y_range = {{0.0, 10.0}};
  Image red = MakeRgbImage(2, 2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) red.at(x, y, 0) = 1;
  ax.raster = PlotRaster{red, 0, 5, 0, 5};  // lower-left quarter (y up)
  PlotSeries line;
  line.points = {Vec2(7.5, 0), Vec2(7.5, 10)};
  line.color = {0, 0, 1};
  line.width = 4;
  line.label = "blue";
  ax.series.push_back(line);
  PlotFigure fig;
  fig.panels = {ax};
  fig.panel_width = 300;
  fig.panel_height = 300;
  fig.png_scale = 1;
  return fig;
}

TEST(Plot, RasterAndSeriesLandAtTheirDataCoordinates) {
  testing::TempDir dir;
  const auto path = dir.path() / "fig.png";
  SaveFigure(TestFigure(), path);
  const Image img = ReadImage(path);
  ASSERT_EQ(img.width(), 300);
  ASSERT_EQ(img.height(), 300);
  // Plot area: x from 62 to 286, y from 30 to 254 (margins in plot.cc). Data (2.5, 2.5) is at
  // 62 + 0.25 * 224 = 118, 254 - 56 = 198; data (7.5, 8) at 230, 75; data (2.5, 8) at 118, 75.
  const Vec3f in_raster = img.LinearRgbAt(118, 198);
  EXPECT_GT(in_raster.x(), 0.9f);
  EXPECT_LT(in_raster.y(), 0.05f);
  const Vec3f on_line = img.LinearRgbAt(230, 75);
  EXPECT_GT(on_line.z(), 0.9f);
  EXPECT_LT(on_line.x(), 0.05f);
  const Vec3f empty = img.LinearRgbAt(118, 75);
  EXPECT_GT(empty.x(), 0.9f);
  EXPECT_GT(empty.z(), 0.9f);
}

TEST(Plot, PdfOutputAndRefusals) {
  testing::TempDir dir;
  const auto pdf = dir.path() / "fig.pdf";
  SaveFigure(TestFigure(), pdf);
  std::ifstream in(pdf, std::ios::binary);
  std::string head(4, '\0');
  in.read(head.data(), 4);
  EXPECT_EQ(head, "%PDF");
  EXPECT_THROW(SaveFigure(TestFigure(), pdf), OutputExistsError);
  EXPECT_THROW(SaveFigure(TestFigure(), dir.path() / "fig.svg"), InputError);
  EXPECT_THROW(SaveFigure(TestFigure(), dir.path() / "missing" / "fig.png"), InputError);
  EXPECT_THROW(SaveFigure(PlotFigure{}, dir.path() / "empty.png"), std::invalid_argument);
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1);
}

TEST(Plot, NiceTicksAndColorMaps) {
  const auto t = NiceTicks(-0.5, 0.5, 5);
  ASSERT_EQ(t.size(), 5u);
  EXPECT_DOUBLE_EQ(t[0], -0.4);
  EXPECT_DOUBLE_EQ(t[2], 0.0);
  const auto big = NiceTicks(0, 511, 5);
  EXPECT_DOUBLE_EQ(big[1] - big[0], 200);  // raw step 102 rounds up to 2 x 100
  const PlotColor mid = ColorMapAt(ColorMap::kHeat, 0.5);
  EXPECT_DOUBLE_EQ(mid.r, 1.0);
  EXPECT_DOUBLE_EQ(mid.g, 0.5);
  EXPECT_DOUBLE_EQ(mid.b, 0.0);
  EXPECT_DOUBLE_EQ(ColorMapAt(ColorMap::kGray, 2.0).r, 1.0);
}

}  // namespace
}  // namespace drlf
