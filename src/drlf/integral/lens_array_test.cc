// Lens array lattices: the thesis' hex300 density, cells against brute-force nearest centres, the
// zoning angles against the cells, and bad specs.

#include "drlf/integral/lens_array.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <utility>

#include "drlf/util/error.h"

namespace drlf {
namespace {

LensArraySpec Spec(LensLayout layout, double pitch, double focal, double w, double h, double dpi) {
  return LensArraySpec::Custom(layout, pitch, focal, w, h, dpi);
}

TEST(LensArray, Hex300MatchesTheThesisDensityByCounting) {
  // Section 9.3: about 134 lenses per square inch, printed at 300 dpi (about 28 px per lenslet).
  auto spec = FindLensArrayPreset("HEX300");
  ASSERT_TRUE(spec);
  EXPECT_EQ(spec->layout, LensLayout::kHex);
  EXPECT_NEAR(spec->pitch_mm, 2.358, 0.002);
  EXPECT_EQ(spec->dpi, 300);
  // Count the lattice on a 10 x 10 inch sheet: edge losses are about one pitch per side (~2%).
  spec->width_mm = spec->height_mm = 254;
  const LensArray a(*spec);
  EXPECT_NEAR(a.size() / 100.0, 134.0, 134.0 * 0.03);
  EXPECT_NEAR(a.pitch_mm() * a.px_per_mm(), 27.85, 0.05);
  // Neighbouring centres are one pitch apart, within a row and to the next row.
  EXPECT_NEAR((a.Centre(0, 1) - a.Centre(0, 0)).norm(), a.pitch_mm(), 1e-12);
  EXPECT_NEAR((a.Centre(1, 0) - a.Centre(0, 0)).norm(), a.pitch_mm(), 1e-12);
  // The 100 x 75 mm default sheet: 1181 x 886 print pixels at 300 dpi.
  const LensArray d(*FindLensArrayPreset("hex300"));
  EXPECT_EQ(d.print_width(), 1181);
  EXPECT_EQ(d.print_height(), 886);
}

TEST(LensArray, CellsAreNearestCentres) {
  std::mt19937 rng(7);
  for (LensLayout layout : {LensLayout::kHex, LensLayout::kSquare}) {
    const LensArray a(Spec(layout, 1.3, 2, 17, 11, 300));
    std::uniform_real_distribution<double> ux(-8.5, 8.5), uy(-5.5, 5.5);
    int inside = 0;
    for (int k = 0; k < 3000; ++k) {
      const Vec2 p(ux(rng), uy(rng));
      int best = -1;
      double best_d = 1e300;
      for (int i = 0; i < a.size(); ++i) {
        const double d = (p - a.Centre(i)).norm();
        if (d < best_d) {
          best_d = d;
          best = i;
        }
      }
      const int got = a.LensletAt(p);
      if (got >= 0) {
        ++inside;
        EXPECT_EQ(got, best) << ToString(layout) << " at " << p.transpose();
      } else {
        // Off the lattice: the point is farther from every centre than a cell reaches.
        EXPECT_GT(best_d, 0.5 * a.pitch_mm() - 1e-9) << ToString(layout);
      }
    }
    EXPECT_GT(inside, 2500) << ToString(layout);
    // Every cell lies on the sheet.
    const Vec2 half = a.CellHalfExtent();
    for (int i = 0; i < a.size(); ++i) {
      EXPECT_LE(std::abs(a.Centre(i).x()) + half.x(), 8.5 + 1e-9);
      EXPECT_LE(std::abs(a.Centre(i).y()) + half.y(), 5.5 + 1e-9);
    }
  }
}

TEST(LensArray, HexCellAreaIsTheHexagon) {
  // Print pixels per cell: the hexagon of inradius p/2 has area (sqrt 3 / 2) p^2.
  const LensArray a(Spec(LensLayout::kHex, 2.0, 3, 60, 40, 400));
  std::vector<int> count(a.size(), 0);
  for (int y = 0; y < a.print_height(); ++y)
    for (int x = 0; x < a.print_width(); ++x) {
      const int i = a.LensletAt(a.SheetFromPixel(x, y));
      if (i >= 0) ++count[i];
    }
  const double expected = std::sqrt(3.0) / 2 * 4.0 * a.px_per_mm() * a.px_per_mm();
  // Averaged over the cells away from the sheet's edge, the pixel count converges on the area.
  double sum = 0;
  int cells = 0;
  for (int r = 1; r + 1 < a.rows(); ++r)
    for (int c = 1; c + 1 < a.cols(); ++c) {
      sum += count[r * a.cols() + c];
      ++cells;
    }
  EXPECT_NEAR(sum / cells, expected, 0.003 * expected);
}

// Distance from lenslet i's centre along dir at which LensletAt changes (bisection).
double CellExit(const LensArray& a, int i, const Vec2& dir) {
  double lo = 0, hi = 2 * a.pitch_mm();
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (a.LensletAt(a.Centre(i) + mid * dir) == i ? lo : hi) = mid;
  }
  return lo;
}

TEST(LensArray, ZoningTangentsAreWhereTheCellEnds) {
  for (LensLayout layout : {LensLayout::kHex, LensLayout::kSquare}) {
    const LensArray a(Spec(layout, 1.5, 2.5, 30, 30, 300));
    const int i = a.rows() / 2 * a.cols() + a.cols() / 2;
    const Vec2 t = a.ZoningTangents();
    // Analytic: across p/2; hex to the vertex p / sqrt 3, square p/2; over f.
    const double ty = layout == LensLayout::kHex ? 1.5 / std::sqrt(3.0) : 0.75;
    EXPECT_NEAR(t.x(), 0.75 / 2.5, 1e-12);
    EXPECT_NEAR(t.y(), ty / 2.5, 1e-12);
    EXPECT_NEAR(CellExit(a, i, Vec2(1, 0)), t.x() * 2.5, 1e-9);
    EXPECT_NEAR(CellExit(a, i, Vec2(-1, 0)), t.x() * 2.5, 1e-9);
    EXPECT_NEAR(CellExit(a, i, Vec2(0, 1)), t.y() * 2.5, 1e-9);
  }
}

TEST(LensArray, LenticularHasOneLensPerStrip) {
  const LensArray a(*FindLensArrayPreset("lpi75"));
  EXPECT_NEAR(a.LensesPerInch(), 75, 1e-9);
  // 100 mm at 75 lpi: 295 whole lenses.
  EXPECT_EQ(a.cols(), 295);
  EXPECT_EQ(a.rows(), a.print_height());
  EXPECT_TRUE(std::isinf(a.ZoningTangents().y()));
}

TEST(LensArray, BadSpecsAreInputErrors) {
  EXPECT_THROW(LensArray(Spec(LensLayout::kHex, 0, 3, 10, 10, 300)), InputError);
  EXPECT_THROW(LensArray(Spec(LensLayout::kHex, 1, -3, 10, 10, 300)), InputError);
  EXPECT_THROW(LensArray(Spec(LensLayout::kHex, 1, 3, NAN, 10, 300)), InputError);
  EXPECT_THROW(LensArray(Spec(LensLayout::kHex, 1, 3, 10, 10, 0)), InputError);
  // A pitch of one print pixel, and a sheet smaller than one lens.
  EXPECT_THROW(LensArray(Spec(LensLayout::kSquare, 0.1, 3, 10, 10, 254)), InputError);
  EXPECT_THROW(LensArray(Spec(LensLayout::kSquare, 5, 3, 4, 10, 300)), InputError);
  try {
    LensArray(Spec(LensLayout::kHex, 1, 3, 10, 10, -5));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dpi"), std::string::npos) << e.what();
  }
}

// The parameter and message of a request ResolveLensArray refuses; "" when it accepts it.
std::string Refusal(const LensArrayRequest& r) {
  try {
    ResolveLensArray(r);
    return "";
  } catch (const ParameterError& e) {
    return e.parameter() + ": " + e.message();
  }
}

TEST(LensArray, ARequestIsCheckedAgainstTheSpecsAtTheirBounds) {
  // Each figure just inside and just outside its spec, NaN and infinity: accepted or refused with
  // the spec's own message (the one every front end shows), the parameter its spec names.
  struct Figure {
    const ParameterSpec& spec;
    std::optional<double> LensArrayRequest::*member;
  };
  for (const Figure& f : {Figure{kLensPitchSpec, &LensArrayRequest::pitch_mm},
                          Figure{kLensFocalSpec, &LensArrayRequest::focal_mm},
                          Figure{kLensDpiSpec, &LensArrayRequest::dpi}}) {
    const double hi = f.spec.range.hi;
    for (const double v : {hi, hi * 0.5, 1e-9}) {
      LensArrayRequest r;
      r.*f.member = v;
      EXPECT_EQ(Refusal(r), "") << f.spec.name << " " << v;
    }
    for (const double v : {0.0, -1.0, hi * (1 + 1e-9), double(NAN), double(INFINITY)}) {
      LensArrayRequest r;
      r.*f.member = v;
      EXPECT_EQ(Refusal(r), std::string(f.spec.name) + ": " + f.spec.Refusal(v)) << v;
    }
  }
  LensArrayRequest sheet;
  sheet.sheet_mm = std::pair{5000.0, 5000.0};
  EXPECT_EQ(Refusal(sheet), "");
  sheet.sheet_mm = std::pair{20.0, 5000.5};
  EXPECT_EQ(Refusal(sheet), "lens.sheet_mm: expected a side in (0, 5000] mm, got 5000.5");
  EXPECT_EQ(kLensPitchSpec.Refusal(-1), "expected a pitch in (0, 1000] mm, got -1");

  // A preset by any case; an unknown one lists the presets; a layout makes the array custom.
  LensArrayRequest named;
  named.preset = "LPI60";
  EXPECT_EQ(ResolveLensArray(named).name, "lpi60");
  named.preset = "lpi61";
  EXPECT_EQ(Refusal(named).rfind("lens: unknown lens array 'lpi61' (presets: hex300, hex1mm", 0),
            0u)
      << Refusal(named);
  named.preset = "hex300";
  named.layout = "Square";
  const LensArraySpec square = ResolveLensArray(named);
  EXPECT_EQ(square.layout, LensLayout::kSquare);
  EXPECT_EQ(square.name, "custom");
  EXPECT_NEAR(square.pitch_mm, FindLensArrayPreset("hex300")->pitch_mm, 0);
  named.layout = "hexagonal";
  EXPECT_EQ(Refusal(named), "lens.layout: expected hex, square or lenticular, got 'hexagonal'");
  // The figures given replace the preset's and nothing else.
  LensArrayRequest changed;
  changed.preset = "hex1mm";
  changed.focal_mm = 2.5;
  changed.sheet_mm = std::pair{30.0, 20.0};
  const LensArraySpec c = ResolveLensArray(changed);
  EXPECT_EQ(c.focal_mm, 2.5);
  EXPECT_EQ(c.width_mm, 30);
  EXPECT_EQ(c.height_mm, 20);
  EXPECT_EQ(c.pitch_mm, 1);
  EXPECT_EQ(c.dpi, 600);
  // LensArray itself holds every spec to the same ranges.
  try {
    LensArray(Spec(LensLayout::kHex, 1, 3, 10, 10, 20001));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "lens array custom: dpi: expected a print resolution in (0, 20000] dpi, got 20001");
  }
}

}  // namespace
}  // namespace drlf
