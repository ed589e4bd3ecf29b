#include "drlf/synth/synthetic.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <optional>
#include <random>
#include <utility>

#include <fmt/format.h>

#include "drlf/image/color.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/util/error.h"
#include "drlf/util/parallel.h"
#include "drlf/util/progress.h"

namespace drlf {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// sin(x) to about 4e-6 for |x| < 2^50: reduction to [-pi, pi], a fold to [-pi/2, pi/2] and an
// odd Taylor polynomial. Branch-free, so the compiler vectorises loops of it. std::sin would cost
// more than all the ray casting.
inline double FastSin(double x) {
  constexpr double kInvTwoPi = 1.0 / (2.0 * kPi);
  // Adding and subtracting 1.5 * 2^52 rounds to the nearest integer (IEEE round-to-nearest).
  constexpr double kRound = 6755399441055744.0;
  const double turns = x * kInvTwoPi;
  const double a = (turns - ((turns + kRound) - kRound)) * (2.0 * kPi);  // [-pi, pi]
  const double m = std::abs(a);
  const double f = std::min(m, kPi - m);  // sin(f) = |sin(a)|
  const double f2 = f * f;
  const double p =
      f * (1.0 + f2 * (-1.0 / 6 + f2 * (1.0 / 120 + f2 * (-1.0 / 5040 + f2 * (1.0 / 362880)))));
  return std::copysign(p, a);
}

// x[i] = sin(x[i]) for n values. RenderView passes the sines of all samples of a pixel at once,
// so the polynomial runs at the processor's throughput rather than at its latency.
inline void FastSinInPlace(double* x, int n) {
  for (int i = 0; i < n; ++i) x[i] = FastSin(x[i]);
}

// A smooth albedo: c0 + t (c1 - c0) with t = 0.5 + sum_i amplitude_i sin(k_i . x + phase_i),
// x in the object's own coordinates and |t - 0.5| <= 0.5. No pattern inside an object has a
// hard edge, and each texture is band-limited by its shortest wave.
constexpr int kWaves = 4;
struct Texture {
  Vec3f c0 = Vec3f::Zero();  // linear RGB at t = 0
  Vec3f c1 = Vec3f::Zero();  // linear RGB at t = 1
  Eigen::Matrix<double, kWaves, 3> k = Eigen::Matrix<double, kWaves, 3>::Zero();  // rad per unit
  Eigen::Array4d phase = Eigen::Array4d::Zero();
  Eigen::Array4d amplitude = Eigen::Array4d::Zero();  // unused waves have amplitude 0
};

Vec3f LinearFromSrgb(double r, double g, double b) {
  return Vec3f(SrgbToLinear(static_cast<float>(r)), SrgbToLinear(static_cast<float>(g)),
               SrgbToLinear(static_cast<float>(b)));
}

// Direction of the fixed light of the baked Lambertian factor: from the upper left, in front.
const Vec3 kLight = Vec3(-0.45, -0.6, -0.66).normalized();

// Lambertian factor in [0.24, 1] of a surface normal; a function of the surface point only, so
// radiance stays view-independent. Used for boxes and spheres, whose shape it makes readable.
inline double Shading(const Vec3& n) { return 0.62 + 0.38 * n.dot(kLight); }

}  // namespace

// One primitive of the ray caster: a flat struct, dispatched by a switch, so the hot loop makes
// no virtual call and no allocation.
struct SyntheticScene::Primitive {
  enum class Shape { kPanel, kBox, kSphere };
  Shape shape = Shape::kPanel;
  int id = 0;
  Vec3 centre = Vec3::Zero();
  // Panels: unit normal and in-plane axes, half sizes along u and v. Boxes: half sizes.
  Vec3 normal = -Vec3::UnitZ();
  Vec3 u_axis = Vec3::UnitX();
  Vec3 v_axis = Vec3::UnitY();
  Vec3 half = Vec3::Zero();
  double radius = 0;
  // Panels: texture coordinates (u, v) are scaled by z_ref / z (z: distance from the camera
  // plane). On a plane that makes them affine functions of every grid camera's image coordinates,
  // so the texture is an exact sum of sinusoids in every view however obliquely the panel is
  // seen: band-limited where a plain texture would be squeezed towards the far end. For a
  // fronto-parallel panel at z_ref the scale is 1.
  double z_ref = 0;  // 0: no scaling
  bool shaded = false;
  Texture texture;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  // world bounding box, for culling

