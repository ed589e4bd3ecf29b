// Look inside (I): the radiance image, colour cube and EPIs of the ray under the cursor.

#include <imgui.h>

#include <algorithm>

#include "drlf/analysis/visualize.h"
#include "drlf/image/color.h"
#include "panels.h"
#include "render_worker.h"

namespace drlf::viewer {
namespace {

// 8-bit sRGB RGB codes of any image (linear float, or stored codes), for a GL texture.
std::vector<uint8_t> DisplayCodes(const Image& img) {
  const int w = img.width(), h = img.height(), n = img.channels();
  std::vector<uint8_t> out(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        out[(static_cast<size_t>(y) * w + x) * 3 + c] =
            LinearToSrgbU8ViaTable(img.LinearAt(x, y, std::min(c, n - 1)));
  return out;
}

void UploadRgb(GLuint texture, int w, int h, const uint8_t* rgb) {
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, w, h, 0, GL_RGB, GL_UNSIGNED_BYTE, rgb);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
}

}  // namespace

void LookInsideView::Update(const ViewModel& m, const FocalSurface& focal) {
  if (gen_ == m.generation && x == hover_x && y == hover_y) return;
  gen_ = m.generation;
  x = hover_x;
  y = hover_y;
  std::vector<uint8_t> excluded;
  try {
    excluded = ResolveViewExcluded(*m.lf, m.view);
  } catch (const std::exception&) {  // reported by the render
  }
  // A plane parallel to C shears by its own disparity; other focal surfaces by the focal point's.
  LookInside l = ComputeLookInside(*m.lf, m.FrameCamera(), focal, hover_x, hover_y, excluded,
                                   m.lf->surface().st_from_world(m.nav.centre()),
                                   m.focus_mode == FocusMode::kPlane && !m.tilted
                                       ? std::optional<double>(m.focus_disparity)
                                       : std::nullopt);
  look = std::move(l);
  if (!textures_[0]) glGenTextures(4, textures_);
  if (look.valid) {
    const int cols = look.radiance.image.width(), rows = look.radiance.image.height();
    const int cell = std::max(1, 160 / std::max(cols, rows));
    const std::vector<Image> pictures = {
        EnlargeCells(look.radiance.image, look.radiance.valid, cell),
        ColorCubeScatter(look.radiance.colors, 160)};
    for (int i = 0; i < 2; ++i) {
      sizes_[i][0] = pictures[i].width();
      sizes_[i][1] = pictures[i].height();
      UploadRgb(textures_[i], pictures[i].width(), pictures[i].height(),
                pictures[i].data<uint8_t>());
    }
  }
  if (look.epi_valid) {
    const Image* epis[2] = {&look.epi.image, &look.sheared.image};
    for (int i = 0; i < 2; ++i) {
      sizes_[2 + i][0] = epis[i]->width();
      sizes_[2 + i][1] = epis[i]->height();
      UploadRgb(textures_[2 + i], epis[i]->width(), epis[i]->height(),
                DisplayCodes(*epis[i]).data());
    }
  }
}

void LookInsideView::Release() {
  if (textures_[0]) glDeleteTextures(4, textures_);
}

void LookInsideView::Draw(const UiRect& frame) {
  ImGui::SetNextWindowPos(ImVec2(frame.x + frame.w - 8, frame.y + frame.h - 8),
                          ImGuiCond_FirstUseEver, ImVec2(1, 1));
  ImGui::Begin("Look inside (I)", &on, ImGuiWindowFlags_AlwaysAutoResize);
  // Never over the pixel it shows, nor the frame's centre. (The cursor may come onto it: over a
  // window the cursor moves no look-inside ray, so the window stays to be used.)
  KeepOff(frame, {{frame.x + static_cast<float>(x), frame.y + static_cast<float>(y)},
                  {frame.x + 0.5f * frame.w, frame.y + 0.5f * frame.h}});
  if (!look.valid) {
    ImGui::TextUnformatted(look.error.empty() ? "waiting for the exact frame" : look.error.c_str());
    ImGui::End();
    return;
  }
  // The text wraps at the pictures' width, so the window stays narrower than half the frame
  // (layout.h keeps it off the frame's centre, which a wider window could not leave).
  const float w = std::clamp(0.4f * frame.w, 120.0f, 320.0f);
  const float wrap = std::max(w, static_cast<float>(sizes_[0][0] + sizes_[1][0]) + 8);
  ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + wrap);
  auto image = [&](int i, float iw, float ih) {
    ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(textures_[i])),
                 ImVec2(iw, ih));
  };
  ImGui::Text("pixel (%.0f, %.0f): %d of %zu cameras see its focal point", x, y, look.cameras_seen,
              look.radiance.valid.size());
  ImGui::Text("colour spread (cost) %.4g, score %.3f", look.radiance.cost, look.radiance.score);
  image(0, static_cast<float>(sizes_[0][0]), static_cast<float>(sizes_[0][1]));
  ImGui::SameLine();
  image(1, static_cast<float>(sizes_[1][0]), static_cast<float>(sizes_[1][1]));
  if (look.epi_valid) {
    const EpiSlice& sl = look.epi.slice;
    ImGui::Text("EPI: camera row %d, image row %d (u %.1f marked)", sl.line, sl.pixel, look.epi_u);
    // Each camera's row drawn 4 pixels tall, the width scaled to w (at most 320 pixels).
    const float row_h = 4;
    for (int i = 2; i < 4; ++i) {
      const ImVec2 at = ImGui::GetCursorScreenPos();
      const float h = row_h * sizes_[i][1];
      image(i, w, h);
      const float u = at.x + w * static_cast<float>((look.epi_u + 0.5) / sizes_[i][0]);
      ImGui::GetWindowDrawList()->AddLine(ImVec2(u, at.y - 2), ImVec2(u, at.y + h + 2),
                                          IM_COL32(255, 220, 0, 200), 1);
      if (i == 2)
        ImGui::TextUnformatted("raw: a feature of disparity d slopes by -d px per camera");
      else
        ImGui::Text("sheared by the focus there (disparity %.4g): in focus is vertical",
                    look.epi_disparity);
    }
  } else {
    ImGui::TextUnformatted("EPI: the focal point is outside the row's nearest camera");
  }
  ImGui::PopTextWrapPos();
  ImGui::End();
}

void LookInsideView::DrawMarker(float frame_x) const {
  if (!look.valid) return;
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  const ImVec2 c(frame_x + static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
  dl->AddCircle(c, 6, IM_COL32(255, 220, 0, 255), 16, 1.5f);
  dl->AddLine(ImVec2(c.x - 10, c.y), ImVec2(c.x - 4, c.y), IM_COL32(255, 220, 0, 255), 1.5f);
  dl->AddLine(ImVec2(c.x + 4, c.y), ImVec2(c.x + 10, c.y), IM_COL32(255, 220, 0, 255), 1.5f);
  dl->AddLine(ImVec2(c.x, c.y - 10), ImVec2(c.x, c.y - 4), IM_COL32(255, 220, 0, 255), 1.5f);
  dl->AddLine(ImVec2(c.x, c.y + 4), ImVec2(c.x, c.y + 10), IM_COL32(255, 220, 0, 255), 1.5f);
}

}  // namespace drlf::viewer
