#include "drlf/analysis/radiance.h"

#include "drlf/image/color.h"
#include "drlf/util/error.h"

namespace drlf {

RadianceImage RadianceAt(const LightField& lf, const Ray& ray, const FocalSurface& focal,
                         const ScoreOptions& options) {
  if (!lf.grid()) ThrowInputError("radiance images need a light field on a camera grid");
  const GridShape g = *lf.grid();
  RadianceImage out;
  out.image = MakeRgbImage(g.cols, g.rows);
  out.valid.assign(static_cast<size_t>(g.rows) * g.cols, 0);
  const auto x_focal = Intersect(focal, ray);
  std::vector<Vec3f> in_space;
  if (x_focal) {
    for (int r = 0; r < g.rows; ++r)
      for (int c = 0; c < g.cols; ++c) {
        const int i = lf.CameraAt(r, c);
        if (i < 0 || (!options.excluded.empty() && options.excluded[i])) continue;
        const DataCamera& cam = lf.camera(i);
        const auto uv = cam.projection.Project(*x_focal);  // M(F->D) = P(s,t) T_F
        Vec3f rgb;
        if (!uv || !cam.image.Bilerp(uv->x(), uv->y(), &rgb)) continue;
        for (int k = 0; k < 3; ++k) out.image.at(c, r, k) = rgb[k];
        out.valid[static_cast<size_t>(r) * g.cols + c] = 1;
        out.colors.push_back(rgb);
        Vec3f v = rgb;
        if (options.space == CostSpace::kEncoded)
          for (int k = 0; k < 3; ++k) v[k] = LinearToSrgb(std::clamp(v[k], 0.0f, 1.0f));
        in_space.push_back(v);
      }
  }
  std::vector<float> scratch;
  out.cost = ColorSampleCost(in_space, options.cost, options.keep_fraction, options.min_cameras,
                             &scratch, nullptr, options.tolerance);
  out.score = ScoreFromCost(out.cost, options.tolerance);
  return out;
}

}  // namespace drlf