  // Updates *best (and *face) when the ray hits this primitive at 0 < lambda < *best.
  bool Intersect(const Ray& ray, double* best, int* face) const {
    switch (shape) {
      case Shape::kPanel: {
        const double denom = normal.dot(ray.d);
        if (denom == 0.0) return false;
        const double lambda = normal.dot(centre - ray.o) / denom;
        if (!(lambda > 0.0 && lambda < *best)) return false;
        const Vec3 r = ray.At(lambda) - centre;
        if (std::abs(r.dot(u_axis)) > half.x() || std::abs(r.dot(v_axis)) > half.y()) return false;
        *best = lambda;
        *face = 0;
        return true;
      }
      case Shape::kBox: {
        // Slabs; the face is the axis of the entering (or, from inside, leaving) slab.
        double t_near = -kInf, t_far = kInf;
        int axis_near = 0, axis_far = 0;
        for (int a = 0; a < 3; ++a) {
          const double inv_d = 1.0 / ray.d[a];  // +-inf for an axis-parallel ray: still right
          double t0 = (centre[a] - half[a] - ray.o[a]) * inv_d;
          double t1 = (centre[a] + half[a] - ray.o[a]) * inv_d;
          if (t0 > t1) std::swap(t0, t1);
          if (t0 > t_near) {
            t_near = t0;
            axis_near = a;
          }
          if (t1 < t_far) {
            t_far = t1;
            axis_far = a;
          }
        }
        if (!(t_near <= t_far)) return false;
        const bool inside = !(t_near > 0.0);
        const double lambda = inside ? t_far : t_near;
        if (!(lambda > 0.0 && lambda < *best)) return false;
        const int a = inside ? axis_far : axis_near;
        // Outward normal: against the ray when entering, along it when leaving.
        const bool positive = inside ? ray.d[a] > 0 : ray.d[a] < 0;
        *best = lambda;
        *face = 2 * a + (positive ? 1 : 0);
        return true;
      }
      case Shape::kSphere: {
        const Vec3 oc = ray.o - centre;
        const double a = ray.d.squaredNorm();
        const double b = oc.dot(ray.d);
        const double c = oc.squaredNorm() - radius * radius;
        const double disc = b * b - a * c;
        if (!(disc >= 0.0)) return false;
        const double sq = std::sqrt(disc);
        // The root without cancellation first, the other from the product of the roots.
        const double q = b > 0 ? -(b + sq) : -(b - sq);
        if (q == 0.0) return false;
        double l0 = q / a, l1 = c / q;
        if (l0 > l1) std::swap(l0, l1);
        const double lambda = l0 > 0.0 ? l0 : l1;
        if (!(lambda > 0.0 && lambda < *best)) return false;
        *best = lambda;
        *face = 0;
        return true;
      }
    }
    return false;
  }

  // Shading of a hit at point p in three steps, so that RenderView can batch the sines of many
  // samples: Surface() gives the arguments of the texture's sines and the Lambertian factor,
  // Colour() the albedo from the sines' values.
  void Surface(const Vec3& p, int face, Eigen::Ref<Eigen::Array4d> args, double* shade) const {
    Vec3 x = Vec3::Zero();
    *shade = 1.0;
    switch (shape) {
      case Shape::kPanel: {
        const Vec3 r = p - centre;
        const double s = z_ref > 0 && p.z() > 0 ? z_ref / p.z() : 1.0;
        x = Vec3(s * r.dot(u_axis), s * r.dot(v_axis), 0.0);
        break;
      }
      case Shape::kBox: {
        x = p - centre;
        if (shaded) {
          Vec3 n = Vec3::Zero();
          n[face / 2] = face % 2 ? 1.0 : -1.0;
          *shade = Shading(n);
        }
        break;
      }
      case Shape::kSphere: {
        x = p - centre;
        if (shaded) *shade = Shading(x / radius);
        break;
      }
    }
    args = (texture.k * x).array() + texture.phase;
  }
  Vec3f Colour(const Eigen::Array4d& sines, double shade) const {
    const float t = static_cast<float>(0.5 + (texture.amplitude * sines).sum());
    return static_cast<float>(shade) * (texture.c0 + t * (texture.c1 - texture.c0));
  }
  // Albedo at the hit point p.
  Vec3f Shade(const Vec3& p, int face) const {
    Eigen::Array4d args;
    double shade;
    Surface(p, face, args, &shade);
    FastSinInPlace(args.data(), kWaves);
    return Colour(args, shade);
  }
};

namespace {

using Primitive = SyntheticScene::Primitive;

// Mid grey, for rays that hit nothing (none does in the default scene: the back wall is large).
const Vec3f kBackground = Vec3f::Constant(SrgbToLinear(0.5f));

// A texture from sRGB end colours and waves given as (wavelength, direction, amplitude, phase).
// Directions are scaled per axis by 1 / aspect, so a wave's wavelength along axis i is
// wavelength * aspect[i] / |direction[i]|: anisotropic textures for oblique surfaces.
struct WaveSpec {
  double wavelength;
  Vec3 direction;
  double amplitude;
  double phase;
};

Texture MakeTexture(const Vec3& c0_srgb, const Vec3& c1_srgb, const std::vector<WaveSpec>& waves,
                    const Vec3& aspect = Vec3::Ones()) {
  Texture tex;
  tex.c0 = LinearFromSrgb(c0_srgb.x(), c0_srgb.y(), c0_srgb.z());
  tex.c1 = LinearFromSrgb(c1_srgb.x(), c1_srgb.y(), c1_srgb.z());
  DRLF_CHECK_LE(waves.size(), static_cast<size_t>(kWaves));
  double total = 0;
  for (size_t i = 0; i < waves.size(); ++i) {
    const WaveSpec& w = waves[i];
    tex.k.row(i) =
        ((2.0 * kPi / w.wavelength) * w.direction.normalized().cwiseQuotient(aspect)).transpose();
    tex.phase[i] = w.phase;
    tex.amplitude[i] = w.amplitude;
    total += std::abs(w.amplitude);
  }
  DRLF_CHECK_LE(total, 0.5);  // t stays in [0, 1]
  return tex;
}

// Unit direction in the (u, v) plane at angle degrees from u.
Vec3 Dir2(double degrees) {
  return Vec3(std::cos(Radians(degrees)), std::sin(Radians(degrees)), 0.0);
}

// World bounding box of a primitive.
void ComputeBounds(Primitive* p) {
  switch (p->shape) {
    case Primitive::Shape::kPanel: {
      const Vec3 e = p->u_axis.cwiseAbs() * p->half.x() + p->v_axis.cwiseAbs() * p->half.y();
      p->lo = p->centre - e;
      p->hi = p->centre + e;
      break;
    }
    case Primitive::Shape::kBox:
      p->lo = p->centre - p->half;
      p->hi = p->centre + p->half;
      break;
    case Primitive::Shape::kSphere:
      p->lo = p->centre - Vec3::Constant(p->radius);
      p->hi = p->centre + Vec3::Constant(p->radius);
      break;
  }
}

// Offsets of the supersample x supersample stratum centres within a pixel, in (-0.5, 0.5).
std::vector<double> StratumOffsets(int n) {
  std::vector<double> o(n);
  for (int i = 0; i < n; ++i) o[i] = (i + 0.5) / n - 0.5;
  return o;
}

}  // namespace

