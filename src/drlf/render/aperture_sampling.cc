#include "drlf/render/aperture_sampling.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "drlf/render/render.h"
#include "drlf/util/error.h"
#include "drlf/util/parallel.h"

namespace drlf {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A data camera's point that its fixed-point iteration did not settle on keeps this share of
// its bilinear weight in a virtual camera's blend (the march found no crossing).
constexpr double kUnsettledWeight = 0.25;

// Taps whose inverse depths differ by more than this ratio span a depth edge; a step of the march
// whose surface comes nearer by more than kJumpRel of its inverse depth (and 3 line steps) went
// behind an occluder.
constexpr double kEdgeRatio = 1.1;
constexpr double kJumpRel = 0.02;

// The depth map at (x, y): bilinear over its finite taps (Image::Bilerp's pixel centres and
// border), +inf where every tap is a miss, NaN off the map. *edge (when given): the taps span a
// depth edge (inverse depths more than 10% apart, or a miss beside a surface), where the
// bilinear value is a surface nobody saw.
double DepthAt(const Image& z, double x, double y, bool* edge = nullptr) {
  const int w = z.width(), h = z.height();
  if (!(x >= -0.5 && y >= -0.5 && x <= w - 0.5 && y <= h - 0.5)) return std::nan("");
  const double cx = std::clamp(x, 0.0, static_cast<double>(w - 1));
  const double cy = std::clamp(y, 0.0, static_cast<double>(h - 1));
  const int x0 = std::min(static_cast<int>(cx), std::max(0, w - 2));
  const int y0 = std::min(static_cast<int>(cy), std::max(0, h - 2));
  const double fx = cx - x0, fy = cy - y0;
  double sum = 0, weight = 0, q_lo = kInf, q_hi = 0;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const double b = (i ? fx : 1 - fx) * (j ? fy : 1 - fy);
      const double v = z.at(std::min(x0 + i, w - 1), std::min(y0 + j, h - 1), 0);
      if (b <= 0) continue;
      const double q = std::isfinite(v) && v > 0 ? 1.0 / v : 0.0;
      q_lo = std::min(q_lo, q);
      q_hi = std::max(q_hi, q);
      if (std::isfinite(v)) {
        sum += b * v;
        weight += b;
      }
    }
  if (edge) *edge = q_hi > kEdgeRatio * q_lo;
  return weight > 0 ? sum / weight : kInf;
}

// The focal point as a line from a centre: points O + lambda dir, lambda = 1 at a finite focal
// point; a focal point at infinity has dir its direction and lambda = inf.
struct Line {
  Vec3 o, dir;
  bool at_infinity = false;
  Vec4 At(double lambda) const {
    return std::isinf(lambda) ? Vec4(dir.x(), dir.y(), dir.z(), 0.0)
                              : Homogeneous(o + lambda * dir);
  }
};

// forward: a direction into the scene (C's normal), which orients a focal point at infinity.
std::optional<Line> LineTo(const Vec3& o, const Vec4& x, const Vec3& forward) {
  Line l;
  l.o = o;
  if (std::abs(x.w()) > 1e-12) {
    l.dir = x.head<3>() / x.w() - o;
  } else {
    l.dir = x.head<3>();
    if (l.dir.dot(forward) < 0) l.dir = -l.dir;
    l.at_infinity = true;
  }
  if (!(l.dir.squaredNorm() > 0)) return std::nullopt;
  return l;
}

// What one data camera says a line sees: the first point of its depth map on the line, and its
// colour there.
struct Hit {
  Vec3f rgb;
  double lambda = kInf;  // along the line
  bool settled = false;  // a crossing of the depth map was found (else the line's last point)
};

// The inverse depths (camera-space) each camera's map spans: nearest (largest) and farthest.
struct InverseDepthRange {
  double near = 0, far = 0;
};

// Else marches the line in steps of at most kMarchPx pixels of camera `cam`, uniform in its inverse
// depth over the range its map spans, from near to far, and returns the first crossing (the line
// at or behind the surface), refined by a secant step. The line passes within a camera spacing
// of the camera's centre, so the march covers a short epipolar segment.
constexpr double kMarchPx = 0.35;
constexpr int kMaxMarchSteps = 64;

// First a fixed-point iteration from the point the camera sees towards the focal point: the
// line's depth set to the map's depth where the line's point projects. Where it settles, the
// point is on the surface this camera sees (and, near the camera, the first on the line).
constexpr int kFixedPointSteps = 3;

