#include "drlf/view/view.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "drlf/image/image_io.h"
#include "drlf/lightfield/focus_range.h"
#include "drlf/math/format.h"
#include "drlf/util/error.h"
#include "drlf/util/log.h"
#include "drlf/util/overloaded.h"
#include "drlf/view/schema.h"

namespace drlf {
namespace fs = std::filesystem;

std::string ToString(ViewRenderer r) { return std::string(kViewRendererNames.Name(r)); }

std::optional<ViewRenderer> ViewRendererFromString(const std::string& name) {
  return kViewRendererNames.Find(name);
}

RendererKind KindOf(ViewRenderer r) {
  switch (r) {
    case ViewRenderer::kCoherent: return RendererKind::kCoherent;
    case ViewRenderer::kRayTrace: return RendererKind::kRayTrace;
    case ViewRenderer::kGl:
    case ViewRenderer::kGlAccumulate: return RendererKind::kGl;
  }
  return RendererKind::kCoherent;
}

std::string ApertureShapeRefusal(const std::string& name) {
  return fmt::format("expected {}, or an image file, got '{}'", NamedApertureShapeChoices(), name);
}

void SetViewApertureFilter(ViewAperture* a, const std::string& shape_or_file) {
  if (const auto shape = NamedApertureShape(shape_or_file)) {
    a->shape = *shape;
    a->image.clear();
    a->filter.reset();
    return;
  }
  std::error_code ec;
  if (shape_or_file.empty() || !fs::is_regular_file(shape_or_file, ec))
    throw ParameterError("aperture.shape", ApertureShapeRefusal(shape_or_file));
  a->shape = ApertureShape::kImage;
  a->image = shape_or_file;
  a->filter.reset();
}

// ---- Validation: every range check of a view.

namespace {

void CheckVector(const Vec3& v, const char* parameter, const char* what) {
  if (!(v.allFinite() && v.cwiseAbs().maxCoeff() <= 1e12))
    ThrowParameterError(parameter, "expected {} with |value| <= 1e12", what);
}

void ValidateFocus(const ViewFocus& focus) {
  std::visit(
      Overloaded{
          [](const FocusDefault&) {},
          [](const FocusDepth& f) { kFocusDepthSpec.Check(f.depth); },
          [](const FocusDisparity& f) { kFocusDisparitySpec.Check(f.disparity); },
          [](const FocusPlane& f) {
            CheckVector(f.point, "focus.point", "a finite point");
            CheckVector(f.normal, "focus.normal", "a finite vector");
            if (f.normal.norm() == 0) ThrowParameterError("focus.normal", "the normal is zero");
          },
          [](const FocusPoints& f) {
            const auto& p = f.points;
            for (const Vec3& v : p) CheckVector(v, "focus.points", "finite points");
            const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]);
            const double scale = std::max((p[1] - p[0]).norm() * (p[2] - p[0]).norm(), 1e-300);
            if (!(n.norm() > 1e-12 * scale))
              ThrowParameterError("focus.points",
                                  "the three points are collinear (or repeat); they span no plane");
          },
          [](const FocusMap& f) {
            if (f.file.empty() && !f.image)
              ThrowParameterError("focus.file",
                                  "a depth or disparity map needs a file or an image");
          },
          [](const FocusPlaneSet& f) {
            if (f.range) {
              const auto [a, b] = *f.range;
              if (f.by_disparity) {
                if (!(kFocusDisparitySpec.Accepts(a) && kFocusDisparitySpec.Accepts(b)))
                  ThrowParameterError("focus.disparities", "{}, got {} .. {}",
                                      kFocusDisparitySpec.Expected(), a, b);
              } else {
                if (!(std::isfinite(a) && a > 0 && a <= 1e12))
                  ThrowParameterError("focus.depths", "expected a near depth in (0, 1e12], got {}",
                                      a);
                if (!(b > 0 && (b <= 1e12 || b == std::numeric_limits<double>::infinity())))
                  ThrowParameterError("focus.depths",
                                      "expected a far depth in (0, 1e12] or inf, got {}", b);
              }
            }
            kPlaneCountSpec.Check(f.count);
            kSquashToSpec.Check(f.squash_to);
            if (f.squash_to > f.count)
              ThrowParameterError("focus.squash_to", "{}: expected 1..{} (the planes scored), or 0",
                                  f.squash_to, f.count);
            kKeepFractionSpec.Check(f.keep, "focus.keep");
            kToleranceSpec.Check(f.tolerance, "focus.tolerance");
            kNBestSpec.Check(f.n_best);
          },
      },
      focus);
}

}  // namespace

