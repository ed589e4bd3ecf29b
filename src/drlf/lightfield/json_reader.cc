#include "drlf/lightfield/json_reader.h"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "drlf/util/error.h"
#include "drlf/util/log.h"

namespace drlf {
namespace fs = std::filesystem;

namespace {

// nlohmann's messages start with "[json.exception.parse_error.101] "; drop that prefix.
std::string Unprefixed(const std::string& what) {
  const size_t p = what.find("] ");
  return p == std::string::npos ? what : what.substr(p + 2);
}

}  // namespace

Json ReadJsonFile(const fs::path& file) {
  std::error_code ec;
  if (fs::is_directory(file, ec))
    ThrowInputError("{}: is a folder, expected a JSON file", file.string());
  std::ifstream f(file);
  if (!f) ThrowInputError("{}: cannot open", file.string());
  try {
    return Json::parse(f);
  } catch (const Json::parse_error& e) {
    // The message carries the position ("parse error at line 3, column 5: ...").
    std::string what = Unprefixed(e.what());
    std::replace(what.begin(), what.end(), '\n', ' ');
    ThrowInputError("{}: invalid JSON: {}", file.string(), what);
  } catch (const Json::out_of_range& e) {
    // A literal too large for a double (1e999): nlohmann refuses it rather than make it inf.
    ThrowInputError("{}: invalid JSON: {} (numbers must be finite)", file.string(),
                    Unprefixed(e.what()));
  }
}

std::string JsonShape(const Json& v) {
  if (!v.is_array()) {
    const std::string type = v.type_name();
    return (type[0] == 'a' || type[0] == 'o' ? "an " : "a ") + type;
  }
  if (v.empty()) return "an empty array";
  if (std::all_of(v.begin(), v.end(), [](const Json& e) { return e.is_array(); })) {
    const size_t m = v[0].size();
    if (std::all_of(v.begin(), v.end(), [&](const Json& e) { return e.size() == m; }))
      return fmt::format("{}x{}", v.size(), m);
    return "rows of different lengths";
  }
  return fmt::format("{} values", v.size());
}

std::string JsonPath(const std::string& where, const std::string& key) {
  return where.empty() ? key : where + "." + key;
}

void JsonReader::Fail(const std::string& where, const std::string& what) const {
  if (where.empty()) ThrowInputError("{}: {}", file_, what);
  ThrowInputError("{}: {}: {}", file_, where, what);
}

double JsonReader::Number(const Json& v, const std::string& where) const {
  if (v.is_null()) Fail(where, "expected a number, got null (NaN or infinity?)");
  if (!v.is_number()) Fail(where, fmt::format("expected a number, got {}", JsonShape(v)));
  const double d = v.get<double>();
  if (!std::isfinite(d)) Fail(where, "non-finite number");
  return d;
}

double JsonReader::NumberOrInfinity(const Json& v, const std::string& where) const {
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (s == "inf" || s == "+inf" || s == "infinity")
      return std::numeric_limits<double>::infinity();
    if (s == "-inf" || s == "-infinity") return -std::numeric_limits<double>::infinity();
    Fail(where, fmt::format("expected a number or \"inf\", got {}", v.dump()));
  }
  if (v.is_null()) Fail(where, "expected a number or \"inf\", got null");
  return Number(v, where);
}

int JsonReader::Integer(const Json& v, const std::string& where, int min, int max) const {
  if (!v.is_number_integer()) Fail(where, fmt::format("expected an integer, got {}", JsonShape(v)));
  const auto i = v.get<int64_t>();
  if (i < min || i > max) {
    if (max == std::numeric_limits<int>::max())
      Fail(where, fmt::format("expected an integer >= {}, got {}", min, i));
    Fail(where, fmt::format("expected an integer in {}..{}, got {}", min, max, i));
  }
  return static_cast<int>(i);
}

bool JsonReader::Bool(const Json& v, const std::string& where) const {
  if (!v.is_boolean()) Fail(where, fmt::format("expected true or false, got {}", JsonShape(v)));
  return v.get<bool>();
}

std::string JsonReader::String(const Json& v, const std::string& where, bool allow_empty) const {
  if (!v.is_string()) Fail(where, fmt::format("expected a string, got {}", JsonShape(v)));
  std::string s = v.get<std::string>();
  if (s.empty() && !allow_empty) Fail(where, "expected a non-empty string");
  return s;
}

