// Fuzzes both HCI cfg readers: the 2016 benchmark's parameters.cfg (INI sections) and the 2013
// archive's "key : value" / "key = value;" lines (lightfield/hci.cc, hci2013.cc).
#include "drlf/lightfield/loaders.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = drlf::fuzz::WriteInput("parameters.cfg", data, size);
  drlf::fuzz::ExpectSuccessOrInputError([&] {
    const drlf::HciParameters p = drlf::ReadHciParameters(path);
    (void)p.FocalPx();
  });
  drlf::fuzz::ExpectSuccessOrInputError([&] { (void)drlf::ReadHci2013Parameters(path); });
  return 0;
}
