// The coherent renderer's per-ray path (CoherentPath::kPerRay): focal surfaces and apertures that
// are chosen per ray (depth and disparity maps, scored plane sets with n-best blending, shrinking
// and per-pixel apertures; thesis Sections 4.2 and 4.3), rendered camera by camera (Section 7.2).
//
// Per tile of the desired image, every ray's aperture centre on C, its focal point(s) and its
// aperture size are found once, in double precision, exactly as the reference ray tracer finds
// them (RenderPerRay, ReconstructRay). A focal point X on the ray through desired pixel p is kept
// as one number, its parallax q: X = alpha (o, 1) + beta (D p, 0) with q = alpha / beta, o the
// desired centre and D p the ray's direction. Data camera i then sees X at
//   P_i X ~ H_i p + q e_i,   H_i = M_i D (the homography at infinity), e_i = P_i (o, 1),
// the plane-plus-parallax form of Section 7.3's homographies, so the per-camera pass is the
// general SIMD kernel with one multiply-add per coordinate more (coherent_kernels.h, SpanOut::q).
// A plane set's n best planes are n such passes over the tile (one parallax plane each), blended
// per pixel with the reference's score weights; a pass is skipped where no pixel of the tile has
// that many planes. Per-ray aperture sizes go to the kernel as a half width per pixel.

#include <algorithm>
#include <cmath>
#include <vector>

#include "drlf/render/coherent.h"
#include "drlf/render/coherent_jobs.h"
#include "drlf/render/coherent_kernels.h"
#include "drlf/render/per_ray.h"
#include "drlf/util/parallel.h"

namespace drlf::coherent {
namespace {

constexpr int kTileWidth = 128, kTileHeight = 8;

// A lattice cell (a data camera, or an unpopulated or excluded cell that only adds to the
// normaliser) with its job.
struct RayCell {
  Vec2 st = Vec2::Zero();
  SpanJob job;
};

struct RayFrame {
  const LightField* lf = nullptr;
  const DesiredCamera* camera = nullptr;
  const RenderSettings* settings = nullptr;
  const FocalSurfaceSet* set = nullptr;
  const PerRayApertures* apertures = nullptr;
  int n_best = 1;              // focal points per ray
  bool per_ray = false;        // ChoosesPerRay: the reference's blend and extra outputs
  std::optional<double> norm;  // constant normaliser (cameras off any lattice)
  double reach = 0;            // the largest aperture's reach
  std::vector<RayCell> cells;
};

// The aperture fields of a job whose half width comes per pixel: the analytic shape and its
// turned frame as at a size where it is not degenerate (the kernel takes the bilinear kernel where
// a pixel's half is 0). (No Aperture is made: making one integrates a disc or Gaussian
// numerically.)
void FillPerPixelAperture(const Aperture& a, SpanJob* job) {
  FillAperture(a, job);
  switch (a.shape()) {
    case ApertureShape::kBox: job->shape = WeightShape::kBox; break;
    case ApertureShape::kTent: job->shape = WeightShape::kTent; break;
    case ApertureShape::kDisc: job->shape = WeightShape::kDisc; break;
    case ApertureShape::kGaussian: job->shape = WeightShape::kGaussian; break;
    case ApertureShape::kImage: break;  // not on this path (PerRayPathCovers)
  }
  job->elliptical = a.aspect() != 1.0 || a.angle_deg() != 0.0;
}

// Aperture::reach of the aperture resized to size, without making it.
double ReachAt(const Aperture& a, double size) {
  if (size < Aperture::MinSize(a.shape())) return 1.0;  // bilinear, never turned
  const double h = 0.5 * size;
  if ((a.aspect() == 1.0 && a.angle_deg() == 0.0) || a.shape() == ApertureShape::kDisc) return h;
  const double c = std::abs(a.frame_u().x()), s = std::abs(a.frame_u().y());
  return std::max(h * c + a.aspect() * h * s, h * s + a.aspect() * h * c);
}

void PrepareCells(RayFrame* f) {
  const LightField& lf = *f->lf;
  const RenderSettings& s = *f->settings;
  const Projection& desired = f->camera->projection();
  const Mat3& D = desired.world_direction_from_pixel();
  const Vec4 centre = Homogeneous(desired.centre());
  const bool varies = f->apertures->varies();
  SpanJob constant_job, per_pixel_job;
  FillAperture(s.aperture, &constant_job);
  FillPerPixelAperture(s.aperture, &per_pixel_job);
  const auto add = [&](int i, const Vec2& st) {
    const bool sampled = i >= 0 && (s.excluded.empty() || !s.excluded[i]);
    if (!sampled && !lf.grid()) return;
    RayCell cell;
    cell.st = st;
    SpanJob& job = cell.job;
    job = varies ? per_pixel_job : constant_job;
    job.constant_weight = false;
    job.cam_s = static_cast<float>(st.x());
    job.cam_t = static_cast<float>(st.y());
    job.accumulate_norm = lf.grid().has_value();
    FillView(sampled ? &lf.camera(i).image : nullptr, &job);
    if (sampled) {
      const Mat34& P = lf.camera(i).projection.pixel_from_world();
      const Mat3 H = P.leftCols<3>() * D;
      const Vec3 e = P * centre;
      const double scale = std::max(H.cwiseAbs().maxCoeff(), e.cwiseAbs().maxCoeff());
      const double k = scale > 0 ? 1.0 / scale : 1.0;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) job.H[3 * r + c] = static_cast<float>(k * H(r, c));
        job.E[r] = static_cast<float>(k * e[r]);
      }
    }
    f->cells.push_back(cell);
  };
  if (!lf.grid()) f->norm = s.aperture.Integral();
  coherent::ForEachFrameCell(lf, f->reach, add);
}

