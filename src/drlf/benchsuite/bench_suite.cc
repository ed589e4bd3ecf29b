#include "drlf/benchsuite/bench_suite.h"

#include <algorithm>

#include "drlf/analysis/multifocal.h"
#include "drlf/lightfield/focus_range.h"

namespace drlf {
namespace {

BenchConfig Make(const LightField& lf, std::string name, const DesiredCamera& camera,
                 FocalSurface focal, const Aperture& aperture) {
  BenchConfig c;
  c.name = std::move(name);
  c.camera = camera;
  c.settings.focal = std::move(focal);
  c.settings.aperture = aperture;
  c.cameras_in_aperture = CamerasInAperture(lf, c.camera, c.settings);
  return c;
}

int GridExtent(const LightField& lf) {
  return lf.grid() ? std::max(lf.grid()->rows, lf.grid()->cols)
                   : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(lf.size()))));
}

// The default desired camera moved onto the centre camera's (s, t), exactly on C: apertures of
// odd width then hold whole rows and columns of cameras, also on even grids.
DesiredCamera AtCentreCamera(const LightField& lf) {
  DesiredCameraEdit e;
  const Vec2 st = lf.camera(lf.CentreCamera()).st;
  e.position_stz = Vec3(st.x(), st.y(), 0.0);
  return MakeDesiredCamera(lf, DesiredCamera::Default(lf), e);
}

}  // namespace

std::vector<BenchConfig> StandardBenchSuite(const LightField& lf, double focus_disparity) {
  const DesiredCamera centre = AtCentreCamera(lf);
  const FocalPlane parallel = FocalPlane::AtDisparity(lf, focus_disparity);
  std::vector<BenchConfig> suite;
  suite.push_back(Make(lf, "shift-full", centre, parallel,
                       Aperture(ApertureShape::kBox, GridExtent(lf) + 0.5)));
  suite.push_back(Make(lf, "shift-disc13", centre, parallel, Aperture(ApertureShape::kDisc, 4.2)));

  DesiredCameraEdit edit;
  edit.position_stz = Vec3(0, 0, -2);
  edit.rotate_deg = Vec3(4, 3, 0);
  edit.size = std::pair{512, 512};
  const DesiredCamera general = MakeDesiredCamera(lf, centre, edit);
  // The focus point: where the central ray of the reference view meets the parallel plane.
  const CameraSurface& c = lf.surface();
  const Ray axis = centre.RayThroughPixel(centre.width() / 2, centre.height() / 2);
  const Vec4 xh = *parallel.Intersect(axis);
  const Vec3 point =
      std::abs(xh.w()) > 1e-12 ? Vec3(xh.head<3>() / xh.w()) : Vec3(c.origin() + 1e6 * c.normal());
  const Vec3 normal = Eigen::AngleAxisd(Radians(25), c.t_axis().normalized()) * c.normal();
  suite.push_back(Make(lf, "general-tent5", general, FocalPlane::ThroughPoint(point, normal),
                       Aperture(ApertureShape::kTent, 5)));
  return suite;
}

std::vector<BenchConfig> ApertureScalingSuite(const LightField& lf, double focus_disparity) {
  const DesiredCamera centre = AtCentreCamera(lf);
  const FocalPlane parallel = FocalPlane::AtDisparity(lf, focus_disparity);
  std::vector<BenchConfig> suite;
  for (int k = 1; k <= GridExtent(lf); k += 2)
    suite.push_back(Make(lf, "shift-box" + std::to_string(k), centre, parallel,
                         Aperture(ApertureShape::kBox, k)));
  return suite;
}

const std::vector<BenchFrame>& ViewerBenchFrames() {
  static const std::vector<BenchFrame> frames = {
      {510, 510, 5.8}, {510, 510, 14.5}, {1024, 768, 5.8}, {1024, 768, 14.5}};
  return frames;
}

std::vector<PerRayBenchView> PerRayBenchViews(const LightField& lf, const View& planar,
                                              std::shared_ptr<const Image> disparity_map) {
  std::vector<PerRayBenchView> views = {{"planar", planar}};
  View map = planar;
  FocusMap focus_map;
  focus_map.image = std::move(disparity_map);
  focus_map.disparity = true;
  focus_map.camera = CameraRef::AtIndex(lf.CentreCamera());
  map.focus = focus_map;
  views.push_back({"disparity-map", map});
  for (int n_best : {1, 2}) {
    View set = planar;
    FocusPlaneSet f;
    f.count = 16;
    f.squash_to = 4;
    f.n_best = n_best;
    set.focus = f;
    views.push_back({"planes16to4-n" + std::to_string(n_best), set});
  }
  View shrink = planar;
  shrink.aperture.shrink_at_edge = true;
  views.push_back({"shrink-edge", shrink});
  return views;
}

std::shared_ptr<const Image> BenchDisparityMap(const LightField& lf) {
  const FocusRange range = SuggestFocusRange(lf);
  MultiFocalOptions o;
  o.planes = PlanesByDisparity(lf, range.near_disparity, range.far_disparity, 16);
  o.reference_camera = lf.CentreCamera();
  const ScoredPlaneSet set = BuildFocalSurfaceSet(lf, o);
  const ScoreVolume& v = set.volume;
  auto map = std::make_shared<Image>(v.width, v.height, 1);
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x) {
      size_t best = 0;
      for (size_t k = 1; k < v.size(); ++k)
        if (v.score[k].at(x, y, 0) > v.score[best].at(x, y, 0)) best = k;
      map->at(x, y, 0) = static_cast<float>(o.planes.disparities[best]);
    }
  return map;
}

}  // namespace drlf
