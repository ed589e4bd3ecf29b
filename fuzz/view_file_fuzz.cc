// Fuzzes the view.json reader (view/view_file.cc). A view that reads must also write and read
// back to the same JSON: the file is drlf's exchange format with the viewer and the web page.
#include "drlf/view/view_file.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = drlf::fuzz::WriteInput("view.json", data, size);
  drlf::fuzz::ExpectSuccessOrInputError([&] {
    const drlf::View view = drlf::ReadViewFile(path);
    const auto dir = drlf::fuzz::ScratchDir();
    const auto json = drlf::ViewToJson(view, dir);
    const auto again = drlf::fuzz::WriteInput(
        "again.json", reinterpret_cast<const uint8_t*>(json.dump().data()), json.dump().size());
    const drlf::View back = drlf::ReadViewFile(again);
    if (drlf::ViewToJson(back, dir) != json) __builtin_trap();  // the round trip must hold
  });
  return 0;
}
