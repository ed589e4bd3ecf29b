#pragma once
// Errors in three tiers (docs/architecture.md):
//  1. InputError: bad user input (a file, a flag, a manifest field). The CLI prints its one-line
//     message, naming the input, and exits non-zero.
//  2. std::invalid_argument: misuse of the library API.
//  3. DRLF_CHECK: internal invariants; prints both operands and aborts.

#include <fmt/format.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace drlf {

// Bad user input. what() is a single line that names the input, e.g.
// "lightfield.json: cameras[12].P: expected 3x4, got 3x3".
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// An output that already exists and may not be replaced (the caller did not ask to overwrite it).
// what() is "<path>: already exists"; a front end adds how to overwrite it (the CLI: --force).
class OutputExistsError : public InputError {
 public:
  explicit OutputExistsError(std::filesystem::path path)
      : InputError(path.string() + ": already exists"), path_(std::move(path)) {}
  // The output as the caller named it.
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Bad input for one named parameter of a library call or a file, e.g. parameter
// "camera.fov_deg", message "expected degrees strictly between 0 and 180, got 200". what() is
// "<parameter>: <message>". Front ends name the parameter in their own terms (the CLI its flag, a
// file reader its file and JSON path) from parameter() and message().
class ParameterError : public InputError {
 public:
  ParameterError(std::string parameter, std::string message)
      : InputError(parameter + ": " + message),
        parameter_(std::move(parameter)),
        message_(std::move(message)) {}
  const std::string& parameter() const { return parameter_; }
  const std::string& message() const { return message_; }

 private:
  std::string parameter_, message_;
};

template <typename... Args>
[[noreturn]] void ThrowParameterError(const std::string& parameter,
                                      fmt::format_string<Args...> format, Args&&... args) {
  throw ParameterError(parameter, fmt::format(format, std::forward<Args>(args)...));
}

template <typename... Args>
[[noreturn]] void ThrowInputError(fmt::format_string<Args...> format, Args&&... args) {
  throw InputError(fmt::format(format, std::forward<Args>(args)...));
}

template <typename... Args>
[[noreturn]] void ThrowInvalidArgument(fmt::format_string<Args...> format, Args&&... args) {
  throw std::invalid_argument(fmt::format(format, std::forward<Args>(args)...));
}

namespace detail {
[[noreturn]] void CheckFailed(const char* file, int line, const std::string& message);
}  // namespace detail

}  // namespace drlf

#define DRLF_CHECK(cond)                                                                  \
  do {                                                                                    \
    if (!(cond)) ::drlf::detail::CheckFailed(__FILE__, __LINE__, "check failed: " #cond); \
  } while (0)

#define DRLF_CHECK_OP(a, op, b)                                                             \
  do {                                                                                      \
    const auto& drlf_a_ = (a);                                                              \
    const auto& drlf_b_ = (b);                                                              \
    if (!(drlf_a_ op drlf_b_))                                                              \
      ::drlf::detail::CheckFailed(                                                          \
          __FILE__, __LINE__,                                                               \
          fmt::format("check failed: " #a " " #op " " #b " ({} vs {})", drlf_a_, drlf_b_)); \
  } while (0)

#define DRLF_CHECK_EQ(a, b) DRLF_CHECK_OP(a, ==, b)
#define DRLF_CHECK_LT(a, b) DRLF_CHECK_OP(a, <, b)
#define DRLF_CHECK_LE(a, b) DRLF_CHECK_OP(a, <=, b)
#define DRLF_CHECK_GT(a, b) DRLF_CHECK_OP(a, >, b)
#define DRLF_CHECK_GE(a, b) DRLF_CHECK_OP(a, >=, b)

#ifdef NDEBUG
#define DRLF_DCHECK(cond) \
  do {                    \
  } while (0)
#else
#define DRLF_DCHECK(cond) DRLF_CHECK(cond)
#endif
