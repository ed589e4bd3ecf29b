// Fuzzes the desired-camera file reader (render/camera_file.cc): position, look-at, fov, P.
#include "drlf/render/camera_file.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = drlf::fuzz::WriteInput("camera.json", data, size);
  drlf::fuzz::ExpectSuccessOrInputError([&] { (void)drlf::ReadCameraFile(path); });
  return 0;
}