// One tile's per-pixel inputs and accumulators, planar, rows pitch floats apart.
struct RayTile {
  int x0 = 0, x1 = 0, y0 = 0, y1 = 0, pitch = 0;
  std::vector<float> s, t, half, norm;
  std::vector<float> q, blend, index;  // per focal point j: plane j * plane() + pixel
  std::vector<float> acc;              // per j: r, g, b, used planes
  size_t plane() const { return static_cast<size_t>(y1 - y0) * pitch; }
  size_t at(int x, int y) const { return static_cast<size_t>(y - y0) * pitch + (x - x0); }
  void Reset(int x0_, int x1_, int y0_, int y1_, int n_best) {
    x0 = x0_;
    x1 = x1_;
    y0 = y0_;
    y1 = y1_;
    pitch = x1 - x0 + kPadPixels;
    const size_t n = plane();
    s.assign(n, NAN);
    t.assign(n, NAN);
    half.assign(n, 0.0f);
    norm.assign(n, 0.0f);
    q.assign(n * n_best, NAN);
    blend.assign(n * n_best, 0.0f);
    index.assign(n * n_best, -1.0f);
    acc.assign(n * n_best * 4, 0.0f);
  }
};

// The parallax of the homogeneous point X on the ray (o, d): X = alpha (o, 1) + beta (d, 0), so
// alpha = X.w and beta d = X.xyz - X.w o; NaN when X is the centre itself.
float Parallax(const Ray& ray, const Vec4& X) {
  const double beta = (X.head<3>() - X.w() * ray.o).dot(ray.d) / ray.d.squaredNorm();
  if (beta == 0.0) return NAN;
  return static_cast<float>(X.w() / beta);
}

