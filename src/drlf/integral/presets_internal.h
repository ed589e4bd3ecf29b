#pragma once
// Lookup of the named presets of integral/ (lens arrays, quilt devices); private to the folder.

#include <algorithm>
#include <cctype>
#include <optional>
#include <string>
#include <vector>

namespace drlf::internal {

// The preset of presets whose name is `name` in any case (preset names are lower case), or none.
template <typename Preset>
std::optional<Preset> FindPresetNamed(const std::vector<Preset>& presets, const std::string& name) {
  std::string lower = name;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (const auto& p : presets)
    if (p.name == lower) return p;
  return std::nullopt;
}

}  // namespace drlf::internal
