#include "drlf/synth/synthetic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <random>

#include <nlohmann/json.hpp>

#include "drlf/image/color.h"
#include "drlf/image/image_io.h"
#include "drlf/image/metrics.h"
#include "drlf/lightfield/lightfield_testing.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/synth/synth_testing.h"
#include "drlf/testing/testing.h"
#include "drlf/util/error.h"
#include "drlf/util/parallel.h"

namespace drlf {
namespace {

namespace fs = std::filesystem;

// Small sets: two rays a side unless a test asks for more.
SyntheticOptions Small(int rows, int cols, int width, int height, int supersample = 2) {
  return testing::SampleOptions(rows, cols, width, height, supersample);
}

using testing::IdAt;
using testing::Interior;

int Count(const Image& ids, int id) {
  int n = 0;
  for (int y = 0; y < ids.height(); ++y)
    for (int x = 0; x < ids.width(); ++x) n += IdAt(ids, x, y) == id;
  return n;
}

// Camera (row, col) of a grid of options' shape.
Vec3 GridCentre(const SyntheticOptions& o, int row, int col) {
  return Vec3(col - 0.5 * (o.cols - 1), row - 0.5 * (o.rows - 1), 0.0);
}

TEST(SyntheticScene, HasTheNamedObjectsWithDistinctIds) {
  const SyntheticScene scene = SyntheticScene::Default();
  std::map<int, std::string> by_id;
  for (const SceneObject& o : scene.objects()) {
    EXPECT_GT(o.id, 0) << o.name;
    EXPECT_TRUE(by_id.emplace(o.id, o.name).second) << "id " << o.id << " repeats";
    EXPECT_NEAR(o.normal.norm(), 1.0, 1e-12) << o.name;
  }
  for (const char* name : {"back wall", "middle panel", "tilted panel", "occluder", "box 1",
                           "box 2", "sphere 1", "sphere 2"})
    EXPECT_EQ(scene.Object(name).name, name);
  EXPECT_THROW(scene.Object("unicorn"), std::invalid_argument);

  EXPECT_EQ(scene.Object("back wall").point.z(), 110.0);
  EXPECT_EQ(scene.Object("back wall").normal, Vec3(0, 0, -1));
  EXPECT_EQ(scene.Object("middle panel").point.z(), 40.0);
  EXPECT_EQ(scene.Object("middle panel").normal, Vec3(0, 0, -1));
  // The tilted panel: normal rotated 45-55 degrees about y, spanning depths ~25 to 70.
  const SceneObject& tilted = scene.Object("tilted panel");
  EXPECT_NEAR(tilted.normal.y(), 0.0, 1e-12);
  const double tilt = Degrees(std::acos(-tilted.normal.z()));
  EXPECT_GE(tilt, 45.0);
  EXPECT_LE(tilt, 55.0 + 1e-9);
  const double dz = tilted.half_size.x() * std::abs(tilted.u_axis.z());
  EXPECT_NEAR(tilted.point.z() - dz, 25.0, 1e-9);
  EXPECT_NEAR(tilted.point.z() + dz, 70.0, 1e-9);
  const SceneObject& occ = scene.Object("occluder");
  EXPECT_GE(occ.point.z() - occ.half_size.z(), 14.0);
  EXPECT_LE(occ.point.z() + occ.half_size.z(), 16.0);
  for (const char* name : {"box 1", "box 2", "sphere 1", "sphere 2"}) {
    const SceneObject& o = scene.Object(name);
    EXPECT_GE(o.point.z(), 20.0) << name;
    EXPECT_LE(o.point.z(), 90.0) << name;
  }
  EXPECT_EQ(scene.Object("box 1").kind, SceneObject::Kind::kBox);
  EXPECT_EQ(scene.Object("sphere 2").kind, SceneObject::Kind::kSphere);
  EXPECT_DOUBLE_EQ(scene.min_depth(), 14.8);
  EXPECT_DOUBLE_EQ(scene.max_depth(), 110.0);

  // An empty scene misses everything, with the documented outputs.
  const SyntheticScene empty;
  Vec3f rgb;
  double lambda = 0;
  int id = -1;
  EXPECT_FALSE(empty.Trace({Vec3::Zero(), Vec3::UnitZ()}, &rgb, &lambda, &id));
  EXPECT_EQ(id, 0);
  EXPECT_TRUE(std::isinf(lambda));
  EXPECT_NEAR(LinearToSrgb(rgb.x()), 0.5f, 1e-6);
}

TEST(SyntheticScene, IntrinsicsFollowTheFieldOfView) {
  const SyntheticOptions o;
  const Mat3 K = SyntheticIntrinsics(o);
  EXPECT_NEAR(K(0, 0), 160.0 / std::tan(Radians(25.0)), 1e-9);
  EXPECT_NEAR(K(0, 0), 343.1, 0.1);
  EXPECT_EQ(K(1, 1), K(0, 0));
  EXPECT_EQ(K(0, 2), 159.5);
  EXPECT_EQ(K(1, 2), 119.5);
  const Projection P = SyntheticCamera(o, Vec3(2, -1, 0));
  EXPECT_LT((P.centre() - Vec3(2, -1, 0)).norm(), 1e-12);
  // A point at depth 40 straight ahead of the camera lands on the principal point.
  const Vec2 p = P.Project(Vec3(2, -1, 40)).value();
  EXPECT_NEAR(p.x(), 159.5, 1e-9);
  EXPECT_NEAR(p.y(), 119.5, 1e-9);
}

TEST(SyntheticScene, AnalyticRayCasts) {
  const SyntheticScene scene = SyntheticScene::Default();
  const SyntheticOptions o;
  Vec3f rgb;
  double lambda;
  int id;

  // The centre pixel ray of the camera at the origin hits the middle panel at depth 40.
  const Projection P = SyntheticCamera(o, Vec3::Zero());
  const Ray centre = P.RayThrough(159.5, 119.5);
  ASSERT_TRUE(scene.Trace(centre, &rgb, &lambda, &id));
  EXPECT_EQ(id, scene.Object("middle panel").id);
  EXPECT_NEAR(lambda, 40.0, 1e-9);  // RayThrough: lambda is depth
  EXPECT_TRUE(rgb.allFinite() && rgb.minCoeff() >= 0 && rgb.maxCoeff() <= 1);

  // From a camera straight in front of the post, the centre ray hits the post's front face.
  const SceneObject& occ = scene.Object("occluder");
  const Projection Q = SyntheticCamera(o, Vec3(occ.point.x(), 0, 0));
  ASSERT_TRUE(scene.Trace(Q.RayThrough(159.5, 119.5), &rgb, &lambda, &id));
  EXPECT_EQ(id, occ.id);
  EXPECT_NEAR(lambda, occ.point.z() - occ.half_size.z(), 1e-9);

  // A ray aimed at a point of the back wall (upper right, between sphere 1 and the view's edge)
  // ends there.
  const Vec3 on_wall(40, -35, 110);
  ASSERT_TRUE(scene.Trace({Vec3::Zero(), on_wall}, &rgb, &lambda, &id));
  EXPECT_EQ(id, scene.Object("back wall").id);
  EXPECT_NEAR(lambda, 1.0, 1e-12);
  EXPECT_NEAR((lambda * on_wall).z(), 110.0, 1e-9);
  // Aimed from another origin with an unnormalised direction: the same point.
  const Vec3 o2(3, 2, 0);
  ASSERT_TRUE(scene.Trace({o2, 7.0 * (on_wall - o2)}, &rgb, &lambda, &id));
  EXPECT_NEAR(lambda, 1.0 / 7.0, 1e-12);

  // Only hits in front of the origin count: a ray starting behind the wall, looking away, misses.
  EXPECT_FALSE(scene.Trace({Vec3(0, 0, 120), Vec3::UnitZ()}, &rgb, &lambda, &id));
  // Looking back from behind the wall, it hits the wall at distance 10.
  ASSERT_TRUE(scene.Trace({Vec3(0, 0, 120), -Vec3::UnitZ()}, &rgb, &lambda, &id));
  EXPECT_EQ(id, scene.Object("back wall").id);
  EXPECT_NEAR(lambda, 10.0, 1e-9);

  // A box's faces: a ray along -y from below box 2 enters through its bottom face.
  const SceneObject& b2 = scene.Object("box 2");
  ASSERT_TRUE(scene.Trace({b2.point + Vec3(0, 10, 0), -Vec3::UnitY()}, &rgb, &lambda, &id));
  EXPECT_EQ(id, b2.id);
  EXPECT_NEAR(lambda, 10.0 - b2.half_size.y(), 1e-9);
  // From inside box 2, the ray leaves through a face.
  ASSERT_TRUE(scene.Trace({b2.point, Vec3::UnitX()}, &rgb, &lambda, &id));
  EXPECT_EQ(id, b2.id);
  EXPECT_NEAR(lambda, b2.half_size.x(), 1e-9);
}

TEST(SyntheticScene, SphereHitsLieOnTheSphere) {
  const SyntheticScene scene = SyntheticScene::Default();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const char* name : {"sphere 1", "sphere 2"}) {
    const SceneObject& s = scene.Object(name);
    int hits = 0;
    for (int i = 0; i < 400; ++i) {
      // From a random point of the camera plane towards a random point of the sphere's box.
      const Vec3 o(8 * u(rng), 8 * u(rng), 0);
      const Vec3 target = s.point + 1.2 * s.radius * Vec3(u(rng), u(rng), u(rng));
      const Ray ray{o, target - o};
      Vec3f rgb;
      double lambda;
      int id;
      if (!scene.Trace(ray, &rgb, &lambda, &id) || id != s.id) continue;
      ++hits;
      const Vec3 p = ray.At(lambda);
      EXPECT_NEAR((p - s.point).norm(), s.radius, 1e-9 * s.radius) << name;
      // The near side: the ray arrives against the outward normal.
      EXPECT_LT((p - s.point).dot(ray.d), 0.0) << name;
    }
    EXPECT_GT(hits, 40) << name;
  }
}

TEST(SyntheticScene, DepthAndIdsAreThoseOfThePixelCentreRay) {
  const SyntheticScene scene = SyntheticScene::Default();
  const SyntheticOptions o = Small(1, 1, 80, 60);
  const Projection P = SyntheticCamera(o, Vec3(1.5, -0.5, 0));
  Image depth, ids;
  const Image rgb = scene.RenderView(P, o.width, o.height, 2, &depth, &ids);
  ASSERT_EQ(depth.width(), 80);
  ASSERT_EQ(ids.channels(), 1);
  const int wall = scene.Object("back wall").id;
  int wall_pixels = 0;
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) {
      Vec3f c;
      double lambda;
      int id;
      ASSERT_TRUE(scene.Trace(P.RayThrough(x, y), &c, &lambda, &id)) << "the wall fills the view";
      ASSERT_EQ(IdAt(ids, x, y), id) << x << "," << y;
      ASSERT_NEAR(depth.at(x, y, 0), lambda, 1e-4 * lambda) << x << "," << y;
      if (id == wall) {
        ++wall_pixels;
        ASSERT_NEAR(depth.at(x, y, 0), 110.0, 1e-4);
      }
      for (int ch = 0; ch < 3; ++ch) ASSERT_TRUE(rgb.at(x, y, ch) >= 0 && rgb.at(x, y, ch) <= 1);
    }
  EXPECT_GT(wall_pixels, 300);
  EXPECT_THROW(scene.RenderView(P, 0, 10, 1), std::invalid_argument);
  EXPECT_THROW(scene.RenderView(P, 10, 10, 0), std::invalid_argument);
}

