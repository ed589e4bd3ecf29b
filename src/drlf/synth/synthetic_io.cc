// WriteSyntheticLightField, apart from the renderer so that the ray caster links without the
// manifest writer.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <system_error>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "drlf/image/color.h"
#include "drlf/image/image_io.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/synth/synthetic.h"
#include "drlf/util/error.h"
#include "drlf/util/staged_folder.h"

namespace drlf {
namespace {

namespace fs = std::filesystem;

nlohmann::json ToJson(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json SceneJson(const SyntheticLightField& s) {
  nlohmann::json objects = nlohmann::json::array();
  for (const SceneObject& o : s.scene.objects()) {
    nlohmann::json j = {{"name", o.name},
                        {"kind", ToString(o.kind)},
                        {"id", o.id},
                        {"point", ToJson(o.point)},
                        {"normal", ToJson(o.normal)}};
    switch (o.kind) {
      case SceneObject::Kind::kPlane:
        j["u_axis"] = ToJson(o.u_axis);
        j["v_axis"] = ToJson(o.v_axis);
        j["half_size"] = {o.half_size.x(), o.half_size.y()};
        break;
      case SceneObject::Kind::kBox: j["half_size"] = ToJson(o.half_size); break;
      case SceneObject::Kind::kSphere: j["radius"] = o.radius; break;
    }
    objects.push_back(std::move(j));
  }
  const SyntheticOptions& opt = s.options;
  nlohmann::json j = {
      {"generator", "drlf synthetic scene"},
      {"frame", "x right, y down, z forward; one unit = one camera spacing"},
      {"grid", {{"rows", opt.rows}, {"cols", opt.cols}}},
      {"width", opt.width},
      {"height", opt.height},
      {"fov_deg", opt.fov_deg},
      {"supersample", opt.supersample},
      {"depth_range", {s.scene.min_depth(), s.scene.max_depth()}},
      {"depth_maps", "depth/depth_RR_CC.pfm: camera-space z per pixel centre, inf on a miss"},
      {"objects", objects}};
  j["layout"] = std::string(kCameraLayoutNames.Name(opt.layout));
  j["scene"] = ToString(opt.scene);
  if (opt.layout != CameraLayout::kGrid) {
    j.erase("grid");
    j["seed"] = opt.seed;
    j["depth_maps"] = "depth/<view>.pfm: camera-space z per pixel centre, inf on a miss";
    nlohmann::json cams = nlohmann::json::array();
    for (const DataCamera& c : s.lf.cameras()) {
      Mat3 K, R;
      Vec3 t;
      c.projection.Decompose(&K, &R, &t);
      nlohmann::json rows = nlohmann::json::array();
      for (int r = 0; r < 3; ++r) rows.push_back({R(r, 0), R(r, 1), R(r, 2)});
      cams.push_back(
          {{"name", c.name}, {"centre", ToJson(c.projection.centre())}, {"world_to_camera", rows}});
    }
    j["cameras"] = cams;
  }
  return j;
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) ThrowInputError("{}: cannot write file", path.string());
}

// A posed layout, as a capture is written: images/, LLFF's poses_bounds.npy, COLMAP's text model.
void WritePosed(const SyntheticLightField& s, const fs::path& tmp) {
  const LightField& lf = s.lf;
  fs::create_directories(tmp / "images");
  fs::create_directories(tmp / "depth");
  std::vector<std::string> names;
  std::vector<std::pair<double, double>> bounds;
  std::vector<Vec3> points;
  std::vector<Vec3f> colours;
  WriteOptions wo;
  wo.overwrite = true;
  // About 4000 points in all for COLMAP's points3D, from every view's depth map.
  const int stride = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(lf.size()) *
                                                            lf.width() * lf.height() / 4000.0)));
  for (size_t i = 0; i < lf.size(); ++i) {
    const DataCamera& cam = lf.camera(i);
    names.push_back(cam.name + ".png");
    WriteImage(tmp / "images" / names.back(), cam.image, wo);
    WriteImage(tmp / "depth" / (cam.name + ".pfm"), s.depth[i], wo);
    const Image& z = s.depth[i];
    double near = std::numeric_limits<double>::infinity(), far = 0;
    for (int y = 0; y < z.height(); ++y)
      for (int x = 0; x < z.width(); ++x) {
        const double d = z.at(x, y, 0);
        if (!std::isfinite(d)) continue;
        near = std::min(near, d);
        far = std::max(far, d);
        if ((y * z.width() + x + static_cast<int>(i)) % (stride * stride) == 0) {
          points.push_back(cam.projection.Unproject(x, y, d));
          Vec3f rgb;
          for (int c = 0; c < 3; ++c)
            rgb[c] = SrgbU8ToLinearTable()[cam.image.data<uint8_t>()[(y * z.width() + x) * 3 + c]];
          colours.push_back(rgb);
        }
      }
    if (!(far > 0)) near = far = 0;  // a view that sees nothing
    bounds.emplace_back(near, far);
  }
  WriteLlffPoses(lf, tmp, bounds);
  WriteColmapText(lf, tmp, names, points, colours);
}

}  // namespace

void WriteSyntheticLightField(const SyntheticLightField& s, const fs::path& dir_in,
                              bool overwrite) {
  const LightField& lf = s.lf;
  if (s.depth.size() != lf.size())
    ThrowInvalidArgument("WriteSyntheticLightField: {} depth maps for {} views", s.depth.size(),
                         lf.size());
  // Assembled whole in a staging folder and only then put in place; an existing folder is only
  // replaced when asked to and when it is a drlf light field folder.
  StagedFolder staged(
      dir_in,
      {overwrite, s.options.layout == CameraLayout::kGrid ? "lightfield.json" : "scene.json"});
  const fs::path& tmp = staged.path();
  try {
    if (s.options.layout == CameraLayout::kGrid) {
      WriteManifestFolder(lf, tmp, /*overwrite=*/false);  // into the (empty) staging folder
      fs::create_directories(tmp / "depth");
      WriteOptions wo;
      wo.overwrite = true;
      for (size_t i = 0; i < lf.size(); ++i) {
        const DataCamera& cam = lf.camera(i);
        const GridIndex g = cam.grid.value_or(GridIndex{0, static_cast<int>(i)});
        WriteImage(tmp / "depth" / fmt::format("depth_{:02d}_{:02d}.pfm", g.row, g.col), s.depth[i],
                   wo);
      }
    } else {
      WritePosed(s, tmp);
    }
    WriteText(tmp / "scene.json", SceneJson(s).dump(2) + "\n");
  } catch (const fs::filesystem_error& e) {
    ThrowInputError("{}: cannot write the synthetic light field: {}", dir_in.string(),
                    e.code().message());
  }
  staged.Commit();
}

}  // namespace drlf