bool SettleOnLine(const DataCamera& cam, const Image& z, const Line& line, double a, double g,
                  Hit* hit) {
  double lambda = line.at_infinity ? kInf : 1.0;
  for (int step = 0; step < kFixedPointSteps; ++step) {
    const auto p = cam.projection.Project(line.At(lambda));
    if (!p) return false;
    bool edge = false;
    const double zs = DepthAt(z, p->x(), p->y(), &edge);
    if (std::isnan(zs)) return false;
    const double next = std::isinf(zs) ? kInf : (zs - a) / g;
    if (!(next > 0)) return false;
    if ((std::isinf(next) && std::isinf(lambda)) ||
        std::abs(next - lambda) <= 1e-4 * std::max(1.0, std::abs(lambda))) {
      hit->lambda = next;
      hit->settled = true;
      const auto ph = cam.projection.Project(line.At(next));
      return ph && cam.image.Bilerp(ph->x(), ph->y(), &hit->rgb);
    }
    lambda = next;
  }
  return false;
}

bool TraceLine(const DataCamera& cam, const Image& z, const InverseDepthRange& range,
               const Line& line, Hit* hit) {
  const double a = cam.projection.Depth(line.o);
  const double g = cam.projection.Depth(line.o + line.dir) - a;
  if (!(g > 1e-12)) return false;
  if (SettleOnLine(cam, z, line, a, g, hit)) return true;
  // The point of the line at camera-space inverse depth q (q = 0: its point at infinity).
  auto lambda_at = [&](double q) { return q <= 0 ? kInf : (1.0 / q - a) / g; };
  const double q0 = range.near, q1 = range.far;
  const auto p0 = cam.projection.Project(line.At(std::max(lambda_at(q0), 1e-9)));
  const auto p1 = cam.projection.Project(line.At(lambda_at(q1)));
  if (!p0 || !p1) return false;
  // Clamped as a real number first: a segment towards the plane at infinity may be huge.
  const double length = (*p1 - *p0).norm() / kMarchPx;
  const int steps = std::isfinite(length)
                        ? static_cast<int>(std::clamp(std::ceil(length), 1.0,
                                                      static_cast<double>(kMaxMarchSteps)))
                        : kMaxMarchSteps;
  double prev_q = 0, prev_f = 0, prev_qs = 0;
  bool have_prev = false;
  Vec2 uv;
  for (int k = 0; k <= steps; ++k) {
    const double q = q0 + (q1 - q0) * k / steps;
    const double lambda = lambda_at(q);
    if (!(lambda > 0)) continue;
    const auto p = cam.projection.Project(line.At(lambda));
    if (!p) continue;
    bool edge = false;
    const double zs = DepthAt(z, p->x(), p->y(), &edge);
    if (std::isnan(zs)) {
      have_prev = false;  // off the view: no surface known there
      continue;
    }
    const double qs = std::isinf(zs) ? 0.0 : 1.0 / zs;
    const double f = q - qs;  // > 0: the line is in front of the surface
    if (f <= 0 && (!have_prev || prev_f > 0)) {
      // A crossing, unless the surface jumped nearer between the two steps: then the line went
      // behind an occluder (hidden from this camera), and the march goes on.
      const bool jump =
          edge || (have_prev && qs - prev_qs > std::max(3.0 * std::abs(q - prev_q), 0.02 * qs));
      if (!jump) {
        double q_hit = q;
        if (have_prev) q_hit = prev_q - prev_f * (q - prev_q) / (f - prev_f);
        hit->lambda = lambda_at(q_hit);
        const auto ph = cam.projection.Project(line.At(hit->lambda));
        uv = ph ? *ph : *p;
        hit->settled = true;
        return cam.image.Bilerp(uv.x(), uv.y(), &hit->rgb);
      }
    }
    prev_q = q;
    prev_f = f;
    prev_qs = qs;
    have_prev = true;
    uv = *p;
  }
  // Hidden from this camera to the map's far end, or in front of everything it holds (a miss
  // seen through): the other cameras around the virtual one decide.
  if (!have_prev || prev_f <= 0) return false;
  hit->lambda = lambda_at(q1);
  hit->settled = false;
  return cam.image.Bilerp(uv.x(), uv.y(), &hit->rgb);
}

