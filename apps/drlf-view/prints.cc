// The view sent to the autostereoscopic outputs from the window (Section 9.3: the viewer's camera
// feeds them): a Looking Glass quilt (ctrl+E), an integral photograph for a fly's-eye lens array
// (ctrl+I) and a lenticular print (ctrl+L), each on the export's thread through the library calls
// drlf quilt, drlf integral --view and drlf lenticular --view make, so each writes the file the
// command line writes for the view. The panel's Export section picks the lens arrays and names
// the files.

#include <fmt/format.h>
#include <imgui.h>

#include "app.h"
#include "drlf/image/image_io.h"
#include "drlf/integral/integral.h"
#include "drlf/integral/lenticular.h"
#include "drlf/integral/quilt.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/error.h"

namespace drlf::viewer {
namespace fs = std::filesystem;
namespace {

// The CPU renderer of a view (the gl renderers need the window's context, on the UI thread).
ViewRenderer CpuRenderer(const View& view) {
  const ViewRenderer r = ViewSession::RendererFor(view);
  return r == ViewRenderer::kGl || r == ViewRenderer::kGlAccumulate ? ViewRenderer::kCoherent : r;
}

LensArray LensOf(const std::string& preset) {
  LensArrayRequest r;
  r.preset = preset;
  return LensArray(ResolveLensArray(r));
}

// A focus at infinity (or on C) places neither a sheet nor a convergence plane.
[[noreturn]] void ThrowFocusAtInfinity() {
  ThrowInputError(
      "the focus does not meet the camera's axis in front of it (at infinity?): focus on "
      "something first");
}

// The presets of fly's-eye arrays, or of lenticular sheets.
std::vector<std::string> LensPresetNames(bool lenticular) {
  std::vector<std::string> names;
  for (const LensArraySpec& s : LensArrayPresets())
    if ((s.layout == LensLayout::kLenticular) == lenticular) names.push_back(s.name);
  return names;
}

}  // namespace

// The current view as a Looking Glass quilt (the "portrait" preset, as drlf quilt makes it by
// default): views along C's s axis converging where the focus meets the central ray, written
// as <stem>_qs<cols>x<rows>a<aspect>.png beside the name in the panel.
void App::ExportQuilt(const fs::path& target, bool overwrite) {
  if (!model_.lf || print_job_.running()) return;
  const View view = model_.ViewOfFrame();
  SetStatus("quilt: rendering its views...");
  print_job_.Start([lf = model_.lf, view, target, overwrite]() -> std::string {
    ViewSession session(lf);
    const ResolvedView rv = session.Resolve(view);
    const QuiltLayout layout = QuiltLayoutOf(*FindQuiltPreset("portrait"));
    const fs::path out = QuiltOutputPath(target, layout);
    const QuiltCameraOptions co = QuiltCameraOptionsForView(*lf, rv.settings.focal, nullptr);
    const Image quilt = RenderQuilt(*lf, layout, QuiltCameras(*lf, layout, co), rv.settings,
                                    session.renderer(CpuRenderer(view)), /*show_progress=*/false);
    WriteOptions w;
    w.overwrite = overwrite;
    WriteImage(out, quilt, w);
    return fmt::format("wrote the quilt {} ({} views converging at {:.4g} spacings)", out.string(),
                       layout.views(), co.focus_depth);
  });
}

// The current view as an integral photograph (Ch. 8) for the lens array in the panel (default
// hex300), its sheet facing the window's camera where the camera's axis meets the focus, as wide
// as the field of view there (PlacementForView with the view's camera, as drlf integral --view),
// with its PRINT.json beside it for drlf integral-view.
void App::ExportIntegral(const fs::path& target, bool overwrite) {
  if (!model_.lf || print_job_.running()) return;
  const View view = model_.ViewOfFrame();
  SetStatus(fmt::format("integral: rendering the lenslets of {}...", integral_lens_));
  print_job_.Start([lf = model_.lf, view, target, overwrite,
                    lens = integral_lens_]() -> std::string {
    const LensArray array = LensOf(lens);
    if (array.layout() == LensLayout::kLenticular)
      ThrowInputError("{} is a lenticular sheet: export it as a lenticular print", lens);
    ViewSession session(lf);
    const ResolvedView rv = session.Resolve(view);
    ArrayPlacement placement;
    try {
      placement =
          PlacementForView(*lf, array, rv.settings.focal, &rv.camera, std::nullopt, std::nullopt);
    } catch (const ParameterError& e) {
      if (e.parameter() != "focus") throw;
      ThrowFocusAtInfinity();
    }
    const Renderer& renderer = session.renderer(CpuRenderer(view));
    IntegralOptions io;
    io.show_progress = false;
    IntegralStats stats;
    const Image print = RenderIntegral(*lf, array, placement, rv.settings, renderer, io, &stats);
    // The print and its sidecar both or neither.
    CheckWritable(PrintInfoPath(target), overwrite);
    AtomicFile file(target, overwrite);
    WriteOptions w;
    w.overwrite = overwrite;
    w.dpi = array.spec().dpi;
    WriteImage(file, print, w);
    WritePrintInfo(PrintInfoPath(target), {array.spec(), placement, stats.side}, overwrite);
    file.Commit();
    return fmt::format(
        "wrote the integral photograph {} ({} lenslets of {}, {} x {} px; {:.0f}% "
        "of their pixels met data cameras) and {}",
        target.string(), stats.lenslets, lens, print.width(), print.height(), 100 * stats.coverage,
        PrintInfoPath(target).filename().string());
  });
}

// The current view as a lenticular print (Section 9.3) for the sheet in the panel (default
// lpi60): its default number of views along C's s axis on the window camera's row, converging
// where the focus meets the camera's axis (QuiltCameraOptionsForView with the view's camera, as
// drlf lenticular --view), interlaced.
void App::ExportLenticular(const fs::path& target, bool overwrite) {
  if (!model_.lf || print_job_.running()) return;
  const View view = model_.ViewOfFrame();
  SetStatus(fmt::format("lenticular: rendering the views for {}...", lenticular_lens_));
  print_job_.Start([lf = model_.lf, view, target, overwrite,
                    lens = lenticular_lens_]() -> std::string {
    const LensArray array = LensOf(lens);
    if (array.layout() != LensLayout::kLenticular)
      ThrowInputError("{} is not a lenticular sheet: export it as an integral photograph", lens);
    ViewSession session(lf);
    const ResolvedView rv = session.Resolve(view);
    QuiltCameraOptions co;
    try {
      co = QuiltCameraOptionsForView(*lf, rv.settings.focal, &rv.camera);
    } catch (const ParameterError& e) {
      if (e.parameter() != "focus") throw;
      ThrowFocusAtInfinity();
    }
    const int n = DefaultLenticularViews(array);
    const Image print =
        RenderLenticular(*lf, array, n, co, rv.settings, session.renderer(CpuRenderer(view)));
    WriteOptions w;
    w.overwrite = overwrite;
    w.dpi = array.spec().dpi;
    WriteImage(target, print, w);
    return fmt::format("wrote the lenticular print {} ({} views for {}, {} x {} px)",
                       target.string(), n, lens, print.width(), print.height());
  });
}

// The panel's Export section: the quilt, the integral photograph and the lenticular print of the
// view, each with its file (and lens array), written over an existing file.
void App::DrawExportSection() {
  if (!ImGui::CollapsingHeader("Export (quilt, integral, lenticular)")) return;
  // The file fields half the panel's width, their buttons beside them.
  const float field = 0.5f * ImGui::GetContentRegionAvail().x;
  ImGui::SetNextItemWidth(field);
  ImGui::InputText("##quilt", quilt_field_, sizeof quilt_field_);
  ImGui::SameLine();
  if (ImGui::Button("Quilt (ctrl+E)")) ExportQuilt(quilt_field_, true);
  const auto lens_combo = [](const char* label, bool lenticular, std::string* lens) {
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 7);
    if (ImGui::BeginCombo(label, lens->c_str())) {
      for (const std::string& name : LensPresetNames(lenticular))
        if (ImGui::Selectable(name.c_str(), name == *lens)) *lens = name;
      ImGui::EndCombo();
    }
  };
  ImGui::SetNextItemWidth(field);
  ImGui::InputText("##integral", integral_field_, sizeof integral_field_);
  ImGui::SameLine();
  if (ImGui::Button("Integral (ctrl+I)")) ExportIntegral(integral_field_, true);
  lens_combo("lens array##integral", false, &integral_lens_);
  ImGui::SetNextItemWidth(field);
  ImGui::InputText("##lenticular", lenticular_field_, sizeof lenticular_field_);
  ImGui::SameLine();
  if (ImGui::Button("Lenticular (ctrl+L)")) ExportLenticular(lenticular_field_, true);
  lens_combo("sheet##lenticular", true, &lenticular_lens_);
  if (print_job_.running()) ImGui::TextUnformatted("rendering the export...");
}

}  // namespace drlf::viewer