std::string ToString(SceneKind kind) { return std::string(kSceneKindNames.Name(kind)); }

std::string ToString(SceneObject::Kind kind) {
  switch (kind) {
    case SceneObject::Kind::kPlane: return "plane";
    case SceneObject::Kind::kBox: return "box";
    case SceneObject::Kind::kSphere: return "sphere";
  }
  return "?";
}

namespace {

// Adds the objects of a scene with their primitives, ids 1, 2, ... in the order added.
class SceneBuilder {
 public:
  SceneBuilder(std::vector<SceneObject>* objects, std::vector<Primitive>* prims)
      : objects_(objects), prims_(prims) {}

  // A rectangle with centre c, in-plane unit axes u (image x) and v (image y), half sizes hu, hv.
  void Panel(const std::string& name, const Vec3& c, const Vec3& u, const Vec3& v, double hu,
             double hv, const Texture& tex) {
    Vec3 n = u.cross(v).normalized();
    if (n.z() > 0) n = -n;  // face the cameras
    auto [obj, p] = Make(SceneObject::Kind::kPlane, Primitive::Shape::kPanel, name, c, n, tex);
    obj.u_axis = p.u_axis = u;
    obj.v_axis = p.v_axis = v;
    obj.half_size = p.half = Vec3(hu, hv, 0);
    p.normal = n;
    p.z_ref = c.z();
    Add(obj, p);
  }
  void Box(const std::string& name, const Vec3& c, const Vec3& half, const Texture& tex) {
    auto [obj, p] =
        Make(SceneObject::Kind::kBox, Primitive::Shape::kBox, name, c, -Vec3::UnitZ(), tex);
    obj.half_size = p.half = half;
    p.shaded = true;
    Add(obj, p);
  }
  void Sphere(const std::string& name, const Vec3& c, double r, const Texture& tex) {
    auto [obj, p] =
        Make(SceneObject::Kind::kSphere, Primitive::Shape::kSphere, name, c, -Vec3::UnitZ(), tex);
    obj.radius = p.radius = r;
    p.shaded = true;
    Add(obj, p);
  }

 private:
  // An object centred at c with the given normal, and its primitive: all but their size.
  static std::pair<SceneObject, Primitive> Make(SceneObject::Kind kind, Primitive::Shape shape,
                                                const std::string& name, const Vec3& c,
                                                const Vec3& normal, const Texture& tex) {
    return {SceneObject{.kind = kind, .name = name, .point = c, .normal = normal},
            Primitive{.shape = shape, .centre = c, .texture = tex}};
  }
  void Add(SceneObject obj, Primitive prim) {
    obj.id = static_cast<int>(objects_->size()) + 1;
    prim.id = obj.id;
    ComputeBounds(&prim);
    objects_->push_back(std::move(obj));
    prims_->push_back(prim);
  }