// The first point on the line from a virtual camera's centre through the focal point, from the
// four data cameras around it (bilinear weights beta), and the line parameter of that point.
// Cameras whose point lies beyond another's (they see past an occluder) keep kOccludedWeight.
struct VirtualCorner {
  int camera = -1;
  double beta = 0;
};

bool VirtualSample(const LightField& lf, const CameraDepthMaps& depths,
                   const std::vector<InverseDepthRange>& ranges, const VirtualCorner (&corners)[4],
                   const Line& line, double tolerance, Vec3f* rgb, double* lambda_hit) {
  Hit hits[4];
  bool ok[4] = {false, false, false, false};
  double nearest = kInf, nearest_any = kInf;
  // The two cameras of the four nearest the virtual one (largest bilinear weights) answer: as
  // good as all four on the synthetic scenes, at half the cost.
  double b[4];
  for (int k = 0; k < 4; ++k) b[k] = corners[k].camera < 0 ? 0 : corners[k].beta;
  std::sort(b, b + 4);
  const double min_beta = b[2];
  for (int k = 0; k < 4; ++k) {
    if (corners[k].camera < 0 || corners[k].beta <= 0 || corners[k].beta < min_beta) continue;
    const int i = corners[k].camera;
    ok[k] = TraceLine(lf.camera(i), depths.z[i], ranges[i], line, &hits[k]);
    if (!ok[k]) continue;
    nearest_any = std::min(nearest_any, hits[k].lambda);
    if (hits[k].settled) nearest = std::min(nearest, hits[k].lambda);
  }
  if (std::isinf(nearest)) nearest = nearest_any;
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  double used = 0;
  for (int k = 0; k < 4; ++k) {
    if (!ok[k]) continue;
    double w = corners[k].beta * (hits[k].settled ? 1.0 : kUnsettledWeight);
    if (std::isfinite(nearest) && hits[k].lambda > nearest * (1 + tolerance)) w *= kOccludedWeight;
    acc += w * hits[k].rgb.cast<double>();
    used += w;
  }
  if (used <= 0) return false;
  *rgb = (acc / used).cast<float>();
  *lambda_hit = nearest;
  return true;
}

InverseDepthRange InverseDepthRangeOf(const Image& z) {
  InverseDepthRange r{0.0, kInf};
  const float* v = z.data<float>();
  for (size_t k = 0; k < z.num_values(); ++k) {
    const double q = std::isfinite(v[k]) && v[k] > 0 ? 1.0 / v[k] : 0.0;
    r.near = std::max(r.near, q);
    r.far = std::min(r.far, q);
  }
  if (std::isinf(r.far)) r.far = 0;
  return r;
}

struct RaySums {
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  double kept = 0;      // weights after the occlusion test
  double coverage = 0;  // weights of the samples found, before it
  double lattice = 0;   // the normaliser: every lattice position's weight
  void Add(const Vec3f& c, double w, double keep) {
    acc += (w * keep) * c.cast<double>();
    kept += w * keep;
    coverage += w;
  }
};

// Section 4.1's sum over the data cameras, with the occlusion test; returns the largest distance
// between copies (pixels) of what the cameras see against the focal point.
double SumDataCameras(const LightField& lf, const RenderSettings& settings, const Vec2& st0,
                      const Vec4& x_focal, RaySums* sums) {
  const ApertureSampling& sampling = settings.sampling;
  const double d_focal = DisparityOfPoint(lf, x_focal);
  double max_copy = 0;
  sums->lattice +=
      ForEachApertureCamera(lf, st0, settings.aperture, settings.excluded, [&](int i, double w) {
        const DataCamera& cam = lf.camera(i);
        const auto uv = cam.projection.Project(x_focal);
        Vec3f c;
        if (!uv || !cam.image.Bilerp(uv->x(), uv->y(), &c)) return;
        double keep = 1.0;
        const double zs = DepthAt(sampling.depths->z[i], uv->x(), uv->y());
        if (!std::isnan(zs)) {
          const double z_focal = std::abs(x_focal.w()) <= 1e-12
                                     ? kInf
                                     : cam.projection.Depth(x_focal.head<3>() / x_focal.w());
          if (sampling.occlusion && zs < z_focal * (1 - sampling.occlusion_tolerance))
            keep = kOccludedWeight;
          const double d_seen =
              std::isinf(zs) ? lf.disparity_model().DisparityFromInverseDistance(0.0)
                             : DisparityOfPoint(
                                   lf, Homogeneous(cam.projection.Unproject(uv->x(), uv->y(), zs)));
          max_copy = std::max(max_copy, std::abs(d_seen - d_focal));
        }
        sums->Add(c, w, keep);
      });
  return max_copy;
}

