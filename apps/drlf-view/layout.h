#pragma once
// drlf-view's layout: the main panel docked at the left of the window, the frame in the rest, the
// floating windows (score view, inset, look inside) over the frame but never over the pixels
// they describe nor over the frame's centre. ImGui; the window's GL context current.

#include <string>
#include <vector>

namespace drlf::viewer {

// A rectangle in window pixels (x right, y down).
struct UiRect {
  float x = 0, y = 0, w = 0, h = 0;
  bool Contains(float px, float py) const { return px >= x && py >= y && px < x + w && py < y + h; }
  bool Overlaps(const UiRect& o) const {
    return x < o.x + o.w && o.x < x + w && y < o.y + o.h && o.y < y + h;
  }
};

// The docked panel's width: at least kMinPanelWidth, at most kMaxPanelFraction of the window;
// collapsed, a strip of kCollapsedPanelWidth with the button that opens it.
inline constexpr float kMinPanelWidth = 220, kDefaultPanelWidth = 330, kCollapsedPanelWidth = 30;
inline constexpr float kMaxPanelFraction = 0.6f;
float ClampPanelWidth(float width, int window_width);

// After ImGui::Begin of a floating window: moved inside the frame as far as it fits, then to
// the frame's first corner (top right, bottom right, top left, bottom left) where it covers none
// of the points, when it covers one; otherwise left where the user put it.
void KeepOff(const UiRect& frame, const std::vector<std::pair<float, float>>& points);

// Whether a window point lies over one of ImGui's windows as the last frame drew them (a click
// there belongs to the widget, not the scene, even before ImGui's hover state catches up).
bool PointOverUi(float x, float y);

// The windows the last frame drew (name and rectangle), for status.json.
struct UiWindow {
  std::string name;
  UiRect rect;
};
std::vector<UiWindow> VisibleWindows();

}  // namespace drlf::viewer
