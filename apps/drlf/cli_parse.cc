#include "cli_parse.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace drlf::cli {

std::string Trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t p = s.find(sep, start);
    parts.push_back(s.substr(start, p == std::string::npos ? std::string::npos : p - start));
    if (p == std::string::npos) break;
    start = p + 1;
  }
  return parts;
}

std::optional<double> ToDouble(const std::string& text) {
  const std::string t = Trim(text);
  if (t.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size()) return std::nullopt;
  if (errno == ERANGE && std::isfinite(v) && v != 0) return std::nullopt;
  return v;
}

double ParseNumber(const std::string& flag, const std::string& text) {
  const auto v = ToDouble(text);
  if (!v || !std::isfinite(*v))
    ThrowUsageError("{}: expected a finite number, got '{}'", flag, text);
  return *v;
}

double ParseNumberOrInfinity(const std::string& flag, const std::string& text) {
  const auto v = ToDouble(text);
  if (!v || std::isnan(*v)) ThrowUsageError("{}: expected a number or 'inf', got '{}'", flag, text);
  return *v;
}

double ParsePositive(const std::string& flag, const std::string& text, double max) {
  const auto v = ToDouble(text);
  if (!v || !std::isfinite(*v) || *v <= 0)
    ThrowUsageError("{}: expected a positive finite number, got '{}'", flag, text);
  if (*v > max) ThrowUsageError("{}: {} is too large (at most {})", flag, text, max);
  return *v;
}

int ParseInt(const std::string& flag, const std::string& text, int lo, int hi) {
  const std::string t = Trim(text);
  errno = 0;
  char* end = nullptr;
  const long long v = t.empty() ? 0 : std::strtoll(t.c_str(), &end, 10);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE)
    ThrowUsageError("{}: expected an integer, got '{}'", flag, text);
  if (v < lo || v > hi) ThrowUsageError("{}: expected {}..{}, got {}", flag, lo, hi, v);
  return static_cast<int>(v);
}

Vec3 ParseVec3(const std::string& flag, const std::string& text, double max_abs) {
  const auto parts = Split(text, ',');
  if (parts.size() != 3)
    ThrowUsageError("{}: expected three numbers 'x,y,z', got '{}'", flag, text);
  Vec3 v;
  for (int i = 0; i < 3; ++i) {
    const auto d = ToDouble(parts[i]);
    if (!d || !std::isfinite(*d))
      ThrowUsageError("{}: expected three finite numbers 'x,y,z', got '{}'", flag, text);
    if (std::abs(*d) > max_abs)
      ThrowUsageError("{}: {} is out of range (|value| <= {})", flag, text, max_abs);
    v[i] = *d;
  }
  return v;
}

std::pair<int, int> ParseSize(const std::string& flag, const std::string& text, int max) {
  const auto parts = Split(Lower(text), 'x');
  if (parts.size() != 2)
    ThrowUsageError("{}: expected 'AxB' (two positive integers), got '{}'", flag, text);
  int v[2];
  for (int i = 0; i < 2; ++i) {
    const std::string t = Trim(parts[i]);
    char* end = nullptr;
    errno = 0;
    const long long n = t.empty() ? 0 : std::strtoll(t.c_str(), &end, 10);
    if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE || n < 1)
      ThrowUsageError("{}: expected 'AxB' (two positive integers), got '{}'", flag, text);
    if (n > max) ThrowUsageError("{}: {} is too large (at most {} each)", flag, text, max);
    v[i] = static_cast<int>(n);
  }
  return {v[0], v[1]};
}

CameraRef ParseCameraRef(const std::string& flag, const std::string& text) {
  const auto ref = CameraRef::Parse(text);
  if (!ref)
    ThrowUsageError("{}: expected a grid position 'ROW,COL' or a camera index, got '{}'", flag,
                    text);
  return *ref;
}

int ResolveCamera(const LightField& lf, const std::string& flag, const CameraRef& ref) {
  try {
    return ResolveCameraRef(lf, ref, flag);
  } catch (const ParameterError& e) {
    ThrowInputError("{} {}", flag, e.message());
  }
}

}  // namespace drlf::cli