TEST(SyntheticScene, IdMapsOfTwoViewsAgreeOnTheMiddlePanel) {
  const SyntheticScene scene = SyntheticScene::Default();
  const SyntheticOptions o = Small(4, 4, 160, 120);
  const Projection A = SyntheticCamera(o, GridCentre(o, 0, 0));
  const Projection B = SyntheticCamera(o, GridCentre(o, 3, 3));
  Image depth_a, ids_a, depth_b, ids_b;
  scene.RenderView(A, o.width, o.height, 1, &depth_a, &ids_a);
  scene.RenderView(B, o.width, o.height, 1, &depth_b, &ids_b);
  const SceneObject& panel = scene.Object("middle panel");
  auto visible = [&](const Projection& P, const Vec3& p) {
    Vec3f rgb;
    double lambda;
    int id;
    return scene.Trace({P.centre(), p - P.centre()}, &rgb, &lambda, &id) && id == panel.id &&
           std::abs(lambda - 1.0) < 1e-9;
  };
  int compared = 0, hidden = 0;
  for (int j = 0; j <= 24; ++j)
    for (int i = 0; i <= 32; ++i) {
      const double u = (i / 32.0 * 2 - 1) * 0.95 * panel.half_size.x();
      const double v = (j / 24.0 * 2 - 1) * 0.95 * panel.half_size.y();
      const Vec3 p = panel.point + u * panel.u_axis + v * panel.v_axis;
      if (!visible(A, p) || !visible(B, p)) {
        ++hidden;
        continue;
      }
      const Vec2 pa = A.Project(p).value(), pb = B.Project(p).value();
      const int xa = static_cast<int>(std::lround(pa.x())),
                ya = static_cast<int>(std::lround(pa.y()));
      const int xb = static_cast<int>(std::lround(pb.x())),
                yb = static_cast<int>(std::lround(pb.y()));
      // Away from silhouettes the pixel centre ray sees the same surface as the exact point.
      if (!Interior(ids_a, xa, ya, IdAt(ids_a, xa, ya)) ||
          !Interior(ids_b, xb, yb, IdAt(ids_b, xb, yb)))
        continue;
      ++compared;
      EXPECT_EQ(IdAt(ids_a, xa, ya), IdAt(ids_b, xb, yb)) << "point " << p.transpose();
      EXPECT_EQ(IdAt(ids_a, xa, ya), panel.id);
      EXPECT_NEAR(depth_a.at(xa, ya, 0), 40.0, 1e-4);
      EXPECT_NEAR(depth_b.at(xb, yb, 0), 40.0, 1e-4);
    }
  EXPECT_GT(compared, 300);
  EXPECT_GT(hidden, 20) << "the occluder should hide part of the panel from one of the views";
}

