#pragma once
// The schema of a view and of the analysis options: one row per field, which every front end
// walks. A row names the field three ways (its path in view.json, the `drlf` flag, the Python
// keyword), and gives its kind, default, range and unit (through the ParameterSpec its library
// layer checks it with), the names of an enum (through the layer's EnumNames table: any case,
// British and American spellings), the help text and the range of a widget that sets it. From
// it come:
//   - the CLI's flags: registration, help, defaults, and the flag named in an error
//     (apps/drlf/flags_view.cc, FlagForParameter);
//   - Python's keyword arguments and the keyword named in a ValueError (python/src/common.cc);
//   - the viewer's widget ranges and the web page's input ranges;
//   - the tables of docs/view.md and docs/cli.md (`drlf schema --markdown`; a test keeps the docs
//     equal to it) and the check of python/drlf/_drlf.pyi.
// The library's checks (ValidateView, ValidateDepthOptions) use the same specs, so a range is
// stated once. To add a scalar field of a view: its member in the struct, its spec beside the
// struct if it is numeric, its check in ValidateView, and one row here that names the member
// (the view file, Python and the viewer's scripts then read and write it; docs/architecture.md).

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "drlf/lightfield/json_reader.h"
#include "drlf/lightfield/lightfield.h"
#include "drlf/util/enum_names.h"
#include "drlf/util/parameter.h"

namespace drlf {

struct View;

enum class FieldKind {
  kNumber,       // a real number (ParameterSpec)
  kInteger,      // a whole number (ParameterSpec)
  kEnum,         // one of `names`
  kFlag,         // on or off
  kVector,       // numbers (a point, a size, a range), checked by the library
  kCamera,       // a data camera: "R,C" or an index
  kPath,         // a file
  kAlternative,  // a field whose value picks an alternative of a variant (focus.type)
};

// Where a scalar field of a view (a number, whole number, name or flag held in one member) lives,
// so that the view file's reader and writer, Python's keywords and the viewer's scripts handle it
// from its row alone. Values travel as JSON: a number (or "inf", "-inf", "nan" in any case), a
// name, true or false.
struct ViewMember {
  // The value to write, or nullopt where this view has none (a plane set's option while the focus
  // is another kind) or where files leave it out (a field at its default that says so).
  std::function<std::optional<Json>(const View&)> get;
  // Sets the value; false where the view has no place for it. ParameterError naming the row's
  // path for a value of the wrong type, a name not in the table or a number that is not whole;
  // the range is ValidateView's to check.
  std::function<bool(View&, const Json&)> set;

  explicit operator bool() const { return static_cast<bool>(set); }
};

struct SchemaField {
  std::string_view path;     // in view.json, or the options struct's member ("sgm.p1")
  std::string_view flag;     // the `drlf` flag; "" when the CLI has none
  std::string_view keyword;  // the Python keyword argument; "" when Python has none
  FieldKind kind = FieldKind::kNumber;
  const ParameterSpec* spec = nullptr;  // kNumber, kInteger: the range the library checks
  std::string choices;                  // kEnum: "box, tent, gaussian or disc"
  std::vector<std::string> names;       // kEnum: every accepted spelling (lower case)
  std::string default_text;             // as help texts show it ("2", "renormalize"); "" none
  std::string_view type_name;           // the flag's value in --help ("D", "NAME")
  std::string_view group;               // the --help group ("Aperture")
  std::string_view help;                // one or two sentences: what it does, its unit
  // A widget's range (viewer sliders, page inputs); log: a logarithmic slider. Within the spec.
  double widget_lo = 0, widget_hi = 0;
  bool widget_log = false;
  ViewMember member;  // Schema::kView scalars held in one member; empty for the others

  bool has_widget() const { return widget_hi > widget_lo; }
};

// The option sets, and their names (`drlf schema NAME`, the docs' table markers).
enum class Schema { kView, kDepth, kAutofocus, kIntegral, kExport };
inline constexpr EnumNames<Schema, 5> kSchemaNames{"option set",
                                                   {{{Schema::kView, "view"},
                                                     {Schema::kDepth, "depth"},
                                                     {Schema::kAutofocus, "autofocus"},
                                                     {Schema::kIntegral, "integral"},
                                                     {Schema::kExport, "export"}}}};

// The rows of a set, in the order of docs/view.md (kView) and `drlf depth --help` (kDepth).
// kIntegral: the lens array and the sheet's placement of the autostereoscopic outputs (integral,
// integral-view, lenticular); kExport: the web page export's own options.
const std::vector<SchemaField>& SchemaFields(Schema schema);
// The row with this path in the set; nullptr for none.
const SchemaField* FindField(Schema schema, std::string_view path);
// The row; std::logic_error for a path the set does not have (a programming error).
const SchemaField& Field(Schema schema, std::string_view path);
// The row of this path in any set (a ParameterError's parameter); nullptr for none.
const SchemaField* FindFieldInAnySet(std::string_view path);
// The row a flag or a keyword names; nullptr for none.
const SchemaField* FieldForFlag(Schema schema, std::string_view flag);
const SchemaField* FieldForKeyword(Schema schema, std::string_view keyword);

// The rows of Schema::kView with a member (ViewMember) whose path is PREFIX.KEY (PREFIX "" for the
// top level), e.g. "aperture" gives size, aspect, angle_deg, vignetting, shrink_at_edge.
std::vector<const SchemaField*> MemberFields(std::string_view prefix);
// Their keys (the part after PREFIX.), for a reader's list of known keys.
std::vector<std::string> MemberKeys(std::string_view prefix);

// A number as every front end takes it: a JSON number, or "inf", "-inf", "nan" in any case, so
// that every value reaches the range check and its one message. ParameterError(path) otherwise.
double NumberFromJson(const Json& v, std::string_view path);

// The table of a set as Markdown (docs/view.md, docs/cli.md): path, flag, keyword, kind,
// default, range or names, help.
std::string SchemaMarkdown(Schema schema);

// The ranges of the view's own fields (the camera's are in render/desired_camera.h).
inline constexpr ParameterSpec kApertureSizeSpec{
    "aperture.size", {0, 1000, kOpen, kClosed}, "a width", "camera spacings"};
inline constexpr ParameterSpec kApertureAspectSpec{
    "aperture.aspect", {0.01, 1}, "a ratio of height to width", ""};
inline constexpr ParameterSpec kApertureAngleSpec{
    "aperture.angle_deg", {-180, 180}, "an angle", "degrees"};
inline constexpr ParameterSpec kFocusDepthSpec{
    "focus.depth", {-1e12, 1e12, kClosed, kClosed, true, true}, "a distance", ""};
inline constexpr ParameterSpec kFocusDisparitySpec{
    "focus.disparity", {-1e6, 1e6}, "a finite disparity", "pixels per camera spacing"};
inline constexpr ParameterSpec kPlaneCountSpec{"focus.count", {1, 4096}, "", "planes", true};
inline constexpr ParameterSpec kSquashToSpec{"focus.squash_to", {0, 4096}, "", "planes", true};
inline constexpr ParameterSpec kNBestSpec{"focus.n_best", {1, 4096}, "", "planes", true};

}  // namespace drlf
