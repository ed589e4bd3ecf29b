// End-to-end test of `drlf export-web` in a real browser: headless Chromium (software GL through
// ANGLE's SwiftShader) opens the exported page of the built-in sample at given views (through the
// URL: index.html#view=<view.json>), and each screenshot's render area must match `drlf render`
// of the same view file, round apertures and elliptical, turned ones alike (the latter clearly not
// the round aperture's picture). A page without WebGL2 must say so. Skipped only where no Chromium
// is installed (scripts/setup.sh installs Debian's `chromium`), and failed there under
// DRLF_REQUIRE_TOOLS (CI).

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_testing.h"
#include "drlf/image/image.h"
#include "drlf/image/image_io.h"
#include "drlf/image/metrics.h"
#include "drlf/testing/testing.h"

namespace drlf {
namespace {

namespace fs = std::filesystem;
using testing::ReadTextFile;

// The page's pixels against the CPU reference (PSNR on sRGB codes, peak 1). JPEG atlases
// (quality 90, 4:4:4) cost each view about 40-45 dB, and the aperture averages that error over
// many views; PNG atlases hold the views exactly, so only float rounding and the 8-bit output
// rounding remain.
constexpr double kMinPsnrJpeg = 38.0;
constexpr double kMinPsnrPng = 60.0;

// The sample's views: 160x120.
constexpr int kWidth = 160, kHeight = 120;

std::string Chromium() {
  if (const char* c = std::getenv("DRLF_CHROMIUM")) return c;
  for (const char* c : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"})
    if (fs::exists(c)) return c;
  return "";
}

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string UrlEncode(const std::string& s) {
  static const char* kHex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : s) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

struct Browse {
  int status = -1;
  std::string dom, log;
};

// Opens url in headless Chromium; writes a screenshot when `screenshot` is given and returns the
// DOM after the page's timers and frames have run.
Browse OpenPage(const fs::path& work, const std::string& name, const std::string& url,
                const fs::path& screenshot, const std::string& extra_flags = "") {
  const fs::path profile = work / ("profile-" + name), dom = work / (name + ".dom.html"),
                 log = work / (name + ".log");
  std::string cmd =
      "timeout 180 " + Quote(Chromium()) +
      " --headless --no-sandbox --use-gl=angle --use-angle=swiftshader --enable-unsafe-swiftshader"
      " --hide-scrollbars --force-device-scale-factor=1 --no-first-run --disable-extensions"
      " --window-size=480,720 --virtual-time-budget=4000 --user-data-dir=" +
      Quote(profile.string()) + " " + extra_flags;
  if (!screenshot.empty()) cmd += " --screenshot=" + Quote(screenshot.string());
  cmd += " --dump-dom " + Quote(url) + " >" + Quote(dom.string()) + " 2>" + Quote(log.string()) +
         " </dev/null";
  Browse b;
  // A browser that did not start or finish loading (a busy machine) gets one more try; what the
  // page draws is checked strictly either way.
  for (int attempt = 0; attempt < 2; ++attempt) {
    fs::remove_all(profile);
    const int raw = std::system(cmd.c_str());
    b.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    b.dom = ReadTextFile(dom);
    b.log = ReadTextFile(log);
    if (b.status == 0 && b.dom.find("data-state=\"loading\"") == std::string::npos &&
        b.dom.find("<body") != std::string::npos)
      break;
    std::printf("%s: the browser exited with %d before the page loaded; trying again\n",
                name.c_str(), b.status);
  }
  return b;
}

// The top-left kWidth x kHeight pixels of a screenshot: the page's render area.
Image RenderArea(const fs::path& screenshot) {
  const Image shot = ReadImage(screenshot);
  EXPECT_GE(shot.width(), kWidth);
  EXPECT_GE(shot.height(), kHeight);
  Image out(kWidth, kHeight, 3, PixelFormat::kU8, ColorEncoding::kSRGB);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x)
      for (int c = 0; c < 3; ++c)
        out.data<uint8_t>()[(y * kWidth + x) * 3 + c] =
            shot.data<uint8_t>()[(static_cast<size_t>(y) * shot.width() + x) * shot.channels() + c];
  return out;
}

std::string Unescape(std::string s) {
  const std::pair<const char*, const char*> kEntities[] = {
      {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&#39;", "'"}, {"&amp;", "&"}};
  for (const auto& [from, to] : kEntities)
    for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + 1))
      s.replace(p, std::strlen(from), to);
  return s;
}

// The view file the page shows in its text box.
std::string PageView(const std::string& dom) {
  const size_t open = dom.find("id=\"view-json\"");
  if (open == std::string::npos) return "";
  const size_t start = dom.find('>', open) + 1, end = dom.find("</textarea>", start);
  return Unescape(dom.substr(start, end - start));
}

class WebCliTest : public testing::CliFixture<WebCliTest> {
 protected:
  static void SetUpTestSuite() {
    CliFixture::SetUpTestSuite();
    // The built-in sample, small: 8x8 views of 160x120.
    auto r = Run("-q synth -o sample --rows 8 --cols 8 --size 160x120 --supersample 1");
    ASSERT_EQ(r.status, 0) << r.err;
    r = Run("-q export-web sample -o web");
    ASSERT_EQ(r.status, 0) << r.err;
  }
  // The page at the view's own pixels (#px=1: one canvas pixel per view pixel, in the top-left
  // corner), so that its pixels compare with drlf render's; `hash` adds "#view=...".
  static std::string PageUrl(const std::string& folder, const std::string& hash = "") {
    return "file://" + fs::absolute(Path(folder) / "index.html").string() + "#px=1" +
           (hash.empty() ? "" : "&" + hash.substr(1));
  }
  // For looking at them: DRLF_WEB_TEST_SHOTS=DIR keeps the screenshots and view files.
  static void KeepShots() {
    const char* keep = std::getenv("DRLF_WEB_TEST_SHOTS");
    if (!keep) return;
    fs::create_directories(keep);
    for (const auto& e : fs::directory_iterator(dir_->path()))
      if (e.path().string().find(".shot.png") != std::string::npos ||
          e.path().extension() == ".json")
        fs::copy_file(e.path(), fs::path(keep) / e.path().filename(),
                      fs::copy_options::overwrite_existing);
  }
};

// The folder holds the page and what the manifest says; an existing folder is refused without
// --force and replaced with it; bad input is one line naming the flag, leaving nothing behind.
TEST_F(WebCliTest, ExportWritesTheFolderAndRefusesBadInput) {
  for (const char* f : {"index.html", "drlf-web.js", "drlf-web.css", "drlf-shaders.js",
                        "drlf-data.js", "manifest.json", "atlas-0.js"})
    EXPECT_TRUE(fs::exists(Path("web") / f)) << f;
  const std::string manifest = ReadTextFile(Path("web/manifest.json"));
  EXPECT_NE(manifest.find("\"budget_bytes\": 33554432"), std::string::npos) << manifest;
  EXPECT_NE(manifest.find("\"dropped_views\": []"), std::string::npos) << manifest;

  auto r = Run("export-web sample -o web --no-depth-map");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("already exists"), std::string::npos) << r.err;
  r = Run("export-web sample -o small --no-depth-map --budget-mb 0.3 --views 3x3");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("of a 0.30 MiB budget"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("dropped 55 views"), std::string::npos) << r.out;
  r = Run("-q --force export-web sample -o small --no-depth-map");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(ReadTextFile(Path("small/manifest.json")).find("\"dropped_views\": []"),
            std::string::npos);

