#pragma once
// What drlf-view writes: screenshots, view files (with a depth map held in memory beside them),
// the scripted mode's status and EPI, camera path files and exports. The window's side of them
// is App's (outputs.cc); these are the parts that need no App.

#include <filesystem>
#include <optional>
#include <string>

#include "drlf/image/image.h"
#include "drlf/view/view.h"
#include "viewer.h"

namespace drlf::viewer {

// Checks before the window opens that every output of scripted mode can be written (a folder
// or an .mp4 for --export-path); false with the reason printed when one cannot.
bool CheckOutputs(const ViewerOptions& options);

// The current GL context's back buffer, w x h, as 8-bit sRGB RGB rows from the top (call
// before the swap).
Image ReadBackBuffer(int w, int h);

// P's screenshot name: drlf-view-YYYYMMDD-HHMMSS.png (local time).
std::string ScreenshotName();

// Writes view v to path; a depth map held in memory (depth from focus) is written beside it as
// <view>-disparity.pfm (or -depth.pfm), both files or neither. Returns that map's path when it
// wrote one (the saved view names it). Throws what WriteViewFile and WriteImage throw.
std::optional<std::filesystem::path> WriteViewAndMap(const std::filesystem::path& path, View v,
                                                     bool overwrite);

}  // namespace drlf::viewer