  std::vector<SceneObject>* objects_;
  std::vector<Primitive>* prims_;
};

// SceneKind::kDefault. Wavelengths below are in world units; at depth z a world unit spans about
// 343 / z pixels of a default view. Shortest waves are about 28 px in the centre view, except on
// the middle panel (below). Blue wall at z = 110 (3.1 px per unit); 800 x 800 units, far beyond
// every view's frustum.
void AddDefaultScene(SceneBuilder* to) {
  const Vec3 ex = Vec3::UnitX(), ey = Vec3::UnitY();
  to->Panel("back wall", Vec3(0, 0, 110), ex, ey, 400, 400,
            MakeTexture({0.10, 0.20, 0.50}, {0.55, 0.80, 1.00},
                        {{9.0, Dir2(20), 0.12, 0.3},
                         {13.0, Dir2(105), 0.12, 1.9},
                         {21.0, Dir2(60), 0.11, 4.1},
                         {37.0, Dir2(150), 0.10, 2.6}}));

  // Red-to-yellow panel at z = 40 (8.6 px per unit), 17.5 x 13 units. Its two shortest waves
  // (about 6.3 and 7.2 px, the finest texture of the scene) make a refocus only 15% off its
  // depth (about 1.1 px of disparity error per camera step) clearly worse, about 31 dB against
  // 45 dB at its depth for a held-out view rebuilt from its 8 neighbours (render_test.cc asks
  // for < 32 and >= 40); longer waves could not tell so small an error apart.
  to->Panel("middle panel", Vec3(2.25, 0.5, 40), ex, ey, 8.75, 6.5,
            MakeTexture({0.40, 0.035, 0.025}, {0.95, 0.72, 0.38},
                        {{0.74, Dir2(35), 0.17, 0.0},
                         {0.84, Dir2(118), 0.15, 2.2},
                         {3.0, Dir2(75), 0.07, 4.4},
                         {5.8, Dir2(165), 0.06, 1.1}}));

  // Green panel whose normal is rotated 55 degrees about y: from (x, z) = (-5, 25) on the right
  // to (-36.5, 70) on the left, 18 units tall. u points to the image's right (towards the
  // cameras). With the z_ref / z scaling the centre view sees about 1.6 px per unit of u and
  // 7.2 px per unit of v; aspect 6 keeps u-wavelengths above ~30 px there.
  {
    const double tilt = Radians(55.0);
    const Vec3 u(std::cos(tilt), 0, -std::sin(tilt));
    const Vec3 near_end(-5.0, 0.5, 25.0);
    const double half_u = 45.0 / std::sin(tilt) / 2;
    to->Panel("tilted panel", near_end - half_u * u, u, ey, half_u, 9.0,
              MakeTexture({0.06, 0.30, 0.08}, {0.65, 0.95, 0.35},
                          {{3.0, Dir2(20), 0.12, 0.7},
                           {4.1, Dir2(100), 0.12, 3.3},
                           {5.7, Dir2(60), 0.11, 5.0},
                           {8.5, Dir2(150), 0.10, 1.4}},
                          Vec3(6, 1, 1)));
  }

  // Violet post at z 14.8-15.2 (23 px per unit), 0.9 wide, taller than any view: about 6% of
  // the centre view, in front of the left half of the middle panel. Thin in z, so that a ray
  // resumed half a unit past its front face is past it. Its texture runs along y.
  to->Box("occluder", Vec3(-1.05, 0, 15), Vec3(0.45, 20, 0.2),
          MakeTexture({0.22, 0.08, 0.50}, {0.82, 0.68, 1.00},
                      {{1.3, Vec3(0.1, 1, 0), 0.16, 0.4},
                       {2.1, Vec3(-0.2, 1, 0.3), 0.15, 2.7},
                       {3.7, Vec3(0.3, 1, -0.2), 0.14, 5.3}}));

  // Solid textures for boxes and spheres; stretched along z (aspect) where side faces are seen
  // obliquely.
  const Vec3 d1(1, 0.35, 0.2), d2(-0.3, 1, 0.45), d3(0.5, -0.6, 1), d4(0.8, 0.7, -0.5);
  to->Box(
      "box 1", Vec3(18, 6, 54.5), Vec3(3.5, 3.5, 3.5),
      MakeTexture(
          {0.50, 0.40, 0.02}, {1.00, 0.95, 0.45},
          {{4.5, d1, 0.12, 0.2}, {6.2, d2, 0.12, 1.7}, {8.8, d3, 0.11, 3.9}, {13, d4, 0.1, 5.5}},
          Vec3(1, 1, 4)));
  to->Box(
      "box 2", Vec3(5, 7.5, 24), Vec3(1.8, 1.8, 1.8),
      MakeTexture(
          {0.02, 0.32, 0.38}, {0.45, 0.95, 0.95},
          {{2.0, d2, 0.12, 0.9}, {2.8, d3, 0.12, 2.4}, {3.9, d4, 0.11, 4.6}, {5.6, d1, 0.1, 0.1}},
          Vec3(1, 1, 3)));
  to->Sphere(
      "sphere 1", Vec3(10.8, -5.7, 30), 2.5,
      MakeTexture(
          {0.50, 0.05, 0.35}, {1.00, 0.55, 0.85},
          {{2.5, d3, 0.12, 1.3}, {3.4, d1, 0.12, 3.1}, {4.8, d4, 0.11, 0.6}, {6.9, d2, 0.1, 4.2}}));
  to->Sphere(
      "sphere 2", Vec3(5, -20, 80), 6.0,
      MakeTexture(
          {0.35, 0.17, 0.05}, {0.97, 0.80, 0.52},
          {{6.5, d4, 0.12, 2.0}, {8.9, d2, 0.12, 0.5}, {12.5, d1, 0.11, 3.6}, {18, d3, 0.1, 5.9}}));
}

// SceneKind::kSlanted. Large smooth slanted surfaces over a wide disparity range: a wall rotated
// about two axes (depths about 60 to 170 where seen), a floor seen at a grazing angle (depths 25 to
// 150 over the view's lower half), a large sphere (z 31-49) and a slanted panel (z 26-34).
// Moderate, band-limited textures of several wavelengths.
void AddSlantedScene(SceneBuilder* to) {
  const Vec3 ex = Vec3::UnitX(), ey = Vec3::UnitY();
  const double a = Radians(30.0), b = Radians(18.0);
  const Vec3 wu(std::cos(a), 0, std::sin(a));
  const Vec3 wv = Vec3(0, std::cos(b), std::sin(b)).normalized();
  to->Panel("slanted wall", Vec3(0, 10, 115), wu, (wv - wv.dot(wu) * wu).normalized(), 120, 130,
            MakeTexture({0.35, 0.25, 0.15}, {0.95, 0.85, 0.60},
                        {{5.0, Dir2(15), 0.14, 0.4},
                         {7.5, Dir2(100), 0.12, 2.1},
                         {12.0, Dir2(55), 0.12, 4.0},
                         {21.0, Dir2(140), 0.10, 1.3}}));
  // The floor: y = 12 - 0.05 z for z in 25..150, seen at a grazing angle.
  const Vec3 fv = Vec3(0, -0.05, 1).normalized();
  to->Panel("floor", Vec3(0, 12 - 0.05 * 87.5, 87.5), ex, fv, 60, 62.5 / fv.z(),
            MakeTexture({0.10, 0.30, 0.25}, {0.55, 0.90, 0.75},
                        {{4.0, Dir2(10), 0.13, 0.9},
                         {5.5, Dir2(80), 0.13, 3.4},
                         {8.0, Dir2(130), 0.12, 5.1},
                         {12.0, Dir2(45), 0.10, 2.2}},
                        Vec3(1, 10, 1)));
  to->Sphere("big sphere", Vec3(-6, -2, 40), 9.0,
             MakeTexture({0.45, 0.10, 0.10}, {1.00, 0.65, 0.50},
                         {{2.2, Vec3(1, 0.3, 0.2), 0.13, 1.0},
                          {3.1, Vec3(-0.2, 1, 0.4), 0.13, 2.5},
                          {4.4, Vec3(0.4, -0.5, 1), 0.12, 4.2},
                          {6.5, Vec3(0.7, 0.6, -0.4), 0.10, 0.3}}));
  {
    const double t = Radians(-40.0);
    to->Panel("slanted panel", Vec3(9, -3, 30), Vec3(std::cos(t), 0, -std::sin(t)), ey, 5.5, 6.0,
              MakeTexture({0.20, 0.15, 0.45}, {0.75, 0.70, 1.00},
                          {{1.1, Dir2(30), 0.14, 0.2},
                           {1.6, Dir2(120), 0.13, 1.8},
                           {2.5, Dir2(75), 0.12, 3.3},
                           {3.9, Dir2(165), 0.10, 5.6}}));
  }
}

// SceneKind::kWeakTexture. Weakly textured surfaces: a far wall (z = 150), a slanted board (z
// 44-66), a box and a sphere whose colours vary by about 13 sRGB codes peak to peak, with one
// strongly textured panel (z = 32) as the only easy surface.
void AddWeakTextureScene(SceneBuilder* to) {
  const Vec3 ex = Vec3::UnitX(), ey = Vec3::UnitY();
  to->Panel(
      "pale wall", Vec3(0, 0, 150), ex, ey, 500, 500,
      MakeTexture(
          {0.72, 0.74, 0.76}, {0.77, 0.79, 0.81},
          {{9.0, Dir2(30), 0.18, 0.5}, {15.0, Dir2(110), 0.16, 2.2}, {25.0, Dir2(70), 0.16, 4.0}}));
  {
    const double t = Radians(50.0);
    to->Panel(
        "pale board", Vec3(-8, 2, 55), Vec3(std::cos(t), 0, -std::sin(t)), ey, 14, 12,
        MakeTexture(
            {0.55, 0.50, 0.42}, {0.61, 0.56, 0.48},
            {{3.0, Dir2(20), 0.17, 0.1}, {5.0, Dir2(100), 0.17, 1.7}, {8.0, Dir2(60), 0.16, 3.9}},
            Vec3(3, 1, 1)));
  }
  to->Box("pale box", Vec3(9, 5, 38), Vec3(4, 4, 4),
          MakeTexture({0.35, 0.45, 0.55}, {0.41, 0.51, 0.61},
                      {{2.5, Vec3(1, 0.3, 0.2), 0.17, 0.7},
                       {4.0, Vec3(-0.2, 1, 0.4), 0.17, 2.9},
                       {6.0, Vec3(0.4, -0.5, 1), 0.16, 5.0}}));
  to->Sphere("pale sphere", Vec3(6, -7, 45), 5.0,
             MakeTexture({0.60, 0.40, 0.35}, {0.66, 0.46, 0.41},
                         {{2.0, Vec3(1, 0.3, 0.2), 0.17, 1.2},
                          {3.3, Vec3(-0.2, 1, 0.4), 0.17, 0.4},
                          {5.1, Vec3(0.4, -0.5, 1), 0.16, 2.6}}));
  to->Panel("textured panel", Vec3(-6, -6, 32), ex, ey, 3.5, 3.0,
            MakeTexture({0.05, 0.15, 0.45}, {0.85, 0.95, 1.00},
                        {{0.9, Dir2(35), 0.15, 0.0},
                         {1.3, Dir2(118), 0.15, 2.2},
                         {2.2, Dir2(75), 0.12, 4.4},
                         {3.5, Dir2(165), 0.08, 1.1}}));
}

// SceneKind::kFineOccluders. Thin occluders in front of textured surfaces: a fence of six vertical
// bars (about 2 px wide in a 160-px view of 50 degrees) at z = 28, two horizontal rails, and a thin
// post at z = 22, over a slanted textured panel (z 53-67) and a far wall (z = 120).
void AddFineOccludersScene(SceneBuilder* to) {
  const Vec3 ex = Vec3::UnitX(), ey = Vec3::UnitY();
  to->Panel("far wall", Vec3(0, 0, 120), ex, ey, 400, 400,
            MakeTexture({0.15, 0.35, 0.15}, {0.70, 0.95, 0.55},
                        {{6.0, Dir2(25), 0.13, 0.6},
                         {9.5, Dir2(105), 0.13, 2.0},
                         {15.0, Dir2(65), 0.12, 3.7},
                         {26.0, Dir2(150), 0.10, 5.2}}));
  {
    const double t = Radians(30.0);
    to->Panel("back panel", Vec3(4, 1, 60), Vec3(std::cos(t), 0, -std::sin(t)), ey, 14, 11,
              MakeTexture({0.45, 0.20, 0.05}, {1.00, 0.80, 0.45},
                          {{2.0, Dir2(20), 0.13, 0.4},
                           {3.0, Dir2(95), 0.13, 2.6},
                           {4.7, Dir2(55), 0.12, 4.9},
                           {7.4, Dir2(140), 0.10, 1.5}}));
  }
  const Texture bars = MakeTexture({0.75, 0.70, 0.80}, {0.25, 0.20, 0.35},
                                   {{1.5, Vec3(0.1, 1, 0), 0.16, 0.4},
                                    {2.3, Vec3(-0.2, 1, 0.3), 0.15, 2.7},
                                    {3.9, Vec3(0.3, 1, -0.2), 0.14, 5.3}});
  for (int i = 0; i < 6; ++i)
    to->Box(fmt::format("bar {}", i + 1), Vec3(-9.0 + 3.6 * i, 0, 28), Vec3(0.17, 20, 0.15), bars);
  for (int i = 0; i < 2; ++i)
    to->Box(fmt::format("rail {}", i + 1), Vec3(0, -4.5 + 8.0 * i, 27.5), Vec3(20, 0.15, 0.15),
            bars);
  to->Box("post", Vec3(3.2, 0, 22), Vec3(0.14, 20, 0.1),
          MakeTexture({0.9, 0.3, 0.3}, {0.4, 0.05, 0.05},
                      {{1.1, Vec3(0, 1, 0), 0.2, 0.0}, {2.0, Vec3(0, 1, 0.2), 0.2, 1.0}}));
}

}  // namespace

