#pragma once
// Reading drlf's JSON files (light field manifests, camera files, print info, view files) with one
// reader: every error names the file and the JSON path of the value ("lightfield.json:
// cameras[12].P: expected 3x4, got 3x3"), and keys the reader does not know are reported rather
// than silently ignored (STYLE.md, error tier 1).

#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "drlf/math/projection.h"

namespace drlf {

using Json = nlohmann::json;

// Parses a JSON file. InputError naming the file when it cannot be opened or is not valid JSON
// (with nlohmann's line and column), or holds a number too large for a double.
Json ReadJsonFile(const std::filesystem::path& file);

// Shape of a JSON value for messages: "3x3", "12 values", "a string", "an object".
std::string JsonShape(const Json& v);

// "where.key", or "key" at the top level.
std::string JsonPath(const std::string& where, const std::string& key);

// Typed access to the values of one parsed file. Every failure is an InputError
// "<file>: <where>: <what>"; where is a JSON path ("cameras[3].P", "focus.depth").
class JsonReader {
 public:
  explicit JsonReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& where, const std::string& what) const;

  // A finite number (JSON has no NaN or infinity; serialisers write them as null).
  double Number(const Json& v, const std::string& where) const;
  // A number or the string "inf" / "-inf" (a plane at infinity); never NaN.
  double NumberOrInfinity(const Json& v, const std::string& where) const;
  // An integer in [min, max].
  int Integer(const Json& v, const std::string& where, int min,
              int max = std::numeric_limits<int>::max()) const;
  bool Bool(const Json& v, const std::string& where) const;
  // A string; non-empty unless allow_empty.
  std::string String(const Json& v, const std::string& where, bool allow_empty = false) const;
  // rows x cols finite numbers as nested arrays; a column vector may also be written flat.
  Eigen::MatrixXd Matrix(const Json& v, int rows, int cols, const std::string& where) const;
  Vec3 Vector3(const Json& v, const std::string& where) const;
  // object[key]; "missing" naming where.key when absent.
  const Json& Member(const Json& object, const char* key, const std::string& where) const;
  void RequireObject(const Json& v, const std::string& where) const;
  // Warns "<file>: <where>.<key>: unknown key (ignored)" for every key of object not in known.
  void WarnUnknownKeys(const Json& object, const std::string& where,
                       std::initializer_list<const char*> known) const;
  void WarnUnknownKeys(const Json& object, const std::string& where,
                       const std::vector<std::string>& known) const;
  // The one parser of pinhole cameras in drlf's files: "P" (3x4 rows, pixel_from_world), or "K"
  // (3x3), "R" (3x3) and "t" (3) with the OpenCV extrinsics x_cam = R x_world + t. Refuses both
  // forms at once, a singular P, and warns when R is not a rotation.
  Projection ReadProjection(const Json& object, const std::string& where) const;
  // Whether object holds a camera in either form (any of P, K, R, t).
  static bool HasProjection(const Json& object);

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// JSON of a 3-vector and of P's three rows (for writers).
Json JsonFromVec3(const Vec3& v);
Json JsonFromMat34(const Mat34& P);

}  // namespace drlf