// The rays of the tile: aperture centre, aperture size and focal points (with their blend weights
// and plane indices). Returns how many focal points some pixel has and the tile's aperture
// centres' bounding box.
int PrepareRays(const RayFrame& f, RayTile* tile, Vec2* lo, Vec2* hi, std::vector<float>* sizes) {
  const LightField& lf = *f.lf;
  const size_t plane = tile->plane();
  std::vector<std::pair<float, int>> ranked(f.set ? f.set->size() : 1, {1.0f, 0});
  int most = 0;
  const double min_size = Aperture::MinSize(f.settings->aperture.shape());
  *lo = Vec2::Constant(HUGE_VAL);
  *hi = Vec2::Constant(-HUGE_VAL);
  for (int y = tile->y0; y < tile->y1; ++y)
    for (int x = tile->x0; x < tile->x1; ++x) {
      const size_t i = tile->at(x, y);
      const Ray ray = f.camera->RayThroughPixel(x, y);
      const auto st0 = lf.surface().Intersect(ray);
      if (!st0) continue;
      tile->s[i] = static_cast<float>(st0->x());
      tile->t[i] = static_cast<float>(st0->y());
      *lo = lo->cwiseMin(*st0);
      *hi = hi->cwiseMax(*st0);
      const double size = f.apertures->SizeAt(x, y, *st0);
      (*sizes)[i] = static_cast<float>(size);
      // Aperture::half_width of the resized aperture; 0 where it is degenerate (bilinear).
      tile->half[i] = size < min_size ? 0.0f : static_cast<float>(0.5 * size);
      if (f.set) f.set->Rank(ray, f.n_best, &ranked);
      for (int j = 0; j < f.n_best; ++j) {
        if (ranked[j].first < 0) break;
        const auto X = f.set ? f.set->plane(ranked[j].second).Intersect(ray)
                             : Intersect(f.settings->focal, ray);
        if (!X) continue;
        tile->q[j * plane + i] = Parallax(ray, *X);
        // Blend weights proportional to the scores; a floor keeps all-zero scores usable.
        tile->blend[j * plane + i] = std::max(1e-6f, ranked[j].first);
        tile->index[j * plane + i] = static_cast<float>(ranked[j].second);
        most = std::max(most, j + 1);
      }
    }
  return most;
}

// Normalises and blends the tile's passes into the output (the reference's arithmetic: Section
// 4.1's normalisation per focal point, then RenderPerRay's score-weighted blend).
void FinishTile(const RayFrame& f, const RayTile& tile, int passes, const std::vector<float>& sizes,
                RenderOutput* out) {
  const bool renormalize = f.settings->vignetting == Vignetting::kRenormalize;
  const size_t plane = tile.plane();
  const int w = f.camera->width();
  for (int y = tile.y0; y < tile.y1; ++y)
    for (int x = tile.x0; x < tile.x1; ++x) {
      const size_t i = tile.at(x, y);
      const double norm = f.norm ? *f.norm : tile.norm[i];
      double acc[3] = {0, 0, 0}, total = 0, coverage = 0;
      float index = -1;
      for (int j = 0; j < passes; ++j) {
        const float* a = tile.acc.data() + 4 * plane * j;
        const double used = a[3 * plane + i];
        if (!(norm > 0) || !(used > 1e-7 * norm)) continue;
        const double divisor = renormalize ? used : norm;
        const double wj = f.per_ray ? tile.blend[j * plane + i] : 1.0;
        for (int c = 0; c < 3; ++c) acc[c] += wj * static_cast<float>(a[c * plane + i] / divisor);
        coverage += wj * static_cast<float>(used / norm);
        total += wj;
        if (index < 0) index = tile.index[j * plane + i];
      }
      const int64_t p = static_cast<int64_t>(y) * w + x;
      float* rgb = out->color.data<float>() + 3 * p;
      for (int c = 0; c < 3; ++c) rgb[c] = total > 0 ? static_cast<float>(acc[c] / total) : 0.0f;
      out->weight.data<float>()[p] = total > 0 ? static_cast<float>(coverage / total) : 0.0f;
      if (f.per_ray) {
        out->surface_index.data<float>()[p] = index;
        out->aperture_size.data<float>()[p] = sizes[i];
      }
    }
}