// The centre view (7, 7) of the default 16x16 set, at the pixel centres.
struct CentreView {
  SyntheticScene scene = SyntheticScene::Default();
  SyntheticOptions options = Small(16, 16, 320, 240, 1);
  Projection camera = SyntheticCamera(options, GridCentre(options, 7, 7));
  Image depth, ids;
  CentreView() { scene.RenderView(camera, options.width, options.height, 1, &depth, &ids); }
};

TEST(SyntheticScene, EveryObjectIsVisibleInTheCentreView) {
  const CentreView v;
  const int w = v.options.width, h = v.options.height;
  EXPECT_EQ(Count(v.ids, 0), 0) << "the back wall should fill the background";
  for (const SceneObject& o : v.scene.objects()) {
    int interior = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) interior += Interior(v.ids, x, y, o.id, 2);
    EXPECT_GT(interior, 800) << o.name << " should be clearly visible";
  }
  const double total = static_cast<double>(w) * h;
  const double occluder = Count(v.ids, v.scene.Object("occluder").id) / total;
  EXPECT_GT(occluder, 0.04);
  EXPECT_LT(occluder, 0.10);
  // The middle panel spans about 40-50% of the width along the centre row.
  int panel_row = 0;
  for (int x = 0; x < w; ++x) {
    const int id = IdAt(v.ids, x, h / 2);
    panel_row += id == v.scene.Object("middle panel").id || id == v.scene.Object("occluder").id;
  }
  EXPECT_GT(panel_row, 0.38 * w);
  EXPECT_LT(panel_row, 0.55 * w);
}

