#include "drlf/lightfield/camera_ref.h"

#include <fmt/format.h>

#include <cctype>
#include <charconv>

#include "drlf/util/error.h"

namespace drlf {
namespace {

std::optional<int> NonNegativeInt(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  if (s.empty()) return std::nullopt;
  int v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || v < 0) return std::nullopt;
  return v;
}

}  // namespace

std::optional<CameraRef> CameraRef::Parse(const std::string& text) {
  const size_t comma = text.find(',');
  if (comma == std::string::npos) {
    const auto i = NonNegativeInt(text);
    if (!i) return std::nullopt;
    return AtIndex(*i);
  }
  const std::string_view all(text);
  const auto r = NonNegativeInt(all.substr(0, comma)), c = NonNegativeInt(all.substr(comma + 1));
  if (!r || !c) return std::nullopt;
  return AtGrid(*r, *c);
}

std::string CameraRef::ToString() const {
  return grid ? fmt::format("{},{}", grid->row, grid->col) : fmt::format("{}", index);
}

int ResolveCameraRef(const LightField& lf, const CameraRef& ref, const std::string& parameter) {
  if (ref.grid) {
    if (!lf.grid())
      ThrowParameterError(parameter,
                          "{}: the light field is not a grid; name the camera by its index 0..{}",
                          ref.ToString(), lf.size() - 1);
    const int i = lf.CameraAt(ref.grid->row, ref.grid->col);
    if (i < 0)
      ThrowParameterError(
          parameter,
          "{}: no camera at row {}, column {} (the grid is {}x{}, rows and columns count from 0)",
          ref.ToString(), ref.grid->row, ref.grid->col, lf.grid()->rows, lf.grid()->cols);
    return i;
  }
  if (ref.index < 0 || static_cast<size_t>(ref.index) >= lf.size())
    ThrowParameterError(parameter, "{}: no camera {} (the light field has cameras 0..{})",
                        ref.ToString(), ref.index, lf.size() - 1);
  return ref.index;
}

}  // namespace drlf