// The virtual cameras of one ray: every point of the lattice n times finer than the cameras'
// inside the aperture's support that is not a camera's.
void SumVirtualCameras(const LightField& lf, const RenderSettings& settings,
                       const std::vector<InverseDepthRange>& ranges, const Vec2& st0,
                       const Vec4& x_focal, int n, RaySums* sums) {
  const ApertureSampling& sampling = settings.sampling;
  const Aperture& aperture = settings.aperture;
  const double h = aperture.reach();
  Vec2 lo = lf.grid_from_st(st0 + Vec2(-h, -h)), hi = lo;
  for (const Vec2& d : {Vec2(h, -h), Vec2(-h, h), Vec2(h, h)}) {
    const Vec2 g = lf.grid_from_st(st0 + d);
    lo = lo.cwiseMin(g);
    hi = hi.cwiseMax(g);
  }
  // The walk stays within a cell of the lattice's populated rectangle: a huge aperture then costs
  // what the lattice holds (the virtual positions past it add no samples; with raw vignetting
  // their share of the normaliser is left out, see docs/sampling.md).
  const GridShape& g = *lf.grid();
  const auto bound = [n](double v, double lo_cell, double hi_cell) {
    return static_cast<int>(std::clamp(v, lo_cell, hi_cell) * n);
  };
  const int k0x = bound(std::floor(lo.x()) - 1, -1, g.cols),
            k1x = bound(std::ceil(hi.x()) + 1, -1, g.cols);
  const int k0y = bound(std::floor(lo.y()) - 1, -1, g.rows),
            k1y = bound(std::ceil(hi.y()) + 1, -1, g.rows);
  const bool focal_at_infinity = std::abs(x_focal.w()) <= 1e-12;
  for (int ky = k0y; ky <= k1y; ++ky)
    for (int kx = k0x; kx <= k1x; ++kx) {
      const int fx_i = ((kx % n) + n) % n, fy_i = ((ky % n) + n) % n;
      if (fx_i == 0 && fy_i == 0) continue;  // a camera's point: SumDataCameras
      const int col = (kx - fx_i) / n, row = (ky - fy_i) / n;
      const double fx = static_cast<double>(fx_i) / n, fy = static_cast<double>(fy_i) / n;
      VirtualCorner corners[4];
      Vec2 st = Vec2::Zero();
      Vec3 offset = Vec3::Zero();  // the corners' centres off C, interpolated
      for (int k = 0; k < 4; ++k) {
        const int c = col + (k & 1), r = row + (k >> 1);
        const double beta = ((k & 1) ? fx : 1 - fx) * ((k >> 1) ? fy : 1 - fy);
        const int i = lf.CameraAt(r, c);
        const Vec2 st_k = i >= 0 ? lf.camera(i).st : lf.st_from_grid(c, r);
        st += beta * st_k;
        if (i >= 0) offset += beta * (lf.camera(i).centre() - lf.surface().world_from_st(st_k));
        if (i >= 0 && (settings.excluded.empty() || !settings.excluded[i])) corners[k] = {i, beta};
      }
      const Vec2 d = st - st0;
      const double w = aperture.Weight(d.x(), d.y());
      if (w <= 0) continue;
      sums->lattice += w;
      const auto line =
          LineTo(lf.surface().world_from_st(st) + offset, x_focal, lf.surface().normal());
      if (!line) continue;
      Vec3f rgb;
      double lambda = kInf;
      if (!VirtualSample(lf, *sampling.depths, ranges, corners, *line, sampling.occlusion_tolerance,
                         &rgb, &lambda)) {
        // Where the depth maps cannot answer (the line hidden from both cameras), the sample of
        // the nearest data camera at the focal point: the thesis' sum's own, so such rays fall
        // back towards the exact refocus instead of losing the weight.
        const VirtualCorner* best = nullptr;
        for (const VirtualCorner& c : corners)
          if (c.camera >= 0 && (!best || c.beta > best->beta)) best = &c;
        if (!best) continue;
        const DataCamera& cam = lf.camera(best->camera);
        const auto uv = cam.projection.Project(x_focal);
        if (!uv || !cam.image.Bilerp(uv->x(), uv->y(), &rgb)) continue;
        sums->Add(rgb, w, 1.0);
        continue;
      }
      const double lambda_focal = focal_at_infinity ? kInf : 1.0;
      const bool occluded = sampling.occlusion && std::isfinite(lambda) &&
                            lambda < lambda_focal * (1 - sampling.occlusion_tolerance);
      sums->Add(rgb, w, occluded ? kOccludedWeight : 1.0);
    }
}

}  // namespace