void RenderTile(const RayFrame& f, int x0, int x1, int y0, int y1, RenderOutput* out) {
  thread_local RayTile tile;
  thread_local std::vector<float> sizes;
  tile.Reset(x0, x1, y0, y1, f.n_best);
  const size_t plane = tile.plane();
  sizes.assign(plane, 0.0f);
  Vec2 lo, hi;
  const int passes = PrepareRays(f, &tile, &lo, &hi, &sizes);
  if (passes > 0) {
    const double slack = 1e-4 * (1.0 + hi.cwiseAbs().maxCoeff() + lo.cwiseAbs().maxCoeff());
    lo.array() -= f.reach + slack;
    hi.array() += f.reach + slack;
    const bool per_pixel_half = f.apertures->varies();
    for (const RayCell& cell : f.cells) {
      if (cell.st.x() < lo.x() || cell.st.x() > hi.x() || cell.st.y() < lo.y() ||
          cell.st.y() > hi.y())
        continue;
      for (int j = 0; j < passes; ++j) {
        if (j > 0 && !cell.job.pixels) break;  // the normaliser is added once
        float* a = tile.acc.data() + 4 * plane * j;
        SpanOut o;
        o.r = a;
        o.g = a + plane;
        o.b = a + 2 * plane;
        o.used = a + 3 * plane;
        o.norm = j == 0 && !f.norm ? tile.norm.data() : nullptr;
        o.s = tile.s.data();
        o.t = tile.t.data();
        o.q = tile.q.data() + j * plane;
        o.half = per_pixel_half ? tile.half.data() : nullptr;
        AccumulateBlock(cell.job, x0, x1, y0, y1, o, tile.pitch);
      }
    }
  }
  FinishTile(f, tile, passes, sizes, out);
}

}  // namespace

bool PerRayPathCovers(const LightField& lf, const RenderSettings& settings) {
  if (settings.aperture.shape() == ApertureShape::kImage) return false;
  const bool varies = settings.shrink_aperture || !settings.aperture_scale.empty();
  // Off a lattice the normaliser is the aperture's integral, which would vary per pixel.
  if (varies && !lf.grid()) return false;
  if (settings.n_best < 1) return false;  // the reference says why
  for (size_t i = 0; i < lf.size(); ++i)
    if (!SimdCapable(lf.camera(i).image)) return false;
  return true;
}

void RenderPerRayCoherent(const LightField& lf, const DesiredCamera& camera,
                          const RenderSettings& settings, RenderOutput* out) {
  const PerRayApertures apertures(lf, camera, settings);
  RayFrame f;
  f.lf = &lf;
  f.camera = &camera;
  f.settings = &settings;
  f.set = AsSet(settings.focal);
  f.apertures = &apertures;
  f.per_ray = ChoosesPerRay(settings);
  f.n_best = f.set ? std::min<int>(settings.n_best, static_cast<int>(f.set->size())) : 1;
  f.reach = apertures.varies() ? std::max(settings.aperture.reach(),
                                          ReachAt(settings.aperture, apertures.max_size()))
                               : settings.aperture.reach();
  PrepareCells(&f);
  const int wd = camera.width(), hd = camera.height();
  const auto fits = [&](const Image& im, int channels) {
    return im.width() == wd && im.height() == hd && im.channels() == channels &&
           im.format() == PixelFormat::kF32 && im.encoding() == ColorEncoding::kLinear;
  };
  if (!fits(out->color, 3)) out->color = MakeRgbImage(wd, hd);
  if (!fits(out->weight, 1)) out->weight = Image(wd, hd, 1);
  if (f.per_ray) {
    if (!fits(out->surface_index, 1)) out->surface_index = Image(wd, hd, 1);
    if (!fits(out->aperture_size, 1)) out->aperture_size = Image(wd, hd, 1);
  } else {
    out->surface_index = Image();
    out->aperture_size = Image();
  }
  const int tiles_x = (wd + kTileWidth - 1) / kTileWidth;
  const int tiles_y = (hd + kTileHeight - 1) / kTileHeight;
  // Every tile writes all of its pixels, adding the cells in a fixed order whatever the thread.
  ParallelFor(0, static_cast<int64_t>(tiles_x) * tiles_y, [&](int64_t k) {
    const int tx = static_cast<int>(k % tiles_x), ty = static_cast<int>(k / tiles_x);
    RenderTile(f, tx * kTileWidth, std::min(wd, (tx + 1) * kTileWidth), ty * kTileHeight,
               std::min(hd, (ty + 1) * kTileHeight), out);
  });
}

}  // namespace drlf::coherent
