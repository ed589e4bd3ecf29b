#pragma once
// Strict parsing of flag values, shared by every subcommand. Each function checks the syntax of
// one value and that it is finite; every error is a UsageError whose message starts with the
// flag's name and quotes the offending text. Ranges that mean something (a field of view, an
// aperture size) are checked once, by the library (ValidateView, ValidateDesiredCameraEdit), and
// reported in flag terms by flags_view.cc.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cli_errors.h"
#include "drlf/lightfield/camera_ref.h"
#include "drlf/lightfield/lightfield.h"
#include "drlf/math/math.h"

namespace drlf::cli {

std::string Trim(const std::string& s);
std::string Lower(std::string s);
std::vector<std::string> Split(const std::string& s, char sep);
// The whole string as a double (no trailing characters); nullopt when it is not a number. "inf"
// and "nan" are numbers here and rejected by the callers that need finite values.
std::optional<double> ToDouble(const std::string& text);

// A finite number.
double ParseNumber(const std::string& flag, const std::string& text);
// A number that may be "inf" or "-inf" but not NaN.
double ParseNumberOrInfinity(const std::string& flag, const std::string& text);
// A finite number in (0, max].
double ParsePositive(const std::string& flag, const std::string& text, double max);
// An integer in [lo, hi].
int ParseInt(const std::string& flag, const std::string& text, int lo, int hi);
// "x,y,z": three finite numbers, each of magnitude <= max_abs.
Vec3 ParseVec3(const std::string& flag, const std::string& text, double max_abs = 1e12);
// "WxH" (or "ROWSxCOLS"): two integers in [1, max].
std::pair<int, int> ParseSize(const std::string& flag, const std::string& text, int max);
// "R,C" (grid row and column) or "I" (camera index).
CameraRef ParseCameraRef(const std::string& flag, const std::string& text);
// Index of the referenced camera in lf; InputError "<flag> <ref>: no camera ..." otherwise.
int ResolveCamera(const LightField& lf, const std::string& flag, const CameraRef& ref);

}  // namespace drlf::cli
