#pragma once
// How the command line reports errors. The library names its own parameters (a view field such as
// "camera.fov_deg", ParameterError) and outputs that exist (OutputExistsError); the CLI says the
// same in its own terms: the flag that gives the parameter, and "pass --force to overwrite".

#include <string>
#include <utility>

#include "drlf/util/error.h"

namespace drlf::cli {

// A command line that could not be understood (a malformed or out-of-range flag value, flags that
// exclude each other). main() prints it like any InputError but exits with status 2.
class UsageError : public InputError {
 public:
  using InputError::InputError;
};

template <typename... Args>
[[noreturn]] void ThrowUsageError(fmt::format_string<Args...> format, Args&&... args) {
  throw UsageError(fmt::format(format, std::forward<Args>(args)...));
}

// The flag that gives a library parameter ("camera.fov_deg" -> "--fov"); empty when none does.
std::string FlagForParameter(const std::string& parameter);
// "<flag>: <message>" for a parameter a flag gives; the error's own text otherwise.
std::string InFlagTerms(const ParameterError& e);

}  // namespace drlf::cli
