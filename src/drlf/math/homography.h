#pragma once
// The homography a plane induces between two views (Hartley and Zisserman, Sec. 13.1): the one
// place drlf derives it. Rendering warps data cameras into the desired view through the focal
// plane with it (thesis Section 7.3), and the plane sweep of the analysis layer warps voting
// cameras into the reference camera.

#include "drlf/math/math.h"
#include "drlf/math/projection.h"

namespace drlf {

// H maps homogeneous pixels p of `from` to homogeneous points H p = to_from_world X p, where
// X = from.world_from_pixel(plane) back-projects p onto the plane: the image in `to` of the point
// where from's ray through p meets the plane. to_from_world is any 3x4 map of homogeneous world
// points (a camera's pixel_from_world, a camera surface's homogeneous st_from_world). Exact and
// closed form for every plane, the plane at infinity and planes behind either camera included;
// defined up to scale (the sign of H p's third component is not a side of the camera). H is zero
// when the plane passes through from's centre.
inline Mat3 PlaneInducedHomography(const Mat34& to_from_world, const Projection& from,
                                   const HPlane& plane) {
  return to_from_world * from.world_from_pixel(plane);
}

// The homography from pixels of camera `from` to pixels of camera `to` through the plane; a
// multiple of the identity when to and from are the same camera.
inline Mat3 PlaneInducedHomography(const Projection& to, const Projection& from,
                                   const HPlane& plane) {
  return PlaneInducedHomography(to.pixel_from_world(), from, plane);
}

}  // namespace drlf