TEST(SyntheticScene, OccluderStandsInFrontOfTheMiddlePanel) {
  const CentreView v;
  const int occ = v.scene.Object("occluder").id, panel = v.scene.Object("middle panel").id;
  int rows_checked = 0;
  for (int y = 0; y < v.options.height; ++y) {
    // The post's run of pixels on this row, flanked by the panel on both sides.
    int x0 = -1, x1 = -1;
    for (int x = 0; x < v.options.width; ++x)
      if (IdAt(v.ids, x, y) == occ) {
        if (x0 < 0) x0 = x;
        x1 = x;
      }
    if (x0 < 2 || IdAt(v.ids, x0 - 2, y) != panel || IdAt(v.ids, x1 + 2, y) != panel) continue;
    ++rows_checked;
    EXPECT_LT(v.depth.at(x0, y, 0), 16.0);
    EXPECT_NEAR(v.depth.at(x0 - 2, y, 0), 40.0, 1e-4);
    EXPECT_GT(x1 - x0 + 1, 12) << "post width in pixels";
  }
  EXPECT_GT(rows_checked, 80) << "the post should cross the panel from top to bottom";
}

TEST(SyntheticScene, TiltedPanelIsUnhiddenAndItsDepthVaries) {
  const CentreView v;
  const SceneObject& t = v.scene.Object("tilted panel");
  // Every pixel whose ray meets the tilted rectangle sees it: nothing stands in front.
  const HPlane plane = HPlane::FromPointNormal(t.point, t.normal);
  int on_panel = 0;
  double zmin = 1e9, zmax = -1e9;
  for (int y = 0; y < v.options.height; ++y)
    for (int x = 0; x < v.options.width; ++x) {
      const Ray r = v.camera.RayThrough(x, y);
      const double lambda = plane.Lambda(r);
      const Vec3 q = r.At(lambda) - t.point;
      if (!(lambda > 0) || std::abs(q.dot(t.u_axis)) > t.half_size.x() - 1e-6 ||
          std::abs(q.dot(t.v_axis)) > t.half_size.y() - 1e-6)
        continue;
      ++on_panel;
      EXPECT_EQ(IdAt(v.ids, x, y), t.id) << x << "," << y;
      zmin = std::min(zmin, static_cast<double>(v.depth.at(x, y, 0)));
      zmax = std::max(zmax, static_cast<double>(v.depth.at(x, y, 0)));
    }
  EXPECT_GT(on_panel, 10000);
  EXPECT_LT(zmin, 27.0);
  EXPECT_GT(zmax, 50.0);
  // On the left third of the view, depth grows towards the left edge along a row.
  const int y = v.options.height / 2;
  EXPECT_EQ(IdAt(v.ids, 2, y), t.id);
  EXPECT_EQ(IdAt(v.ids, 80, y), t.id);
  EXPECT_GT(v.depth.at(2, y, 0), v.depth.at(80, y, 0) + 20.0);
}

