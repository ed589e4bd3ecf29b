#include "look_inside.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "drlf/util/error.h"
#include "navigation.h"

namespace drlf::viewer {

LookInside ComputeLookInside(const LightField& lf, const DesiredCamera& camera,
                             const FocalSurface& focal, double x, double y,
                             const std::vector<uint8_t>& excluded, const Vec2& near_st,
                             std::optional<double> disparity) {
  LookInside l;
  if (!(x >= 0 && y >= 0 && x <= camera.width() - 1 && y <= camera.height() - 1)) {
    l.error = "move the cursor over the frame";
    return l;
  }
  try {
    if (!lf.grid()) ThrowInputError("radiance images and EPIs need a camera grid");
    const Ray ray = camera.projection().RayThrough(x, y);
    ScoreOptions so;
    so.excluded = excluded;
    l.radiance = RadianceAt(lf, ray, focal, so);
    for (uint8_t v : l.radiance.valid) l.cameras_seen += v;
    l.valid = true;
    const std::optional<Vec4> p = Intersect(focal, ray);
    const int nearest = NearestDataCamera(lf, near_st);
    const DataCamera& cam = lf.camera(nearest);
    std::optional<Vec2> uv;
    if (p && cam.grid) uv = cam.projection.Project(*p);
    if (uv && uv->y() >= -0.5 && uv->y() < lf.height() - 0.5) {
      l.epi_camera = nearest;
      l.epi_u = uv->x();
      const int v = std::clamp(static_cast<int>(std::lround(uv->y())), 0, lf.height() - 1);
      l.epi = ExtractEpi(lf, {EpiAxis::kSU, cam.grid->row, v});
      if (disparity) {
        l.epi_disparity = *disparity;
      } else {
        const double z = std::abs((*p)[3]) > 1e-12 ? lf.surface().Distance(p->head<3>() / (*p)[3])
                                                   : std::numeric_limits<double>::infinity();
        l.epi_disparity = lf.disparity_model().DisparityFromDepth(z);
      }
      l.sheared = ReparameterizeEpi(l.epi, EpiFocus{l.epi_disparity});
      l.epi_valid = true;
    }
  } catch (const std::exception& e) {
    l.error = e.what();
  }
  return l;
}

}  // namespace drlf::viewer
