// Fuzzes the decoding of PFM files (ground-truth disparity maps, depth maps) through
// OpenImageIO and drlf's ReadImage checks.
#include "drlf/image/image_io.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = drlf::fuzz::WriteInput("map.pfm", data, size);
  drlf::fuzz::ExpectSuccessOrInputError([&] {
    const drlf::Image im = drlf::ReadImage(path, drlf::ReadOptions{std::nullopt, false});
    volatile float sink = 0;
    for (int y = 0; y < im.height(); ++y)
      for (int x = 0; x < im.width(); ++x) sink = sink + im.LinearAt(x, y, 0);
  });
  return 0;
}
