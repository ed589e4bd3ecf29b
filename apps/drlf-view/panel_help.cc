// The help window (F1 or H): every line of the key map.

#include <imgui.h>

#include "keymap.h"
#include "panels.h"

namespace drlf::viewer {

void DrawHelpWindow(int fb_w, int fb_h, bool* open) {
  ImGui::SetNextWindowPos(ImVec2(fb_w * 0.5f, fb_h * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowBgAlpha(1.0f);  // opaque: the frame's detail would drown the text
  ImGui::Begin("Help (F1 or H closes)", open,
               ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse);
  static const std::vector<std::pair<std::string, std::string>> kLines = KeyHelpLines();
  if (ImGui::BeginTable("keys", 2)) {
    for (const auto& [keys, help] : kLines) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(keys.c_str());
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(help.c_str());
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

}  // namespace drlf::viewer
