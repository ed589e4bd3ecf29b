#pragma once
// Ground-truth comparisons of the aperture sampling (render/aperture_sampling.h) shared by
// aperture_sampling_test.cc and bench/fidelity.cc: the exact refocus and the densely sampled one
// against the ray caster's true thin lens, and a novel view focused on its own true depth against
// the pinhole view, with the cameras' true or estimated depth maps.

#include <memory>
#include <vector>

#include "drlf/analysis/depth_from_focus.h"
#include "drlf/aperture/aperture.h"
#include "drlf/focal/focal_surface.h"
#include "drlf/image/metrics.h"
#include "drlf/render/aperture_sampling.h"
#include "drlf/render/desired_camera.h"
#include "drlf/render/render.h"
#include "drlf/synth/synthetic.h"

namespace drlf::testing {

inline std::shared_ptr<const CameraDepthMaps> TrueDepths(const SyntheticLightField& s) {
  auto d = std::make_shared<CameraDepthMaps>();
  d->z = s.depth;
  d->source = "true depth";
  return d;
}

// The cameras' maps as a user without true depth gets them (CameraDepthsFromFocus).
inline std::shared_ptr<const CameraDepthMaps> EstimatedDepths(const SyntheticLightField& s) {
  return std::make_shared<CameraDepthMaps>(CameraDepthsFromFocus(s.lf));
}

struct Scores {
  double exact = 0, sampled = 0;
};

// PSNR of the exact refocus and of the sampled one (density N, the given maps) against the true
// thin lens of the same focus and aperture, at the default view, without a border of `border`
// pixels (past the views' edges no sum of them can know what the lens saw).
inline Scores AgainstThinLens(const SyntheticLightField& s, double focus_depth,
                              const Aperture& aperture, int density,
                              std::shared_ptr<const CameraDepthMaps> depths, int border = 8,
                              int lens_samples = 24) {
  const DesiredCamera cam = DesiredCamera::Default(s.lf);
  const int w = cam.width(), h = cam.height();
  const FocalPlane focus = FocalPlane::ParallelToSurface(s.lf.surface(), focus_depth);
  SyntheticScene::ThinLens lens;
  lens.surface = s.lf.surface();
  lens.focus = focus.plane();
  lens.weight = [&](double ds, double dt) { return aperture.Weight(ds, dt); };
  lens.half_width = aperture.reach();
  lens.samples = lens_samples;
  const Image truth = s.scene.RenderThinLens(cam.projection(), w, h, lens);
  RenderSettings exact;
  exact.focal = focus;
  exact.aperture = aperture;
  RenderSettings sampled = exact;
  sampled.sampling.density = density;
  sampled.sampling.depths = std::move(depths);
  std::vector<uint8_t> inner(static_cast<size_t>(w) * h, 0);
  for (int y = border; y < h - border; ++y)
    for (int x = border; x < w - border; ++x) inner[static_cast<size_t>(y) * w + x] = 1;
  return {Psnr(RenderRayTraced(s.lf, cam, exact).color, truth, &inner),
          Psnr(RenderRayTraced(s.lf, cam, sampled).color, truth, &inner)};
}

// The novel view of the occlusion test: the default view moved between the data cameras and in
// front of them (0.37, -0.21, 1.5), with its pinhole truth and true depth map, and the settings
// that focus on that map with a disc 3 wide.
struct NovelView {
  DesiredCamera camera;
  Image truth, depth;
  RenderSettings settings;
};
inline NovelView MakeNovelView(const SyntheticLightField& s, int w, int h) {
  const DesiredCamera centre = DesiredCamera::Default(s.lf);
  Mat3 K, R;
  Vec3 t;
  centre.projection().Decompose(&K, &R, &t);
  const Vec3 c = centre.projection().centre() + Vec3(0.37, -0.21, 1.5);
  NovelView v{DesiredCamera(Projection::FromKRt(K, R, -R * c), w, h), Image(), Image(), {}};
  // One ray per pixel, through its centre: the colour of the very point the depth map holds.
  v.truth = s.scene.RenderView(v.camera.projection(), w, h, 1, &v.depth);
  v.settings.focal = std::make_shared<const DepthMapSurface>(v.camera.projection(), v.depth);
  v.settings.aperture = Aperture(ApertureShape::kDisc, 3.0);
  return v;
}

}  // namespace drlf::testing
