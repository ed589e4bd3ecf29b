#include "camera_path.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "drlf/image/image_io.h"
#include "drlf/lightfield/json_reader.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/error.h"
#include "drlf/view/session.h"
#include "drlf/view/view_file.h"

namespace drlf::viewer {

KeyView InterpolateKeys(const KeyView& a, const KeyView& b, double f) {
  f = std::clamp(f, 0.0, 1.0);
  KeyView k;
  k.camera = NavCamera::Interpolate(a.camera, b.camera, f);
  k.view = f < 1 ? a.view : b.view;
  const auto* da = std::get_if<FocusDisparity>(&a.view.focus);
  const auto* db = std::get_if<FocusDisparity>(&b.view.focus);
  if (da && db) k.view.focus = FocusDisparity{(1 - f) * da->disparity + f * db->disparity};
  // Apertures alike but for their size: the size moves between them.
  const ViewAperture &pa = a.view.aperture, &pb = b.view.aperture;
  ViewAperture pa_sized = pa;
  pa_sized.size = pb.size;
  if (pa_sized == pb) k.view.aperture.size = (1 - f) * pa.size + f * pb.size;
  return k;
}

double PathDuration(size_t keys, double seconds_per_key) {
  return keys < 2 ? 0.0 : static_cast<double>(keys - 1) * seconds_per_key;
}

int PathFrameCount(size_t keys, double seconds_per_key, double fps) {
  return static_cast<int>(std::lround(PathDuration(keys, seconds_per_key) * fps)) + 1;
}

KeyView PathAt(const std::vector<KeyView>& keys, double seconds_per_key, double t) {
  if (keys.empty()) throw std::invalid_argument("PathAt: the path has no key views");
  if (!(seconds_per_key > 0))
    throw std::invalid_argument("PathAt: seconds_per_key must be positive");
  if (keys.size() == 1) return keys[0];
  const double u = std::clamp(t / seconds_per_key, 0.0, static_cast<double>(keys.size() - 1));
  const size_t i = std::min(static_cast<size_t>(std::floor(u)), keys.size() - 2);
  return InterpolateKeys(keys[i], keys[i + 1], u - static_cast<double>(i));
}

namespace {
std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

void CheckExportTarget(const std::filesystem::path& target, bool overwrite) {
  namespace fs = std::filesystem;
  if (target.extension() == ".mp4") return CheckWritable(target, overwrite);
  std::error_code ec;
  if (fs::exists(target, ec) && !overwrite) throw OutputExistsError(target);
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(parent, ec))
    ThrowInputError("{}: its folder {} does not exist", target.string(), parent.string());
}

int ExportCameraPath(std::shared_ptr<const LightField> lf, const std::vector<KeyView>& keys,
                     const std::filesystem::path& target, const PathExportOptions& o) {
  namespace fs = std::filesystem;
  if (keys.empty()) ThrowInputError("{}: the camera path has no key views", target.string());
  if (o.width <= 0 || o.height <= 0)
    ThrowInputError("{}: expected a frame size, got {}x{}", target.string(), o.width, o.height);
  CheckExportTarget(target, o.overwrite);
  const bool mp4 = target.extension() == ".mp4";
  const int frames = PathFrameCount(keys.size(), o.seconds_per_key, o.fps);
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const fs::path tmp =
      parent / fmt::format(".{}.tmp-{}", target.filename().string(), static_cast<int>(getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  ViewSession session(std::move(lf));
  try {
    for (int k = 0; k < frames; ++k) {
      if (o.cancel && *o.cancel) ThrowInputError("{}: export cancelled", target.string());
      const KeyView kv = PathAt(keys, o.seconds_per_key, k / o.fps);
      View v = WithCamera(kv.view, kv.camera.At(o.width, o.height));
      if (v.renderer == ViewRenderer::kGl || v.renderer == ViewRenderer::kGlAccumulate)
        v.renderer = ViewRenderer::kCoherent;
      const RenderOutput out = session.Render(v);
      const std::string name = fmt::format("frame_{:04d}", k);
      WriteImage(tmp / (name + ".png"), out.color);
      if (!mp4) WriteViewFile(tmp / (name + ".json"), v, false);
      if (o.done) ++*o.done;
    }
    if (mp4) {
      const std::string cmd = fmt::format(
          "ffmpeg -nostdin -loglevel error -y -framerate {} -i {} -vf "
          "'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -pix_fmt yuv420p {} 2>&1",
          o.fps, ShellQuote((tmp / "frame_%04d.png").string()),
          ShellQuote((tmp / "out.mp4").string()));
      if (std::system(cmd.c_str()) != 0)
        ThrowInputError("{}: ffmpeg could not encode the frames", target.string());
      if (o.overwrite) fs::remove_all(target);
      fs::rename(tmp / "out.mp4", target);
      fs::remove_all(tmp);
    } else {
      if (o.overwrite) fs::remove_all(target);
      fs::rename(tmp, target);
    }
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(tmp, ignored);
    throw;
  }
  return frames;
}

void WriteCameraPath(const std::filesystem::path& file, const std::vector<KeyView>& keys,
                     double seconds_per_key, int width, int height, bool overwrite) {
  nlohmann::ordered_json j;
  j["drlf_camera_path"] = 1;
  j["seconds_per_key"] = seconds_per_key;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const KeyView& k : keys)
    list.push_back(ViewToJson(WithCamera(k.view, k.camera.At(width, height)), file.parent_path()));
  j["keys"] = list;
  WriteFileAtomically(file, j.dump(2) + "\n", overwrite);
}

std::vector<KeyView> ReadCameraPath(const std::filesystem::path& file, const LightField& lf,
                                    double* seconds_per_key) {
  const Json j = ReadJsonFile(file);
  const JsonReader in(file.string());
  in.RequireObject(j, "");
  if (!j.contains("drlf_camera_path"))
    in.Fail("", "not a camera path (expected \"drlf_camera_path\": 1)");
  in.WarnUnknownKeys(j, "", {"drlf_camera_path", "seconds_per_key", "keys"});
  if (in.Integer(j["drlf_camera_path"], "drlf_camera_path", 1, 1) != 1)
    in.Fail("drlf_camera_path", "expected version 1");
  *seconds_per_key = 2;
  if (j.contains("seconds_per_key")) {
    *seconds_per_key = in.Number(j["seconds_per_key"], "seconds_per_key");
    if (!(*seconds_per_key > 0)) in.Fail("seconds_per_key", "expected a positive number");
  }
  const Json& list = in.Member(j, "keys", "");
  if (!list.is_array() || list.empty()) in.Fail("keys", "expected a list of one or more views");
  std::vector<KeyView> keys;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = "keys[" + std::to_string(i) + "]";
    try {
      KeyView k;
      k.view = ViewFromJson(JsonReader(file.string() + ": " + where), list[i], file.parent_path());
      ValidateView(k.view);
      k.camera = NavCamera(ResolveViewCamera(lf, k.view.camera));
      keys.push_back(std::move(k));
    } catch (const ParameterError& e) {  // a field out of range, or a camera that is not there
      in.Fail(where + "." + e.parameter(), e.message());
    }
  }
  return keys;
}

}  // namespace drlf::viewer