  // A set that states its default view (a light-field-renderer folder, converted) opens the page
  // with its aperture, as drlf render does, unless an aperture flag is given.
  std::string json = ReadTextFile(Path("sample/lightfield.json"));
  json.insert(json.find('\n') + 1, "  \"default_aperture_diameter\": 3.5,\n");
  std::ofstream(Path("sample/default-view.json")) << json;
  r = Run("-q export-web sample/default-view.json -o defview --no-depth-map");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string data = ReadTextFile(Path("defview/drlf-data.js"));
  EXPECT_NE(data.find("\"aperture\":{\"shape\":\"disc\",\"shrink_at_edge\":false,\"size\":3.5"),
            std::string::npos);
  r = Run("-q export-web sample/default-view.json -o flagview --no-depth-map --aperture-size 2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(ReadTextFile(Path("flagview/drlf-data.js")).find("\"size\":2.0"), std::string::npos);

  const std::pair<const char*, const char*> bad[] = {
      {"--views 9x2", "--views"},
      {"--budget-mb 0.001", "--budget-mb"},
      {"--gpu-budget-mb 0", "--gpu-budget-mb"},
      {"--image-format gif", "--image-format"},
      {"--quality 0", "--quality"},
      {"--focus-depthmap sample/depth/depth_03_03.pfm", "focal plane"},
      {"--aperture-size 0", "--aperture-size"},
  };
  for (const auto& [flags, named] : bad) {
    r = Run(std::string("export-web sample -o bad --no-depth-map ") + flags);
    EXPECT_NE(r.status, 0) << flags;
    EXPECT_NE(r.err.find(named), std::string::npos) << flags << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(Path("bad"))) << flags;
  }
}