void ValidateView(const View& view) {
  try {
    ValidateDesiredCameraEdit(view.camera.edit);
  } catch (const ParameterError& e) {
    throw ParameterError("camera." + e.parameter(), e.message());
  }
  if (view.camera.given && view.camera.of)
    ThrowParameterError("camera.of", "give an explicit camera or a data camera, not both");
  ValidateFocus(view.focus);
  const ViewAperture& a = view.aperture;
  kApertureSizeSpec.Check(a.size);
  kApertureAspectSpec.Check(a.aspect);
  kApertureAngleSpec.Check(a.angle_deg);
  if (a.shape == ApertureShape::kImage && a.image.empty() && !a.filter)
    ThrowParameterError("aperture.image", "an image aperture needs a filter image");
  kDataFocalScaleSpec.Check(view.data_cameras.focal_scale);
  kOcclusionToleranceSpec.Check(view.sampling.occlusion_tolerance);
  kMaxCopySpec.Check(view.sampling.max_copy_px);
}

namespace {

template <typename LF>
LF ApplyDataCameras(LF lf, const ViewDataCameras& d) {
  try {
    return ScaleDataFocalLengths(std::move(lf), d.focal_scale);
  } catch (const ParameterError& e) {
    throw ParameterError("data_cameras." + e.parameter(), e.message());
  }
}

}  // namespace

LightField ApplyViewDataCameras(LightField lf, const ViewDataCameras& data_cameras) {
  return ApplyDataCameras(std::move(lf), data_cameras);
}

std::shared_ptr<const LightField> ApplyViewDataCameras(std::shared_ptr<const LightField> lf,
                                                       const ViewDataCameras& data_cameras) {
  return ApplyDataCameras(std::move(lf), data_cameras);
}

// ---- Resolution.

DesiredCamera ResolveViewCamera(const LightField& lf, const ViewCamera& camera) {
  DesiredCamera base;
  if (camera.given)
    base = *camera.given;
  else if (camera.of)
    base = DesiredCamera::OfDataCamera(lf, ResolveCameraRef(lf, *camera.of, "camera.of"));
  else
    base = DesiredCamera::Default(lf);
  if (camera.edit.empty()) return base;
  try {
    return MakeDesiredCamera(lf, base, camera.edit);
  } catch (const ParameterError& e) {
    throw ParameterError("camera." + e.parameter(), e.message());
  }
}

namespace {

// The first channel of an image as a one-channel float image (raw values, no colour decoding).
Image FirstChannel(const Image& in) {
  Image out(in.width(), in.height(), 1);
  for (int y = 0; y < in.height(); ++y)
    for (int x = 0; x < in.width(); ++x) out.at(x, y, 0) = in.LinearAt(x, y, 0);
  return out;
}

FocalSurface ResolveMap(const LightField& lf, const DesiredCamera& camera, const FocusMap& f,
                        std::string* desc) {
  Projection reference = camera.projection();
  int w = camera.width(), h = camera.height();
  std::string owner = "desired camera";
  if (f.camera) {
    const int i = ResolveCameraRef(lf, *f.camera, "focus.camera");
    reference = lf.camera(i).projection;
    w = lf.width();
    h = lf.height();
    owner = "data camera " + f.camera->ToString();
  }
  const std::string name = f.image ? std::string("in memory") : f.file.string();
  Image map;
  if (f.image) {
    map = FirstChannel(*f.image);
  } else {
    const Image raw = ReadImage(f.file, ReadOptions{ColorEncoding::kLinear, false});
    if (raw.format() != PixelFormat::kF32)
      DRLF_LOG_WARN(
          "{}: an integer image; its values are read as code/max in [0, 1] (a float PFM or EXR "
          "holds depths)",
          name);
    map = FirstChannel(raw);
  }
  if (map.width() != w || map.height() != h) {
    // A map given in memory is an argument of the caller's, not a file: a parameter error.
    if (f.image)
      ThrowParameterError("focus.file", "the map is {}x{}, but the {} is {}x{}", map.width(),
                          map.height(), owner, w, h);
    ThrowInputError("{}: the map is {}x{}, but the {} is {}x{}", name, map.width(), map.height(),
                    owner, w, h);
  }
  FocalSurface surface;
  try {
    if (!f.disparity)
      surface = std::make_shared<const DepthMapSurface>(reference, std::move(map));
    else
      surface = std::make_shared<const DepthMapSurface>(
          DepthMapSurface::FromDisparity(lf, reference, map));
  } catch (const std::invalid_argument& e) {
    ThrowInputError("{}: {}", name, e.what());
  }
  *desc = fmt::format("{} map {} of the {}", f.disparity ? "disparity" : "depth", name, owner);
  return surface;
}

FocalSurface ResolvePlaneSet(const LightField& lf, const FocusPlaneSet& f,
                             const std::vector<uint8_t>& excluded, std::string* desc,
                             std::optional<ScoredPlaneSet>* plane_set,
                             const ResolveOptions& options) {
  MultiFocalOptions mf;
  std::string range_note;
  if (!f.range) {
    const FocusRange r = SuggestFocusRange(lf);
    mf.planes = PlanesByDisparity(lf, r.near_disparity, r.far_disparity, f.count);
    range_note = ", the suggested focus range";
  } else if (f.by_disparity) {
    mf.planes = PlanesByDisparity(lf, f.range->first, f.range->second, f.count);
  } else {
    mf.planes = PlanesByDepth(lf, f.range->first, f.range->second, f.count);
  }
  mf.reference_camera = f.scores_camera
                            ? ResolveCameraRef(lf, *f.scores_camera, "focus.scores_camera")
                            : lf.CentreCamera();
  mf.scores.cost = f.cost;
  mf.scores.keep_fraction = f.keep;
  mf.scores.tolerance = f.tolerance;
  mf.scores.excluded = excluded;
  mf.scores.show_progress = options.show_progress;
  mf.squash_to = f.squash_to;
  mf.lambda = f.lambda;
  const size_t n = mf.planes.size();
  DRLF_LOG_INFO(
      "scoring {} planes from disparity {:.4g}{} to {:.4g}{}{} at the pixels of camera {}", n,
      mf.planes.disparities[0], DepthNote(lf.disparity_model(), mf.planes.disparities[0]),
      mf.planes.disparities[n - 1], DepthNote(lf.disparity_model(), mf.planes.disparities[n - 1]),
      range_note, lf.camera(mf.reference_camera).name);
  ScoredPlaneSet built = BuildFocalSurfaceSet(lf, mf);
  *desc = built.Describe();  // ResolveView adds the blend (NBestNote): n_best is the render's
  FocalSurface surface = built.set;
  if (plane_set) *plane_set = std::move(built);
  return surface;
}

}  // namespace

