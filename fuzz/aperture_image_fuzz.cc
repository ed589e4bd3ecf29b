// Fuzzes aperture images (any format OpenImageIO reads; the input is a PNG by name) through the
// view's aperture resolution: decode, the filter's checks (empty, all zero, negative, NaN) and
// the weights it gives.
#include "drlf/view/view.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = drlf::fuzz::WriteInput("aperture.png", data, size);
  drlf::fuzz::ExpectSuccessOrInputError([&] {
    drlf::ViewAperture a;
    a.shape = drlf::ApertureShape::kImage;
    a.image = path;
    a.size = 4.0;
    const drlf::Aperture ap = drlf::ResolveViewAperture(a);
    const double w = ap.Weight(0.3, -0.2);
    if (!(w >= 0) || !std::isfinite(ap.Integral())) __builtin_trap();
  });
  return 0;
}
