#pragma once
// drlf-view's windows over the frame, each with the state it draws (ImGui; the window's GL
// context current): the score view (panel_scores.cc), look inside (panel_look_inside.cc), the
// camera-surface inset (panel_inset.cc) and the help (panel_help.cc). The main panel is
// App::DrawMainPanel (panel_main.cc).

#include <epoxy/gl.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "drlf/analysis/multifocal.h"
#include "drlf/aperture/aperture.h"
#include "layout.h"
#include "look_inside.h"
#include "view_model.h"

namespace drlf::viewer {

// The score view (Fig. 4-10, 4-13): a plane set's score textures (white: likely), and the best
// plane per pixel.
class ScoreView {
 public:
  // Makes the textures of a new set (none for nullptr).
  void Update(std::shared_ptr<const ScoredPlaneSet> scores);
  // The window, at first at the top right of the frame, kept off its centre (layout.h).
  void Draw(const UiRect& frame);
  void Release();

  std::shared_ptr<const ScoredPlaneSet> scores;  // the set shown
  bool show = true;

 private:
  std::vector<GLuint> textures_;  // one per plane, then the best-plane map
  int w_ = 0, h_ = 0;
  int plane_ = -1;  // shown: a plane, or -1 for the best plane per pixel
};

// Look inside (I): the ray under the cursor. Its radiance image and colour cube (Fig. 4-12), and
// the EPI of the row of cameras nearest the desired camera at the image row where the ray's
// focal point lies in the row's nearest camera, raw and sheared by the focus there (Ch. 5).
class LookInsideView {
 public:
  // The pictures of the ray under the cursor for the exact frame on screen (focal: its focal
  // surface), when the frame or the cursor moved.
  void Update(const ViewModel& model, const FocalSurface& focal);
  // I: on or off (the pictures are made again for the next exact frame).
  void Toggle() {
    on = !on;
    gen_ = 0;
  }
  // The window, at first at the bottom right of the frame, kept off the looked-at pixel and the
  // frame's centre (layout.h); and the looked-at pixel's marker (the frame from column frame_x).
  void Draw(const UiRect& frame);
  void DrawMarker(float frame_x) const;
  void Release();

  bool on = false;
  double hover_x = -1, hover_y = -1;  // the cursor
  double x = -1, y = -1;              // the pixel the pictures are of
  LookInside look;

 private:
  uint64_t gen_ = 0;                   // the frame the pictures are of
  GLuint textures_[4] = {0, 0, 0, 0};  // radiance cells, colour cube, EPI, sheared EPI
  int sizes_[4][2] = {};
};

// The camera surface (Fig. 4-1) with the cameras the aperture uses (K).
class ApertureInset {
 public:
  struct Camera {
    int index = 0;
    double weight = 0;  // normalised as the render normalises (raw or renormalised)
  };
  // The cameras the aperture uses for the inset's ray (the look-inside ray, else the frame's
  // central pixel) and where that ray crosses C; false when it does not cross C.
  bool Cameras(const ViewModel& model, const LookInsideView& look, Vec2* st0,
               std::vector<Camera>* cameras) const;
  // The window, at first at the bottom left of the frame, kept off the frame's centre and the
  // inset's pixel (layout.h).
  void Draw(const ViewModel& model, const LookInsideView& look, const UiRect& frame);

  bool show = false;

 private:
  // The view's aperture filter, resolved once per frame generation (an image aperture is read
  // from its file only when the view changes).
  const Aperture& InsetAperture(const ViewModel& model) const;
  mutable uint64_t aperture_gen_ = 0;
  mutable Aperture aperture_;
};

// The help window (F1): the key map's lines, opaque, centred in a fb_w x fb_h window; *open is
// cleared when it is closed.
void DrawHelpWindow(int fb_w, int fb_h, bool* open);

}  // namespace drlf::viewer
