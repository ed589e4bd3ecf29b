#include "drlf/web/web_export.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "drlf/image/image_io.h"
#include "drlf/synth/synthetic.h"
#include "drlf/testing/testing.h"
#include "drlf/view/schema.h"

namespace drlf {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const SyntheticLightField& Sample() {
  static const SyntheticLightField s = [] {
    SyntheticOptions o;
    o.rows = 5;
    o.cols = 5;
    o.width = 64;
    o.height = 48;
    o.supersample = 1;
    o.show_progress = false;
    return MakeSyntheticLightField(o);
  }();
  return s;
}

// RFC 4648 base64 (the page decodes it with atob).
bool Base64Decode(const std::string& in, std::string& out) {
  static const std::string kAlphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  out.clear();
  uint32_t acc = 0;
  int bits = 0;
  for (char ch : in) {
    if (ch == '=') break;
    const size_t v = kAlphabet.find(ch);
    if (v == std::string::npos) return false;
    acc = (acc << 6) | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xff));
    }
  }
  return true;
}

// The JSON a script assigns: "window.X = {...};" after a comment line.
Json ScriptJson(const fs::path& file) {
  const std::string text = testing::ReadTextFile(file);
  const size_t eq = text.find(" = ");
  const size_t end = text.rfind(';');
  EXPECT_NE(eq, std::string::npos) << file;
  return Json::parse(text.substr(eq + 3, end - eq - 3));
}

// Decodes atlas-N.js (a data: URL) into an image.
Image AtlasImage(const fs::path& dir, int a, const std::string& ext) {
  const std::string text = testing::ReadTextFile(dir / ("atlas-" + std::to_string(a) + ".js"));
  const size_t b = text.find("base64,") + 7, e = text.rfind('"');
  std::string bytes;
  EXPECT_TRUE(Base64Decode(text.substr(b, e - b), bytes));
  const fs::path tmp = dir.parent_path() / ("atlas" + ext);
  std::ofstream(tmp, std::ios::binary) << bytes;
  Image img = ReadImage(tmp);
  fs::remove(tmp);
  return img;
}

WebExportOptions Fast() {
  WebExportOptions o;
  o.depth_map = false;
  return o;
}

