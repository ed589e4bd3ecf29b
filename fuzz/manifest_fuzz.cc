// Fuzzes the lightfield.json reader (lightfield/manifest.cc, json_reader.cc): the JSON parse, the
// grid, cameras (K, R, t or P), disparity model and provenance fields. The folder beside the
// manifest holds a real 2x2 light field of 8x6 views (views/view_RR_CC.png), so inputs that name
// them reach the loader's checks of view sizes, counts and projections.
#include "drlf/image/image.h"
#include "drlf/image/image_io.h"
#include "drlf/lightfield/loaders.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const auto views = drlf::fuzz::ScratchDir() / "views";
  std::filesystem::create_directories(views);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) {
      drlf::Image im(8, 6, 3);
      im.at(r * 3, c * 2, 0) = 1.0f;
      drlf::WriteOptions o;
      o.overwrite = true;
      drlf::WriteImage(views / ("view_0" + std::to_string(r) + "_0" + std::to_string(c) + ".png"),
                       im, o);
    }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = drlf::fuzz::WriteInput("lightfield.json", data, size);
  drlf::fuzz::ExpectSuccessOrInputError([&] {
    drlf::LoadOptions o;
    o.show_progress = false;
    const drlf::LightField lf = drlf::LoadManifest(path, o);
    (void)lf.size();
  });
  return 0;
}