double DisparityOfPoint(const LightField& lf, const Vec4& x) {
  if (std::abs(x.w()) <= 1e-12) return lf.disparity_model().DisparityFromInverseDistance(0.0);
  return lf.disparity_model().DisparityFromDepth(lf.surface().Distance(x.head<3>() / x.w()));
}

void ValidateApertureSampling(const LightField& lf, const ApertureSampling& s) {
  kVirtualDensitySpec.Check(s.density);
  kOcclusionToleranceSpec.Check(s.occlusion_tolerance);
  kMaxCopySpec.Check(s.max_copy_px);
  if (!s.active()) return;
  if (s.density > 1 && !lf.grid())
    ThrowParameterError("sampling.virtual_cameras",
                        "virtual cameras need a camera lattice (a grid set); this set is posed");
  if (!s.depths || s.depths->z.size() != lf.size())
    ThrowInvalidArgument("aperture sampling needs a depth map per camera ({} cameras, {} maps)",
                         lf.size(), s.depths ? s.depths->z.size() : 0);
  for (size_t i = 0; i < lf.size(); ++i) {
    const Image& z = s.depths->z[i];
    if (z.width() != lf.width() || z.height() != lf.height() || z.channels() != 1)
      ThrowInputError("{}: the depth map of camera {} is {}x{}x{}, its view {}x{}",
                      s.depths->source, lf.camera(i).name, z.width(), z.height(), z.channels(),
                      lf.width(), lf.height());
  }
}

RenderOutput RenderSampledAperture(const LightField& lf, const DesiredCamera& camera,
                                   const RenderSettings& settings) {
  ValidateApertureSampling(lf, settings.sampling);
  if (ChoosesPerRay(settings))
    ThrowParameterError("sampling",
                        "virtual cameras and the occlusion test take one focal "
                        "surface and one aperture, not a plane set or a per-ray aperture");
  const ApertureSampling& sampling = settings.sampling;
  const int w = camera.width(), h = camera.height();
  RenderOutput out{MakeRgbImage(w, h), Image(w, h, 1), Image(), Image(), Image(w, h, 1)};
  std::vector<InverseDepthRange> ranges(lf.size());
  if (sampling.density > 1)
    ParallelFor(0, static_cast<int64_t>(lf.size()),
                [&](int64_t i) { ranges[i] = InverseDepthRangeOf(sampling.depths->z[i]); });
  ParallelFor(0, h, [&](int64_t yy) {
    const int y = static_cast<int>(yy);
    for (int x = 0; x < w; ++x) {
      const Ray ray = camera.RayThroughPixel(x, y);
      const auto st0 = lf.surface().Intersect(ray);
      if (!st0) continue;
      const auto x_focal = Intersect(settings.focal, ray);
      if (!x_focal) continue;
      RaySums sums;
      const double max_copy = SumDataCameras(lf, settings, *st0, *x_focal, &sums);
      const double need = std::ceil(max_copy / sampling.max_copy_px - 1e-9);
      const int n =
          std::isfinite(need)
              ? static_cast<int>(std::clamp(need, 1.0, static_cast<double>(sampling.density)))
              : sampling.density;
      if (n > 1) SumVirtualCameras(lf, settings, ranges, *st0, *x_focal, n, &sums);
      out.density.at(x, y, 0) = static_cast<float>(n);
      if (sums.kept <= 0 || sums.lattice <= 0) continue;
      // Renormalised over the weights kept; raw vignetting darkens by the coverage alone.
      Eigen::Vector3d c = sums.acc / sums.kept;
      if (settings.vignetting == Vignetting::kRaw) c *= sums.coverage / sums.lattice;
      for (int ch = 0; ch < 3; ++ch) out.color.at(x, y, ch) = static_cast<float>(c[ch]);
      out.weight.at(x, y, 0) = static_cast<float>(sums.coverage / sums.lattice);
    }
  });
  return out;
}