TEST(SyntheticLightField, IsDeterministicAndIndependentOfThreadCount) {
  const SyntheticOptions o = Small(4, 4, 80, 60, 3);
  const SyntheticLightField many = MakeSyntheticLightField(o);
  SyntheticLightField one;
  {
    ThreadLimit limit(1);
    one = MakeSyntheticLightField(o);
  }
  const SyntheticLightField again = MakeSyntheticLightField(o);
  ASSERT_EQ(many.lf.size(), 16u);
  ASSERT_EQ(one.lf.size(), 16u);
  for (size_t i = 0; i < many.lf.size(); ++i) {
    for (const SyntheticLightField* other :
         {static_cast<const SyntheticLightField*>(&one), &again}) {
      const Image& a = many.lf.camera(i).image;
      const Image& b = other->lf.camera(i).image;
      ASSERT_EQ(a.size_bytes(), b.size_bytes());
      EXPECT_EQ(std::memcmp(a.raw(), b.raw(), a.size_bytes()), 0) << "view " << i;
      EXPECT_EQ(std::memcmp(many.depth[i].raw(), other->depth[i].raw(), many.depth[i].size_bytes()),
                0);
      EXPECT_EQ(std::memcmp(many.ids[i].raw(), other->ids[i].raw(), many.ids[i].size_bytes()), 0);
    }
  }
}

TEST(SyntheticLightField, BuildsTheDocumentedLightField) {
  const SyntheticOptions o = Small(3, 4, 64, 48, 2);
  const SyntheticLightField s = MakeSyntheticLightField(o);
  const LightField& lf = s.lf;
  ASSERT_EQ(lf.size(), 12u);
  ASSERT_TRUE(lf.grid().has_value());
  EXPECT_EQ(lf.grid()->rows, 3);
  EXPECT_EQ(lf.grid()->cols, 4);
  EXPECT_EQ(lf.source_format(), "synthetic");
  EXPECT_TRUE(lf.calibrated());
  ASSERT_TRUE(lf.depth_range.has_value());
  EXPECT_DOUBLE_EQ(lf.depth_range->first, 14.8);
  EXPECT_DOUBLE_EQ(lf.depth_range->second, 110.0);
  EXPECT_EQ(lf.width(), 64);
  EXPECT_EQ(lf.height(), 48);
  // Unit camera spacing: disparity f_px / z.
  EXPECT_NEAR(lf.disparity_model().DisparityFromInverseDistance(1.0 / 40),
              32.0 / std::tan(Radians(25)) / 40, 1e-6);
  EXPECT_EQ(s.depth.size(), 12u);
  EXPECT_EQ(s.ids.size(), 12u);
  for (size_t i = 0; i < lf.size(); ++i) {
    const DataCamera& c = lf.camera(i);
    ASSERT_TRUE(c.grid.has_value());
    EXPECT_EQ(static_cast<size_t>(lf.CameraAt(c.grid->row, c.grid->col)), i);
    EXPECT_EQ(c.name, fmt::format("synth {:02d}_{:02d}", c.grid->row, c.grid->col));
    EXPECT_LT((c.centre() - GridCentre(o, c.grid->row, c.grid->col)).norm(), 1e-12);
    EXPECT_NEAR(c.st.x(), c.grid->col - 1.5, 1e-9);
    EXPECT_NEAR(c.st.y(), c.grid->row - 1.0, 1e-9);
    EXPECT_EQ(c.image.format(), PixelFormat::kU8);
    EXPECT_EQ(c.image.encoding(), ColorEncoding::kSRGB);
    EXPECT_EQ(c.image.channels(), 3);
  }
  // The stored codes are EncodeToCode of the linear render.
  const DataCamera& c = lf.camera(5);
  const Image linear = s.scene.RenderView(c.projection, o.width, o.height, o.supersample);
  int mismatches = 0;
  for (size_t k = 0; k < linear.num_values(); ++k)
    mismatches += c.image.data<uint8_t>()[k] !=
                  EncodeToCode(linear.data<float>()[k], ColorEncoding::kSRGB, 255);
  EXPECT_EQ(mismatches, 0);

  SyntheticOptions bad = o;
  bad.rows = 0;
  EXPECT_THROW(MakeSyntheticLightField(bad), std::invalid_argument);
  bad = o;
  bad.fov_deg = 180;
  EXPECT_THROW(MakeSyntheticLightField(bad), std::invalid_argument);
  bad = o;
  bad.supersample = 0;
  EXPECT_THROW(MakeSyntheticLightField(bad), std::invalid_argument);
}

