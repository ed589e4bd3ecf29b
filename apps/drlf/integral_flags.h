#pragma once
// Flags shared by the autostereoscopic subcommands (integral, integral-view, quilt, lenticular);
// defined in integral.cc.

#include <string>

#include "cli_common.h"
#include "drlf/integral/lens_array.h"
#include "drlf/integral/quilt.h"
#include "flags_view.h"

namespace drlf::cli {

// --lens PRESET with --layout, --pitch, --lens-focal, --sheet and --dpi overrides: the lens rows
// of Schema::kIntegral.
struct LensFlags {
  std::string lens, layout, pitch, focal, sheet, dpi;
  // Registers the flags; `preset` is the command's default (also shown in --help), "" for none.
  void Add(CLI::App* app, const std::string& preset);
  bool given() const { return !lens.empty(); }
  // The array they name (ResolveLensArray, then LensArray): UsageError for text that is no
  // number, ParameterError (reported in flag terms) for a preset or value the library refuses,
  // InputError for a lens array that cannot be made.
  LensArray Make() const;
};

// The cameras of a quilt's or a lenticular print's views (QuiltCameraOptionsForView): converging
// where the focus meets the default view's axis, from --from to --to along s (default: the light
// field's extent), on the row of the view's camera when a view file is given (else the middle of
// C). UsageError when the focus meets that axis at infinity.
QuiltCameraOptions ViewCameraOptions(const LightField& lf, const ViewFlags& flags,
                                     const ResolvedView& view, const std::string& from,
                                     const std::string& to);
// The flags of a quilt's or a lenticular print's line of cameras: --from and --to (in group), then
// the view flags without the camera's and the excluded views' (the views' cameras span the camera
// surface) and the loader flags.
void AddCameraLineFlags(CLI::App* app, const std::string& group, std::string* from, std::string* to,
                        ViewFlags* view, LoaderFlags* loader);

}  // namespace drlf::cli
