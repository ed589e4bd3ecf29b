#pragma once
// The one table of names of an enum: every reader (view files, the command line, Python, the
// viewer's scripts) and every writer (ToString, view files, help texts) goes through it, so an
// enum is spelled the same way everywhere. Lookups are case-insensitive and accept the aliases a
// table lists (British and American spellings, older names); the first name given for a value is
// its canonical one, the one writers use.
//
//   inline constexpr EnumNames<Vignetting, 3> kVignettingNames{
//       "vignetting mode", {{{Vignetting::kRaw, "raw"}, {Vignetting::kRenormalize,
//       "renormalize"}, {Vignetting::kRenormalize, "renormalise"}}}};
//   kVignettingNames.Parse("Renormalise", "aperture.vignetting");  // kRenormalize
//
// Parse throws ParameterError(parameter, "expected raw or renormalize, got 'x'"), a message the
// same in every front end, which each names the parameter in its own terms.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "drlf/util/error.h"

namespace drlf {

template <typename E>
struct EnumName {
  E value;
  std::string_view name;
};

namespace detail {
constexpr bool EqualsIgnoringCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}
}  // namespace detail

template <typename E, size_t N>
struct EnumNames {
  std::string_view what;  // what the names name, for messages: "aperture shape"
  std::array<EnumName<E>, N> names;

  // The value a name (any case, or an alias) names; nullopt for none.
  constexpr std::optional<E> Find(std::string_view name) const {
    for (const auto& n : names)
      if (detail::EqualsIgnoringCase(n.name, name)) return n.value;
    return std::nullopt;
  }
  // The canonical name of a value ("?" for a value the table does not list).
  constexpr std::string_view Name(E value) const {
    for (const auto& n : names)
      if (n.value == value) return n.name;
    return "?";
  }
  // Whether `index` is the first (canonical) entry of its value.
  constexpr bool IsCanonical(size_t index) const {
    for (size_t i = 0; i < index; ++i)
      if (names[i].value == names[index].value) return false;
    return true;
  }
  // The canonical names as a reader's message lists them: "box, tent, gaussian or disc".
  std::string Choices(std::string_view conjunction = "or") const {
    std::string out;
    size_t count = 0, total = 0;
    for (size_t i = 0; i < N; ++i) total += IsCanonical(i);
    for (size_t i = 0; i < N; ++i) {
      if (!IsCanonical(i)) continue;
      if (count > 0 && count + 1 == total) {
        out += ' ';
        out += conjunction;
        out += ' ';
      } else if (count > 0) {
        out += ", ";
      }
      out += names[i].name;
      ++count;
    }
    return out;
  }
  // Find, or ParameterError(parameter, "expected box, tent, gaussian or disc, got 'x'").
  E Parse(std::string_view name, const std::string& parameter) const {
    if (const auto v = Find(name)) return *v;
    ThrowParameterError(parameter, "expected {}, got '{}'", Choices(), name);
  }
};

}  // namespace drlf
