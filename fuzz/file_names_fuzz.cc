// Fuzzes the parsers of view file names: Stanford archive names (out_RR_CC_<y>_<x>.ext), HCI
// benchmark names (input_CamKKK.png), light-field-renderer names and Looking Glass quilt names
// (<stem>_qs<cols>x<rows>a<aspect>). A quilt name that parses must survive QuiltFileStem and
// parse back to the same grid.
#include <cmath>

#include "drlf/lightfield/loaders.h"
#include "drlf/lightfield/loaders_internal.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::filesystem::path name{std::string(drlf::fuzz::AsText(data, size))};
  drlf::fuzz::ExpectSuccessOrInputError([&] {
    drlf::internal::StanfordName s;
    (void)drlf::internal::ParseStanfordName(name, &s);
    int k = 0;
    (void)drlf::internal::ParseHciViewName(name, &k);
    (void)drlf::ParseLightFieldRendererName(name);
    if (const auto q = drlf::ParseQuiltName(name)) {
      // Parsed: a grid LoadQuilt can check (it refuses a zero grid or aspect, by name).
      if (q->cols < 0 || q->rows < 0 || !(q->aspect >= 0) || !std::isfinite(q->aspect))
        __builtin_trap();
      // A usable name, as drlf writes it, parses back to the same grid. (QuiltFileStem keeps 4
      // significant digits without an exponent only for display aspects in (1e-3, 1e3).)
      if (q->cols > 0 && q->rows > 0 && q->aspect > 1e-3 && q->aspect < 1e3) {
        const auto back = drlf::ParseQuiltName(
            drlf::QuiltFileStem(q->stem, q->cols, q->rows, q->aspect) + name.extension().string());
        if (!back || back->cols != q->cols || back->rows != q->rows) __builtin_trap();
      }
    }
  });
  return 0;
}
