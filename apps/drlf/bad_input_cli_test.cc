// The catalogue of bad input (issue 16): every kind of broken file, folder, manifest, cfg, view
// file and flag a user can hand drlf, each run through the real binary. For every case the
// command must exit non-zero (1: bad input, 2: a bad command line), print exactly one line that
// names the input at fault, and leave no output (and no temporary file) behind.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "cli_testing.h"
#include "drlf/image/image.h"
#include "drlf/image/image_io.h"

namespace drlf {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;

class BadInputTest : public testing::CliFixture<BadInputTest> {
 public:
  using CliFixture::Path;
};

std::string ReadBytes(const fs::path& p) { return testing::ReadTextFile(p); }
void WriteBytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

// A copy of the suite's 4x4 sample (a drlf folder: lightfield.json + views/).
fs::path CopyTiny(const fs::path& to) {
  fs::copy(BadInputTest::Path("tiny"), to, fs::copy_options::recursive);
  return to;
}

// A PNG header (signature and IHDR, CRC correct) claiming width x height, with no pixel data.
std::string PngClaiming(uint32_t width, uint32_t height) {
  auto be32 = [](uint32_t v) {
    return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
  };
  std::string ihdr = "IHDR" + be32(width) + be32(height) + std::string{8, 2, 0, 0, 0};
  uint32_t crc = 0xffffffffu;
  for (unsigned char c : ihdr) {
    crc ^= c;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return std::string("\x89PNG\r\n\x1a\n", 8) + be32(13) + ihdr + be32(~crc);
}

// Replaces the first `from` in s (which must hold it) by `to`.
void Replace(std::string* s, const std::string& from, const std::string& to) {
  const size_t at = s->find(from);
  ASSERT_NE(at, std::string::npos) << from;
  s->replace(at, from.size(), to);
}

struct Case {
  std::string what;                           // the kind of bad input
  std::function<void(const fs::path&)> make;  // writes the inputs into the case's folder
  std::string args;                           // drlf's arguments, run in the case's folder
  int status;                                 // 1: bad input, 2: bad command line
  std::string names;                          // what the one-line error must name
  std::vector<std::string> outputs;           // files the command would write: none may exist after
};

// The writers of a case's inputs, and what they share.
const auto nothing = [](const fs::path&) {};
const auto tiny = [](const fs::path& d) { CopyTiny(d / "lf"); };
const auto with_manifest = [](std::function<void(std::string*)> edit) {
  return [edit](const fs::path& d) {
    CopyTiny(d / "lf");
    std::string m = ReadBytes(d / "lf" / "lightfield.json");
    edit(&m);
    WriteBytes(d / "lf" / "lightfield.json", m);
  };
};
const auto with_view = [](const std::string& file, std::function<void(std::string*)> edit) {
  return [file, edit](const fs::path& d) {
    CopyTiny(d / "lf");
    std::string bytes = ReadBytes(d / "lf" / "views" / file);
    edit(&bytes);
    WriteBytes(d / "lf" / "views" / file, bytes);
  };
};
const auto hci = [](const std::string& cfg) {
  return [cfg](const fs::path& d) {
    fs::create_directories(d / "hci");
    for (int k = 0; k < 9; ++k) {
      Image v(16, 8, 3);
      v.at(k, 3, 1) = 1.0f;
      WriteImage(d / "hci" / ("input_Cam00" + std::to_string(k) + ".png"), v);
    }
    WriteBytes(d / "hci" / "parameters.cfg", cfg);
  };
};
const std::string good_cfg =
    "[intrinsics]\nfocal_length_mm = 50\nimage_resolution_x_px = 16\nimage_resolution_y_px = "
    "8\nsensor_size_mm = 32\n[extrinsics]\nnum_cams_x = 3\nnum_cams_y = 3\nbaseline_mm = "
    "20\nfocus_distance_m = 4\n[meta]\ndisp_min = -1\ndisp_max = 1\n";
const auto view_file = [](const std::string& json) {
  return [json](const fs::path& d) {
    CopyTiny(d / "lf");
    WriteBytes(d / "v.json", json);
  };
};
const std::vector<std::string> png = {"out.png"};

// Light fields, manifests and HCI folders.
std::vector<Case> DataCases() {
  std::vector<Case> c;
  // Light fields: paths, folders, view files.
  c.push_back({"a light field that does not exist", nothing, "render nowhere -o out.png", 1,
               "nowhere", png});
  c.push_back({"an empty folder", [](const fs::path& d) { fs::create_directories(d / "empty"); },
               "render empty -o out.png", 1, "empty", png});
  c.push_back({"a folder of text files",
               [](const fs::path& d) {
                 fs::create_directories(d / "txt");
                 WriteBytes(d / "txt" / "a.txt", "hello");
                 WriteBytes(d / "txt" / "b.txt", "world");
               },
               "render txt -o out.png", 1, "txt", png});
  c.push_back({"a view cut to half its bytes",
               with_view("view_01_02.png", [](std::string* b) { b->resize(b->size() / 2); }),
               "render lf -o out.png", 1, "view_01_02.png", png});
  c.push_back({"an empty view file",
               with_view("view_02_02.png", [](std::string* b) { b->clear(); }),
               "render lf -o out.png", 1, "view_02_02.png", png});
  c.push_back({"a view that is not an image",
               with_view("view_00_03.png", [](std::string* b) { *b = std::string(500, 'x'); }),
               "render lf -o out.png", 1, "view_00_03.png", png});
  c.push_back({"a view of another size",
               [](const fs::path& d) {
                 CopyTiny(d / "lf");
                 WriteOptions replace;
                 replace.overwrite = true;
                 WriteImage(d / "lf" / "views" / "view_03_03.png", Image(40, 30, 3), replace);
               },
               "render lf -o out.png", 1, "view_03_03.png", png});
  c.push_back(
      {"a view whose header claims 100000 x 100000 pixels",
       with_view("view_01_01.png", [](std::string* b) { *b = PngClaiming(100000, 100000); }),
       "render lf -o out.png", 1, "view_01_01.png", png});
  c.push_back({"a manifest naming a view that is missing",
               [](const fs::path& d) {
                 CopyTiny(d / "lf");
                 fs::remove(d / "lf" / "views" / "view_02_01.png");
               },
               "render lf -o out.png", 1, "view_02_01.png", png});
  // Manifests.
  c.push_back({"a manifest that is not JSON",
               with_manifest([](std::string* m) { m->resize(m->size() / 3); }),
               "render lf -o out.png", 1, "lightfield.json", png});
  c.push_back({"a manifest whose cameras are not a list", with_manifest([](std::string* m) {
                 Replace(m, "\"cameras\": [", "\"cameras\": {\"x\":[");
               }),
               "render lf -o out.png", 1, "lightfield.json", png});
  c.push_back({"a manifest with a 3x3 projection", with_manifest([](std::string* m) {
                 Replace(m, "\"P\":[[", "\"P\":[[1,0,0],[0,1,0],[0,0,1]],\"Q\":[[");
               }),
               "render lf -o out.png", 1, "lightfield.json", png});
  c.push_back({"a manifest with an infinite projection entry",
               with_manifest([](std::string* m) { Replace(m, "\"P\":[[", "\"P\":[[1e999,"); }),
               "render lf -o out.png", 1, "lightfield.json", png});
  c.push_back({"a manifest camera outside its grid", with_manifest([](std::string* m) {
                 Replace(m, "\"row\":3,\"col\":3", "\"row\":7,\"col\":3");
               }),
               "render lf -o out.png", 1, "lightfield.json", png});
  c.push_back(
      {"a cut .drlfcache",
       [](const fs::path& d) {
         CopyTiny(d / "lf");
         ASSERT_EQ(testing::RunCommand(d, DRLF_CLI_BINARY, "-q convert lf -o c --cache").status, 0);
         const fs::path cache = d / "c" / "lightfield.drlfcache";
         fs::resize_file(cache, fs::file_size(cache) / 2);
         fs::rename(cache, d / "cut.drlfcache");
       },
       "render cut.drlfcache -o out.png", 1, "cut.drlfcache", png});
  // HCI cfgs.
  c.push_back({"an HCI cfg whose focal length is not a number", hci([&] {
                 std::string s = good_cfg;
                 Replace(&s, "focal_length_mm = 50", "focal_length_mm = fifty");
                 return s;
               }()),
               "render hci -o out.png", 1, "parameters.cfg", png});
  c.push_back({"an HCI cfg with a negative baseline", hci([&] {
                 std::string s = good_cfg;
                 Replace(&s, "baseline_mm = 20", "baseline_mm = -20");
                 return s;
               }()),
               "render hci -o out.png", 1, "parameters.cfg", png});
  c.push_back({"an HCI cfg whose grid does not match the views", hci([&] {
                 std::string s = good_cfg;
                 Replace(&s, "num_cams_x = 3", "num_cams_x = 4");
                 return s;
               }()),
               "render hci -o out.png", 1, "hci", png});
  return c;
}

std::vector<Case> FileAndFlagCases() {
  std::vector<Case> c;
  // View and camera files.
  c.push_back({"a view file that is not JSON", view_file("{\"drlf_view\": 1, \"camera\": "),
               "render lf --view v.json -o out.png", 1, "v.json", png});
  c.push_back({"an empty view file", view_file(""), "render lf --view v.json -o out.png", 1,
               "v.json", png});
  c.push_back({"a view file with an unknown renderer",
               view_file("{\"drlf_view\": 1, \"renderer\": \"warp-drive\"}"),
               "render lf --view v.json -o out.png", 1, "renderer", png});
  c.push_back({"a view file with a field of view of 200 degrees",
               view_file("{\"drlf_view\": 1, \"camera\": {\"fov_deg\": 200}}"),
               "render lf --view v.json -o out.png", 1, "fov_deg", png});
  c.push_back({"a camera file without a projection",
               [](const fs::path& d) {
                 CopyTiny(d / "lf");
                 WriteBytes(d / "cam.json", "{\"width\": 80, \"height\": 60}");
               },
               "render lf --camera cam.json -o out.png", 1, "cam.json", png});
  c.push_back({"an all-black aperture image",
               [](const fs::path& d) {
                 CopyTiny(d / "lf");
                 WriteImage(d / "black.png", Image(8, 8, 1));
               },
               "render lf --aperture black.png --aperture-size 3 -o out.png", 1, "black.png", png});
  c.push_back({"a depth map of the wrong size",
               [](const fs::path& d) {
                 CopyTiny(d / "lf");
                 Image z(7, 5, 1);
                 for (int y = 0; y < 5; ++y)
                   for (int x = 0; x < 7; ++x) z.at(x, y, 0) = 40.0f;
                 WriteImage(d / "z.pfm", z);
               },
               "render lf --focus-depthmap z.pfm -o out.png", 1, "z.pfm", png});
  c.push_back({"a quilt name with zero columns",
               [](const fs::path& d) { WriteImage(d / "q_qs0x6a1.png", Image(60, 60, 3)); },
               "render q_qs0x6a1.png -o out.png", 1, "q_qs0x6a1.png", png});
  c.push_back({"depth maps of different sizes",
               [](const fs::path& d) {
                 WriteImage(d / "a.pfm", Image(8, 6, 1));
                 WriteImage(d / "b.pfm", Image(9, 6, 1));
               },
               "evaluate-depth a.pfm b.pfm --error-map err.png",
               1,
               "b.pfm",
               {"err.png"}});
  // Flags.
  c.push_back({"a NaN focus depth", tiny, "render lf --focus-depth nan -o out.png", 2,
               "--focus-depth", png});
  c.push_back({"an absurd aperture size", tiny, "render lf --aperture-size 1e9 -o out.png", 2,
               "--aperture-size", png});
  c.push_back({"a negative aperture size", tiny, "render lf --aperture-size -1 -o out.png", 2,
               "--aperture-size", png});
  c.push_back({"a NaN data-camera focal scale", tiny, "render lf --data-focal-scale nan -o out.png",
               2, "--data-focal-scale", png});
  c.push_back({"a view file with a data-camera focal scale of 0",
               view_file("{\"drlf_view\": 1, \"data_cameras\": {\"focal_scale\": 0}}"),
               "render lf --view v.json -o out.png", 1, "data_cameras.focal_scale", png});
  c.push_back({"an unknown aperture shape", tiny, "render lf --aperture hexagon -o out.png", 1,
               "hexagon", png});
  c.push_back({"an output of 100000 x 100000 pixels", tiny,
               "render lf --size 100000x100000 -o out.png", 2, "--size", png});
  c.push_back({"a camera that does not exist", tiny, "render lf --exclude 9,9 -o out.png", 1,
               "--exclude", png});
  c.push_back(
      {"an output format nobody reads", tiny, "render lf -o out.xyz", 2, "out.xyz", {"out.xyz"}});
  // Hostile paths.
  c.push_back({"an output in a folder that does not exist",
               tiny,
               "render lf -o no/such/folder/out.png",
               1,
               "no/such/folder",
               {"no"}});
  c.push_back({"an output path that is a folder",
               [](const fs::path& d) {
                 CopyTiny(d / "lf");
                 fs::create_directories(d / "out.png");
               },
               "render lf -o out.png",
               1,
               "out.png",
               {}});
  return c;
}

std::vector<Case> Catalogue() {
  std::vector<Case> c = DataCases();
  for (Case& more : FileAndFlagCases()) c.push_back(std::move(more));
  return c;
}

TEST_F(BadInputTest, EveryKindIsRefusedInOneLineNamingTheInputAndLeavesNothing) {
  const std::vector<Case> cases = Catalogue();
  EXPECT_GE(cases.size(), 25u);
  int n = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what + ": drlf " + c.args);
    const fs::path dir = Path("case" + std::to_string(n++));
    fs::create_directories(dir);
    c.make(dir);
    std::vector<fs::path> before;
    for (const auto& e : fs::recursive_directory_iterator(dir)) before.push_back(e.path());
    const CommandResult r = testing::RunCommand(dir, DRLF_CLI_BINARY, "-q " + c.args);
    EXPECT_EQ(r.status, c.status) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.names), std::string::npos)
        << "the error names " << c.names << ": " << r.err;
    EXPECT_EQ(r.err.find("terminate"), std::string::npos) << r.err;
    for (const std::string& o : c.outputs) EXPECT_FALSE(fs::exists(dir / o)) << o;
    // Nothing new in the folder: no partial output, no temporary file.
    for (const auto& e : fs::recursive_directory_iterator(dir))
      EXPECT_NE(std::find(before.begin(), before.end(), e.path()), before.end())
          << "left behind: " << e.path();
  }
}

}  // namespace
}  // namespace drlf
