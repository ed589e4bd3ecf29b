#include "drlf/render/registry.h"

#include <algorithm>
#include <mutex>
#include <utility>

#include <fmt/ranges.h>

#include "drlf/util/error.h"

namespace drlf {
namespace {

struct Registry {
  std::mutex mutex;
  std::vector<std::pair<std::string, RendererFactory>> factories;
  Registry() {
    factories.emplace_back("coherent", [] { return MakeRenderer(RendererKind::kCoherent); });
    factories.emplace_back("raytrace", [] { return MakeRenderer(RendererKind::kRayTrace); });
  }
};

Registry& TheRegistry() {
  static Registry r;
  return r;
}

}  // namespace

void RegisterRenderer(const std::string& name, RendererFactory factory) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (auto& [n, f] : r.factories)
    if (n == name) {
      f = std::move(factory);
      return;
    }
  r.factories.emplace_back(name, std::move(factory));
}

bool IsRendererRegistered(const std::string& name) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return std::any_of(r.factories.begin(), r.factories.end(),
                     [&](const auto& e) { return e.first == name; });
}

std::vector<std::string> RegisteredRenderers() {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& e : r.factories) names.push_back(e.first);
  return names;
}

std::unique_ptr<Renderer> MakeRendererNamed(const std::string& name) {
  RendererFactory factory;
  {
    Registry& r = TheRegistry();
    std::lock_guard<std::mutex> lock(r.mutex);
    for (const auto& e : r.factories)
      if (e.first == name) factory = e.second;
  }
  if (!factory)
    ThrowParameterError("renderer", "{} is not in this build (it has {})", name,
                        fmt::join(RegisteredRenderers(), ", "));
  return factory();
}

}  // namespace drlf
