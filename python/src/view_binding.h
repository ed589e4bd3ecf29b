#pragma once
// drlf.View as the other bindings use it: the library's View plus whether an aperture was given
// (when none was, the data set's default aperture applies, as on the command line).

#include "common.h"
#include "drlf/view/view.h"

namespace drlf::python {

struct PyView {
  View view;
  bool aperture_given = false;  // by a keyword or a view file
};

// The keywords drlf.View takes, and applying them to a view (then ValidateView). TypeError for
// an unknown keyword, ValueError naming the keyword for a bad value.
const std::vector<std::string>& ViewKeywords();
void ApplyViewKeywords(PyView* view, const py::dict& keywords);
// A view from what a function was given: a drlf.View, a view file's path or None, with keywords
// replacing its fields.
// The view given (a drlf.View, a view file or None) with the keywords applied. ValueError when its
// data_cameras.focal_scale, when not 1, is not the one l's data cameras were scaled by
// (with_data_focal_scale).
PyView ViewFromKeywords(const PyLightField& l, const py::object& view, const py::dict& keywords);
// The view as the command line would render it on lf (WithDataSetAperture when no aperture).
View ViewForLightField(const PyView& view, const LightField& lf);
// The renderer of that kind, made once per thread and kind (an OpenGL context belongs to its
// thread). ValueError("renderer: no OpenGL here ...") where OpenGL cannot be had.
const Renderer& RendererFor(ViewRenderer renderer);
// ResolveView, a ParameterError of a disparity map naming focus_disparitymap (ValueError).
ResolvedView ResolveViewForPython(const LightField& lf, const View& view);
// ResolveView and render with the view's renderer (made once per thread); *resolved when given.
RenderOutput RenderView(const LightField& lf, const View& view, ResolvedView* resolved);

}  // namespace drlf::python