SyntheticScene SyntheticScene::Default() { return Make(SceneKind::kDefault); }

SyntheticScene SyntheticScene::Make(SceneKind kind) {
  SyntheticScene scene;
  std::vector<Primitive> prims;
  SceneBuilder builder(&scene.objects_, &prims);
  switch (kind) {
    case SceneKind::kDefault: AddDefaultScene(&builder); break;
    case SceneKind::kSlanted: AddSlantedScene(&builder); break;
    case SceneKind::kWeakTexture: AddWeakTextureScene(&builder); break;
    case SceneKind::kFineOccluders: AddFineOccludersScene(&builder); break;
  }

  scene.min_depth_ = kInf;
  scene.max_depth_ = -kInf;
  for (const Primitive& p : prims) {
    scene.min_depth_ = std::min(scene.min_depth_, p.lo.z());
    scene.max_depth_ = std::max(scene.max_depth_, p.hi.z());
  }
  scene.primitives_ = std::make_shared<const std::vector<Primitive>>(std::move(prims));
  return scene;
}

const SceneObject& SyntheticScene::Object(const std::string& name) const {
  for (const SceneObject& o : objects_)
    if (o.name == name) return o;
  ThrowInvalidArgument("synthetic scene has no object named '{}'", name);
}

bool SyntheticScene::Trace(const Ray& ray, Vec3f* rgb, double* lambda, int* id) const {
  double best = kInf;
  int face = 0, hit = -1;
  if (primitives_) {
    const std::vector<Primitive>& prims = *primitives_;
    for (size_t i = 0; i < prims.size(); ++i)
      if (prims[i].Intersect(ray, &best, &face)) hit = static_cast<int>(i);
  }
  if (hit < 0) {
    if (rgb) *rgb = kBackground;
    if (lambda) *lambda = kInf;
    if (id) *id = 0;
    return false;
  }
  const Primitive& p = (*primitives_)[hit];
  if (rgb) *rgb = p.Shade(ray.At(best), face);
  if (lambda) *lambda = best;
  if (id) *id = p.id;
  return true;
}

