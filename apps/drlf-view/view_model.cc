#include "view_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <variant>

#include "drlf/image/image_io.h"
#include "drlf/lightfield/focus_range.h"
#include "drlf/render/gl/gl_context.h"
#include "drlf/util/overloaded.h"
#include "drlf/view/view_file.h"

namespace drlf::viewer {
namespace fs = std::filesystem;

const char* FocusTypeName(const ViewFocus& f) {
  return std::visit(
      Overloaded{
          [](const FocusDefault&) { return "default"; }, [](const FocusDepth&) { return "depth"; },
          [](const FocusDisparity&) { return "disparity"; },
          [](const FocusPlane&) { return "plane"; }, [](const FocusPoints&) { return "points"; },
          [](const FocusMap& m) { return m.disparity ? "disparity_map" : "depth_map"; },
          [](const FocusPlaneSet&) { return "plane_set"; }},
      f);
}

const char* const* ShapeNames() {
  static const auto names = [] {
    std::array<const char*, 4> n{};
    for (int i = 0; i < 4; ++i) n[i] = kApertureShapeNames.Name(kShapes[i]).data();
    return n;
  }();
  return names.data();
}

DataFocal CentreDataFocal(const LightField& lf) {
  Mat3 K, R;
  Vec3 t;
  lf.camera(lf.CentreCamera()).projection.Decompose(&K, &R, &t);
  return {K(0, 0), 2 * std::atan(0.5 * lf.width() / K(0, 0)) * 180 / M_PI};
}

void ExcludeOffStride(const LightField& lf, const DesiredCamera& camera, int camera_stride,
                      std::vector<uint8_t>* excluded) {
  if (camera_stride <= 1) return;
  const Ray ray = camera.RayThroughPixel(camera.width() / 2, camera.height() / 2);
  const auto st = lf.surface().Intersect(ray);
  const int anchor = NearestDataCamera(lf, st ? *st : Vec2::Zero());
  const auto& a = lf.camera(anchor).grid;
  if (excluded->empty()) excluded->assign(lf.size(), 0);
  for (size_t i = 0; i < lf.size(); ++i) {
    const auto& g = lf.camera(i).grid;
    if (a && g &&
        ((g->row - a->row) % camera_stride != 0 || (g->col - a->col) % camera_stride != 0))
      (*excluded)[i] = 1;
  }
}

void StatusLog::Set(const std::string& s, bool is_error) {
  text = s;
  error = is_error;
  messages.push_back(s);
  if (is_error) std::fprintf(stderr, "drlf-view: %s\n", s.c_str());
}

// ---- The light field and its view.

void ViewModel::SetLightField(std::shared_ptr<const LightField> loaded) {
  lf = base_lf = std::move(loaded);
  lf_scale = 1.0;
  data_focal = CentreDataFocal(*lf);
  range = SuggestFocusRange(*lf);
  const DataCamera& centre = lf->camera(lf->CentreCamera());
  std::snprintf(map_camera_field, sizeof map_camera_field, "%s",
                (centre.grid ? CameraRef::AtGrid(centre.grid->row, centre.grid->col)
                             : CameraRef::AtIndex(lf->CentreCamera()))
                    .ToString()
                    .c_str());
}

void ViewModel::UseDataCameras(const ViewDataCameras& d) {
  if (!base_lf || d.focal_scale == lf_scale) return;
  lf = ApplyViewDataCameras(base_lf, d);
  lf_scale = d.focal_scale;
  data_focal = CentreDataFocal(*lf);
  // A stated depth range moves in disparity with the focal length; an estimated one is in pixels.
  if (range.depths) range = SuggestFocusRange(*lf);
}

void ViewModel::SetDataFocalScale(double scale) {
  if (!lf) return;
  view.data_cameras.focal_scale = std::clamp(scale, kMinDataFocalScale, kMaxDataFocalScale);
  UseDataCameras(view.data_cameras);
  status->Set(fmt::format("data cameras' focal length x{:.4g}: {:.1f} px, field of view {:.1f} deg",
                          view.data_cameras.focal_scale, data_focal.px, data_focal.fov_deg));
  Changed();  // a plane set is scored again with the new cameras
}

void ViewModel::SetDefaultView() {
  view = View();
  UseDataCameras(view.data_cameras);
  // The fastest renderer here (docs/viewer.md): gl on a GPU, the CPU's coherent renderer on a
  // software rasteriser or an unknown one; --renderer and a view file's renderer override it.
  if (const std::string gpu = CurrentGlRenderer(); !gpu.empty() && !IsSoftwareRasterizer(gpu))
    view.renderer = ViewRenderer::kGl;
  view =
      WithDataSetAperture(std::move(view), *lf);  // the data set's own aperture, if it states one
  nav = NavCamera(DesiredCamera::Default(*lf));
  tilted = false;
  tilt_s_deg = tilt_t_deg = 0;
  focus_mode = FocusMode::kPlane;
  picking_points = false;
  picking.clear();
  pivot.reset();
  SetFocusDisparity(DefaultFocusDisparity(*lf));  // the data set's stated default, else the middle
  if (!options.renderer.empty()) view.renderer = *ViewRendererFromString(options.renderer);
  if (!options.aperture_shape.empty()) {
    if (const auto shape = NamedApertureShape(options.aperture_shape))
      view.aperture.shape = *shape;
    else
      SetImageAperture(options.aperture_shape, /*quiet=*/true);
  }
  if (options.aperture_size) view.aperture.size = *options.aperture_size;
  if (options.focus_disparity) SetFocusDisparity(*options.focus_disparity);
}

void ViewModel::AdoptView(const View& v) {
  try {
    ValidateView(v);
    UseDataCameras(v.data_cameras);  // a data camera's intrinsics are the scaled ones
    const DesiredCamera camera = ResolveViewCamera(*lf, v.camera);
    view = v;
    nav = NavCamera(camera);
    // An image aperture's file is read once here, not by every frame's render.
    if (view.aperture.shape == ApertureShape::kImage && !view.aperture.filter)
      view.aperture.filter = std::make_shared<const Image>(
          ReadImage(view.aperture.image, ReadOptions{ColorEncoding::kLinear, false}));
    tilted = false;
    std::visit(Overloaded{
                   [&](const FocusDisparity& d) { SetFocusDisparity(d.disparity); },
                   [&](const FocusDepth& z) {
                     SetFocusDisparity(lf->disparity_model().DisparityFromDepth(z.depth));
                   },
                   // The one default-focus rule: the data set's stated default, else the middle.
                   [&](const FocusDefault&) { SetFocusDisparity(DefaultFocusDisparity(*lf)); },
                   [&](const FocusPoints& p) {
                     points = p.points;
                     SetFocusMode(FocusMode::kPoints);
                   },
                   [&](const FocusPlaneSet& set) {
                     plane_set = set;  // the panel's multi-focal controls start from the file's
                     SetFocusMode(FocusMode::kPlaneSet);
                     Changed();
                   },
                   [&](const FocusMap& m) {
                     map = m;
                     if (!m.file.empty())
                       std::snprintf(map_field, sizeof map_field, "%s", m.file.c_str());
                     map_is_disparity = m.disparity;
                     std::snprintf(map_camera_field, sizeof map_camera_field, "%s",
                                   m.camera ? m.camera->ToString().c_str() : "");
                     SetFocusMode(FocusMode::kMap);
                   },
                   [&](const FocusPlane&) {
                     focus_mode =
                         FocusMode::kFile;  // a plane by point and normal: drawn as the file says
                     Changed();
                   },
               },
               v.focus);
    // Flags given with --view override its fields, as on the command line.
    if (!options.renderer.empty()) view.renderer = *ViewRendererFromString(options.renderer);
    if (options.aperture_size) view.aperture.size = *options.aperture_size;
    if (options.focus_disparity) SetFocusDisparity(*options.focus_disparity);
    Changed();
  } catch (const std::exception& e) {
    status->Set(std::string("view: ") + e.what(), true);
  }
}

void ViewModel::ApplyKey(const KeyView& k) {
  // (The render worker's session resolves the focus again only when it differs.)
  nav = k.camera;
  view = k.view;
  // The panel follows the key's focus (view.focus is already the key's).
  std::visit(Overloaded{[&](const FocusDisparity& d) {
                          focus_disparity = d.disparity;
                          focus_mode = FocusMode::kPlane;
                          tilted = false;
                        },
                        [&](const FocusPoints& p) {
                          points = p.points;
                          focus_mode = FocusMode::kPoints;
                        },
                        [&](const FocusPlaneSet& set) {
                          plane_set = set;
                          focus_mode = FocusMode::kPlaneSet;
                        },
                        [&](const FocusMap& m) {
                          map = m;
                          focus_mode = FocusMode::kMap;
                        },
                        // Shown as the file's focus (the panel has no control for them).
                        [&](const FocusDefault&) { focus_mode = FocusMode::kFile; },
                        [&](const FocusDepth&) { focus_mode = FocusMode::kFile; },
                        [&](const FocusPlane&) { focus_mode = FocusMode::kFile; }},
             k.view.focus);
  Changed();
}

// ---- Focus.

// The focus of the UI: a plane parallel to C at a disparity, or a tilted plane (Fig. 4-7) through
// the point at that plane's depth on C's normal above the desired camera, its normal turned from
// C's by two angles, about C's t axis (towards s) and about its s axis.
void ViewModel::UpdateFocusFromUi() {
  if (!lf) return;
  switch (focus_mode) {
    case FocusMode::kFile: Changed(); return;  // view.focus as the file gave it
    case FocusMode::kPoints:
      view.focus = FocusPoints{points};
      Changed();
      return;
    case FocusMode::kPlaneSet: {
      // The session scores the set again only when more than n_best changed.
      view.focus = plane_set;
      Changed();
      return;
    }
    case FocusMode::kMap:
      view.focus = map;
      Changed();
      return;
    case FocusMode::kPlane: break;
  }
  if (!tilted || (tilt_s_deg == 0 && tilt_t_deg == 0)) {
    view.focus = FocusDisparity{focus_disparity};
  } else {
    const CameraSurface& c = lf->surface();
    const double z = lf->disparity_model().DepthFromDisparity(focus_disparity);
    if (!std::isfinite(z) || z <= 0) {
      view.focus = FocusDisparity{focus_disparity};
      status->Set("a tilted plane needs a finite depth in front of the cameras", true);
    } else {
      const Vec2 st = c.st_from_world(nav.centre());
      const Vec3 point = c.world_from_st(st) + z * c.normal();
      const double a = tilt_t_deg * M_PI / 180, b = tilt_s_deg * M_PI / 180;
      const Vec3 s = c.s_axis().normalized(), t = c.normal().cross(s).normalized();
      const Vec3 n = (std::cos(a) * std::cos(b)) * c.normal() + std::sin(a) * s +
                     std::cos(a) * std::sin(b) * t;
      view.focus = FocusPlane{point, n.normalized()};
    }
  }
  Changed();
}

void ViewModel::SetFocusDisparity(double d) {
  if (!std::isfinite(d)) return;
  focus_disparity = std::clamp(d, -1e6, 1e6);
  focus_mode = FocusMode::kPlane;  // a disparity is a plane (tilted when tilted)
  UpdateFocusFromUi();
}

void ViewModel::SetFocusMode(FocusMode mode) {
  focus_mode = mode;
  UpdateFocusFromUi();
}

void ViewModel::FocusStep(double notches) {
  const double step = (range.near_disparity - range.far_disparity) / 64.0;
  SetFocusDisparity(focus_disparity + notches * (step == 0 ? 0.1 : step));
}

void ViewModel::Changed() { ++generation; }

void ViewModel::CameraMoved() {
  if (tilted && focus_mode == FocusMode::kPlane) UpdateFocusFromUi();
  Changed();
}

void ViewModel::Move(const Vec3& step) {
  nav.MoveInCameraFrame(step, CameraSpacing(*lf));
  CameraMoved();
}

void ViewModel::Turn(double yaw_deg, double pitch_deg) {
  nav.Rotate(yaw_deg, pitch_deg);
  CameraMoved();
}

void ViewModel::ToggleRotateAboutPoint() {
  rotate_about_point = !rotate_about_point;
  status->Set(rotate_about_point
                  ? "right-drag rotates about the focal surface's point under the cursor"
                  : "right-drag rotates about the eye");
}

std::optional<Vec3> ViewModel::FocalPointUnder(double x, double y,
                                               const FocalSurface* focal) const {
  if (!lf) return std::nullopt;
  const Ray ray = FrameCamera().projection().RayThrough(x, y);
  const std::optional<Vec4> X =
      focal ? Intersect(*focal, ray) : FocalPlane::AtDisparity(*lf, focus_disparity).Intersect(ray);
  if (!X || !(std::abs(X->w()) > 1e-12 * X->head<3>().norm())) return std::nullopt;
  const Vec3 p = X->head<3>() / X->w();
  // Farther than a million spacings is the plane at infinity for an orbit.
  if (!p.allFinite() || (p - nav.centre()).norm() > 1e6 * CameraSpacing(*lf)) return std::nullopt;
  return p;
}

double ViewModel::FocusDistanceSpacings() const {
  const double z = lf->disparity_model().DepthFromDisparity(focus_disparity);
  return (z - lf->surface().Distance(nav.centre())) / CameraSpacing(*lf);
}

double ViewModel::KeyDollySpacings() const {
  return viewer::KeyDollySpacings(FocusDistanceSpacings(), GridExtent(*lf));
}

int ViewModel::CamerasInApertureNow() const {
  if (!lf) return -1;
  const DesiredCamera camera = FrameCamera();
  const auto st0 =
      lf->surface().Intersect(camera.RayThroughPixel(camera.width() / 2, camera.height() / 2));
  if (!st0) return 0;
  try {
    int n = 0;
    ForEachApertureCamera(*lf, *st0, ResolveViewAperture(view.aperture),
                          ResolveViewExcluded(*lf, view), [&](int, double) { ++n; });
    return n;
  } catch (const std::exception&) {
    return -1;
  }
}

void ViewModel::BackToData() {
  const DesiredCamera camera = FrameCamera();
  const auto st =
      lf->surface().Intersect(camera.RayThroughPixel(camera.width() / 2, camera.height() / 2));
  if (!st) {
    ResetCamera();
    return;
  }
  Vec2 lo = lf->camera(0).st, hi = lo;
  for (const DataCamera& c : lf->cameras()) {
    lo = lo.cwiseMin(c.st);
    hi = hi.cwiseMax(c.st);
  }
  auto move_to = [&](const Vec2& target) {
    const Vec2 d = target - *st;
    nav.MoveInCameraFrame(
        nav.rotation() * (d.x() * lf->surface().s_axis() + d.y() * lf->surface().t_axis()), 1.0);
  };
  const NavCamera before = nav;
  const Vec2 inside = st->cwiseMax(lo).cwiseMin(hi);
  move_to(inside);
  if (CamerasInApertureNow() == 0) {
    nav = before;
    move_to(lf->camera(NearestDataCamera(*lf, inside)).st);
  }
  status->Set(fmt::format("back over the data: {} cameras in the aperture",
                          std::max(0, CamerasInApertureNow())));
  CameraMoved();
}

void ViewModel::ToggleTiltedPlane() {
  tilted = !tilted;
  SetFocusMode(FocusMode::kPlane);
}

void ViewModel::ToggleMultiFocal() {
  SetFocusMode(focus_mode == FocusMode::kPlaneSet ? FocusMode::kPlane : FocusMode::kPlaneSet);
  status->Set(focus_mode == FocusMode::kPlaneSet ? "multi-focal: scoring the planes..."
                                                 : "multi-focal off");
}

void ViewModel::StepNBest() {
  plane_set.n_best = plane_set.n_best % 4 + 1;
  if (focus_mode != FocusMode::kPlaneSet) status->Set("multi-focal: scoring the planes...");
  SetFocusMode(FocusMode::kPlaneSet);
  status->Set(fmt::format("multi-focal: each ray blends its {} best plane{}", plane_set.n_best,
                          plane_set.n_best == 1 ? "" : "s"));
}

// Three-point mode (Fig. 4-7): each click's ray meets the scene where click-to-focus finds it;
// the third point sets the plane through the three.
void ViewModel::StartPickingPoints() {
  picking_points = !picking_points;
  picking.clear();
  status->Set(picking_points ? "tilted plane: click three points of the scene"
                             : "tilted plane by three points: cancelled");
}

void ViewModel::PickedPoint(const Vec3& p_world, double disparity, double x, double y,
                            bool finite) {
  if (!finite) {
    status->Set(fmt::format("tilted plane: the ray at ({:.0f}, {:.0f}) meets nothing in front of "
                            "the cameras; click another point",
                            x, y),
                true);
    return;
  }
  picking.push_back(p_world);
  if (picking.size() < 3) {
    SetFocusDisparity(disparity);  // focus on each point as it is picked
    status->Set(fmt::format("tilted plane: point {} of 3 at ({:.4g}, {:.4g}, {:.4g})",
                            picking.size(), p_world.x(), p_world.y(), p_world.z()));
    return;
  }
  const Vec3 n = (picking[1] - picking[0]).cross(picking[2] - picking[0]);
  const double scale =
      std::max({(picking[1] - picking[0]).squaredNorm(), (picking[2] - picking[0]).squaredNorm(),
                (picking[2] - picking[1]).squaredNorm()});
  if (!(n.squaredNorm() > 1e-12 * scale * scale)) {
    picking.pop_back();
    status->Set("tilted plane: the three points lie on a line; click another third point", true);
    return;
  }
  std::copy(picking.begin(), picking.end(), points.begin());
  picking_points = false;
  picking.clear();
  SetFocusMode(FocusMode::kPoints);
  status->Set(
      fmt::format("tilted plane through ({:.4g}, {:.4g}, {:.4g}), ({:.4g}, {:.4g}, {:.4g}), "
                  "({:.4g}, {:.4g}, {:.4g})",
                  points[0].x(), points[0].y(), points[0].z(), points[1].x(), points[1].y(),
                  points[1].z(), points[2].x(), points[2].y(), points[2].z()));
}

// Depth and disparity maps: the lumigraph's depth correction as a focal surface.
void ViewModel::FocusOnMap(FocusMap m) {
  if (!lf) return;
  try {
    std::string description;
    (void)ResolveViewFocus(*lf, FrameCamera(), m, {}, &description);
    map = std::move(m);
    SetFocusMode(FocusMode::kMap);
    status->Set("focus: " + description);
  } catch (const std::exception& e) {
    status->Set(std::string("map focus: ") + e.what(), true);
  }
}

void ViewModel::FocusOnMapFile(const fs::path& file) {
  std::snprintf(map_field, sizeof map_field, "%s", file.c_str());
  FocusMap m;
  m.file = file;
  m.disparity = map_is_disparity;
  const std::string camera = map_camera_field;
  if (camera.find_first_not_of(' ') != std::string::npos) {
    m.camera = CameraRef::Parse(camera);
    if (!m.camera) {
      status->Set(fmt::format("map focus: camera '{}': expected R,C or an index", camera), true);
      return;
    }
  }
  FocusOnMap(m);
}

// ---- Camera and aperture.

void ViewModel::SnapTo(int i) {
  if (!lf || i < 0 || i >= static_cast<int>(lf->size())) return;
  nav = NavCamera(DesiredCamera::OfDataCamera(*lf, i));
  const DataCamera& cam = lf->camera(i);
  status->Set(cam.grid ? fmt::format("at data camera {},{}", cam.grid->row, cam.grid->col)
                       : fmt::format("at data camera {}", i));
  Changed();
}

void ViewModel::SnapStep(int by) {
  const int n = static_cast<int>(lf->size());
  SnapTo((NearestCamera() + (by > 0 ? 1 : n - 1)) % n);
}

void ViewModel::StepDataFocal(int steps) {
  SetDataFocalScale(view.data_cameras.focal_scale * std::pow(kDataFocalStep, steps));
}

void ViewModel::ResetCamera() {
  const double fov = NavCamera(DesiredCamera::Default(*lf)).fov_deg();
  nav = NavCamera(DesiredCamera::Default(*lf));
  nav.set_fov_deg(fov);
  status->Set("reset to the centre of the camera surface");
  Changed();
}

int ViewModel::NearestCamera() const {
  return NearestDataCamera(*lf, lf->surface().st_from_world(nav.centre()));
}

void ViewModel::SetApertureShape(ApertureShape shape) {
  view.aperture.shape = shape;
  Changed();
}

void ViewModel::ScaleAperture(double factor) {
  view.aperture.size = std::clamp(view.aperture.size * factor, 0.5, 1000.0);
  Changed();
}

std::optional<double> ViewModel::FNumber() const {
  if (!lf || !lf->disparity_model().depth_known() || focus_mode != FocusMode::kPlane || tilted)
    return std::nullopt;
  const double z = std::abs(lf->disparity_model().DepthFromDisparity(focus_disparity));
  const double width = view.aperture.size * CameraSpacing(*lf);
  if (!std::isfinite(z) || !(width > 0)) return std::nullopt;
  return z / width;
}

bool ViewModel::SetFNumber(double n) {
  const std::optional<double> now = FNumber();
  if (!now || !(n > 0) || !std::isfinite(n)) return false;
  const double size = view.aperture.size * *now / n;
  if (!(size >= 0.5 && size <= 1000)) return false;
  view.aperture.size = size;
  Changed();
  return true;
}

void ViewModel::ToggleVignetting() {
  view.aperture.vignetting =
      view.aperture.vignetting == Vignetting::kRaw ? Vignetting::kRenormalize : Vignetting::kRaw;
  Changed();
}

void ViewModel::NextRenderer() {
  int i = 0;
  while (kRenderers[i] != view.renderer && i < 2) ++i;
  view.renderer = kRenderers[(i + 1) % 3];
  Changed();
}

void ViewModel::SetImageAperture(const fs::path& file, bool quiet) {
  std::snprintf(aperture_field, sizeof aperture_field, "%s", file.c_str());
  ViewAperture a = view.aperture;
  a.shape = ApertureShape::kImage;
  a.image = file;
  a.filter.reset();
  try {
    // Read once (a missing or unreadable file is a message), kept in memory for the renders;
    // the file name is what a saved view names.
    a.filter =
        std::make_shared<const Image>(ReadImage(file, ReadOptions{ColorEncoding::kLinear, false}));
    (void)ResolveViewAperture(a);  // an all-zero filter is refused here
    view.aperture = a;
    if (!quiet) status->Set("aperture: the image " + file.string());
    Changed();
  } catch (const std::exception& e) {
    status->Set(std::string("aperture: ") + e.what(), true);
  }
}

// ---- The frame.

DesiredCamera ViewModel::FrameCamera(double scale) const {
  const int w = std::max(1, static_cast<int>(std::lround(fb_w * scale)));
  const int h = std::max(1, static_cast<int>(std::lround(fb_h * scale)));
  return nav.At(w, h);
}

View ViewModel::ViewOfFrame(double scale) const {
  View v = WithCamera(view, FrameCamera(scale));
  // A preview while the view moves samples the aperture at two virtual cameras per spacing at
  // most; the exact frame that follows, at the view's own density.
  if (scale < 1 && v.sampling.virtual_cameras != VirtualCameras::kOff)
    v.sampling.virtual_cameras = VirtualCameras::k2;
  return v;
}

bool ViewModel::ExcludedOrReport(std::vector<uint8_t>* excluded) {
  try {
    *excluded = ResolveViewExcluded(*lf, view);
    return true;
  } catch (const std::exception& e) {
    status->Set(e.what(), true);
    return false;
  }
}

}  // namespace drlf::viewer