TEST(WebExport, PngAtlasesHoldEveryViewExactly) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "web";
  WebExportOptions o = Fast();
  o.format = WebImageFormat::kPng;
  o.max_texture_size = 256;  // 64x48 views: 4 a row, 5 rows: two atlases for 25 views
  const LightField& lf = Sample().lf;
  const WebExportReport r = ExportWeb(lf, View{}, dir, o);
  EXPECT_EQ(r.kept_views, 25);
  EXPECT_TRUE(r.dropped_views.empty());
  EXPECT_EQ(r.view_width, 64);
  EXPECT_GE(r.atlases, 2);
  EXPECT_LE(std::max(r.atlas_width, r.atlas_height), 256);
  for (const char* f : {"index.html", "drlf-web.js", "drlf-web.css", "drlf-shaders.js",
                        "drlf-data.js", "manifest.json", "atlas-0.js"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const Json data = ScriptJson(dir / "drlf-data.js");
  ASSERT_EQ(data["cameras"].size(), lf.size());
  std::vector<Image> atlases;
  for (int a = 0; a < r.atlases; ++a) atlases.push_back(AtlasImage(dir, a, ".png"));
  // The page's cameras come centre first (the order it loads them in); source_index names each.
  for (size_t k = 0; k < lf.size(); ++k) {
    const Json& c = data["cameras"][k];
    const size_t i = c["source_index"].get<size_t>();
    if (k == 0) EXPECT_EQ(c["grid"], Json({2, 2}));  // the middle of the 5x5 grid
    const Image& atlas = atlases[c["atlas"].get<int>()];
    const int x0 = c["tile"][0], y0 = c["tile"][1];
    const Image& view = lf.camera(i).image;
    int worst = 0;
    for (int y = 0; y < view.height(); ++y)
      for (int x = 0; x < view.width(); ++x)
        for (int k = 0; k < 3; ++k)
          worst = std::max(
              worst,
              std::abs(
                  int(view.data<uint8_t>()[(y * view.width() + x) * 3 + k]) -
                  int(atlas.data<uint8_t>()[((y0 + y) * atlas.width() + x0 + x) * atlas.channels() +
                                            k])));
    EXPECT_EQ(worst, 0) << "view " << i;
    // Unresized: the same projection.
    for (int rr = 0; rr < 3; ++rr)
      for (int cc = 0; cc < 4; ++cc)
        EXPECT_DOUBLE_EQ(c["P"][rr][cc].get<double>(), lf.camera(i).pixel_from_world()(rr, cc));
  }
  // The shaders are the page's GLSL files, and the page loads the scripts.
  const Json shaders = ScriptJson(dir / "drlf-shaders.js");
  EXPECT_NE(shaders["render.frag.glsl"].get<std::string>().find("ApertureWeight"),
            std::string::npos);
  const std::string html = testing::ReadTextFile(dir / "index.html");
  for (const char* s : {"drlf-data.js", "drlf-shaders.js", "drlf-web-util.js", "drlf-web.js"})
    EXPECT_NE(html.find(s), std::string::npos) << s;
  const Json manifest = Json::parse(testing::ReadTextFile(dir / "manifest.json"));
  EXPECT_EQ(manifest["budget_bytes"].get<int64_t>(), o.budget_bytes);
  int64_t sum = 0;
  for (const auto& [name, bytes] : manifest["files"].items()) {
    EXPECT_EQ(static_cast<int64_t>(fs::file_size(dir / name)), bytes.get<int64_t>()) << name;
    sum += bytes.get<int64_t>();
  }
  EXPECT_GE(manifest["total_bytes"].get<int64_t>(), sum);
}

TEST(WebExport, ResizedViewsKeepTheirProjectionsConsistent) {
  testing::TempDir tmp;
  WebExportOptions o = Fast();
  o.max_size = 32;  // 64x48 -> 32x24
  const LightField& lf = Sample().lf;
  const WebExportReport r = ExportWeb(lf, View{}, tmp.path() / "web", o);
  EXPECT_EQ(r.view_width, 32);
  EXPECT_EQ(r.view_height, 24);
  const Json data = ScriptJson(tmp.path() / "web" / "drlf-data.js");
  // A world point maps to the resized pixel: u' = k (u + 0.5) - 0.5.
  const Vec4 X(1.5, -0.7, 30.0, 1.0);
  for (size_t k = 0; k < lf.size(); ++k) {
    const size_t i = data["cameras"][k]["source_index"].get<size_t>();
    Mat34 P;
    for (int rr = 0; rr < 3; ++rr)
      for (int cc = 0; cc < 4; ++cc) P(rr, cc) = data["cameras"][k]["P"][rr][cc];
    const Vec3 h = P * X;
    const Vec2 uv = *lf.camera(i).projection.Project(X);
    EXPECT_NEAR(h.x() / h.z(), 0.5 * (uv.x() + 0.5) - 0.5, 1e-9);
    EXPECT_NEAR(h.y() / h.z(), 0.5 * (uv.y() + 0.5) - 0.5, 1e-9);
    // st stays in the source's camera spacings.
    EXPECT_NEAR(data["cameras"][k]["st"][0].get<double>(), lf.camera(i).st.x(), 1e-9);
  }
}

// Noise does not compress: its atlases weigh what their pixels do.
const LightField& Noise() {
  static const LightField lf = MakeNoiseLightField(5, 5, 128, 96, 7);
  return lf;
}

TEST(WebExport, BudgetResizesThenDropsViewsAndSaysSo) {
  testing::TempDir tmp;
  const LightField& lf = Noise();
  WebExportOptions o = Fast();
  const WebExportReport full = ExportWeb(lf, View{}, tmp.path() / "full", o);
  ASSERT_TRUE(full.notes.empty());

  // Below the full export's atlases: the views shrink.
  o.budget_bytes = full.total_bytes - full.atlas_bytes * 3 / 10;
  const WebExportReport smaller = ExportWeb(lf, View{}, tmp.path() / "smaller", o);
  EXPECT_LE(smaller.total_bytes, o.budget_bytes);
  EXPECT_LT(smaller.view_width, 128);
  EXPECT_FALSE(smaller.notes.empty());

  // Room for little more than the page itself: views are dropped too, corners kept.
  o.budget_bytes = full.total_bytes - full.atlas_bytes * 15 / 16;
  const WebExportReport fewer = ExportWeb(lf, View{}, tmp.path() / "fewer", o);
  EXPECT_LE(fewer.total_bytes, o.budget_bytes);
  EXPECT_LT(fewer.kept_views, 25);
  EXPECT_EQ(fewer.kept_views + static_cast<int>(fewer.dropped_views.size()), 25);
  for (const char* corner : {"0,0", "0,4", "4,0", "4,4"})
    EXPECT_EQ(std::count(fewer.dropped_views.begin(), fewer.dropped_views.end(), corner), 0);
  const Json manifest = Json::parse(testing::ReadTextFile(tmp.path() / "fewer" / "manifest.json"));
  EXPECT_EQ(manifest["dropped_views"].size(), fewer.dropped_views.size());
  EXPECT_FALSE(manifest["notes"].empty());
}

// The GPU budget: a 17x17 grid whose atlases would take 4 x 289 x 128 x 96 bytes (14 MiB) on the
// GPU is exported within 4 MiB (the views shrink, then fewer are kept), and says so; the
// manifest's gpu_bytes is the atlases' texel count times 4.
TEST(WebExport, GpuBudgetShrinksTheAtlases) {
  testing::TempDir tmp;
  static const LightField lf = MakeNoiseLightField(17, 17, 128, 96, 3);
  WebExportOptions o = Fast();
  o.gpu_budget_bytes = int64_t{4} << 20;
  const WebExportReport r = ExportWeb(lf, View{}, tmp.path() / "web", o);
  const int64_t gpu = int64_t{4} * r.atlas_width * r.atlas_height * r.atlases;
  EXPECT_EQ(r.gpu_bytes, gpu);
  EXPECT_LE(gpu, o.gpu_budget_bytes);
  EXPECT_GT(gpu, o.gpu_budget_bytes / 3);  // not shrunk far past the budget
  EXPECT_LT(r.view_width * r.view_height * r.kept_views, 128 * 96 * 289);
  EXPECT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("GPU budget"), std::string::npos) << r.notes[0];
  const Json manifest = Json::parse(testing::ReadTextFile(tmp.path() / "web" / "manifest.json"));
  EXPECT_EQ(manifest["gpu_bytes"].get<int64_t>(), gpu);
  EXPECT_EQ(manifest["gpu_budget_bytes"].get<int64_t>(), o.gpu_budget_bytes);
  // Unshrunk where it fits: the default budget holds these views whole.
  const WebExportReport whole = ExportWeb(lf, View{}, tmp.path() / "whole", Fast());
  EXPECT_EQ(whole.view_width, 128);
  EXPECT_EQ(whole.kept_views, 289);
}