// Mean absolute differences, per object interior, between a view rendered with the principal
// point moved by half a pixel (in x, then in y) and (a) the original view, (b) its bilinear
// resampling; in linear light, on the [0, 1] range.
TEST(SyntheticScene, TexturesAreBandLimited) {
  const SyntheticScene scene = SyntheticScene::Default();
  const SyntheticOptions o;
  const Vec3 centre = GridCentre(o, 7, 7);
  Image ids_a;
  const Image a =
      scene.RenderView(SyntheticCamera(o, centre), o.width, o.height, 3, nullptr, &ids_a);
  for (int axis = 0; axis < 2; ++axis) {
    Mat3 K = SyntheticIntrinsics(o);
    K(axis, 2) += 0.5;  // B(x) sees what A sees half a pixel before x along axis
    Image ids_b;
    const Image b = scene.RenderView(Projection::FromKRt(K, Mat3::Identity(), -centre), o.width,
                                     o.height, 3, nullptr, &ids_b);
    const int sx = axis == 0, sy = axis == 1;
    for (const SceneObject& obj : scene.objects()) {
      double raw = 0, bilinear = 0;
      int n = 0;
      for (int y = 2; y < o.height - 2; ++y)
        for (int x = 2; x < o.width - 2; ++x) {
          if (!Interior(ids_a, x, y, obj.id, 2) || !Interior(ids_b, x, y, obj.id, 2)) continue;
          for (int ch = 0; ch < 3; ++ch) {
            const double vb = b.at(x, y, ch);
            raw += std::abs(vb - a.at(x, y, ch));
            bilinear += std::abs(vb - 0.5 * (a.at(x - sx, y - sy, ch) + a.at(x, y, ch)));
          }
          ++n;
        }
      ASSERT_GT(n, 500) << obj.name;
      raw /= 3.0 * n;
      bilinear /= 3.0 * n;
      std::printf(
          "%-13s half-pixel shift in %c: mean |diff| %.4f, after bilinear resampling %.5f\n",
          obj.name.c_str(), "xy"[axis], raw, bilinear);
      // The middle panel carries the finest texture by design (about 6-7 px waves), so that a
      // refocus 15% off its depth is clearly worse (RefocusAtThePanelDepth... below).
      const bool finest = obj.name == "middle panel";
      EXPECT_LT(raw, finest ? 0.021 : 0.01) << obj.name;
      EXPECT_LT(bilinear, finest ? 0.005 : 0.001) << obj.name;
      EXPECT_GT(raw, 3 * bilinear) << obj.name << ": textured, not flat";
    }
  }
}

// The renderer's tests (render/render_test.cc) use a 7x7 set of 320x240 views of the default
// scene. The tests below check that the scene supports them, with a minimal refocus of their
// own: bilinear samples of the neighbouring views at a focal plane, weighted by an aperture.
const SyntheticLightField& Sample7x7() { return testing::FullSizeSample(); }

// Pixels of view `view` that see object `id` away from its silhouette and that every camera
// within `radius` grid steps also sees there, unoccluded (the mask render_test.cc uses).
using testing::VisibleMask;

size_t CountMask(const std::vector<uint8_t>& m) { return std::count(m.begin(), m.end(), 1); }

// View `view` rebuilt from the cameras within `radius` grid steps, each sampled bilinearly where
// the pixel's ray meets the focal plane and weighted by aperture(d_col, d_row); weights are
// renormalised per pixel. With exclude_self the view's own camera is left out.
template <typename Aperture>
Image Refocus(const LightField& lf, int view, const HPlane& focal, int radius, Aperture aperture,
              bool exclude_self) {
  const Projection& P = lf.camera(view).projection;
  const GridIndex g = *lf.camera(view).grid;
  Image out = MakeRgbImage(lf.width(), lf.height());
  ParallelFor(0, lf.height(), [&](int64_t y) {
    for (int x = 0; x < lf.width(); ++x) {
      const Ray ray = P.RayThrough(x, static_cast<double>(y));
      const Vec3 p = ray.At(focal.Lambda(ray));
      Vec3f sum = Vec3f::Zero();
      double weight = 0;
      for (int dr = -radius; dr <= radius; ++dr)
        for (int dc = -radius; dc <= radius; ++dc) {
          const int cam = lf.CameraAt(g.row + dr, g.col + dc);
          const double wt = aperture(dc, dr);
          if (cam < 0 || wt <= 0 || (exclude_self && dr == 0 && dc == 0)) continue;
          const Vec2 q = lf.camera(cam).projection.Project(p).value();
          Vec3f rgb;
          if (!lf.camera(cam).image.Bilerp(q.x(), q.y(), &rgb)) continue;
          sum += static_cast<float>(wt) * rgb;
          weight += wt;
        }
      if (weight > 0) sum /= static_cast<float>(weight);
      for (int ch = 0; ch < 3; ++ch) out.at(x, static_cast<int>(y), ch) = sum[ch];
    }
  });
  return out;
}

