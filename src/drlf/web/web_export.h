#pragma once
// A light field as a self-contained web page (docs/web.md): the views packed into a few texture
// atlases, the cameras, camera surface and grid as a JavaScript file, a click-to-focus depth map,
// and a WebGL2 page that renders the same ray model as ReconstructRay (Section 4.1) in a fragment
// shader. The page's sources live in src/drlf/web/page/ and are compiled into the library, so an
// installed binary needs nothing else.
//
// The folder opens from disk (file://) as well as from any static server: no fetch() of local
// files (the metadata is a script, the atlases are scripts holding data: URLs that the page
// decodes into <img> elements, the only way a file:// page may upload its images to WebGL), no
// network, no build step.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "drlf/lightfield/lightfield.h"
#include "drlf/view/export_options.h"
#include "drlf/view/session.h"
#include "drlf/view/view.h"

namespace drlf {

std::string ToString(WebImageFormat f);  // its name in kWebImageFormatNames: "jpeg", "png"

// What the export wrote and what it left out, also recorded in the folder's manifest.json.
struct WebExportReport {
  int64_t budget_bytes = 0;
  int64_t total_bytes = 0;  // every file of the folder
  int64_t atlas_bytes = 0;
  int source_width = 0, source_height = 0;  // the light field's views
  int view_width = 0, view_height = 0;      // the views in the page
  int source_views = 0, kept_views = 0;
  std::optional<GridShape> source_grid, kept_grid;
  std::vector<std::string> dropped_views;  // "R,C" (or indices), the views left out
  std::vector<std::string> notes;          // why: each resize or subsampling step, in words
  int atlases = 0, atlas_width = 0, atlas_height = 0;
  int64_t gpu_budget_bytes = 0;
  int64_t gpu_bytes = 0;  // the atlases decoded on the GPU (4 bytes a texel)
  std::vector<std::pair<std::string, int64_t>> files;  // name, bytes
};

// Writes the page of lf at `view` into the folder dir, which appears whole or not at all
// (StagedFolder). The view must resolve to one focal plane (parallel or tilted) and an analytic
// aperture (box, tent, gaussian, disc; round or elliptical and turned), with no excluded cameras:
// ParameterError naming "focus", "aperture.shape" or "exclude" otherwise.
// ParameterError naming the option's spec (view/export_options.h: "export.max_size", ...) for
// values out of range, and "export.budget_mb" when even the smallest export does not fit.
// OutputExistsError when dir exists and holds files, unless options.overwrite.
WebExportReport ExportWeb(const LightField& lf, const View& view, const std::filesystem::path& dir,
                          const WebExportOptions& options);
// The same through a view session of the light field (view/session.h), which resolves the view and
// the default focus as every front end resolves them (the overload above makes one over lf).
WebExportReport ExportWeb(ViewSession& session, const View& view, const std::filesystem::path& dir,
                          const WebExportOptions& options);

// The page's source files as compiled into the library and written into the folder: name
// ("index.html", "drlf-web.js", ...) and content, render.frag.glsl with the GLSL it shares with
// the OpenGL renderer (src/drlf/render/gl/bilerp.glsl and aperture.glsl) spliced in.
struct WebPageFile {
  std::string name;
  std::string content;
};
std::vector<WebPageFile> WebPageSources();

}  // namespace drlf