TEST(WebExport, RefusesAnExistingFolderAndLeavesNothingOnError) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "web";
  const LightField& lf = Sample().lf;
  ExportWeb(lf, View{}, dir, Fast());
  const auto before = fs::last_write_time(dir / "drlf-data.js");
  EXPECT_THROW(ExportWeb(lf, View{}, dir, Fast()), OutputExistsError);
  EXPECT_EQ(fs::last_write_time(dir / "drlf-data.js"), before);

  View depth_map;
  FocusMap map;
  map.file = "nowhere.pfm";
  depth_map.focus = map;
  EXPECT_THROW(ExportWeb(lf, depth_map, tmp.path() / "bad", Fast()), ParameterError);
  View excluded;
  excluded.exclude = {CameraRef::AtIndex(3)};
  EXPECT_THROW(ExportWeb(lf, excluded, tmp.path() / "bad", Fast()), ParameterError);
  WebExportOptions tiny = Fast();
  tiny.budget_bytes = 64 << 10;  // less than the page and 256 cameras' metadata
  EXPECT_THROW(ExportWeb(MakeNoiseLightField(16, 16, 16, 16), View{}, tmp.path() / "bad", tiny),
               ParameterError);
  EXPECT_FALSE(fs::exists(tmp.path() / "bad"));
  for (const auto& e : fs::directory_iterator(tmp.path()))
    EXPECT_TRUE(e.path().filename() == "web") << e.path();
}