// Separable tent of support width `width` grid steps (width 2: bilinear between cameras).
auto Tent(double width) {
  return [width](int dc, int dr) {
    return std::max(0.0, 1 - 2.0 * std::abs(dc) / width) *
           std::max(0.0, 1 - 2.0 * std::abs(dr) / width);
  };
}

HPlane FrontoParallel(double z) { return HPlane::FromPointNormal(Vec3(0, 0, z), Vec3(0, 0, -1)); }

// Held-out view (3, 4) rebuilt from its 8 neighbours (tent of width 4) on a plane through the
// middle panel: at the panel's depth bilinear resampling reproduces it to better than 40 dB;
// 15% off (about 1.1 px of disparity per camera step) it is clearly worse.
TEST(SyntheticLightField, RefocusAtThePanelDepthReproducesAHeldOutView) {
  const SyntheticLightField& s = Sample7x7();
  const LightField& lf = s.lf;
  const auto [held, panel, mask] = testing::SeeObject(s, 3, 4, "middle panel", 2);
  ASSERT_GT(CountMask(mask), 8000u) << "the middle panel should be widely visible";
  const Image& truth = lf.camera(held).image;
  const double z = panel.point.z();
  const double right = Psnr(Refocus(lf, held, FrontoParallel(z), 1, Tent(4), true), truth, &mask);
  const double wrong =
      Psnr(Refocus(lf, held, FrontoParallel(1.15 * z), 1, Tent(4), true), truth, &mask);
  std::printf(
      "held-out view (3,4), %zu panel pixels: %.2f dB at the panel's depth, %.2f dB at 1.15x\n",
      CountMask(mask), right, wrong);
  EXPECT_GE(right, 42.0);
  EXPECT_LT(wrong, 32.0);
}

// A focal plane through the tilted panel beats every fronto-parallel plane on it (tent of
// width 6: a shallow depth of field).
TEST(SyntheticLightField, TiltedFocalPlaneBeatsFrontoParallelPlanes) {
  const SyntheticLightField& s = Sample7x7();
  const LightField& lf = s.lf;
  const auto [view, tilted, mask] = testing::SeeObject(s, 4, 4, "tilted panel", 2);
  ASSERT_GT(CountMask(mask), 2000u);
  const Image& truth = lf.camera(view).image;
  const double on_panel = Psnr(
      Refocus(lf, view, HPlane::FromPointNormal(tilted.point, tilted.normal), 2, Tent(6), false),
      truth, &mask);
  double best = 0, best_z = 0;
  for (int i = 0; i <= 12; ++i) {
    const double z = 1.0 / (1.0 / 20 + (1.0 / 80 - 1.0 / 20) * i / 12.0);
    const double p = Psnr(Refocus(lf, view, FrontoParallel(z), 2, Tent(6), false), truth, &mask);
    if (p > best) {
      best = p;
      best_z = z;
    }
  }
  std::printf("tilted panel: tilted focal plane %.2f dB, best parallel plane (z=%.1f) %.2f dB\n",
              on_panel, best_z, best);
  EXPECT_GT(on_panel, 40.0);
  EXPECT_GT(on_panel, best + 6.0);
}

// Behind the occluder, a wide aperture focused on the middle panel sees the panel; a narrow one
// sees the post.
TEST(SyntheticLightField, WideApertureSeesThroughTheOccluder) {
  const SyntheticLightField& s = Sample7x7();
  const LightField& lf = s.lf;
  const int view = lf.CameraAt(4, 4);
  const int occ = s.scene.Object("occluder").id, panel = s.scene.Object("middle panel").id;
  // What the pixels that see the post would see without it: traced on from just past it.
  const auto [mask, behind] = testing::LookBehind(s, view, occ, panel);
  ASSERT_GT(CountMask(mask), 1000u);
  const HPlane focal = FrontoParallel(s.scene.Object("middle panel").point.z());
  const double narrow = Psnr(Refocus(lf, view, focal, 0, Tent(2), false), behind, &mask);
  const auto disc = [](int dc, int dr) { return dc * dc + dr * dr < 16 ? 1.0 : 0.0; };
  const double wide = Psnr(Refocus(lf, view, focal, 4, disc, false), behind, &mask);
  std::printf("behind the occluder: narrow aperture %.2f dB, wide aperture %.2f dB\n", narrow,
              wide);
  EXPECT_LT(narrow, 15.0);
  EXPECT_GT(wide, narrow + 6.0);
}