Eigen::MatrixXd JsonReader::Matrix(const Json& v, int rows, int cols,
                                   const std::string& where) const {
  Eigen::MatrixXd m(rows, cols);
  // A column vector may also be written flat: "t": [x, y, z].
  if (cols == 1 && v.is_array() && static_cast<int>(v.size()) == rows &&
      std::none_of(v.begin(), v.end(), [](const Json& e) { return e.is_array(); })) {
    for (int r = 0; r < rows; ++r) m(r, 0) = Number(v[r], fmt::format("{}[{}]", where, r));
    return m;
  }
  const bool ok = v.is_array() && static_cast<int>(v.size()) == rows &&
                  std::all_of(v.begin(), v.end(), [&](const Json& r) {
                    return r.is_array() && static_cast<int>(r.size()) == cols;
                  });
  if (!ok) Fail(where, fmt::format("expected {}x{}, got {}", rows, cols, JsonShape(v)));
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      m(r, c) = Number(v[r][c], fmt::format("{}[{}][{}]", where, r, c));
  return m;
}

Vec3 JsonReader::Vector3(const Json& v, const std::string& where) const {
  if (!v.is_array() || v.size() != 3 ||
      std::any_of(v.begin(), v.end(), [](const Json& e) { return e.is_array(); }))
    Fail(where, fmt::format("expected 3 numbers, got {}", JsonShape(v)));
  Vec3 p;
  for (int i = 0; i < 3; ++i) p[i] = Number(v[i], fmt::format("{}[{}]", where, i));
  return p;
}

const Json& JsonReader::Member(const Json& object, const char* key,
                               const std::string& where) const {
  const auto it = object.find(key);
  if (it == object.end()) Fail(JsonPath(where, key), "missing");
  return *it;
}

void JsonReader::RequireObject(const Json& v, const std::string& where) const {
  if (!v.is_object()) Fail(where, fmt::format("expected an object, got {}", JsonShape(v)));
}

void JsonReader::WarnUnknownKeys(const Json& object, const std::string& where,
                                 std::initializer_list<const char*> known) const {
  for (const auto& item : object.items()) {
    const std::string& key = item.key();  // not a structured binding: clang 14 cannot capture one
    if (std::none_of(known.begin(), known.end(), [&](const char* k) { return key == k; }))
      DRLF_LOG_WARN("{}: {}: unknown key (ignored)", file_, JsonPath(where, key));
  }
}

void JsonReader::WarnUnknownKeys(const Json& object, const std::string& where,
                                 const std::vector<std::string>& known) const {
  for (const auto& [key, value] : object.items())
    if (std::find(known.begin(), known.end(), key) == known.end())
      DRLF_LOG_WARN("{}: {}: unknown key (ignored)", file_, JsonPath(where, key));
}

bool JsonReader::HasProjection(const Json& object) {
  return object.is_object() && (object.contains("P") || object.contains("K") ||
                                object.contains("R") || object.contains("t"));
}

Projection JsonReader::ReadProjection(const Json& c, const std::string& where) const {
  const bool has_p = c.contains("P");
  const bool has_krt = c.contains("K") || c.contains("R") || c.contains("t");
  if (has_p && has_krt) Fail(where, "give either P or K, R and t, not both");
  if (has_p) {
    const Mat34 P = Matrix(c["P"], 3, 4, JsonPath(where, "P"));
    try {
      return Projection(P);
    } catch (const std::invalid_argument&) {
      Fail(JsonPath(where, "P"),
           "singular: its left 3x3 block is not invertible (not a pinhole camera)");
    }
  }
  if (!has_krt) Fail(where, "missing P (or K, R and t)");
  const Mat3 K = Matrix(Member(c, "K", where), 3, 3, JsonPath(where, "K"));
  const Mat3 R = Matrix(Member(c, "R", where), 3, 3, JsonPath(where, "R"));
  const Json& jt = Member(c, "t", where);
  const Vec3 t = !jt.empty() && jt.is_array() && jt[0].is_array()
                     ? Vec3(Matrix(jt, 3, 1, JsonPath(where, "t")).col(0))
                     : Vector3(jt, JsonPath(where, "t"));
  const double off = (R * R.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (off > 1e-3)
    DRLF_LOG_WARN("{}: {}: not a rotation (R R^T differs from I by {:.3g})", file_,
                  JsonPath(where, "R"), off);
  try {
    return Projection::FromKRt(K, R, t);
  } catch (const std::invalid_argument&) {
    Fail(where, "K, R and t give a singular projection (is K invertible?)");
  }
}

Json JsonFromVec3(const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }

Json JsonFromMat34(const Mat34& P) {
  Json rows = Json::array();
  for (int r = 0; r < 3; ++r) rows.push_back(Json::array({P(r, 0), P(r, 1), P(r, 2), P(r, 3)}));
  return rows;
}

}  // namespace drlf
