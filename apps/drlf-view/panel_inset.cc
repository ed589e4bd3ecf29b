// The camera-surface inset (K): the cameras the aperture uses and their weights.

#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "panels.h"

namespace drlf::viewer {

const Aperture& ApertureInset::InsetAperture(const ViewModel& m) const {
  if (aperture_gen_ != m.generation) {
    aperture_ = ResolveViewAperture(m.view.aperture);
    aperture_gen_ = m.generation;
  }
  return aperture_;
}

bool ApertureInset::Cameras(const ViewModel& m, const LookInsideView& look, Vec2* st0,
                            std::vector<Camera>* cameras) const {
  cameras->clear();
  if (!m.lf) return false;
  const DesiredCamera camera = m.FrameCamera();
  const bool looking = look.on && look.look.valid;
  const Ray ray = looking ? camera.projection().RayThrough(look.x, look.y)
                          : camera.RayThroughPixel(camera.width() / 2, camera.height() / 2);
  const auto st = m.lf->surface().Intersect(ray);
  if (!st) return false;
  *st0 = *st;
  Aperture aperture;
  std::vector<uint8_t> excluded;
  try {
    aperture = InsetAperture(m);
    excluded = ResolveViewExcluded(*m.lf, m.view);
  } catch (const std::exception&) {
    return false;
  }
  double sum = 0;
  const double norm = ForEachApertureCamera(*m.lf, *st, aperture, excluded, [&](int i, double w) {
    cameras->push_back({i, w});
    sum += w;
  });
  // Section 4.1, Fig. 4-4: raw weights over the ideal lattice, or renormalised over those used.
  const double by = m.view.aperture.vignetting == Vignetting::kRaw ? norm : sum;
  for (Camera& c : *cameras) c.weight = by > 0 ? c.weight / by : 0;
  return true;
}

// The camera surface (Fig. 4-1): every data camera as a dot at its (s, t), those in the aperture
// as squares whose brightness is their weight, the aperture's support around where the ray
// crosses C.
void ApertureInset::Draw(const ViewModel& m, const LookInsideView& look, const UiRect& frame) {
  ImGui::SetNextWindowPos(ImVec2(frame.x + 8, frame.y + frame.h - 8), ImGuiCond_FirstUseEver,
                          ImVec2(0, 1));
  ImGui::Begin("Camera surface (K)", &show, ImGuiWindowFlags_AlwaysAutoResize);
  // Never over the pixel whose ray it shows (the look-inside pixel, else the frame's centre).
  std::vector<std::pair<float, float>> avoid = {
      {frame.x + 0.5f * frame.w, frame.y + 0.5f * frame.h}};
  if (look.on && look.look.valid)
    avoid.emplace_back(frame.x + static_cast<float>(look.x), frame.y + static_cast<float>(look.y));
  KeepOff(frame, avoid);
  Vec2 st0;
  std::vector<Camera> used;
  if (!Cameras(m, look, &st0, &used)) {
    ImGui::TextUnformatted("the ray does not cross the camera surface");
    ImGui::End();
    return;
  }
  Vec2 lo = st0, hi = st0;
  for (const DataCamera& c : m.lf->cameras()) {
    lo = lo.cwiseMin(c.st);
    hi = hi.cwiseMax(c.st);
  }
  const double h = InsetAperture(m).half_width();
  lo = lo.cwiseMin(st0 - Vec2(h, h)) - Vec2(0.5, 0.5);
  hi = hi.cwiseMax(st0 + Vec2(h, h)) + Vec2(0.5, 0.5);
  const float size = std::clamp(0.3f * std::min(frame.w, frame.h), 90.0f, 220.0f);
  const double scale = size / std::max(hi.x() - lo.x(), hi.y() - lo.y());
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  auto at = [&](const Vec2& st) {
    return ImVec2(origin.x + static_cast<float>((st.x() - lo.x()) * scale),
                  origin.y + static_cast<float>((st.y() - lo.y()) * scale));
  };
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(origin, ImVec2(origin.x + size, origin.y + size), IM_COL32(20, 20, 24, 255));
  for (const DataCamera& c : m.lf->cameras())
    dl->AddCircleFilled(at(c.st), 1.5f, IM_COL32(120, 120, 130, 255));
  double top = 0;
  for (const Camera& c : used) top = std::max(top, c.weight);
  const float cell = static_cast<float>(std::max(2.0, 0.42 * scale));
  for (const Camera& c : used) {
    const ImVec2 p = at(m.lf->camera(c.index).st);
    const int v = static_cast<int>(std::lround(60 + 195 * (top > 0 ? c.weight / top : 0)));
    dl->AddRectFilled(ImVec2(p.x - cell, p.y - cell), ImVec2(p.x + cell, p.y + cell),
                      IM_COL32(v, v * 200 / 255, 40, 255));
  }
  const ImVec2 c0 = at(st0);
  const float r = static_cast<float>(h * scale);
  if (m.view.aperture.shape == ApertureShape::kDisc && !InsetAperture(m).degenerate())
    dl->AddCircle(c0, r, IM_COL32(90, 200, 255, 255), 48, 1.5f);
  else
    dl->AddRect(ImVec2(c0.x - r, c0.y - r), ImVec2(c0.x + r, c0.y + r), IM_COL32(90, 200, 255, 255),
                0, 0, 1.5f);
  dl->AddLine(ImVec2(c0.x - 5, c0.y), ImVec2(c0.x + 5, c0.y), IM_COL32(255, 80, 80, 255), 1.5f);
  dl->AddLine(ImVec2(c0.x, c0.y - 5), ImVec2(c0.x, c0.y + 5), IM_COL32(255, 80, 80, 255), 1.5f);
  ImGui::Dummy(ImVec2(size, size));
  ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + std::max(size, 200.0f));
  ImGui::TextWrapped("%zu cameras at (s, t) = (%.2f, %.2f); largest weight %.3g", used.size(),
                     st0.x(), st0.y(), top);
  ImGui::TextUnformatted(look.on && look.look.valid ? "for the look-inside ray"
                                                    : "for the frame's central ray");
  ImGui::PopTextWrapPos();
  ImGui::End();
}

}  // namespace drlf::viewer
