// End-to-end tests of drlf integral, integral-view, quilt and lenticular on a tiny sample: files
// with the right size, dpi and name, and one-line errors with no output for bad input.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_testing.h"
#include "drlf/image/image_io.h"
#include "drlf/testing/testing.h"

namespace drlf {
namespace {

namespace fs = std::filesystem;

using Result = testing::CommandResult;

class IntegralCliTest : public testing::CliFixture<IntegralCliTest> {};

constexpr const char* kLens = "--lens square1mm --sheet 20x15 --dpi 254 --lens-focal 4";

TEST_F(IntegralCliTest, HelpTeachesByExample) {
  for (const char* cmd :
       {"integral --help", "integral-view --help", "quilt --help", "lenticular --help"})
    EXPECT_EQ(Run(cmd).status, 0) << cmd;
}

TEST_F(IntegralCliTest, PrintViewQuiltAndStrip) {
  Result r = Run(std::string("-q integral tiny -o print.png --focus-depth 40 --place 0,0,20 ") +
                 kLens + " --array-width 3 --pdf print.pdf");
  ASSERT_EQ(r.status, 0) << r.err;
  const ImageSpecInfo spec = ReadImageSpec(Path("print.png"));
  EXPECT_EQ(spec.width, 200);  // 20 mm at 254 dpi
  EXPECT_EQ(spec.height, 150);
  EXPECT_TRUE(fs::exists(Path("print.png.json")));
  EXPECT_TRUE(fs::exists(Path("print.pdf")));
  r =
      Run("-q integral-view print.png -o seen.png --eye-world 0.5,0,0 --scale 2 --animate walk.gif "
          "--frames 3");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(ReadImageSpec(Path("seen.png")).width, 40);
  EXPECT_TRUE(fs::exists(Path("walk.gif")));
  r = Run("-q quilt tiny -o q --tiles 3x2 --size 120x60 --aspect 1.333 --focus-depth 40");
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(fs::exists(Path("q_qs3x2a1.333.png")));
  EXPECT_EQ(Run("-q info q_qs3x2a1.333.png").status, 0);
  r = Run("-q lenticular -o strip.png --test-strip --lens lpi60 --sheet 40x10 --bands 2");
  ASSERT_EQ(r.status, 0) << r.err;
  r = Run("-q lenticular tiny -o lent.png --lens lpi20 --sheet 30x20 --views 4 --focus-depth 40");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(ReadImageSpec(Path("lent.png")).width, 354);  // 30 mm at 300 dpi
}

// A multi-focal print (Section 4.3) and the renderers: the coherent default and the reference
// make the same print to within one 8-bit code but for the ties at aperture edges.
TEST_F(IntegralCliTest, MultiFocalPrintAndRendererChoice) {
  const std::string common = std::string(" --place 0,0,20 ") + kLens + " --array-width 3";
  Result r =
      Run("integral tiny -o mf.png --focus-planes 14:120:8 --squash-to 3 --renderer gl" + common);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("3 planes (squashed from 8"), std::string::npos) << r.err;
  // Multi-focal prints are ray traced: a --renderer given with them is reported as unused.
  EXPECT_NE(r.err.find("--renderer gl is not used"), std::string::npos) << r.err;
  EXPECT_EQ(ReadImageSpec(Path("mf.png")).width, 200);
  ASSERT_EQ(Run("-q integral tiny -o rt.png --focus-depth 40 --renderer raytrace" + common).status,
            0);
  ASSERT_EQ(Run("-q integral tiny -o co.png --focus-depth 40" + common).status, 0);
  // The exceptions: print rows whose lines cross C exactly on the edge of an aperture's support
  // (this placement is axis-aligned and rational), where float and double settle the tie
  // differently (docs/performance.md, "Tolerance against the reference"): 0.9% measured.
  EXPECT_LT(testing::FractionOfCodesOff(Path("rt.png"), Path("co.png"), 1), 0.015);
}

TEST_F(IntegralCliTest, BadInputIsOneLineAndLeavesNothing) {
  struct Case {
    std::string args;
    int status;
    std::string says;
  };
  for (const Case& c : {
           Case{"integral tiny -o bad1.png --lens nosuch --focus-depth 40", 1,
                "--lens: unknown lens array 'nosuch' (presets: hex300, "},
           Case{"integral tiny -o bad2.png --lens lpi60 --focus-depth 40", 2, "lenticular"},
           Case{"integral tiny -o bad3.png --lens hex300 --pitch -1", 1,
                "--pitch: expected a pitch in (0, 1000] mm, got -1"},
           Case{"integral tiny -o bad4.png --lens hex300 --sheet 1x1", 1, "no whole lens"},
           Case{"integral missing -o bad5.png --focus-depth 40", 1, "missing"},
           Case{"integral-view missing.png -o bad6.png --lens hex300", 1, "missing.png"},
           Case{"quilt tiny -o bad7 --device nosuch --focus-depth 40", 2, "--device"},
           Case{"lenticular -o bad8.png --test-strip --lens hex300", 2, "not a lenticular"},
           Case{"integral tiny -o bad9.png --focus-planes 14:120:8 --focus-depth 40", 2,
                "exclude each other"},
           Case{"integral tiny -o bad10.png --focus-planes 14:120:8 --squash-to 9", 2,
                "--squash-to"},
           Case{"integral tiny -o bad11.png --focus-depth 40 --renderer nosuch", 2, "--renderer"},
           Case{"quilt tiny -o bad12 --focus-depth 40 --renderer nosuch", 2, "--renderer"},
           // The layout's names are kLensLayoutNames' (any case), as in Python and print files.
           Case{"integral tiny -o bad13.png --lens hex300 --layout hexagonal --focus-depth 40", 1,
                "--layout: expected hex, square or lenticular, got 'hexagonal'"},
       }) {
    const Result r = Run(c.args);
    EXPECT_EQ(r.status, c.status) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  for (const auto& e : fs::directory_iterator(dir_->path()))
    EXPECT_EQ(e.path().filename().string().rfind("bad", 0), std::string::npos) << e.path();
}

}  // namespace
}  // namespace drlf
