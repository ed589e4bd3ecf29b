// Fuzzes the memory-mapped .drlfcache reader (lightfield/cache.cc): header, cameras, view table
// and offsets. Every pixel of every view is read, so an offset or size past the mapping shows
// up under AddressSanitizer.
#include "drlf/lightfield/cache.h"
#include "drlf/lightfield/lightfield.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = drlf::fuzz::WriteInput("lf.drlfcache", data, size);
  drlf::fuzz::ExpectSuccessOrInputError([&] {
    const drlf::LightField lf = drlf::OpenLightFieldCache(path);
    volatile float sink = 0;
    for (size_t i = 0; i < lf.size(); ++i) {
      const drlf::Image& v = lf.camera(i).image;
      for (int y = 0; y < v.height(); ++y)
        for (int x = 0; x < v.width(); ++x) sink = sink + v.LinearAt(x, y, 0);
    }
  });
  return 0;
}
