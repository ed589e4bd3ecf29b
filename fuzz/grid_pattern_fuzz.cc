// Fuzzes the plain-grid loader's name filter (GlobMatch: '*' and '?') and the natural
// sort order of view names. The input is "pattern\nname\nother".
#include "drlf/lightfield/loaders_internal.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text = drlf::fuzz::AsText(data, size);
  const size_t a = text.find('\n');
  const std::string_view pattern = text.substr(0, a);
  const std::string_view rest = a == std::string_view::npos ? "" : text.substr(a + 1);
  const size_t b = rest.find('\n');
  const std::string name(rest.substr(0, b));
  const std::string other(b == std::string_view::npos ? "" : rest.substr(b + 1));
  drlf::fuzz::ExpectSuccessOrInputError([&] {
    (void)drlf::internal::GlobMatch(pattern, name);
    if (drlf::internal::GlobMatch("*", name) != true) __builtin_trap();
    if (!name.empty() && !drlf::internal::GlobMatch(name.find_first_of("*?") == std::string::npos
                                                        ? std::string_view(name)
                                                        : std::string_view("*"),
                                                    name))
      __builtin_trap();  // a name without wildcards matches itself
    // A strict weak order: never both a < b and b < a, never a < a.
    if (drlf::internal::NaturalLess(name, name)) __builtin_trap();
    if (drlf::internal::NaturalLess(name, other) && drlf::internal::NaturalLess(other, name))
      __builtin_trap();
  });
  return 0;
}