// One test, so that every browser starts at once (each mostly waits on its own start-up): the
// page at three views (two focus depths, one wide aperture; JPEG atlases, and PNG ones for the
// last) against drlf render of the same view file; the export's default view against drlf render
// of the view file the page gives ("Copy view"); and a browser without WebGL2.
TEST_F(WebCliTest, PageInHeadlessChromium) {
  if (Chromium().empty())
    DRLF_SKIP_OR_FAIL("DRLF_REQUIRE_TOOLS",
                      "no Chromium (/usr/bin/chromium; set DRLF_CHROMIUM): the browser test "
                      "cannot run");
  struct Case {
    const char* name;
    const char* flags;
    const char* folder;
    double min_psnr;
  };
  const Case cases[] = {
      {"near", "--focus-depth 18 --aperture disc --aperture-size 3", "web", kMinPsnrJpeg},
      {"far", "--focus-depth 90 --aperture disc --aperture-size 3", "web", kMinPsnrJpeg},
      // A wide aperture, on a tilted plane, seen from behind and beside the camera surface.
      {"wide",
       "--focus-plane 0,0,40 0.342,0,0.94 --aperture gaussian --aperture-size 9 "
       "--position 0.7,-0.4,-3",
       "web", kMinPsnrJpeg},
      {"wide-png",
       "--focus-plane 0,0,40 0.342,0,0.94 --aperture gaussian --aperture-size 9 "
       "--position 0.7,-0.4,-3",
       "web-png", kMinPsnrPng},
  };
  const auto png = Run("-q export-web sample -o web-png --image-format png --no-depth-map");
  ASSERT_EQ(png.status, 0) << png.err;
  for (const Case& c : cases) {
    const std::string n = c.name;
    const auto r =
        Run(std::string("-q render sample -o ") + n + ".png --save-view " + n + ".json " + c.flags);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  std::vector<std::future<Browse>> runs;
  for (const Case& c : cases) {
    const std::string n = c.name;
    const std::string hash = "#view=" + UrlEncode(ReadTextFile(Path(n + ".json")));
    runs.push_back(std::async(std::launch::async, [=] {
      return OpenPage(dir_->path(), n, PageUrl(c.folder, hash), Path(n + ".shot.png"));
    }));
  }
  auto default_run = std::async(std::launch::async, [] {
    return OpenPage(dir_->path(), "default", PageUrl("web"), Path("default.shot.png"));
  });
  // A set that states its own default focus (a manifest's default_focus_depth): the page opens on
  // that plane, as `drlf render` of the set's default view draws it (DefaultFocusDisparity).
  fs::copy(Path("sample"), Path("stated"), fs::copy_options::recursive);
  nlohmann::json manifest = nlohmann::json::parse(ReadTextFile(Path("stated/lightfield.json")));
  manifest["default_focus_depth"] = 30.0;
  std::ofstream(Path("stated/lightfield.json")) << manifest.dump();
  for (const char* args :
       {"-q export-web stated -o web-stated --image-format png --no-depth-map"}) {
    const auto r = Run(args);
    ASSERT_EQ(r.status, 0) << args << ": " << r.err;
  }
  auto stated_run = std::async(std::launch::async, [] {
    return OpenPage(dir_->path(), "stated", PageUrl("web-stated"), Path("stated.shot.png"));
  });
  auto no_webgl_run = std::async(std::launch::async, [] {
    return OpenPage(dir_->path(), "nowebgl", PageUrl("web"), Path("nowebgl.shot.png"),
                    "--disable-webgl --disable-3d-apis");
  });

  for (size_t i = 0; i < runs.size(); ++i) {
    const Case& c = cases[i];
    const std::string n = c.name;
    SCOPED_TRACE(n);
    const Browse b = runs[i].get();
    ASSERT_EQ(b.status, 0) << b.log;
    ASSERT_NE(b.dom.find("data-state=\"ready\""), std::string::npos)
        << "the page did not draw: " << b.dom.substr(0, 2000);
    const double psnr = Psnr(RenderArea(Path(n + ".shot.png")), ReadImage(Path(n + ".png")));
    std::printf("%s: page vs drlf render: PSNR %.2f dB (at least %.0f)\n", c.name, psnr,
                c.min_psnr);
    EXPECT_GE(psnr, c.min_psnr);
  }
  {
    SCOPED_TRACE("copied view");
    const Browse b = default_run.get();
    ASSERT_EQ(b.status, 0) << b.log;
    const std::string view = PageView(b.dom);
    ASSERT_NE(view.find("\"drlf_view\""), std::string::npos) << b.dom.substr(0, 2000);
    std::ofstream(Path("page-view.json")) << view;
    const auto r = Run("-q render sample -o page-view.png --view page-view.json");
    ASSERT_EQ(r.status, 0) << r.err << "\n" << view;
    const double psnr =
        Psnr(RenderArea(Path("default.shot.png")), ReadImage(Path("page-view.png")));
    std::printf("default view: page vs drlf render of its copied view: PSNR %.2f dB\n", psnr);
    EXPECT_GE(psnr, kMinPsnrJpeg);
  }
  {
    SCOPED_TRACE("a set's stated default focus");
    const Browse b = stated_run.get();
    ASSERT_EQ(b.status, 0) << b.log;
    ASSERT_NE(b.dom.find("data-state=\"ready\""), std::string::npos) << b.dom.substr(0, 2000);
    // The page may open the default aperture wider (so that refocusing shows): drlf render at
    // the focus it was given and the aperture the page chose.
    const nlohmann::json page = nlohmann::json::parse(PageView(b.dom));
    const double size = page["aperture"]["size"];
    const std::string ap = fmt::format(" --aperture-size {:.17g}", size);
    for (const std::string& args :
         {"-q render stated -o stated.png" + ap, "-q render sample -o middle.png" + ap}) {
      const auto r = Run(args);
      ASSERT_EQ(r.status, 0) << args << ": " << r.err;
    }
    const Image shot = RenderArea(Path("stated.shot.png"));
    const double psnr = Psnr(shot, ReadImage(Path("stated.png")));
    std::printf("stated default focus: page vs drlf render: PSNR %.2f dB\n", psnr);
    EXPECT_GE(psnr, kMinPsnrPng);
    // The middle of the suggested range (the sample's default) is another picture.
    EXPECT_LT(Psnr(shot, ReadImage(Path("middle.png"))), 40.0);
  }
  {
    SCOPED_TRACE("no WebGL2");
    const Browse b = no_webgl_run.get();
    ASSERT_EQ(b.status, 0) << b.log;
    EXPECT_NE(b.dom.find("data-state=\"no-webgl2\""), std::string::npos) << b.dom.substr(0, 2000);
    EXPECT_NE(b.dom.find("needs WebGL2"), std::string::npos);
  }
  KeepShots();
}

// An elliptical, turned aperture (Aperture::Elliptical, through aperture.glsl's ap_frame and
// ap_reach): the export's view opens the page on a disc squashed to 0.4 and turned by 30 degrees,
// and a view file in the address gives a box squashed to 0.25 and turned by -50 degrees (its
// turned rectangle widens the grid walk's reach). Each page matches drlf render of the same view
// as closely as the round ones do, and is clearly not the round aperture's picture; the page's
// view file keeps the ellipse.
TEST_F(WebCliTest, PageDrawsAnEllipticalAperture) {
  if (Chromium().empty())
    DRLF_SKIP_OR_FAIL("DRLF_REQUIRE_TOOLS",
                      "no Chromium (/usr/bin/chromium; set DRLF_CHROMIUM): the browser test "
                      "cannot run");
  const std::string disc = " --focus-depth 18 --aperture disc --aperture-size 6";
  const std::string disc_ellipse = disc + " --aperture-aspect 0.4 --aperture-angle 30";
  const std::string box = " --focus-depth 90 --aperture box --aperture-size 5";
  const std::string box_ellipse = box + " --aperture-aspect 0.25 --aperture-angle -50";
  for (const std::string& args :
       {"-q export-web sample -o web-ellipse --image-format png --no-depth-map" + disc_ellipse,
        "-q render sample -o ellipse-disc.png" + disc_ellipse,
        "-q render sample -o round-disc.png" + disc,
        "-q render sample -o ellipse-box.png --save-view ellipse-box.json" + box_ellipse,
        "-q render sample -o round-box.png" + box}) {
    const auto r = Run(args);
    ASSERT_EQ(r.status, 0) << args << ": " << r.err;
  }
  const std::string hash = "#view=" + UrlEncode(ReadTextFile(Path("ellipse-box.json")));
  auto disc_run = std::async(std::launch::async, [] {
    return OpenPage(dir_->path(), "ellipse-disc", PageUrl("web-ellipse"),
                    Path("ellipse-disc.shot.png"));
  });
  auto box_run = std::async(std::launch::async, [=] {
    return OpenPage(dir_->path(), "ellipse-box", PageUrl("web-ellipse", hash),
                    Path("ellipse-box.shot.png"));
  });
  for (auto [name, run] : {std::pair<const char*, std::future<Browse>*>{"ellipse-disc", &disc_run},
                           {"ellipse-box", &box_run}}) {
    const std::string n = name;
    SCOPED_TRACE(n);
    const Browse b = run->get();
    ASSERT_EQ(b.status, 0) << b.log;
    ASSERT_NE(b.dom.find("data-state=\"ready\""), std::string::npos)
        << "the page did not draw: " << b.dom.substr(0, 2000);
    const Image shot = RenderArea(Path(n + ".shot.png"));
    const double psnr = Psnr(shot, ReadImage(Path(n + ".png")));
    const std::string round = "round" + n.substr(n.find('-'));
    const double round_psnr = Psnr(shot, ReadImage(Path(round + ".png")));
    std::printf(
        "%s: page vs drlf render: PSNR %.2f dB (at least %.0f); vs the round aperture's "
        "render: %.2f dB\n",
        name, psnr, kMinPsnrPng, round_psnr);
    EXPECT_GE(psnr, kMinPsnrPng);
    EXPECT_LT(round_psnr, 35.0);
    const std::string view = PageView(b.dom);
    EXPECT_NE(view.find(n == "ellipse-disc" ? "\"aspect\": 0.4" : "\"aspect\": 0.25"),
              std::string::npos)
        << view;
    EXPECT_NE(view.find(n == "ellipse-disc" ? "\"angle_deg\": 30" : "\"angle_deg\": -50"),
              std::string::npos)
        << view;
  }
  KeepShots();
}

}  // namespace
}  // namespace drlf
