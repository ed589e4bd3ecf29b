#pragma once
// "Look inside" for drlf-view (docs/viewer.md): for one desired ray, its radiance image on the
// focal surface (Section 4.3, Fig. 4-12) and the epipolar plane image of the camera row it is
// nearest (Ch. 5), raw and sheared by the focus at the ray's focal point. Library calls only
// (RadianceAt, ExtractEpi, ReparameterizeEpi); no window.

#include <optional>
#include <string>
#include <vector>

#include "drlf/analysis/radiance.h"
#include "drlf/focal/focal_surface.h"
#include "drlf/lightfield/lightfield.h"
#include "drlf/rayspace/epi.h"
#include "drlf/render/desired_camera.h"

namespace drlf::viewer {

struct LookInside {
  bool valid = false;  // the radiance image was made
  std::string error;   // why not
  RadianceImage radiance;
  int cameras_seen = 0;  // cameras that see the focal point
  bool epi_valid = false;
  Epi epi, sheared;
  int epi_camera = -1;       // the row's camera nearest near_st
  double epi_u = 0;          // where the focal point lies in its image (column)
  double epi_disparity = 0;  // the shear: the focus at the focal point
};

// The ray through pixel (x, y) of camera on focal: its radiance image (cameras in excluded left
// out), and the s-u EPI of the grid row of the data camera nearest near_st (on C) at the image
// row where that camera sees the ray's focal point, sheared by disparity (nullopt: the disparity
// of the plane parallel to C through the focal point). Light fields without a grid, and pixels
// outside the camera, give valid = false with an error.
LookInside ComputeLookInside(const LightField& lf, const DesiredCamera& camera,
                             const FocalSurface& focal, double x, double y,
                             const std::vector<uint8_t>& excluded, const Vec2& near_st,
                             std::optional<double> disparity);

}  // namespace drlf::viewer