double DefaultFocusDisparity(const LightField& lf) {
  // The data set's own default view (e.g. light-field-renderer's config.cfg), else the middle of
  // the suggested range.
  return lf.default_focus_depth ? lf.disparity_model().DisparityFromDepth(*lf.default_focus_depth)
                                : SuggestFocusRange(lf).MiddleDisparity();
}

FocalSurface ResolveViewFocus(const LightField& lf, const DesiredCamera& camera,
                              const ViewFocus& focus, const std::vector<uint8_t>& excluded,
                              std::string* description, std::optional<ScoredPlaneSet>* plane_set,
                              const ResolveOptions& options) {
  std::string desc;
  const DisparityModel& dm = lf.disparity_model();
  FocalSurface surface = std::visit(
      Overloaded{
          [&](const FocusDefault&) -> FocalSurface {
            if (lf.default_focus_depth) {
              const double z = *lf.default_focus_depth;
              desc =
                  fmt::format("plane at depth {} (disparity {:.4g}), the data set's default focus",
                              FormatDepth(z), dm.DisparityFromDepth(z));
              return FocalPlane::ParallelToSurface(lf.surface(), z);
            }
            const double d = DefaultFocusDisparity(lf);
            desc = fmt::format("plane at disparity {:.4g}{}, the middle of the suggested range", d,
                               DepthNote(dm, d));
            return FocalPlane::AtDisparity(lf, d);
          },
          [&](const FocusDepth& f) -> FocalSurface {
            desc = fmt::format("plane at depth {} (disparity {:.4g})", FormatDepth(f.depth),
                               dm.DisparityFromDepth(f.depth));
            return FocalPlane::ParallelToSurface(lf.surface(), f.depth);
          },
          [&](const FocusDisparity& f) -> FocalSurface {
            desc =
                fmt::format("plane at disparity {:g}{}", f.disparity, DepthNote(dm, f.disparity));
            return FocalPlane::AtDisparity(lf, f.disparity);
          },
          [&](const FocusPlane& f) -> FocalSurface {
            desc = fmt::format("plane through {} with normal {}", FormatVec(f.point),
                               FormatVec(f.normal));
            return FocalPlane::ThroughPoint(f.point, f.normal);
          },
          [&](const FocusPoints& f) -> FocalSurface {
            desc = fmt::format("plane through {}, {}, {}", FormatVec(f.points[0]),
                               FormatVec(f.points[1]), FormatVec(f.points[2]));
            try {
              return FocalPlane::ThroughPoints(f.points[0], f.points[1], f.points[2]);
            } catch (const std::invalid_argument& e) {
              ThrowParameterError("focus.points", "{}", e.what());
            }
          },
          [&](const FocusMap& f) -> FocalSurface { return ResolveMap(lf, camera, f, &desc); },
          [&](const FocusPlaneSet& f) -> FocalSurface {
            return ResolvePlaneSet(lf, f, excluded, &desc, plane_set, options);
          },
      },
      focus);
  if (description) *description = desc;
  return surface;
}

