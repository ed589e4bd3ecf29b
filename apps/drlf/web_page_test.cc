// The exported web page used as people use it: headless Chromium driven through the DevTools
// protocol (web_page_driver.mjs, Node's own modules over --remote-debugging-pipe) with clicks,
// drags, two-finger pinches, keys, a phone's 375-pixel viewport, a slow link and a lost WebGL
// context, on the built-in sample and, where ../shared/data has them, the Stanford knights and
// HCI backgammon. Each scripted session writes screenshots (DRLF_WEB_TEST_SHOTS=DIR keeps them).
// Skipped where no Chromium or Node is installed, failed there under DRLF_REQUIRE_TOOLS (CI).

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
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
using Json = nlohmann::json;
using testing::ReadTextFile;

std::string FindTool(const char* env, std::initializer_list<const char*> paths) {
  if (const char* c = std::getenv(env)) return c;
  for (const char* c : paths)
    if (fs::exists(c)) return c;
  return "";
}
std::string Chromium() {
  return FindTool("DRLF_CHROMIUM",
                  {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"});
}
// Data set paths hold no quotes; a word for the shell.
std::string Quote(const fs::path& p) { return "'" + fs::absolute(p).string() + "'"; }
std::string Node() { return FindTool("DRLF_NODE", {"/usr/bin/node", "/usr/local/bin/node"}); }

#define REQUIRE_BROWSER()                                                                     \
  if (Chromium().empty() || Node().empty())                                                   \
  DRLF_SKIP_OR_FAIL("DRLF_REQUIRE_TOOLS",                                                     \
                    "no Chromium (/usr/bin/chromium; DRLF_CHROMIUM) or Node (/usr/bin/node; " \
                    "DRLF_NODE): the scripted browser test cannot run")

// JavaScript the steps evaluate in the page.
const char* kReady = "document.body.dataset.state === 'ready'";
const char* kRefined =
    "document.body.dataset.refined === '1' && document.body.dataset.state === 'ready'";
// The canvas's pixels, as the page drew them: their mean and a fingerprint to compare with a
// later frame (window.__px[name]), through a 2D canvas.
std::string Snap(const std::string& name) {
  return "(() => { const c = document.getElementById('view'); const t = "
         "document.createElement('canvas'); t.width = c.width; t.height = c.height; const g = "
         "t.getContext('2d'); g.drawImage(c, 0, 0); const d = g.getImageData(0, 0, c.width, "
         "c.height).data; let s = 0; for (let i = 0; i < d.length; i += 4) s += d[i] + d[i+1] + "
         "d[i+2]; (window.__px = window.__px || {})['" +
         name + "'] = d; return s / (3 * d.length / 4); })()";
}
// The mean absolute difference of two snapped frames of one size, codes 0-255.
std::string SnapDiff(const std::string& a, const std::string& b) {
  return "(() => { const a = window.__px['" + a + "'], b = window.__px['" + b +
         "']; if (a.length !== b.length) return -1; let s = 0; for (let i = 0; i < a.length; i += "
         "4) s += Math.abs(a[i] - b[i]) + Math.abs(a[i+1] - b[i+1]) + Math.abs(a[i+2] - b[i+2]); "
         "return s / (3 * a.length / 4); })()";
}
std::string Text(const std::string& id) {
  return "document.getElementById('" + id + "').textContent";
}

// A touch step: each event's type (start, move, end) and its touch points.
Json Touch(
    const std::vector<std::pair<std::string, std::vector<std::pair<double, double>>>>& events) {
  Json list = Json::array();
  for (const auto& [type, points] : events) {
    Json pts = Json::array();
    for (const auto& [x, y] : points) pts.push_back(Json::array({x, y}));
    list.push_back(Json::array({type, pts}));
  }
  return {{"touch", list}};
}

class WebPageTest : public testing::CliFixture<WebPageTest> {
 protected:
  static void SetUpTestSuite() {
    CliFixture::SetUpTestSuite();
    auto r = Run("-q synth -o sample --rows 8 --cols 8 --size 160x120 --supersample 1");
    ASSERT_EQ(r.status, 0) << r.err;
    // Six atlases of 12 views (the loading test sees them arrive one by one), lossless.
    r = Run("-q export-web sample -o web --image-format png --max-texture 512");
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static std::string FileUrl(const std::string& folder, const std::string& hash = "") {
    return "file://" + fs::absolute(Path(folder) / "index.html").string() + hash;
  }
  // Runs one scripted session; its results, one per "eval" step.
  static Json Drive(const std::string& name, Json script) {
    script["chromium"] = Chromium();
    script["out"] = Path("shots-" + name).string();
    if (!script.contains("timeout_s")) script["timeout_s"] = 150;
    const fs::path file = Path(name + ".script.json"), out = Path(name + ".out.json");
    std::ofstream(file) << script.dump(1);
    const std::string cmd = fmt::format("timeout 200 '{}' '{}' '{}' > '{}' 2>&1 </dev/null", Node(),
                                        DRLF_WEB_DRIVER, file.string(), out.string());
    const int raw = std::system(cmd.c_str());
    const std::string text = ReadTextFile(out);
    Json j = Json::parse(text, nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << name << ": " << text;
    EXPECT_EQ(raw, 0) << name << ": " << text;
    if (j.is_discarded() || !j.contains("results")) return Json::array();
    for (const Json& r : j["results"])
      EXPECT_FALSE(r.is_object() && r.contains("error")) << name << ": " << r.dump();
    KeepShots(name);
    return j["results"];
  }
  static void KeepShots(const std::string& name) {
    const char* keep = std::getenv("DRLF_WEB_TEST_SHOTS");
    const fs::path from = Path("shots-" + name);
    if (!keep || !fs::exists(from)) return;
    fs::create_directories(keep);
    for (const auto& e : fs::directory_iterator(from))
      fs::copy_file(e.path(), fs::path(keep) / (name + "-" + e.path().filename().string()),
                    fs::copy_options::overwrite_existing);
  }
};

// Click-to-focus over the whole signed disparity range on a rectified set without calibration
// (the knights, where the march used to skip every non-positive inverse depth): clicks on both
// knights and the floor each find a surface, the one at (40, 195) at the disparity `drlf
// autofocus --pixel` finds there (to a tenth of the set's range), negative; the focus glides
// there through intermediate frames; the labels speak in disparity and never show a depth.
TEST_F(WebPageTest, ClickToFocusOnTheKnights) {
  REQUIRE_BROWSER();
  DRLF_REQUIRE_SHARED_DATA(knights, "stanford-lego-knights-17x17");
  const std::string set = Quote(knights);
  auto r = Run("-q export-web " + set + " -o knights --max-size 128 --depth-planes 32");
  ASSERT_EQ(r.status, 0) << r.err;
  r = Run("autofocus " + set + " --pixel 40,195");
  ASSERT_EQ(r.status, 0) << r.err;
  const size_t at = r.out.find("disparity ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const double autofocus = std::stod(r.out.substr(at + 10));
  const Json manifest = Json::parse(ReadTextFile(Path("knights/manifest.json")));
  EXPECT_FALSE(manifest["depth_known"].get<bool>());
  const double lo = manifest["disparity_range"]["lo"], hi = manifest["disparity_range"]["hi"];
  EXPECT_LT(lo, 0);
  EXPECT_GT(hi, 0);

  // A 512x512 canvas (the page's width) over 128x128 views: a view pixel (x, y) is at CSS (4x + 2,
  // 4y + 2).
  const auto click = [](double x, double y) { return Json{{"click", {4 * x + 2, 4 * y + 2}}}; };
  const std::string state =
      "[document.body.dataset.focused, " + Text("status") + ", " + Text("focus-value") +
      ", document.getElementById('focus').getAttribute('aria-valuetext'), drlf.frames]";
  Json steps = {{{"wait", kReady}}, {{"shot", "open"}}, {{"eval", "drlf.frames"}}};
  // Left knight (the autofocus pixel, at the page's 128-pixel scale), right knight, floor.
  for (const auto& [x, y] : {std::pair{20.0, 97.5}, {75.0, 60.0}, {64.0, 122.0}}) {
    steps.push_back({{"eval", "delete document.body.dataset.focused"}});
    steps.push_back(click(x, y));
    steps.push_back({{"wait", std::string("document.body.dataset.focused && ") + kRefined}});
    steps.push_back({{"eval", state}});
    steps.push_back({{"shot", fmt::format("focus-{}-{}", x, y)}});
  }
  const Json res = Drive(
      "knights", {{"url", FileUrl("knights")}, {"width", 512}, {"height", 1000}, {"steps", steps}});
  ASSERT_EQ(res.size(), 7u);
  int frames = res[0].get<int>();
  for (int k = 0; k < 3; ++k) {
    const Json& s = res[2 * k + 2];
    SCOPED_TRACE(s.dump());
    ASSERT_TRUE(s[0].is_string());
    const double d = std::stod(s[0].get<std::string>());
    EXPECT_GE(d, lo - 0.1 * (hi - lo));
    EXPECT_LE(d, hi + 0.1 * (hi - lo));
    EXPECT_EQ(s[1].get<std::string>().rfind("Focused at disparity", 0), 0u);
    for (int i : {1, 2, 3}) {
      const std::string t = s[i];
      EXPECT_EQ(t.find("depth"), std::string::npos) << t;
      EXPECT_EQ(t.find("away"), std::string::npos) << t;
      EXPECT_EQ(t.find("infinity"), std::string::npos) << t;
    }
    EXPECT_NE(s[3].get<std::string>().find("pixels per camera spacing"), std::string::npos);
    // The refocus glides: frames between the click and the settled focus.
    EXPECT_GE(s[4].get<int>() - frames, 2);
    frames = s[4];
    if (k == 0) {
      std::printf("knights (40, 195): page %.3f, drlf autofocus %.3f (range %.3f to %.3f)\n", d,
                  autofocus, lo, hi);
      EXPECT_LT(d, 0);
      EXPECT_NEAR(d, autofocus, 0.1 * (hi - lo));
    }
  }
}

// The sample states its calibration: the focus label is a distance in front of the cameras, and
// over the whole focus slider, past infinity too, no label shows a negative or invented depth.
// The first view, the wheel, Reset and the address: a drag far past the array's edge is held on
// it (the frame is not black, the status and the mini-map say so), Reset brings back the opening
// view and says so, and the address holds the view shown.
TEST_F(WebPageTest, SampleLabelsEdgeResetAndAddress) {
  REQUIRE_BROWSER();
  const std::string sweep =
      "(() => { const f = document.getElementById('focus'); const out = []; const lo = "
      "Number(f.min), hi = Number(f.max); for (let i = 0; i <= 40; ++i) { f.value = String(lo + "
      "(hi - lo) * i / 40); f.dispatchEvent(new Event('input')); out.push(" +
      Text("focus-value") + "); } return out; })()";
  const Json steps = {
      {{"wait", kReady}},
      {{"eval", Snap("open")}},
      {{"eval", "JSON.stringify(drlf.view())"}},
      {{"eval", sweep}},
      {{"wait", kRefined}},
      {{"eval", "document.getElementById('reset').click()"}},
      {{"wait", kRefined}},
      // 130 pixels and then 400 more, to the right: off the array before the clamp.
      {{"drag", {100, 100, 230, 100, 8}}},
      {{"drag", {100, 100, 500, 120, 8}}},
      {{"wait", kRefined}},
      {{"shot", "edge"}},
      {{"eval", "[" + Text("status") + ", " + Snap("edge") +
                    ", document.getElementById('minimap').classList.contains('edge'), "
                    "JSON.stringify(drlf.view())]"}},
      {{"eval", "document.getElementById('reset').click()"}},
      {{"wait", kRefined}},
      {{"sleep", 500}},
      {{"eval",
        "[" + Text("status") + ", JSON.stringify(drlf.view()), " + Snap("reset") + ", " +
            SnapDiff("open", "reset") +
            ", decodeURIComponent(location.hash), document.getElementById('hint').hidden]"}},
  };
  const Json res =
      Drive("sample", {{"url", FileUrl("web")}, {"width", 800}, {"height", 900}, {"steps", steps}});
  ASSERT_EQ(res.size(), 7u);
  const std::string opening = res[1];
  for (const Json& label : res[2]) {
    const std::string t = label;
    SCOPED_TRACE(t);
    EXPECT_EQ(t.find("depth"), std::string::npos);
    // "Z away (disparity D px)", Z > 0; or at or beyond infinity.
    if (t.find("away") != std::string::npos)
      EXPECT_GT(std::stod(t), 0);
    else
      EXPECT_NE(t.find("infinity"), std::string::npos);
  }
  std::printf("sample focus labels: %s ... %s\n", res[2].front().get<std::string>().c_str(),
              res[2].back().get<std::string>().c_str());
  const Json& edge = res[4];
  EXPECT_NE(edge[0].get<std::string>().find("edge of the camera array"), std::string::npos);
  EXPECT_GT(edge[1].get<double>(), 0.5 * res[0].get<double>()) << "the frame went dark";
  EXPECT_TRUE(edge[2].get<bool>());
  // Held on the array: the camera's s is the last column's.
  const Json view = Json::parse(edge[3].get<std::string>());
  const Json& reset = res[6];
  EXPECT_EQ(reset[0].get<std::string>(), "Back to the opening view.");
  EXPECT_EQ(reset[1].get<std::string>(), opening);
  EXPECT_NE(view.dump(), Json::parse(opening).dump());
  EXPECT_EQ(reset[3].get<double>(), 0.0);  // the same pixels as the opening frame
  const std::string hash = reset[4];
  ASSERT_EQ(hash.rfind("#view=", 0), 0u) << hash;
  EXPECT_EQ(Json::parse(hash.substr(6)), Json::parse(opening));
  EXPECT_TRUE(reset[5].get<bool>());  // the hint went on the first touch
}

// Backgammon's first view opens the aperture wide enough that refocusing shows (the default
// 2-spacing tent gave the same picture at every focus), says so in a hint, and two focus
// settings then give clearly different pictures. On a phone (375 CSS pixels at 2 device pixels
// each, touch), the page fits the width without scrolling sideways, the canvas is as wide as the
// screen at its device pixels, a pinch zooms (the camera stays, its focal length grows, no
// focus is taken) and a one-finger drag moves the camera.
TEST_F(WebPageTest, BackgammonOnAPhone) {
  REQUIRE_BROWSER();
  DRLF_REQUIRE_SHARED_DATA(backgammon, "hci-backgammon");
  auto r = Run("-q export-web " + Quote(backgammon) + " -o backgammon --depth-planes 24");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string camera = "JSON.stringify([drlf.view().camera.P, drlf.view().aperture.size, " +
                             Text("status") + ", drlf.state.camera.c])";
  const std::string focus_at = [](const char* end) {
    return std::string("(() => { const f = document.getElementById('focus'); f.value = f.") + end +
           "; f.dispatchEvent(new Event('input')); return f.value; })()";
  }("min");
  const Json steps = {
      {{"wait", kReady}},
      {{"shot", "phone-open"}},
      {{"eval",
        "[document.documentElement.scrollWidth, "
        "document.getElementById('view').getBoundingClientRect().width, "
        "document.getElementById('view').width, document.getElementById('hint').hidden, " +
            Text("hint") + ", drlf.view().aperture.size]"}},
      {{"eval", focus_at}},
      {{"wait", kRefined}},
      {{"eval", Snap("near")}},
      {{"eval",
        "(() => { const f = document.getElementById('focus'); f.value = f.max; "
        "f.dispatchEvent(new Event('input')); return f.value; })()"}},
      {{"wait", kRefined}},
      {{"eval", Snap("far")}},
      {{"eval", SnapDiff("near", "far")}},
      {{"eval", camera}},
      // A pinch: two fingers spread from 60 to 180 pixels apart about (187, 150).
      Touch({{"start", {{157, 150}, {217, 150}}},
             {"move", {{137, 150}, {237, 150}}},
             {"move", {{117, 150}, {257, 150}}},
             {"move", {{97, 150}, {277, 150}}},
             {"end", {}}}),
      {{"wait", kRefined}},
      {{"shot", "phone-pinched"}},
      {{"eval", camera}},
      // One finger: the camera moves.
      Touch({{"start", {{187, 150}}},
             {"move", {{200, 150}}},
             {"move", {{215, 150}}},
             {"move", {{230, 150}}},
             {"end", {}}}),
      {{"wait", kRefined}},
      {{"eval", camera}},
  };
  const Json res = Drive("phone", {{"url", FileUrl("backgammon")},
                                   {"width", 375},
                                   {"height", 740},
                                   {"dpr", 2},
                                   {"mobile", true},
                                   {"touch", true},
                                   {"steps", steps}});
  ASSERT_EQ(res.size(), 9u);
  const Json& open = res[0];
  EXPECT_LE(open[0].get<int>(), 375);  // nothing wider than the screen
  EXPECT_NEAR(open[1].get<double>(), 375, 1);
  // 375 x 2 device pixels, held at the views' 512 (no more detail in the data).
  EXPECT_EQ(open[2].get<int>(), 512);
  EXPECT_FALSE(open[3].get<bool>());
  EXPECT_NE(open[4].get<std::string>().find("Aperture opened to"), std::string::npos);
  EXPECT_GT(open[5].get<double>(), 2.5);
  const double diff = res[5];
  std::printf("backgammon: aperture %.2f; nearest vs farthest focus: mean difference %.2f codes\n",
              open[5].get<double>(), diff);
  EXPECT_GT(diff, 3.0);
  const Json before = Json::parse(res[6].get<std::string>());
  const Json pinched = Json::parse(res[7].get<std::string>());
  const Json dragged = Json::parse(res[8].get<std::string>());
  // The pinch: the focal length (P's first row's scale) about 3 times, no focus taken.
  const auto focal = [](const Json& P) {
    return std::hypot(P[0][0].get<double>(), P[0][1].get<double>(), P[0][2].get<double>()) /
           std::hypot(P[2][0].get<double>(), P[2][1].get<double>(), P[2][2].get<double>());
  };
  EXPECT_NEAR(focal(pinched[0]) / focal(before[0]), 3.0, 0.3);
  EXPECT_EQ(pinched[2].get<std::string>().rfind("Zoom", 0), 0u) << pinched[2];
  // The camera's centre is where it was (a pinch is no camera drag); the one-finger drag then
  // moves it.
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(pinched[3][i].get<double>(), before[3][i].get<double>(), 1e-9);
  EXPECT_GT(std::abs(dragged[3][0].get<double>() - pinched[3][0].get<double>()) +
                std::abs(dragged[3][1].get<double>() - pinched[3][1].get<double>()),
            1e-3);
}

// The early preview: over a slow link (served over http at 160 kB/s) the page draws from the
// first atlas (the centre views) while the rest load, with a progress bar between 0 and 100%, and
// is ready with every view; the atlases' data: URLs are let go. Opened from disk, the same.
TEST_F(WebPageTest, LoadsWithProgressAndAnEarlyPreview) {
  REQUIRE_BROWSER();
  const Json manifest = Json::parse(ReadTextFile(Path("web/manifest.json")));
  ASSERT_GE(manifest["atlases"]["count"].get<int>(), 4);
  const std::string preview =
      "document.body.dataset.state === 'preview' && Number(document.body.dataset.frames) > 0";
  const std::string look =
      "[Number(document.body.dataset.progress), "
      "!document.getElementById('progress').hidden, " +
      Text("progress-text") + ", " + Text("status") + "]";
  const Json steps = {
      {{"wait", preview}},   {{"eval", look}},
      {{"shot", "preview"}}, {{"wait", kReady}},
      {{"eval", look}},      {{"eval", "(window.DRLF_ATLASES || []).filter((u) => u).length"}},
  };
  auto slow = std::async(std::launch::async, [&] {
    return Drive("slow", {{"serve", Path("web").string()},
                          {"url", "index.html"},
                          {"throttle_bytes_per_s", 160000},
                          {"width", 600},
                          {"height", 700},
                          {"steps", steps}});
  });
  const Json disk = Drive("disk", {{"url", FileUrl("web")},
                                   {"width", 600},
                                   {"height", 700},
                                   {"steps", {{{"wait", kReady}}, steps[4], steps[5]}}});
  const Json res = slow.get();
  ASSERT_EQ(res.size(), 3u);
  const Json& early = res[0];
  EXPECT_GT(early[0].get<int>(), 0);
  EXPECT_LT(early[0].get<int>(), 100);
  EXPECT_TRUE(early[1].get<bool>());
  EXPECT_NE(early[2].get<std::string>().find("%"), std::string::npos);
  EXPECT_NE(early[3].get<std::string>().find("Preview from"), std::string::npos);
  for (const Json& done : {res[1], disk[0]}) {
    EXPECT_EQ(done[0].get<int>(), 100);
    EXPECT_FALSE(done[1].get<bool>());
    EXPECT_EQ(done[3].get<std::string>(), "64 views of 160x120.");
  }
  EXPECT_EQ(res[2].get<int>(), 0);
  ASSERT_EQ(disk.size(), 2u);
  EXPECT_EQ(disk[1].get<int>(), 0);
}

// Keyboard and screen readers, a lost context and Save image. On the focusable canvas: four
// ArrowRight presses move the camera one camera spacing, + moves the focus by a hundredth of the
// slider's range, Enter focuses on the middle; the aperture slider's arrow step is a visible
// factor, not 0.1% of a range; the sliders tell their values in the data's units. A lost WebGL
// context says so and, restored, draws the same pixels again. Save image writes the refined
// frame, which is drlf render of the page's view file (PNG atlases, the view's own pixels).
TEST_F(WebPageTest, KeyboardContextLossAndSaveImage) {
  REQUIRE_BROWSER();
  const std::string st = "JSON.stringify(drlf.view())";
  const Json steps = {
      {{"wait", kReady}},
      {{"eval", "document.getElementById('view').focus(); document.activeElement.id"}},
      {{"eval", st}},
      {{"key", "ArrowRight"}, {"count", 4}},
      {{"key", "+"}},
      {{"wait", kRefined}},
      {{"eval", st}},
      {{"eval",
        "[document.getElementById('focus').step, "
        "document.getElementById('focus').max, document.getElementById('focus').min, "
        "document.getElementById('focus').getAttribute('aria-valuetext'), "
        "document.getElementById('aperture-size').getAttribute('aria-valuetext'), "
        "drlf.view().aperture.size]"}},
      {{"eval", "document.getElementById('aperture-size').focus()"}},
      {{"key", "ArrowRight"}},
      {{"eval", "drlf.view().aperture.size"}},
      {{"eval", "document.getElementById('view').focus()"}},
      {{"eval", "delete document.body.dataset.focused"}},
      {{"key", "Enter"}},
      {{"wait", std::string("document.body.dataset.focused && ") + kRefined}},
      {{"eval", Text("status")}},
      {{"eval", Snap("before")}},
      {{"eval",
        "window.__lose = document.getElementById('view').getContext('webgl2')"
        ".getExtension('WEBGL_lose_context'); window.__lose.loseContext(); 1"}},
      {{"wait", "document.body.dataset.state === 'lost'"}},
      {{"eval", "[document.getElementById('message').hidden, " + Text("message") + "]"}},
      {{"shot", "lost"}},
      {{"eval", "window.__lose.restoreContext(); 1"}},
      {{"wait", kRefined}},
      {{"eval", Snap("after")}},
      {{"eval",
        "[" + SnapDiff("before", "after") + ", document.getElementById('message').hidden]"}},
      {{"eval", "document.getElementById('save-image').click(); " + st}},
      {{"sleep", 1500}},
  };
  const Json res =
      Drive("keys",
            {{"url", FileUrl("web", "#px=1")}, {"width", 700}, {"height", 800}, {"steps", steps}});
  ASSERT_EQ(res.size(), 16u);
  EXPECT_EQ(res[0].get<std::string>(), "view");
  const Json v0 = Json::parse(res[1].get<std::string>()),
             v1 = Json::parse(res[2].get<std::string>());
  // One camera spacing along s: the camera centre moves by the s axis (P's last column changes
  // by -M s_axis); checked through the view's focus and the status below; here: it moved.
  EXPECT_NE(v0["camera"]["P"], v1["camera"]["P"]);
  const Json& ranges = res[3];
  const double step = std::stod(ranges[0].get<std::string>()),
               span = std::stod(ranges[1].get<std::string>()) -
                      std::stod(ranges[2].get<std::string>());
  EXPECT_NEAR(step, span / 100, 1e-9 * span);
  EXPECT_NE(ranges[3].get<std::string>().find("focus distance"), std::string::npos) << ranges[3];
  EXPECT_NE(ranges[4].get<std::string>().find("camera spacings"), std::string::npos) << ranges[4];
  const double size0 = ranges[5], size1 = res[5];
  EXPECT_GT(size1 / size0, 1.03);
  EXPECT_LT(size1 / size0, 1.2);
  EXPECT_EQ(res[8].get<std::string>().rfind("Focused at", 0), 0u) << res[8];
  EXPECT_FALSE(res[11][0].get<bool>());
  EXPECT_NE(res[11][1].get<std::string>().find("took this page's drawing surface away"),
            std::string::npos);
  EXPECT_EQ(res[14][0].get<double>(), 0.0);  // the same pixels after the restore
  EXPECT_TRUE(res[14][1].get<bool>());
  // The saved image against drlf render of the page's view file.
  const fs::path saved = Path("shots-keys/drlf-view.png");
  ASSERT_TRUE(fs::exists(saved));
  std::ofstream(Path("keys-view.json")) << res[15].get<std::string>();
  const auto r = Run("-q render sample -o keys-view.png --view keys-view.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const double psnr = Psnr(ReadImage(saved), ReadImage(Path("keys-view.png")));
  std::printf("saved image vs drlf render of the page's view: PSNR %.2f dB\n", psnr);
  EXPECT_GE(psnr, 60.0);
}

// The drag preview and the bench: on the knights (at 128x128, to keep the test short) with a disc
// of 8 camera spacings, #bench times the refined frame and the drag preview (each frame's draw
// and finish); the preview has fewer pixels and every other camera row and column. Times are
// printed, not asserted (docs/web.md has the full-size figures).
TEST_F(WebPageTest, BenchTimesTheRefinedFrameAndTheDragPreview) {
  REQUIRE_BROWSER();
  DRLF_REQUIRE_SHARED_DATA(knights, "stanford-lego-knights-17x17");
  auto r = Run("-q export-web " + Quote(knights) +
               " -o knights-bench --no-depth-map --max-size 128 --aperture disc --aperture-size 8");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string done = "document.body.dataset.benchDone === '1'";
  const std::string look = "[" + Text("stats") +
                           ", Number(document.body.dataset.benchMedian), "
                           "Number(document.body.dataset.benchMean), drlf.benchDraw]";
  Json out[2];
  for (int preview = 0; preview < 2; ++preview) {
    const std::string hash = preview ? "#bench=8&preview=1" : "#bench=3";
    const Json res = Drive(preview ? "bench-preview" : "bench-refined",
                           {{"url", FileUrl("knights-bench", hash)},
                            {"width", 900},
                            {"height", 900},
                            {"steps", {{{"wait", done}, {"ms", 120000}}, {{"eval", look}}}}});
    ASSERT_EQ(res.size(), 1u);
    out[preview] = res[0];
    std::printf("knights, disc 8: %s\n", res[0][0].get<std::string>().c_str());
  }
  EXPECT_GT(out[0][1].get<double>(), 0);
  EXPECT_GT(out[1][1].get<double>(), 0);
  EXPECT_NE(out[1][0].get<std::string>().find("drag preview"), std::string::npos);
  EXPECT_LT(out[1][3]["width"].get<int>(), out[0][3]["width"].get<int>());
  EXPECT_EQ(out[1][3]["stride"].get<int>(), 2);
  EXPECT_EQ(out[0][3]["stride"].get<int>(), 1);
}

// The large case in the browser: a 17x17 set of 1024x768 views (smooth content, the
// size of the Stanford knights at full resolution) exported with the default options fits the
// default GPU and byte budgets (measured: 4 atlases of 4096x3840, 289 views kept at 508x381,
// 240 MiB on the GPU of 256), and the page loads it and draws a refined frame.
TEST_F(WebPageTest, A17x17SetOf1024x768ViewsLoadsWithinTheGpuBudget) {
  REQUIRE_BROWSER();
  const fs::path big = Path("big");
  fs::create_directories(big);
  Image view(1024, 768, 3, PixelFormat::kU8, ColorEncoding::kSRGB);
  for (int r = 0; r < 17; ++r)
    for (int c = 0; c < 17; ++c) {
      auto* p = view.data<uint8_t>();
      for (int y = 0; y < 768; ++y)
        for (int x = 0; x < 1024; ++x)
          for (int k = 0; k < 3; ++k)
            p[(static_cast<size_t>(y) * 1024 + x) * 3 + k] =
                static_cast<uint8_t>((x + 3 * c) / 5 + (y + 3 * r) / 4 + 60 * k);
      WriteImage(big / fmt::format("v_{:02d}_{:02d}.png", r, c), view);
    }
  const auto r = Run("-q export-web big -o bigweb");
  ASSERT_EQ(r.status, 0) << r.err;
  const Json manifest = Json::parse(ReadTextFile(Path("bigweb/manifest.json")));
  const int64_t gpu = manifest["gpu_bytes"].get<int64_t>();
  EXPECT_LE(gpu, manifest["gpu_budget_bytes"].get<int64_t>());
  EXPECT_LE(manifest["total_bytes"].get<int64_t>(), manifest["budget_bytes"].get<int64_t>());
  const Json res = Drive("big", {{"url", FileUrl("bigweb")},
                                 {"width", 900},
                                 {"height", 800},
                                 {"timeout_s", 180},
                                 {"steps",
                                  {{{"wait", kRefined}},
                                   {{"eval", Snap("big")}},
                                   {{"eval", Text("status")}},
                                   {{"shot", "big"}}}}});
  ASSERT_GE(res.size(), 2u);
  std::printf("17x17 of 1024x768: %.1f MiB on the GPU; the page's status: %s\n", gpu / 1048576.0,
              res[1].dump().c_str());
  EXPECT_GT(res[0].get<double>(), 20.0);  // drawn, not black
  EXPECT_NE(res[1].get<std::string>().find("289 views"), std::string::npos) << res[1];
}

}  // namespace
}  // namespace drlf