Image SyntheticScene::RenderView(const Projection& camera, int width, int height, int supersample,
                                 Image* depth, Image* ids) const {
  if (width <= 0 || height <= 0)
    ThrowInvalidArgument("RenderView: image size must be positive, got {}x{}", width, height);
  if (supersample <= 0)
    ThrowInvalidArgument("RenderView: supersample must be positive, got {}", supersample);
  Image rgb = MakeRgbImage(width, height);
  Image depth_map(width, height, 1), id_map(width, height, 1);
  static const std::vector<Primitive> kNone;
  const std::vector<Primitive>& prims = primitives_ ? *primitives_ : kNone;

  // Screen-space culling: a primitive can only be hit by rays through the pixel rectangle of its
  // projected bounding box (when the box lies wholly in front of the camera). Per 16x16 tile, the
  // candidates are sorted by the nearest depth of their box; camera rays have lambda = depth
  // (Projection::RayThrough), so the search stops once the hit is nearer than the next box.
  struct Footprint {
    double x0 = -kInf, y0 = -kInf, x1 = kInf, y1 = kInf;
    double min_depth = -kInf;
    bool visible = true;
  };
  std::vector<Footprint> footprints(prims.size());
  for (size_t i = 0; i < prims.size(); ++i) {
    Footprint& f = footprints[i];
    double dmin = kInf, dmax = -kInf;
    std::array<Vec3, 8> corners;
    for (int c = 0; c < 8; ++c) {
      corners[c] =
          Vec3(c & 1 ? prims[i].hi.x() : prims[i].lo.x(), c & 2 ? prims[i].hi.y() : prims[i].lo.y(),
               c & 4 ? prims[i].hi.z() : prims[i].lo.z());
      const double d = camera.Depth(corners[c]);
      dmin = std::min(dmin, d);
      dmax = std::max(dmax, d);
    }
    f.min_depth = dmin;
    if (!(dmax > 0)) {
      f.visible = false;  // wholly behind the camera
      continue;
    }
    if (!(dmin > 0)) continue;  // straddles the camera's plane: a candidate everywhere
    f.x0 = f.y0 = kInf;
    f.x1 = f.y1 = -kInf;
    for (const Vec3& c : corners) {
      const std::optional<Vec2> px = camera.Project(c);
      f.x0 = std::min(f.x0, px->x());
      f.x1 = std::max(f.x1, px->x());
      f.y0 = std::min(f.y0, px->y());
      f.y1 = std::max(f.y1, px->y());
    }
  }
  std::vector<int> order(prims.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return footprints[a].min_depth < footprints[b].min_depth; });

  constexpr int kTile = 16;
  constexpr double kMargin = 1.0;  // pixels, against rounding in the projected bounds
  const int tiles_x = (width + kTile - 1) / kTile, tiles_y = (height + kTile - 1) / kTile;
  std::vector<int> tile_begin(static_cast<size_t>(tiles_x) * tiles_y + 1, 0);
  std::vector<int> tile_prims;
  for (int ty = 0; ty < tiles_y; ++ty)
    for (int tx = 0; tx < tiles_x; ++tx) {
      const double x0 = tx * kTile - 0.5 - kMargin;
      const double x1 = std::min(width, (tx + 1) * kTile) - 0.5 + kMargin;
      const double y0 = ty * kTile - 0.5 - kMargin;
      const double y1 = std::min(height, (ty + 1) * kTile) - 0.5 + kMargin;
      for (int i : order) {
        const Footprint& f = footprints[i];
        if (f.visible && f.x1 >= x0 && f.x0 <= x1 && f.y1 >= y0 && f.y0 <= y1)
          tile_prims.push_back(i);
      }
      tile_begin[static_cast<size_t>(ty) * tiles_x + tx + 1] = static_cast<int>(tile_prims.size());
    }

  const std::vector<double> offsets = StratumOffsets(supersample);
  const bool centre_is_sample = supersample % 2 == 1;
  const double inv_samples = 1.0 / (static_cast<double>(supersample) * supersample);

  ParallelFor(0, static_cast<int64_t>(tiles_x) * tiles_y, [&](int64_t tile) {
    const int tx = static_cast<int>(tile % tiles_x), ty = static_cast<int>(tile / tiles_x);
    const int* cand = tile_prims.data() + tile_begin[tile];
    const int num_cand = tile_begin[tile + 1] - tile_begin[tile];
    // Nearest hit among the tile's candidates; returns the primitive index or -1.
    auto nearest = [&](const Ray& ray, double* lambda, int* face) {
      double best = kInf;
      int hit = -1;
      for (int k = 0; k < num_cand; ++k) {
        const int i = cand[k];
        if (footprints[i].min_depth > best) break;
        if (prims[i].Intersect(ray, &best, face)) hit = i;
      }
      *lambda = best;
      return hit;
    };
    // Per pixel: cast all samples, then take the sines of all their textures in one batch.
    const int num_samples = supersample * supersample;
    constexpr int kBatch = 16;
    Eigen::Array<double, kWaves, kBatch> args;
    std::array<int, kBatch> hits;
    std::array<double, kBatch> shades;
    for (int y = ty * kTile; y < std::min(height, (ty + 1) * kTile); ++y)
      for (int x = tx * kTile; x < std::min(width, (tx + 1) * kTile); ++x) {
        double sum[3] = {0, 0, 0};
        int centre_hit = -1;
        double centre_lambda = kInf;
        const Ray centre_ray = camera.RayThrough(x, y);
        for (int first = 0; first < num_samples; first += kBatch) {
          const int count = std::min(kBatch, num_samples - first);
          for (int b = 0; b < count; ++b) {
            const int i = (first + b) % supersample, j = (first + b) / supersample;
            const Ray ray = camera.RayThrough(x + offsets[i], y + offsets[j]);
            double lambda;
            int face = 0;
            hits[b] = nearest(ray, &lambda, &face);
            if (hits[b] >= 0) {
              prims[hits[b]].Surface(ray.At(lambda), face, args.col(b), &shades[b]);
            } else {
              args.col(b).setZero();
            }
            if (centre_is_sample && 2 * i + 1 == supersample && 2 * j + 1 == supersample) {
              centre_hit = hits[b];
              centre_lambda = lambda;
            }
          }
          FastSinInPlace(args.data(), kWaves * count);
          for (int b = 0; b < count; ++b) {
            const Vec3f c =
                hits[b] >= 0 ? prims[hits[b]].Colour(args.col(b), shades[b]) : kBackground;
            for (int ch = 0; ch < 3; ++ch) sum[ch] += c[ch];
          }
        }
        if (!centre_is_sample) {
          int face = 0;
          centre_hit = nearest(centre_ray, &centre_lambda, &face);
        }
        for (int ch = 0; ch < 3; ++ch) rgb.at(x, y, ch) = static_cast<float>(sum[ch] * inv_samples);
        depth_map.at(x, y, 0) = centre_hit >= 0
                                    ? static_cast<float>(camera.Depth(centre_ray.At(centre_lambda)))
                                    : std::numeric_limits<float>::infinity();
        id_map.at(x, y, 0) = centre_hit >= 0 ? static_cast<float>(prims[centre_hit].id) : 0.0f;
      }
  });
  if (depth) *depth = std::move(depth_map);
  if (ids) *ids = std::move(id_map);
  return rgb;
}