Aperture ResolveViewAperture(const ViewAperture& a) {
  return ResolveRoundAperture(a).Elliptical(a.aspect, a.angle_deg);
}

Aperture ResolveRoundAperture(const ViewAperture& a) {
  if (a.shape != ApertureShape::kImage) return Aperture(a.shape, a.size);
  if (a.filter) {
    try {
      return Aperture::FromImage(*a.filter, a.size);
    } catch (const std::invalid_argument& e) {
      ThrowParameterError("aperture.image", "{}", e.what());
    }
  }
  const Image filter = ReadImage(a.image, ReadOptions{ColorEncoding::kLinear, false});
  try {
    return Aperture::FromImage(filter, a.size);
  } catch (const std::invalid_argument& e) {
    ThrowInputError("{}: {}", a.image.string(), e.what());
  }
}

std::vector<uint8_t> ResolveViewExcluded(const LightField& lf, const View& view) {
  if (view.exclude.empty()) return {};
  std::vector<uint8_t> mask(lf.size(), 0);
  for (const auto& ref : view.exclude) mask[ResolveCameraRef(lf, ref, "exclude")] = 1;
  if (std::all_of(mask.begin(), mask.end(), [](uint8_t m) { return m != 0; }))
    ThrowParameterError("exclude",
                        "every camera of the light field is excluded; nothing is left to render");
  return mask;
}

std::string DescribeViewAperture(const ViewAperture& a) {
  const std::string shape = a.shape != ApertureShape::kImage ? ToString(a.shape)
                            : a.filter                       ? std::string("image (in memory)")
                                       : "image " + a.image.filename().string();
  const std::string ellipse =
      a.aspect != 1 || a.angle_deg != 0
          ? fmt::format(", elliptical {:g}:1 at {:g} degrees", 1 / a.aspect, a.angle_deg)
          : "";
  return fmt::format("{} aperture of size {:g}{}, {} vignetting{}", shape, a.size, ellipse,
                     ToString(a.vignetting), a.shrink_at_edge ? ", shrinking at the edge" : "");
}

std::string NBestNote(const ViewFocus& focus) {
  const auto* set = std::get_if<FocusPlaneSet>(&focus);
  return set && set->n_best > 1 ? fmt::format(", {} best blended", set->n_best) : "";
}

ResolvedView ResolveViewExceptFocus(const LightField& lf, const View& view) {
  ValidateView(view);
  ResolvedView r;
  r.camera = ResolveViewCamera(lf, view.camera);
  r.settings.excluded = ResolveViewExcluded(lf, view);
  r.settings.aperture = ResolveViewAperture(view.aperture);
  r.settings.vignetting = view.aperture.vignetting;
  r.settings.shrink_aperture = view.aperture.shrink_at_edge;
  if (const auto* set = std::get_if<FocusPlaneSet>(&view.focus)) r.settings.n_best = set->n_best;
  r.aperture_description = DescribeViewAperture(view.aperture);
  return r;
}

ResolvedView ResolveView(const LightField& lf, const View& view, const ResolveOptions& options) {
  ResolvedView r = ResolveViewExceptFocus(lf, view);
  std::optional<ScoredPlaneSet> plane_set;
  r.settings.focal = ResolveViewFocus(lf, r.camera, view.focus, r.settings.excluded,
                                      &r.focus_description, &plane_set, options);
  r.focus_description += NBestNote(view.focus);
  if (plane_set) r.plane_set = std::make_shared<const ScoredPlaneSet>(std::move(*plane_set));
  r.settings.sampling =
      ResolveViewSampling(lf, view.sampling, r.camera, r.settings.focal, &r.sampling_description);
  return r;
}

View WithCamera(View view, const DesiredCamera& camera) {
  view.camera = ViewCamera{camera, std::nullopt, {}};
  return view;
}

View WithDataSetAperture(View view, const LightField& lf) {
  if (lf.default_aperture_diameter) {
    view.aperture.shape = ApertureShape::kDisc;
    view.aperture.image.clear();
    view.aperture.filter.reset();
    view.aperture.size = *lf.default_aperture_diameter;
  }
  return view;
}

View ViewToSave(const LightField& lf, View view, const DesiredCamera& camera) {
  view = WithCamera(std::move(view), camera);
  // The default focus is the middle of this light field's suggested range: say which plane, so
  // the file means the same for any reader.
  if (std::holds_alternative<FocusDefault>(view.focus))
    view.focus = FocusDisparity{DefaultFocusDisparity(lf)};
  return view;
}

}  // namespace drlf
