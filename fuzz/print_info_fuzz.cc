// Fuzzes the integral print's side file reader (integral/integral.cc ReadPrintInfo): the lens
// array, its placement and the scene side.
#include "drlf/integral/integral.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = drlf::fuzz::WriteInput("print.json", data, size);
  drlf::fuzz::ExpectSuccessOrInputError([&] { (void)drlf::ReadPrintInfo(path); });
  return 0;
}
