#include "drlf/integral/integral.h"

#include <cairo-pdf.h>
#include <cairo.h>

#include <OpenImageIO/imageio.h>
#include <limits>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>

#include "drlf/image/color.h"
#include "drlf/lightfield/json_reader.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/error.h"
#include "drlf/util/overloaded.h"
#include "drlf/util/parallel.h"
#include "drlf/util/progress.h"

namespace drlf {
namespace fs = std::filesystem;

std::string ToString(SceneSide side) {
  return side == SceneSide::kBehind ? "behind the display" : "in front of the display";
}

SceneSide FindSceneSide(const FocalSurface& focal, const ArrayPlacement& placement) {
  const Vec3 into = placement.rotation.row(2).transpose();
  const Ray axis{placement.centre, into};
  return std::visit(
      Overloaded{[&](const FocalPlane& plane) {
                   const double lambda = plane.plane().Lambda(axis);
                   return std::isfinite(lambda) && lambda < 0 ? SceneSide::kInFront
                                                              : SceneSide::kBehind;
                 },
                 // A focal surface set: the side of its plane nearest the sheet along the sheet's
                 // axis (the plane the sheet sits on when it is placed on the focus).
                 [&](const std::shared_ptr<const FocalSurfaceSet>& set) {
                   size_t nearest = 0;
                   double best = std::numeric_limits<double>::infinity();
                   for (size_t k = 0; k < set->size(); ++k) {
                     const double lambda = std::abs(set->plane(k).plane().Lambda(axis));
                     if (lambda < best) {
                       best = lambda;
                       nearest = k;
                     }
                   }
                   return FindSceneSide(FocalSurface(set->plane(nearest)), placement);
                 },
                 // A depth map: the side of the point its reference camera sees at the middle of
                 // its inverse depths (homogeneous: it may lie at infinity or beyond).
                 [&](const std::shared_ptr<const DepthMapSurface>& map) {
                   const Vec4 x =
                       map->PointAt(0.5 * (map->width() - 1), 0.5 * (map->height() - 1),
                                    0.5 * (map->min_inverse_depth() + map->max_inverse_depth()));
                   const double side = into.dot(x.head<3>() - x.w() * placement.centre);
                   return (x.w() < 0 ? -side : side) < 0 ? SceneSide::kInFront : SceneSide::kBehind;
                 }},
      focal);
}

namespace {

// The sheet's scale: width_world world units wide, or as large as the camera's field of view at
// the sheet's depth (the whole sheet inside it).
double WorldPerMm(const LensArray& array, const DesiredCamera& camera, const Vec3& centre,
                  std::optional<double> width_world) {
  const double sheet_w = array.spec().width_mm, sheet_h = array.spec().height_mm;
  if (width_world) {
    kArrayWidthSpec.Check(*width_world);
    return *width_world / sheet_w;
  }
  Mat3 K, R;
  Vec3 t;
  camera.projection().Decompose(&K, &R, &t);
  const double depth = std::abs(camera.projection().Depth(centre));
  const double view_w = depth * camera.width() / K(0, 0),
               view_h = depth * camera.height() / K(1, 1);
  return std::min(view_w / sheet_w, view_h / sheet_h);
}

}  // namespace

ArrayPlacement DefaultPlacement(const LightField& lf, const LensArray& array,
                                const Vec3& position_stz, std::optional<double> width_world) {
  if (!position_stz.allFinite())
    ThrowParameterError("integral.place", "expected finite s, t and z, got ({}, {}, {})",
                        position_stz.x(), position_stz.y(), position_stz.z());
  if (position_stz.z() == 0)
    ThrowParameterError("integral.place",
                        "distance 0 puts the sheet on the camera surface; give a non-zero "
                        "distance along its normal");
  const DesiredCamera camera = DesiredCamera::Default(lf);
  Mat3 K, R;
  Vec3 t;
  camera.projection().Decompose(&K, &R, &t);
  ArrayPlacement place;
  place.rotation = R;
  const CameraSurface& c = lf.surface();
  place.centre =
      c.world_from_st(position_stz.head<2>()) + position_stz.z() * c.s_axis().norm() * c.normal();
  place.world_per_mm = WorldPerMm(array, camera, place.centre, width_world);
  return place;
}

ArrayPlacement PlacementFromCamera(const LensArray& array, const DesiredCamera& camera,
                                   double distance, std::optional<double> width_world) {
  if (!(std::isfinite(distance) && distance > 0))
    ThrowInputError(
        "array distance along the camera's axis must be a positive finite number of world units, "
        "got {}",
        distance);
  Mat3 K, R;
  Vec3 t;
  camera.projection().Decompose(&K, &R, &t);
  ArrayPlacement place;
  place.rotation = R;
  // The point of the principal axis at that depth (Depth() = distance).
  const Vec2 pp(K(0, 2), K(1, 2));
  place.centre = camera.projection().Unproject(pp.x(), pp.y(), distance);
  place.world_per_mm = WorldPerMm(array, camera, place.centre, width_world);
  return place;
}

std::optional<double> FocusDistanceOnAxis(const LightField& lf, const FocalSurface& focal) {
  const auto x =
      Intersect(focal, DesiredCamera::Default(lf).RayThroughPixel(lf.width() / 2, lf.height() / 2));
  const double z = x && x->w() != 0 ? lf.surface().Distance(x->head<3>() / x->w()) : 0;
  if (!std::isfinite(z) || z == 0) return std::nullopt;
  return z / lf.surface().s_axis().norm();
}

ArrayPlacement PlacementForView(const LightField& lf, const LensArray& array,
                                const FocalSurface& focal, const DesiredCamera* view_camera,
                                std::optional<Vec3> position_stz,
                                std::optional<double> width_world) {
  if (position_stz) return DefaultPlacement(lf, array, *position_stz, width_world);
  if (view_camera) {
    const Projection& projection = view_camera->projection();
    // The principal axis: the ray through the principal point (M m3^T, for P = K [R | t]).
    const Mat34& P = projection.pixel_from_world();
    const Vec3 pp = P.leftCols<3>() * P.block<1, 3>(2, 0).transpose();
    const auto x = Intersect(focal, projection.RayThrough(pp.x() / pp.z(), pp.y() / pp.z()));
    const double depth = x && x->w() != 0 ? projection.Depth(x->head<3>() / x->w()) : 0.0;
    if (!(std::isfinite(depth) && depth > 0))
      ThrowParameterError("focus",
                          "does not meet the view camera's axis in front of it (at infinity?); "
                          "give a finite focus or the sheet's position");
    return PlacementFromCamera(array, *view_camera, depth, width_world);
  }
  const auto z = FocusDistanceOnAxis(lf, focal);
  if (!z)
    ThrowParameterError("focus",
                        "meets the central view's axis at infinity (or on the camera surface); "
                        "give a finite focus or the sheet's position");
  return DefaultPlacement(lf, array, Vec3(0, 0, *z), width_world);
}

DesiredCamera LensletCamera(const LensArray& array, const ArrayPlacement& placement, int i,
                            SceneSide side, int* x0, int* y0) {
  const Vec2 c_mm = array.Centre(i);
  const Vec2 c_px = array.PixelFromSheet(c_mm);
  const Vec2 half_px = array.CellHalfExtent() * array.px_per_mm();
  const int bx0 = std::max(0, static_cast<int>(std::floor(c_px.x() - half_px.x())));
  const int by0 = std::max(0, static_cast<int>(std::floor(c_px.y() - half_px.y())));
  const int bx1 =
      std::min(array.print_width() - 1, static_cast<int>(std::ceil(c_px.x() + half_px.x())));
  const int by1 =
      std::min(array.print_height() - 1, static_cast<int>(std::ceil(c_px.y() + half_px.y())));
  *x0 = bx0;
  *y0 = by0;
  // The print pixel at offset d (mm) from the principal point lies f behind it: direction
  // (d_x, d_y, f) in the sheet frame, so a pinhole with focal length f * ppm pixels and principal
  // point at the lenslet centre maps it to its own print pixel.
  const double F = array.focal_mm() * array.px_per_mm();
  const Mat3& R = placement.rotation;
  const Vec3 centre = placement.WorldFromSheet(Vec3(c_mm.x(), c_mm.y(), 0));
  Mat3 KR;
  KR.row(0) = F * R.row(0) + (c_px.x() - bx0) * R.row(2);
  KR.row(1) = F * R.row(1) + (c_px.y() - by0) * R.row(2);
  KR.row(2) = R.row(2);
  Mat34 P;
  P << KR, -KR * centre;
  // Facing the viewer's side is the same projective map with the opposite depth sign.
  if (side == SceneSide::kInFront) P = -P;
  return DesiredCamera(Projection(P), bx1 - bx0 + 1, by1 - by0 + 1);
}

Image RenderIntegral(const LightField& lf, const LensArray& array, const ArrayPlacement& placement,
                     const RenderSettings& settings, const Renderer& renderer,
                     const IntegralOptions& options, IntegralStats* stats) {
  if (array.layout() == LensLayout::kLenticular)
    ThrowInputError(
        "lens array {} is lenticular: interlace views for it (drlf lenticular) instead of an "
        "integral print",
        array.spec().name);
  if (!settings.excluded.empty() && settings.excluded.size() != lf.size())
    ThrowInvalidArgument("excluded mask has {} entries for {} cameras", settings.excluded.size(),
                         lf.size());
  const auto start = std::chrono::steady_clock::now();
  const SceneSide side = FindSceneSide(settings.focal, placement);
  Image print = MakeRgbImage(array.print_width(), array.print_height());
  const int n = array.size();
  std::vector<int64_t> rendered(n, 0), covered(n, 0), owned(n, 0);
  std::optional<Progress> progress;
  if (options.show_progress) progress.emplace(fmt::format("rendering {} lenslets", n), n);

  auto render_one = [&](int64_t i) {
    int x0 = 0, y0 = 0;
    const DesiredCamera camera =
        LensletCamera(array, placement, static_cast<int>(i), side, &x0, &y0);
    const RenderOutput sub = renderer.Render(lf, camera, settings);
    rendered[i] = static_cast<int64_t>(camera.width()) * camera.height();
    // Keep the pixels of this lenslet's own cell; cells are disjoint, so every print pixel is
    // written by at most one task.
    for (int y = 0; y < camera.height(); ++y)
      for (int x = 0; x < camera.width(); ++x) {
        if (array.LensletAt(array.SheetFromPixel(x0 + x, y0 + y)) != i) continue;
        ++owned[i];
        if (sub.weight.at(x, y, 0) > 0) ++covered[i];
        for (int c = 0; c < 3; ++c) print.at(x0 + x, y0 + y, c) = sub.color.at(x, y, c);
      }
    if (progress) progress->Advance();
  };
  if (options.parallel_lenslets)
    ParallelFor(0, n, render_one);
  else
    for (int64_t i = 0; i < n; ++i) render_one(i);
  if (progress) progress->Finish();

  if (stats) {
    int64_t r = 0, c = 0, o = 0;
    for (int i = 0; i < n; ++i) {
      r += rendered[i];
      c += covered[i];
      o += owned[i];
    }
    stats->lenslets = n;
    stats->pixels_rendered = r;
    stats->coverage = o > 0 ? static_cast<double>(c) / o : 0.0;
    stats->side = side;
    stats->seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return print;
}

// ---- Files.

fs::path PrintInfoPath(const fs::path& print) {
  return print.parent_path() / (print.filename().string() + ".json");
}

namespace {

nlohmann::json JsonFromVec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

void WritePrintInfo(const fs::path& json, const PrintInfo& info, bool overwrite) {
  nlohmann::json j;
  j["lens"] = {{"name", info.lens.name},
               {"layout", ToString(info.lens.layout)},
               {"pitch_mm", info.lens.pitch_mm},
               {"focal_mm", info.lens.focal_mm},
               {"width_mm", info.lens.width_mm},
               {"height_mm", info.lens.height_mm},
               {"dpi", info.lens.dpi}};
  const Mat3& R = info.placement.rotation;
  j["placement"] = {
      {"centre", JsonFromVec(info.placement.centre)},
      {"rotation", {JsonFromVec(R.row(0)), JsonFromVec(R.row(1)), JsonFromVec(R.row(2))}},
      {"world_per_mm", info.placement.world_per_mm}};
  j["scene_side"] = info.side == SceneSide::kBehind ? "behind" : "in front";
  WriteFileAtomically(json, j.dump(2) + "\n", overwrite);
}

PrintInfo ReadPrintInfo(const fs::path& json) {
  const Json j = ReadJsonFile(json);
  const JsonReader in(json.string());
  in.RequireObject(j, "");
  in.WarnUnknownKeys(j, "", {"lens", "placement", "scene_side"});
  PrintInfo info;
  const Json& l = in.Member(j, "lens", "");
  in.RequireObject(l, "lens");
  in.WarnUnknownKeys(l, "lens",
                     {"name", "layout", "pitch_mm", "focal_mm", "width_mm", "height_mm", "dpi"});
  info.lens.name = in.String(in.Member(l, "name", "lens"), "lens.name");
  const std::string layout = in.String(in.Member(l, "layout", "lens"), "lens.layout");
  try {
    info.lens.layout = kLensLayoutNames.Parse(layout, "lens.layout");
  } catch (const ParameterError& e) {
    in.Fail("lens.layout", e.message());
  }
  info.lens.pitch_mm = in.Number(in.Member(l, "pitch_mm", "lens"), "lens.pitch_mm");
  info.lens.focal_mm = in.Number(in.Member(l, "focal_mm", "lens"), "lens.focal_mm");
  info.lens.width_mm = in.Number(in.Member(l, "width_mm", "lens"), "lens.width_mm");
  info.lens.height_mm = in.Number(in.Member(l, "height_mm", "lens"), "lens.height_mm");
  info.lens.dpi = in.Number(in.Member(l, "dpi", "lens"), "lens.dpi");
  const Json& p = in.Member(j, "placement", "");
  in.RequireObject(p, "placement");
  in.WarnUnknownKeys(p, "placement", {"centre", "rotation", "world_per_mm"});
  info.placement.centre = in.Vector3(in.Member(p, "centre", "placement"), "placement.centre");
  info.placement.rotation =
      in.Matrix(in.Member(p, "rotation", "placement"), 3, 3, "placement.rotation");
  info.placement.world_per_mm =
      in.Number(in.Member(p, "world_per_mm", "placement"), "placement.world_per_mm");
  info.side = SceneSide::kBehind;
  if (j.contains("scene_side")) {
    const std::string side = in.String(j["scene_side"], "scene_side");
    if (side == "in front")
      info.side = SceneSide::kInFront;
    else if (side != "behind")
      in.Fail("scene_side", fmt::format("expected \"behind\" or \"in front\", got '{}'", side));
  }
  LensArray validated(info.lens);  // InputError for bad values
  (void)validated;
  return info;
}

std::optional<double> ReadImageDpi(const fs::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) ThrowInputError("{}: cannot read image: {}", path.string(), OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  const float x = spec.get_float_attribute("XResolution", 0.0f);
  const std::string unit = spec.get_string_attribute("ResolutionUnit", "");
  in->close();
  if (!(x > 0)) return std::nullopt;
  if (unit == "cm") return x * 2.54;
  if (unit == "in" || unit == "inch" || unit.empty()) return x;
  return std::nullopt;  // "none" or unknown: an aspect ratio, not a resolution
}

void WritePrintPdf(const fs::path& path, const Image& print, double dpi, bool overwrite) {
  if (print.empty() || !(dpi > 0)) ThrowInvalidArgument("WritePrintPdf: empty print or bad dpi");
  AtomicFile file(path, overwrite);
  const int w = print.width(), h = print.height();
  cairo_surface_t* image = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  const int stride = cairo_image_surface_get_stride(image);
  unsigned char* data = cairo_image_surface_get_data(image);
  cairo_surface_flush(image);
  for (int y = 0; y < h; ++y) {
    auto* row = reinterpret_cast<uint32_t*>(data + static_cast<size_t>(y) * stride);
    for (int x = 0; x < w; ++x) {
      const Vec3f c = print.LinearRgbAt(x, y);
      uint32_t px = 0;
      for (int k = 0; k < 3; ++k)
        px = (px << 8) | static_cast<uint32_t>(EncodeToCode(c[k], ColorEncoding::kSRGB, 255));
      row[x] = px;
    }
  }
  cairo_surface_mark_dirty(image);
  // Points are 1/72 inch: the page is the sheet at true size.
  const double scale = 72.0 / dpi;
  cairo_surface_t* pdf = cairo_pdf_surface_create(file.temp_path().c_str(), w * scale, h * scale);
  cairo_t* cr = cairo_create(pdf);
  cairo_scale(cr, scale, scale);
  cairo_set_source_surface(cr, image, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_paint(cr);
  cairo_show_page(cr);
  const cairo_status_t status = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_finish(pdf);
  const cairo_status_t surface_status = cairo_surface_status(pdf);
  cairo_surface_destroy(pdf);
  cairo_surface_destroy(image);
  if (status != CAIRO_STATUS_SUCCESS || surface_status != CAIRO_STATUS_SUCCESS)
    ThrowInputError(
        "{}: cannot write PDF: {}", path.string(),
        cairo_status_to_string(status != CAIRO_STATUS_SUCCESS ? status : surface_status));
  file.Commit();
}

}  // namespace drlf