Mat3 SyntheticIntrinsics(const SyntheticOptions& options) {
  const double f = 0.5 * options.width / std::tan(0.5 * Radians(options.fov_deg));
  Mat3 K;
  K << f, 0, 0.5 * (options.width - 1), 0, f, 0.5 * (options.height - 1), 0, 0, 1;
  return K;
}

Projection SyntheticCamera(const SyntheticOptions& options, const Vec3& centre) {
  return Projection::FromKRt(SyntheticIntrinsics(options), Mat3::Identity(), -centre);
}

namespace {

// Exactly EncodeToCode(v, kSRGB, 255) for every float, from precomputed thresholds (the linear
// value at which each code starts): a pow per channel would cost a good part of the ray casting.
class SrgbU8Encoder {
 public:
  SrgbU8Encoder() {
    // EncodeToCode is monotone in its argument; find, for each code k, the smallest float with
    // code >= k by bisection over the bit patterns of non-negative floats (ordered like values).
    for (uint32_t k = 1; k <= 255; ++k) {
      uint32_t lo = 0, hi = kOneBits;
      while (lo < hi) {
        const uint32_t mid = lo + (hi - lo) / 2;
        if (EncodeToCode(FromBits(mid), ColorEncoding::kSRGB, 255) >= k) {
          hi = mid;
        } else {
          lo = mid + 1;
        }
      }
      start_[k] = FromBits(lo);
    }
    start_[256] = std::numeric_limits<float>::infinity();
    // First guess per bucket of floats sharing their top 16 bits: the code of the bucket's
    // smallest value. A bucket spans less than one code, so one or two steps finish the job.
    uint32_t c = 0;
    for (uint32_t b = 0; b < kBuckets; ++b) {
      const float v = FromBits(b << 16);
      while (c < 255 && v >= start_[c + 1]) ++c;
      guess_[b] = static_cast<uint8_t>(c);
    }
  }
  uint8_t operator()(float v) const {
    if (!(v > 0.0f)) return 0;  // also NaN, which EncodeToCode encodes as black
    if (v >= 1.0f) return 255;
    uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    uint32_t c = guess_[bits >> 16];
    while (v >= start_[c + 1]) ++c;
    return static_cast<uint8_t>(c);
  }

