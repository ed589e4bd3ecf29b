#include "layout.h"

#include <imgui.h>
#include <imgui_internal.h>

#include <algorithm>

namespace drlf::viewer {

float ClampPanelWidth(float width, int window_width) {
  const float hi = std::max(kMinPanelWidth, kMaxPanelFraction * static_cast<float>(window_width));
  return std::clamp(width, kMinPanelWidth, hi);
}

void KeepOff(const UiRect& frame, const std::vector<std::pair<float, float>>& points) {
  // Not while it appears: its size is not known yet, and a move would cancel the placement by
  // its pivot that ImGui makes once it is.
  if (ImGui::IsWindowAppearing()) return;
  const ImVec2 size = ImGui::GetWindowSize();
  ImVec2 pos = ImGui::GetWindowPos();
  // Inside the frame (as far as it fits): never over the panel nor off the window.
  const ImVec2 was = pos;
  pos.x = std::max(frame.x, std::min(pos.x, frame.x + frame.w - size.x));
  pos.y = std::max(frame.y, std::min(pos.y, frame.y + frame.h - size.y));
  if (pos.x != was.x || pos.y != was.y) ImGui::SetWindowPos(pos);
  auto covers = [&](float x, float y) {
    const UiRect r{x, y, size.x, size.y};
    for (const auto& [px, py] : points)
      if (r.Contains(px, py)) return true;
    return false;
  };
  if (!covers(pos.x, pos.y)) return;
  constexpr float m = 8;
  const float left = frame.x + m, right = frame.x + frame.w - m - size.x;
  const float top = frame.y + m, bottom = frame.y + frame.h - m - size.y;
  const ImVec2 corners[] = {{right, top}, {right, bottom}, {left, top}, {left, bottom}};
  for (const ImVec2& c : corners)
    if (!covers(c.x, c.y)) {
      ImGui::SetWindowPos(c);
      return;
    }
}

namespace {

// The windows shown: active this frame or the last, not hidden, taking input (a tooltip or an
// overlay without inputs lets clicks through), top-level (a child lies inside its parent).
bool Shown(const ImGuiWindow* w) {
  return (w->Active || w->WasActive) && !w->Hidden && !(w->Flags & ImGuiWindowFlags_NoInputs) &&
         !(w->Flags & ImGuiWindowFlags_ChildWindow) && !(w->Flags & ImGuiWindowFlags_Tooltip);
}

}  // namespace

bool PointOverUi(float x, float y) {
  const ImGuiContext* g = ImGui::GetCurrentContext();
  if (!g) return false;
  for (const ImGuiWindow* w : g->Windows)
    if (Shown(w) && w->Rect().Contains(ImVec2(x, y))) return true;
  return false;
}

std::vector<UiWindow> VisibleWindows() {
  std::vector<UiWindow> out;
  const ImGuiContext* g = ImGui::GetCurrentContext();
  if (!g) return out;
  for (const ImGuiWindow* w : g->Windows)
    if (Shown(w) && std::string(w->Name).rfind("Debug##", 0) != 0)
      out.push_back({w->Name, {w->Pos.x, w->Pos.y, w->Size.x, w->Size.y}});
  return out;
}

}  // namespace drlf::viewer
