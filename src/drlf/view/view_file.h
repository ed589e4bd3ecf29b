#pragma once
// view.json: a View (view/view.h) as a versioned JSON file (docs/view.md has the format and an
// example). Read with drlf's one JSON reader (lightfield/json_reader.h): every error names the file
// and the JSON path, unknown keys are warned about, and ValidateView's range checks apply.
//
//   {"drlf_view": 1,
//    "camera": {"P": [[...4], [...4], [...4]], "width": 512, "height": 512},
//    "focus": {"type": "depth", "depth": 40},
//    "aperture": {"shape": "disc", "size": 8, "vignetting": "renormalize"},
//    "exclude": ["3,4"],
//    "renderer": "coherent"}

#include <filesystem>

#include "drlf/lightfield/json_reader.h"
#include "drlf/view/view.h"

namespace drlf {

inline constexpr int kViewFileVersion = 1;

// The view in j. Relative file names (depth maps, aperture images) are taken relative to
// base_dir. InputError "<file>: <json path>: <what>".
View ViewFromJson(const JsonReader& in, const Json& j, const std::filesystem::path& base_dir);

// The view with one field (its path in view.json, "aperture.size", or a whole group, "focus")
// given a JSON value, read back through ViewFromJson: the same names, ranges and messages as a
// view file, `name` standing for the file ("set: aperture.size: expected ..."). For front ends
// that set fields one by one (drlf-view's scripts). InputError; the view itself is unchanged.
View WithViewFileField(const View& view, const std::string& path, const Json& value,
                       const std::string& name);
// The view as JSON, file names relative to base_dir where they lie below it. A given camera is
// written as its P, width and height, exactly (reading it back gives the same camera bit for bit).
// ParameterError for what a file cannot hold (a depth map or aperture filter held only in memory).
// Keys in the order of the file format's documentation.
nlohmann::ordered_json ViewToJson(const View& view, const std::filesystem::path& base_dir);

// Reads a view file.
View ReadViewFile(const std::filesystem::path& file);
// Writes a view file atomically (2-space indented JSON). OutputExistsError when the file exists and
// overwrite is false.
void WriteViewFile(const std::filesystem::path& file, const View& view, bool overwrite);

}  // namespace drlf
