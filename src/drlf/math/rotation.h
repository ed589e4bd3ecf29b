#pragma once
// Rotations as axis-angle vectors and their interpolation (radians throughout).

#include "drlf/math/math.h"

namespace drlf {

// Axis-angle vector of a rotation matrix: the unit axis times the angle in [0, pi] (radians);
// zero for the identity.
Vec3 RotationVector(const Mat3& R);

// Rotation matrix of an axis-angle vector (radians): the identity for a vector shorter than 1e-15.
Mat3 RotationFromVector(const Vec3& w);

// The rotation a fraction f of the way from a to b along the shorter arc (slerp of unit
// quaternions: f = 0 gives a, f = 1 gives b). a and b may be reflections of the same handedness
// (det -1): the reflection is split off as a flip of the z axis, so the result is one too.
Mat3 SlerpRotation(const Mat3& a, const Mat3& b, double f);

}  // namespace drlf
