// The score view (Fig. 4-10, 4-13): the plane set's score texture of one plane, or the plane each
// pixel scores best on, at the pixels of the scores' reference camera.

#include <imgui.h>

#include <algorithm>
#include <limits>

#include "drlf/analysis/visualize.h"
#include "panels.h"

namespace drlf::viewer {

// The textures are 8-bit sRGB codes, drawn by ImGui as they are: each plane's score texture in
// grey (white: likely, as Fig. 4-10 draws them), then the best-scoring plane per pixel through
// the turbo colour map (plane 0, the nearest: blue, the last: red; black where no plane has a
// score).
void ScoreView::Update(std::shared_ptr<const ScoredPlaneSet> set) {
  scores = std::move(set);
  if (!textures_.empty())
    glDeleteTextures(static_cast<GLsizei>(textures_.size()), textures_.data());
  textures_.clear();
  if (!scores || scores->volume.size() == 0) return;
  const ScoreVolume& v = scores->volume;
  w_ = v.width;
  h_ = v.height;
  std::vector<Image> pictures;
  for (const Image& score : v.score)
    pictures.push_back(ColorMapped(score, 0, 1, ColorMapKind::kGrey));
  Image best(v.width, v.height, 1, PixelFormat::kF32, ColorEncoding::kLinear);
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x) {
      float top = 0;
      float k = std::numeric_limits<float>::quiet_NaN();
      for (size_t i = 0; i < v.size(); ++i) {
        const float sc = v.score[i].at(x, y, 0);
        if (sc > top) {
          top = sc;
          k = static_cast<float>(i);
        }
      }
      best.at(x, y, 0) = k;
    }
  pictures.push_back(ColorMapped(best, 0, std::max<double>(1, static_cast<double>(v.size()) - 1),
                                 ColorMapKind::kTurbo));
  textures_.resize(pictures.size());
  glGenTextures(static_cast<GLsizei>(textures_.size()), textures_.data());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  for (size_t i = 0; i < pictures.size(); ++i) {
    glBindTexture(GL_TEXTURE_2D, textures_[i]);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, v.width, v.height, 0, GL_RGB, GL_UNSIGNED_BYTE,
                 pictures[i].data<uint8_t>());
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  plane_ = std::clamp(plane_, -1, static_cast<int>(v.size()) - 1);
}

void ScoreView::Release() {
  if (!textures_.empty())
    glDeleteTextures(static_cast<GLsizei>(textures_.size()), textures_.data());
}

void ScoreView::Draw(const UiRect& frame) {
  ImGui::SetNextWindowPos(ImVec2(frame.x + frame.w - 8, frame.y + 8), ImGuiCond_FirstUseEver,
                          ImVec2(1, 0));
  ImGui::Begin("Scores", &show, ImGuiWindowFlags_AlwaysAutoResize);
  KeepOff(frame, {{frame.x + 0.5f * frame.w, frame.y + 0.5f * frame.h}});
  if (!scores || textures_.empty()) {
    ImGui::TextUnformatted("scoring...");
    ImGui::End();
    return;
  }
  const ScoreVolume& v = scores->volume;
  const int n = static_cast<int>(v.size());
  ImGui::SetNextItemWidth(200);
  ImGui::SliderInt("plane", &plane_, -1, n - 1, plane_ < 0 ? "best" : "%d");
  const int i = plane_ < 0 ? n : plane_;
  const float w = 256, h = w * h_ / std::max(1, w_);
  ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(textures_[i])), ImVec2(w, h));
  if (plane_ < 0)
    ImGui::TextUnformatted("best plane per pixel (blue: plane 0, nearest)");
  else if (plane_ < static_cast<int>(v.inverse_depths.size()))
    ImGui::Text("plane %d (white: likely)", plane_);
  ImGui::End();
}

}  // namespace drlf::viewer
