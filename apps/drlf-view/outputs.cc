#include "outputs.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>

#include "app.h"
#include "drlf/image/image_io.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/error.h"
#include "drlf/view/view_file.h"

namespace drlf::viewer {
namespace fs = std::filesystem;

bool CheckOutputs(const ViewerOptions& o) {
  for (const std::string* out : {&o.screenshot, &o.save_view, &o.save_status, &o.save_epi,
                                 &o.export_path, &o.save_camera_path}) {
    try {
      if (out == &o.export_path && !out->empty())
        CheckExportTarget(*out, o.force);  // a folder of frames, or an .mp4
      else if (!out->empty())
        CheckWritable(*out, o.force);
    } catch (const OutputExistsError& e) {
      std::fprintf(stderr, "drlf-view: error: %s (pass --force to overwrite)\n", e.what());
      return false;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "drlf-view: error: %s\n", e.what());
      return false;
    }
  }
  return true;
}

Image ReadBackBuffer(int w, int h) {
  Image img(w, h, 3, PixelFormat::kU8, ColorEncoding::kSRGB);
  std::vector<uint8_t> rows(static_cast<size_t>(w) * h * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
  const size_t stride = static_cast<size_t>(w) * 3;
  for (int y = 0; y < h; ++y)  // GL's row 0 is the bottom one
    std::copy_n(rows.data() + (h - 1 - y) * stride, stride, img.data<uint8_t>() + y * stride);
  return img;
}

std::string ScreenshotName() {
  char name[64];
  const std::time_t now = std::time(nullptr);
  std::strftime(name, sizeof name, "drlf-view-%Y%m%d-%H%M%S.png", std::localtime(&now));
  return name;
}

std::optional<fs::path> WriteViewAndMap(const fs::path& path, View v, bool overwrite) {
  auto* map = std::get_if<FocusMap>(&v.focus);
  if (!map || !map->file.empty() || !map->image) {
    WriteViewFile(path, v, overwrite);
    return std::nullopt;
  }
  fs::path map_path = path;
  map_path.replace_filename(path.stem().string() +
                            (map->disparity ? "-disparity.pfm" : "-depth.pfm"));
  std::vector<AtomicFile> files;
  files.emplace_back(map_path, overwrite);
  files.emplace_back(path, overwrite);
  WriteOptions w;
  w.encoding = ColorEncoding::kLinear;
  WriteImage(files[0], *map->image, w);
  map->file = map_path;
  std::ofstream(files[1].temp_path()) << ViewToJson(v, path.parent_path()).dump(2) << "\n";
  CommitAll(files);
  return map_path;
}

// ---- The window's outputs.

void App::Screenshot(const fs::path& path, bool overwrite) {
  const Image img = ReadBackBuffer(win_w_, win_h_);  // the window: the frame and the panels
  try {
    WriteOptions w;
    w.overwrite = overwrite;
    WriteImage(path, img, w);
    SetStatus("wrote " + path.string());
  } catch (const std::exception& e) {
    SetStatus(std::string("screenshot: ") + e.what(), true);
  }
}

// Taken by the frame loop once the exact frame is drawn (a frame drawn before the key may be a
// preview, and the back buffer after a swap holds none).
void App::ScreenshotNow() { pending_shot_ = ScreenshotName(); }

void App::SaveView(const fs::path& path, bool overwrite) {
  if (!model_.lf) return;
  try {
    if (const auto map_path = WriteViewAndMap(path, model_.ViewOfFrame(), overwrite)) {
      model_.map.file = *map_path;  // the view's map is that file from now on
      std::snprintf(model_.map_field, sizeof model_.map_field, "%s", map_path->c_str());
      SetStatus(
          fmt::format("saved the view to {} and its map to {}", path.string(), map_path->string()));
      return;
    }
    SetStatus("saved the view to " + path.string());
  } catch (const std::exception& e) {
    SetStatus(std::string("save view: ") + e.what(), true);
  }
}

void App::LoadViewFile(const fs::path& path) {
  try {
    const View v = ReadViewFile(path);
    if (!model_.lf) {
      pending_view_ = v;
      SetStatus("the view applies when a light field is open");
      return;
    }
    model_.AdoptView(v);
    SetStatus("loaded the view " + path.string());
  } catch (const std::exception& e) {
    SetStatus(std::string("view: ") + e.what(), true);
  }
}

namespace {

using OrderedJson = nlohmann::ordered_json;

// Each result's disparity, and its depth where the light field knows depths (null where not).
OrderedJson FocusResultsJson(const std::vector<FocusResult>& results, bool depth_known) {
  OrderedJson focus = OrderedJson::array();
  for (const FocusResult& f : results) {
    OrderedJson r;
    r["kind"] = f.kind;
    r["disparity"] = f.disparity;
    r["depth"] = depth_known ? OrderedJson(f.depth) : OrderedJson();
    r["plane_step_disparity"] = f.plane_step_disparity;
    if (f.kind == "click") {
      r["pixel"] = {f.x, f.y};
      r["point"] = {f.p_world.x(), f.p_world.y(), f.p_world.z()};
    } else {
      r["region"] = {f.region.x, f.region.y, f.region.width, f.region.height};
    }
    focus.push_back(r);
  }
  return focus;
}

OrderedJson LookInsideJson(const LookInsideView& v) {
  OrderedJson l;
  l["pixel"] = {v.x, v.y};
  l["cameras_seen"] = v.look.cameras_seen;
  l["cost"] = v.look.radiance.cost;
  l["score"] = v.look.radiance.score;
  if (v.look.epi_valid) {
    l["epi_camera_row"] = v.look.epi.slice.line;
    l["epi_image_row"] = v.look.epi.slice.pixel;
    l["epi_u"] = v.look.epi_u;
    l["epi_disparity"] = v.look.epi_disparity;
  }
  return l;
}

}  // namespace

void App::SaveStatus(const fs::path& path) {
  const ViewModel& m = model_;
  OrderedJson j;
  j["status"] = status_.text;
  j["error"] = status_.error;
  j["messages"] = status_.messages;
  j["lightfield"] = m.lf ? m.lf_path : "";
  j["renderer"] = ToString(m.view.renderer);
  j["focus_disparity"] = m.focus_disparity;
  j["data_focal_scale"] = m.view.data_cameras.focal_scale;
  j["focus_type"] = FocusTypeName(m.view.focus);
  const bool plane_set = scores_.scores && m.focus_mode == FocusMode::kPlaneSet;
  j["plane_set"] = plane_set ? scores_.scores->Describe() : "";
  j["score_planes"] = plane_set ? scores_.scores->volume.size() : 0;
  OrderedJson picked = OrderedJson::array();
  for (const Vec3& p : m.picking) picked.push_back({p.x(), p.y(), p.z()});
  j["picked_points"] = picked;
  j["key_views"] = path_.keys.size();
  j["cameras_in_aperture"] = cameras_full_;
  // The fewest cameras the aperture held over every view shown since the light field opened.
  j["cameras_in_aperture_min"] = aperture_min_;
  j["views_checked"] = aperture_checks_;
  // The layout as the last frame drew it: the frame and every window, in window pixels.
  j["frame_rect"] = {frame_x_, 0, model_.fb_w, model_.fb_h};
  OrderedJson windows = OrderedJson::array();
  for (const UiWindow& w : VisibleWindows())
    windows.push_back({{"name", w.name}, {"rect", {w.rect.x, w.rect.y, w.rect.w, w.rect.h}}});
  j["windows"] = windows;
  OrderedJson previews = OrderedJson::array();
  for (const auto& p : previews_)
    previews.push_back({{"scale", p[0]},
                        {"camera_stride", static_cast<int>(p[1])},
                        {"cameras", static_cast<int>(p[2])}});
  j["previews"] = previews;
  if (inset_.show) {
    Vec2 st0;
    std::vector<ApertureInset::Camera> used;
    OrderedJson inset;
    if (inset_.Cameras(m, look_, &st0, &used)) {
      inset["st"] = {st0.x(), st0.y()};
      OrderedJson cams = OrderedJson::array();
      for (const ApertureInset::Camera& c : used) {
        OrderedJson k;
        k["index"] = c.index;
        if (const auto& g = m.lf->camera(c.index).grid) k["grid"] = {g->row, g->col};
        k["weight"] = c.weight;
        cams.push_back(k);
      }
      inset["cameras"] = cams;
    }
    j["aperture_inset"] = inset;
  }
  if (look_.on && look_.look.valid) j["look_inside"] = LookInsideJson(look_);
  j["exact_frame_ms"] = last_exact_ms_;
  j["focus_results"] =
      FocusResultsJson(focus_results_, m.lf && m.lf->disparity_model().depth_known());
  try {
    AtomicFile file(path, opt_.force);
    std::ofstream(file.temp_path()) << j.dump(2) << "\n";
    file.Commit();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drlf-view: error: %s\n", e.what());
  }
}

void App::SaveEpi(const fs::path& path) {
  if (!look_.on || !look_.look.epi_valid) {
    std::fprintf(stderr, "drlf-view: error: %s: no EPI to save (look inside, I, shows one)\n",
                 path.c_str());
    return;
  }
  try {
    WriteOptions w;
    w.overwrite = opt_.force;
    WriteImage(path, look_.look.sheared.image, w);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drlf-view: error: %s\n", e.what());
  }
}

void App::WriteScriptOutputs() {
  // The status first: the message on screen in the captured frame.
  if (!opt_.save_status.empty()) SaveStatus(opt_.save_status);
  if (!opt_.screenshot.empty()) Screenshot(opt_.screenshot, opt_.force);
  if (!opt_.save_view.empty()) SaveView(opt_.save_view, opt_.force);
  if (!opt_.save_epi.empty()) SaveEpi(opt_.save_epi);
  if (!opt_.save_camera_path.empty()) SaveCameraPath(opt_.save_camera_path, opt_.force);
}

// ---- Camera paths: key views, playback, files, export.

void App::AddKeyView() {
  if (!model_.lf) return;
  path_.keys.push_back({model_.nav, model_.view});
  SetStatus(fmt::format("camera path: key view {} added", path_.keys.size()));
}

void App::TogglePlayback() {
  if (path_.playing) {
    path_.playing = false;
    SetStatus("camera path: stopped");
  } else if (path_.keys.size() < 2) {
    SetStatus("camera path: add at least two key views (B) to play", true);
  } else {
    path_.playing = true;
    path_.play_start = Clock::now();
    SetStatus(fmt::format("camera path: playing {} key views", path_.keys.size()));
  }
}

void App::StepPlayback() {
  if (!path_.playing || path_.keys.size() < 2) return;
  const double t = MsSince(path_.play_start) / 1000;
  const double duration = PathDuration(path_.keys.size(), path_.seconds_per_key);
  model_.ApplyKey(PathAt(path_.keys, path_.seconds_per_key, std::min(t, duration)));
  last_input_ = Clock::now();  // previews while it moves
  if (t >= duration) {
    path_.playing = false;
    SetStatus("camera path: played");
  }
}

void App::LoadCameraPath(const fs::path& file) {
  if (!model_.lf) return;
  try {
    double spk = path_.seconds_per_key;
    path_.keys = ReadCameraPath(file, *model_.lf, &spk);
    path_.seconds_per_key = static_cast<float>(spk);
    path_.playing = false;
    SetStatus(fmt::format("camera path: {} key views from {}", path_.keys.size(), file.string()));
  } catch (const std::exception& e) {
    SetStatus(std::string("camera path: ") + e.what(), true);
  }
}

void App::SaveCameraPath(const fs::path& file, bool overwrite) {
  if (!model_.lf) return;
  if (path_.keys.empty()) {
    SetStatus("camera path: no key views to save (B adds one)", true);
    return;
  }
  try {
    WriteCameraPath(file, path_.keys, path_.seconds_per_key, model_.fb_w, model_.fb_h, overwrite);
    SetStatus(
        fmt::format("camera path: saved {} key views to {}", path_.keys.size(), file.string()));
  } catch (const std::exception& e) {
    SetStatus(std::string("camera path: ") + e.what(), true);
  }
}

// Renders the path's frames at the window's frame size on a job thread (ExportCameraPath:
// nothing is left behind on a failure).
bool App::StartExport(const fs::path& target, bool overwrite) {
  if (!model_.lf || path_.export_job.running()) return false;
  if (path_.keys.size() < 2) {
    SetStatus("export: add at least two key views (B) first", true);
    return false;
  }
  std::error_code ec;
  if (fs::exists(target, ec) && !overwrite) {
    SetStatus(fmt::format("export: {} exists; tick 'overwrite' to replace it", target.string()),
              true);
    return false;
  }
  if (target.extension() == ".mp4" && std::system("ffmpeg -version >/dev/null 2>&1") != 0) {
    SetStatus("export: ffmpeg is not installed (scripts/setup.sh installs it)", true);
    return false;
  }
  PathExportOptions o;
  o.seconds_per_key = path_.seconds_per_key;
  o.fps = path_.fps;
  o.width = model_.fb_w;
  o.height = model_.fb_h;
  o.overwrite = overwrite;
  const int frames = PathFrameCount(path_.keys.size(), o.seconds_per_key, o.fps);
  path_.export_total = frames;
  *path_.export_done = 0;
  SetStatus(fmt::format("export: rendering {} frames of {}x{}...", frames, o.width, o.height));
  path_.export_job.Start([lf = model_.lf, keys = path_.keys, o, target, done = path_.export_done,
                          cancel = path_.export_cancel]() mutable -> std::string {
    o.done = done.get();
    o.cancel = cancel.get();
    const int n = ExportCameraPath(lf, keys, target, o);
    return fmt::format("exported {} frames to {}", n, target.string());
  });
  return true;
}

}  // namespace drlf::viewer