int PlenopticDensity(std::pair<double, double> scene, std::pair<double, double> focal,
                     double max_copy_px) {
  const double spread =
      std::max({std::abs(scene.first - focal.first), std::abs(scene.first - focal.second),
                std::abs(scene.second - focal.first), std::abs(scene.second - focal.second)});
  const double need = std::ceil(spread / max_copy_px - 1e-9);
  if (!std::isfinite(need)) return kMaxAutoDensity;
  return static_cast<int>(std::clamp(need, 1.0, static_cast<double>(kMaxAutoDensity)));
}

std::optional<std::pair<double, double>> DisparityRangeOf(const LightField& lf,
                                                          const CameraDepthMaps& depths) {
  double lo = kInf, hi = -kInf;
  for (size_t i = 0; i < depths.z.size() && i < lf.size(); ++i) {
    const Image& z = depths.z[i];
    const Projection& p = lf.camera(i).projection;
    // Sparse: every 4th pixel of every row and column is plenty for a range.
    for (int y = 0; y < z.height(); y += 4)
      for (int x = 0; x < z.width(); x += 4) {
        const double v = z.at(x, y, 0);
        if (!std::isfinite(v)) continue;
        const double d = DisparityOfPoint(lf, Homogeneous(p.Unproject(x, y, v)));
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
  }
  if (lo > hi) return std::nullopt;
  return std::make_pair(lo, hi);
}

Image WarpDepthMap(const Projection& from, const Image& z_from, const Projection& to, int width,
                   int height) {
  Image out(width, height, 1);
  float* o = out.data<float>();
  std::fill(o, o + out.num_values(), std::numeric_limits<float>::quiet_NaN());
  bool any_miss = false;
  for (int y = 0; y < z_from.height(); ++y)
    for (int x = 0; x < z_from.width(); ++x) {
      const double z = z_from.at(x, y, 0);
      if (!std::isfinite(z)) {
        any_miss = true;
        continue;
      }
      const Vec3 p = from.Unproject(x, y, z);
      const auto uv = to.Project(p);
      const double zt = to.Depth(p);
      if (!uv || !(zt > 0)) continue;
      // The 2x2 nearest pixels, so that a surface seen more obliquely leaves no cracks.
      const int x0 = static_cast<int>(std::floor(uv->x())),
                y0 = static_cast<int>(std::floor(uv->y()));
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
          const int u = x0 + i, v = y0 + j;
          if (u < 0 || v < 0 || u >= width || v >= height) continue;
          float& cell = o[static_cast<size_t>(v) * width + u];
          if (std::isnan(cell) || zt < cell) cell = static_cast<float>(zt);
        }
    }
  // Holes: disocclusions show the background, so the farthest finite neighbour fills them;
  // where none is finite after a few rounds, a miss (when the source had misses) or the farthest
  // depth seen.
  for (int round = 0; round < 8; ++round) {
    Image next = out;
    float* n = next.data<float>();
    bool holes = false;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        if (!std::isnan(o[static_cast<size_t>(y) * width + x])) continue;
        float best = -1;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int u = x + dx, v = y + dy;
            if (u < 0 || v < 0 || u >= width || v >= height) continue;
            const float c = o[static_cast<size_t>(v) * width + u];
            if (!std::isnan(c)) best = std::max(best, c);
          }
        if (best >= 0)
          n[static_cast<size_t>(y) * width + x] = best;
        else
          holes = true;
      }
    out = std::move(next);
    o = out.data<float>();
    if (!holes) break;
  }
  float far = 0;
  for (size_t k = 0; k < out.num_values(); ++k)
    if (std::isfinite(o[k])) far = std::max(far, o[k]);
  for (size_t k = 0; k < out.num_values(); ++k)
    if (std::isnan(o[k])) o[k] = any_miss ? std::numeric_limits<float>::infinity() : far;
  return out;
}

CameraDepthMaps CameraDepthsFromOneMap(const LightField& lf, int reference, const Image& z,
                                       std::string source) {
  CameraDepthMaps maps;
  maps.source = std::move(source);
  maps.z.resize(lf.size());
  const Projection& ref = lf.camera(reference).projection;
  ParallelFor(0, static_cast<int64_t>(lf.size()), [&](int64_t i) {
    maps.z[i] =
        i == reference ? z : WarpDepthMap(ref, z, lf.camera(i).projection, lf.width(), lf.height());
  });
  return maps;
}

}  // namespace drlf