// The back wall shows widely in the corner views too (render_test.cc measures vignetting there).
TEST(SyntheticLightField, BackWallIsWidelyVisibleFromTheCorners) {
  const SyntheticLightField& s = Sample7x7();
  const int wall = s.scene.Object("back wall").id;
  for (const auto& [row, col] : {std::pair{0, 0}, {0, 6}, {6, 0}, {6, 6}}) {
    const int view = s.lf.CameraAt(row, col);
    EXPECT_GT(CountMask(VisibleMask(s, view, wall, 0)), 4000u) << row << "," << col;
  }
}

TEST(SyntheticLightField, WriteThenLoadReproducesThePixels) {
  const SyntheticLightField s = MakeSyntheticLightField(Small(2, 3, 40, 30, 2));
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "synth";
  WriteSyntheticLightField(s, dir);
  EXPECT_TRUE(fs::is_regular_file(dir / "lightfield.json"));
  EXPECT_TRUE(fs::is_regular_file(dir / "scene.json"));
  EXPECT_TRUE(fs::is_regular_file(dir / "depth" / "depth_01_02.pfm"));
  // Nothing but the folder itself is left beside it.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(tmp.path())) ++entries;
  EXPECT_EQ(entries, 1);
  const LightField back = LoadManifest(dir / "lightfield.json", testing::Quiet());
  ASSERT_EQ(back.size(), s.lf.size());
  ASSERT_TRUE(back.grid().has_value());
  EXPECT_EQ(back.grid()->rows, 2);
  EXPECT_EQ(back.grid()->cols, 3);
  for (size_t i = 0; i < back.size(); ++i) {
    const DataCamera& a = s.lf.camera(i);
    const DataCamera& b = back.camera(back.CameraAt(a.grid->row, a.grid->col));
    ASSERT_EQ(b.image.format(), PixelFormat::kU8);
    ASSERT_EQ(b.image.size_bytes(), a.image.size_bytes());
    EXPECT_EQ(std::memcmp(a.image.raw(), b.image.raw(), a.image.size_bytes()), 0) << i;
    EXPECT_LT((a.pixel_from_world() - b.pixel_from_world()).norm(), 1e-9);
    const Image d =
        ReadImage(dir / "depth" / fmt::format("depth_{:02d}_{:02d}.pfm", a.grid->row, a.grid->col),
                  ReadOptions{std::nullopt, false});
    ASSERT_EQ(d.channels(), 1);
    ASSERT_EQ(d.width(), 40);
    for (int y = 0; y < 30; ++y)
      for (int x = 0; x < 40; ++x)
        ASSERT_EQ(d.at(x, y, 0), s.depth[i].at(x, y, 0)) << x << "," << y;
  }
  ASSERT_TRUE(back.depth_range.has_value());
  EXPECT_DOUBLE_EQ(back.depth_range->second, 110.0);

  std::ifstream in(dir / "scene.json");
  const nlohmann::json scene = nlohmann::json::parse(in);
  ASSERT_EQ(scene["objects"].size(), s.scene.objects().size());
  for (const nlohmann::json& o : scene["objects"]) {
    const SceneObject& ref = s.scene.Object(o["name"].get<std::string>());
    EXPECT_EQ(o["id"].get<int>(), ref.id);
    EXPECT_EQ(o["kind"].get<std::string>(), ToString(ref.kind));
    EXPECT_DOUBLE_EQ(o["point"][2].get<double>(), ref.point.z());
    EXPECT_DOUBLE_EQ(o["normal"][0].get<double>(), ref.normal.x());
  }

  // An existing set is only replaced with overwrite; other folders never.
  EXPECT_THROW(WriteSyntheticLightField(s, dir), InputError);
  WriteSyntheticLightField(s, dir, /*overwrite=*/true);
  EXPECT_TRUE(fs::is_regular_file(dir / "scene.json"));
  const fs::path other = tmp.path() / "photos";
  fs::create_directories(other);
  std::ofstream(other / "keep.txt") << "mine";
  EXPECT_THROW(WriteSyntheticLightField(s, other, true), InputError);
  EXPECT_TRUE(fs::exists(other / "keep.txt"));
  entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(tmp.path())) ++entries;
  EXPECT_EQ(entries, 2);
}

}  // namespace
}  // namespace drlf
