#include "drlf/benchsuite/bench_suite.h"

#include <algorithm>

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

}  // namespace drlf
