// SyntheticPoses: where the synthetic data cameras stand (synthetic.h, CameraLayout). The grid is
// the sample's; the posed layouts stand for what people capture today (FORMATS.md "Posed
// captures"): a rig placed by hand, a phone swept in an arc in front of a scene, a drone's
// survey passes. Offsets are uniform in the stated bounds, from std::mt19937(options.seed).

#include <cmath>
#include <random>

#include "drlf/math/rotation.h"
#include "drlf/synth/synthetic.h"
#include "drlf/util/error.h"

namespace drlf {
namespace {

// The rotation (world to camera) of a camera at `centre` looking at `target`, its image's x axis
// kept horizontal (perpendicular to the world's y, which points down).
Mat3 LookAt(const Vec3& centre, const Vec3& target) {
  const Vec3 forward = (target - centre).normalized();
  const Vec3 right = Vec3::UnitY().cross(forward).normalized();
  const Vec3 down = forward.cross(right);
  Mat3 cam_to_world;
  cam_to_world << right, down, forward;
  return cam_to_world.transpose();
}

class Jitter {
 public:
  explicit Jitter(uint32_t seed) : rng_(seed) {}
  double Uniform(double bound) { return bound * u_(rng_); }
  // A turn by up to `degrees` about a random axis.
  Mat3 Turn(double degrees) {
    const Vec3 axis = Vec3(u_(rng_), u_(rng_), u_(rng_)).normalized();
    return RotationFromVector(axis * Radians(Uniform(degrees)));
  }

 private:
  std::mt19937 rng_;
  std::uniform_real_distribution<double> u_{-1.0, 1.0};
};

}  // namespace

std::vector<SyntheticPose> SyntheticPoses(const SyntheticOptions& o) {
  if (o.rows <= 0 || o.cols <= 0)
    ThrowInvalidArgument("synthetic poses: grid must be positive, got {}x{}", o.rows, o.cols);
  Jitter jitter(o.seed);
  const SyntheticScene scene = SyntheticScene::Make(o.scene);
  // The middle of the scene's depth range in disparity (the harmonic mean of its bounds).
  const double middle = 2.0 / (1.0 / scene.min_depth() + 1.0 / scene.max_depth());
  std::vector<SyntheticPose> poses;
  for (int row = 0; row < o.rows; ++row)
    for (int k = 0; k < o.cols; ++k) {
      // Flight passes alternate direction; the others are row-major.
      const int col = o.layout == CameraLayout::kFlight && row % 2 ? o.cols - 1 - k : k;
      const Vec3 grid(col - 0.5 * (o.cols - 1), row - 0.5 * (o.rows - 1), 0.0);
      SyntheticPose p;
      switch (o.layout) {
        case CameraLayout::kGrid: p.centre = grid; break;
        case CameraLayout::kJittered:
          p.centre = grid + Vec3(jitter.Uniform(0.3), jitter.Uniform(0.3), jitter.Uniform(0.1));
          p.R = jitter.Turn(3.0).transpose();
          break;
        case CameraLayout::kHandheld: {
          // The grid's point (x, y) bent onto the sphere of radius `middle` about the target.
          const Vec3 target(0, 0, middle);
          const double r2 = grid.x() * grid.x() + grid.y() * grid.y();
          const double sag = middle - std::sqrt(std::max(0.0, middle * middle - r2));
          p.centre = Vec3(grid.x(), grid.y(), sag) +
                     Vec3(jitter.Uniform(0.25), jitter.Uniform(0.25), jitter.Uniform(0.25));
          p.R = jitter.Turn(2.0).transpose() * LookAt(p.centre, target);
          break;
        }
        case CameraLayout::kFlight: {
          p.centre = grid + Vec3(jitter.Uniform(0.2), jitter.Uniform(0.1), jitter.Uniform(0.15));
          const Mat3 heading = RotationFromVector(Vec3::UnitZ() * Radians(jitter.Uniform(4.0)));
          const Mat3 tilt = RotationFromVector(
              Vec3(Radians(jitter.Uniform(1.5)), Radians(jitter.Uniform(1.5)), 0.0));
          p.R = (tilt * heading).transpose();
          break;
        }
      }
      poses.push_back(p);
    }
  return poses;
}

}  // namespace drlf