TEST(WebExport, DepthMapForClickToFocusFollowsTheScene) {
  testing::TempDir tmp;
  const SyntheticLightField& s = Sample();
  WebExportOptions o;
  o.depth_planes = 24;
  ExportWeb(s.lf, View{}, tmp.path() / "web", o);
  const Json data = ScriptJson(tmp.path() / "web" / "drlf-data.js");
  const Json& m = data["depth_map"];
  ASSERT_TRUE(m.is_object());
  const int cam = m["camera"], w = m["width"], h = m["height"];
  std::string codes;
  ASSERT_TRUE(Base64Decode(m["codes_u16le_base64"].get<std::string>(), codes));
  ASSERT_EQ(codes.size(), size_t(w) * h * 2);
  const double q0 = m["q_min"], q1 = m["q_max"];
  // Against the ground-truth depth of that view (camera z; the cameras look along C's normal):
  // most pixels within 15% in depth.
  const Image& truth = s.depth[data["cameras"][cam]["source_index"].get<size_t>()];
  int good = 0, known = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int c = uint8_t(codes[2 * (y * w + x)]) | (uint8_t(codes[2 * (y * w + x) + 1]) << 8);
      if (c == 0) continue;
      ++known;
      const double q = q0 + (c - 1) / 65534.0 * (q1 - q0);
      good += std::abs(1 / q - truth.at(x, y, 0)) < 0.15 * truth.at(x, y, 0);
    }
  EXPECT_GT(known, w * h / 2);
  EXPECT_GT(good, known * 7 / 10);
  // The page's focus range holds the map's disparities, signed (d = alpha q + beta), and the
  // sample states its calibration, so the page may show depths.
  EXPECT_TRUE(data["depth_known"].get<bool>());
  const double d0 = m["d_min"], d1 = m["d_max"];
  EXPECT_NEAR(d0,
              data["disparity_model"]["alpha"].get<double>() * q0 +
                  data["disparity_model"]["beta"].get<double>(),
              1e-9);
  EXPECT_LE(data["disparity_range"]["lo"].get<double>(), std::min(d0, d1));
  EXPECT_GE(data["disparity_range"]["hi"].get<double>(), std::max(d0, d1));
}