 private:
  static constexpr uint32_t kOneBits = 0x3f800000u;  // 1.0f
  static constexpr uint32_t kBuckets = (kOneBits >> 16) + 1;
  static float FromBits(uint32_t b) {
    float v;
    std::memcpy(&v, &b, sizeof v);
    return v;
  }
  std::array<float, 257> start_{};  // start_[k]: smallest float of code k (start_[256] = inf)
  std::array<uint8_t, kBuckets> guess_{};
};

Image EncodeSrgbU8(const Image& linear) {
  static const SrgbU8Encoder encode;
  Image out(linear.width(), linear.height(), linear.channels(), PixelFormat::kU8,
            ColorEncoding::kSRGB);
  const float* in = linear.data<float>();
  uint8_t* o = out.data<uint8_t>();
  for (size_t i = 0; i < linear.num_values(); ++i) o[i] = encode(in[i]);
  return out;
}

}  // namespace

namespace {

// The range of distances from the camera surface of the surface points the views see.
std::pair<double, double> SeenDepthRange(const SyntheticLightField& s) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (size_t i = 0; i < s.lf.size(); ++i) {
    const Projection& P = s.lf.camera(i).projection;
    const Image& z = s.depth[i];
    for (int y = 0; y < z.height(); ++y)
      for (int x = 0; x < z.width(); ++x) {
        const double depth = z.at(x, y, 0);
        if (!std::isfinite(depth)) continue;
        const double d = s.lf.surface().Distance(P.Unproject(x, y, depth));
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
  }
  if (!(hi > lo)) return {s.scene.min_depth(), s.scene.max_depth()};
  return {lo, hi};
}

}  // namespace

SyntheticLightField MakeSyntheticLightField(const SyntheticOptions& options) {
  if (options.rows <= 0 || options.cols <= 0)
    ThrowInvalidArgument("synthetic light field: grid must be positive, got {}x{}", options.rows,
                         options.cols);
  if (options.width <= 0 || options.height <= 0)
    ThrowInvalidArgument("synthetic light field: image size must be positive, got {}x{}",
                         options.width, options.height);
  if (!(options.fov_deg > 0 && options.fov_deg < 180))
    ThrowInvalidArgument("synthetic light field: field of view must be in (0, 180) degrees, got {}",
                         options.fov_deg);
  if (options.supersample <= 0)
    ThrowInvalidArgument("synthetic light field: supersample must be positive, got {}",
                         options.supersample);

  SyntheticLightField s;
  s.scene = SyntheticScene::Make(options.scene);
  s.options = options;
  const bool grid = options.layout == CameraLayout::kGrid;
  const std::vector<SyntheticPose> poses = SyntheticPoses(options);
  const int n = options.rows * options.cols;
  std::vector<DataCamera> cameras(n);
  s.depth.resize(n);
  s.ids.resize(n);
  std::optional<Progress> progress;
  if (options.show_progress) progress.emplace(fmt::format("rendering {} views", n), n);
  const Mat3 K = SyntheticIntrinsics(options);
  ParallelFor(0, n, [&](int64_t i) {
    const int row = static_cast<int>(i / options.cols), col = static_cast<int>(i % options.cols);
    DataCamera& cam = cameras[i];
    cam.projection = Projection::FromKRt(K, poses[i].R, -poses[i].R * poses[i].centre);
    if (grid) {
      cam.grid = GridIndex{row, col};
      cam.name = fmt::format("synth {:02d}_{:02d}", row, col);
    } else {
      cam.name = fmt::format("view_{:0{}d}", i, n > 1000 ? 4 : 3);
    }
    const Image linear = s.scene.RenderView(cam.projection, options.width, options.height,
                                            options.supersample, &s.depth[i], &s.ids[i]);
    cam.image = EncodeSrgbU8(linear);
    if (progress) progress->Advance();
  });
  if (progress) progress->Finish();
  if (grid) {
    s.lf = LightField(std::move(cameras), GridShape{options.rows, options.cols});
    s.lf.depth_range = std::make_pair(s.scene.min_depth(), s.scene.max_depth());
  } else {
    std::vector<Mat3> rotations;
    std::vector<Vec3> centres;
    for (const SyntheticPose& p : poses) {
      rotations.push_back(p.R);
      centres.push_back(p.centre);
    }
    s.lf = LightField(std::move(cameras), std::nullopt,
                      FitPosedSurface(rotations, centres,
                                      fmt::format("synthetic {} layout",
                                                  kCameraLayoutNames.Name(options.layout))));
    s.lf.depth_range = SeenDepthRange(s);
    s.lf.default_aperture_diameter = NearestCamerasAperture(s.lf);
  }
  s.lf.set_source_format("synthetic");
  s.lf.set_calibrated(true);
  return s;
}

LightField MakeNoiseLightField(int rows, int cols, int width, int height, uint32_t seed) {
  if (rows <= 0 || cols <= 0 || width <= 0 || height <= 0)
    ThrowInvalidArgument("MakeNoiseLightField: {}x{} views of {}x{}", rows, cols, width, height);
  const GridShape grid{rows, cols};
  std::mt19937 rng(seed);
  std::vector<DataCamera> cams;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      DataCamera cam;
      cam.image = Image(width, height, 3, PixelFormat::kU8, ColorEncoding::kSRGB);
      auto* p = cam.image.data<uint8_t>();
      for (size_t i = 0; i < cam.image.num_values(); ++i) p[i] = static_cast<uint8_t>(rng());
      cam.grid = GridIndex{r, c};
      cam.projection = ShiftOnlyProjection(r, c, grid, width, height);
      cams.push_back(std::move(cam));
    }
  return LightField(std::move(cams), grid);
}

}  // namespace drlf