// The page's ranges are the schema's (data.ranges, keyed by the row's path): the spec's bounds
// and words, and the widget range where the row has one. An elliptical, turned aperture is
// exported (no longer refused) and opens the page: the view file in the data keeps it.
TEST(WebExport, RangesComeFromTheSchemaAndAnEllipticalApertureOpensThePage) {
  testing::TempDir tmp;
  View view;
  view.aperture.shape = ApertureShape::kDisc;
  view.aperture.size = 6;
  view.aperture.aspect = 0.4;
  view.aperture.angle_deg = 30;
  ExportWeb(Sample().lf, view, tmp.path() / "web", Fast());
  const Json data = ScriptJson(tmp.path() / "web" / "drlf-data.js");
  const Json& ap = data["view"]["aperture"];
  EXPECT_EQ(ap["aspect"].get<double>(), 0.4);
  EXPECT_EQ(ap["angle_deg"].get<double>(), 30);
  const Json& ranges = data["ranges"];
  for (const char* path : {"focus.depth", "focus.disparity", "aperture.size", "aperture.aspect",
                           "aperture.angle_deg"}) {
    SCOPED_TRACE(path);
    const SchemaField& f = Field(Schema::kView, path);
    ASSERT_TRUE(ranges.contains(path));
    const Json& r = ranges[path];
    EXPECT_EQ(r["lo"].get<double>(), f.spec->range.lo);
    EXPECT_EQ(r["hi"].get<double>(), f.spec->range.hi);
    EXPECT_EQ(r["lo_open"].get<bool>(), f.spec->range.lo_open);
    EXPECT_EQ(r["hi_open"].get<bool>(), f.spec->range.hi_open);
    EXPECT_EQ(r["infinity"].get<bool>(), f.spec->range.infinity);
    EXPECT_EQ(r["nonzero"].get<bool>(), f.spec->range.nonzero);
    EXPECT_EQ(r["expected"].get<std::string>(), f.spec->Expected());
    EXPECT_EQ(r.contains("widget"), f.has_widget());
    if (f.has_widget()) {
      EXPECT_EQ(r["widget"]["lo"].get<double>(), f.widget_lo);
      EXPECT_EQ(r["widget"]["hi"].get<double>(), f.widget_hi);
      EXPECT_EQ(r["widget"]["log"].get<bool>(), f.widget_log);
    }
  }
  // The sliders the schema gives a widget range: the aperture's size, aspect and angle.
  for (const char* path : {"aperture.size", "aperture.aspect", "aperture.angle_deg"})
    EXPECT_TRUE(ranges[path].contains("widget")) << path;
  // The page has no range of its own for them: its inputs get theirs from data.ranges.
  std::string html, js;
  for (const auto& f : WebPageSources()) {
    if (f.name == "index.html") html = f.content;
    if (f.name == "drlf-web.js") js = f.content;
  }
  for (const char* id : {"focus", "aperture-size", "aperture-aspect", "aperture-angle"}) {
    const size_t at = html.find(std::string("<input id=\"") + id + "\"");
    ASSERT_NE(at, std::string::npos) << id;
    const std::string input = html.substr(at, html.find('>', at) - at);
    EXPECT_EQ(input.find("min="), std::string::npos) << input;
    EXPECT_EQ(input.find("max="), std::string::npos) << input;
  }
  for (const char* path : {"'aperture.size'", "'aperture.aspect'", "'aperture.angle_deg'"})
    EXPECT_NE(js.find(path), std::string::npos) << path;

  // The names and defaults the page reads a view file with are the library's: every spelling of
  // the tables (any case, aliases) to its canonical name, and the defaults of a View.
  const Json& names = data["names"];
  for (const auto& n : kApertureShapeNames.names)
    EXPECT_EQ(names["aperture.shape"]["names"][std::string(n.name)],
              std::string(kApertureShapeNames.Name(n.value)));
  EXPECT_EQ(names["aperture.shape"]["names"]["disk"], "disc");
  EXPECT_EQ(names["aperture.vignetting"]["names"]["renormalise"], "renormalize");
  EXPECT_EQ(names["aperture.vignetting"]["choices"], kVignettingNames.Choices());
  const ViewAperture defaults;
  const Json& d = data["defaults"];
  EXPECT_EQ(d["aperture.shape"], ToString(defaults.shape));
  EXPECT_EQ(d["aperture.size"].get<double>(), defaults.size);
  EXPECT_EQ(d["aperture.aspect"].get<double>(), defaults.aspect);
  EXPECT_EQ(d["aperture.angle_deg"].get<double>(), defaults.angle_deg);
  EXPECT_EQ(d["aperture.vignetting"], ToString(defaults.vignetting));
  // Nor lists of names of its own: the selects are filled from data.names.
  EXPECT_EQ(html.find("<option"), std::string::npos);
}

TEST(WebExport, PageSourcesAreCompiledIn) {
  std::vector<std::string> names;
  for (const auto& f : WebPageSources()) {
    names.push_back(f.name);
    EXPECT_FALSE(f.content.empty()) << f.name;
  }
  for (const char* n :
       {"index.html", "drlf-web.js", "drlf-web.css", "render.vert.glsl", "render.frag.glsl"})
    EXPECT_EQ(std::count(names.begin(), names.end(), n), 1) << n;
}

// The fragment shader carries the GLSL it shares with the OpenGL renderer (render/gl/bilerp.glsl
// and aperture.glsl), spliced in where its #include lines stood.
TEST(WebExport, FragmentShaderCarriesTheSharedApertureGlsl) {
  std::string frag;
  for (const auto& f : WebPageSources())
    if (f.name == "render.frag.glsl") frag = f.content;
  ASSERT_FALSE(frag.empty());
  EXPECT_EQ(frag.find("#include \""), std::string::npos);
  EXPECT_EQ(frag.rfind("#version 300 es\n", 0), 0u);
  for (const char* f :
       {"bool BilerpTaps(", "float ApertureWeight(vec2 d)",
        "bool ApertureCentre(vec3 p, out vec2 st0)", "float WalkGrid(", "void WalkCameraList("})
    EXPECT_NE(frag.find(f), std::string::npos) << f;
  // Each shared function comes before the page's code that calls it, and the reverse.
  EXPECT_LT(frag.find("bool BilerpTaps("), frag.find("bool Bilerp(ivec2 tile"));
  EXPECT_LT(frag.find("Cell GridCell("), frag.find("float WalkGrid("));
}

}  // namespace
}  // namespace drlf
