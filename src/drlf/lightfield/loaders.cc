#include "drlf/lightfield/loaders.h"

#include "drlf/lightfield/cache.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <exception>
#include <fstream>
#include <limits>
#include <mutex>
#include <numeric>
#include <optional>
#include <regex>
#include <set>

#include "drlf/lightfield/loaders_internal.h"
#include "drlf/util/error.h"
#include "drlf/util/log.h"
#include "drlf/util/parallel.h"
#include "drlf/util/progress.h"

namespace drlf {
namespace fs = std::filesystem;

namespace internal {

std::string Trim(const std::string& s) {
  const char* ws = " \t\r\n";
  const size_t b = s.find_first_not_of(ws);
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool IsImageFile(const fs::path& path) {
  static const char* kExtensions[] = {".png",  ".jpg", ".jpeg", ".tif",
                                      ".tiff", ".exr", ".pfm",  ".bmp"};
  const std::string e = Lower(path.extension().string());
  return std::any_of(std::begin(kExtensions), std::end(kExtensions),
                     [&](const char* k) { return e == k; });
}

bool NaturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  auto is_digit = [](char c) { return c >= '0' && c <= '9'; };
  while (i < a.size() && j < b.size()) {
    if (is_digit(a[i]) && is_digit(b[j])) {
      size_t ie = i, je = j;
      while (ie < a.size() && is_digit(a[ie])) ++ie;
      while (je < b.size() && is_digit(b[je])) ++je;
      // Compare the runs as numbers without overflow: skip leading zeros, then length, then text.
      size_t is = i, js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      const int c = a.compare(is, ie - is, b, js, je - js);
      if (c != 0) return c < 0;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
      ++i;
      ++j;
    }
  }
  if ((i < a.size()) != (j < b.size())) return j < b.size();
  return a < b;
}

bool GlobMatch(std::string_view pattern, std::string_view name) {
  // Iterative matcher: on a mismatch, let the most recent '*' absorb one more character.
  size_t p = 0, n = 0, star = std::string_view::npos, star_n = 0;
  while (n < name.size()) {
    // '*' first: it is a wildcard even where the name holds a '*' itself.
    if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      star_n = n;
    } else if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == name[n])) {
      ++p;
      ++n;
    } else if (star != std::string_view::npos) {
      p = star + 1;
      n = ++star_n;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

bool IsNonViewImage(const fs::path& path) {
  // Whole words of the name, so that "display_001.png" stays a view.
  static const std::set<std::string> kWords = {
      "gt",          "groundtruth",  "mask",      "masks",      "depth",
      "depths",      "depthmap",     "disp",      "dispmap",    "disparity",
      "disparities", "disparitymap", "occlusion", "occlusions", "normals"};
  const std::string stem = Lower(path.stem().string());
  size_t b = 0;
  while (b < stem.size()) {
    size_t e = stem.find_first_of("_-. ", b);
    if (e == std::string::npos) e = stem.size();
    std::string word = stem.substr(b, e - b);
    // "mask3", "depth01": a numbered map is still a map.
    while (!word.empty() && std::isdigit(static_cast<unsigned char>(word.back()))) word.pop_back();
    if (kWords.count(word)) return true;
    b = e + 1;
  }
  return stem.find("ground_truth") != std::string::npos;
}

std::vector<fs::path> ListImageFiles(const fs::path& folder) {
  std::vector<fs::path> files;
  std::error_code ec;
  fs::directory_iterator it(folder, ec);
  if (ec) ThrowInputError("{}: cannot list folder: {}", folder.string(), ec.message());
  int skipped = 0;
  for (const auto& entry : it) {
    const std::string name = entry.path().filename().string();
    // Hidden files include editors' and writers' temporaries and macOS "._" resource forks.
    if (name.empty() || name[0] == '.') continue;
    if (!entry.is_regular_file(ec) || !IsImageFile(entry.path())) continue;
    if (IsNonViewImage(entry.path())) {
      ++skipped;
      continue;
    }
    files.push_back(entry.path());
  }
  // PFM is the format of ground truth (HCI's gt_disp_lowres.pfm, depth maps); beside other images
  // it is never a view.
  const bool others = std::any_of(files.begin(), files.end(), [](const fs::path& p) {
    return Lower(p.extension().string()) != ".pfm";
  });
  if (others)
    skipped += static_cast<int>(std::erase_if(
        files, [](const fs::path& p) { return Lower(p.extension().string()) == ".pfm"; }));
  if (skipped > 0)
    DRLF_LOG_DEBUG("{}: {} image(s) are ground truth, masks or maps, not views", folder.string(),
                   skipped);
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    return NaturalLess(a.filename().string(), b.filename().string());
  });
  return files;
}

std::vector<Image> DecodeViews(const std::vector<fs::path>& paths, const LoadOptions& options,
                               const ReadOptions& read_options) {
  std::vector<Image> images(paths.size());
  std::optional<Progress> progress;
  if (options.show_progress)
    progress.emplace(fmt::format("loading {} views", paths.size()),
                     static_cast<int64_t>(paths.size()));
  // oneTBB would rethrow whichever failure came first in time; keep the one of the lowest index
  // instead, so the message does not depend on scheduling. Views after a failed one are skipped,
  // views before it are still read, so the lowest failing index is always found.
  std::mutex mutex;
  std::exception_ptr first_error;
  std::atomic<int64_t> first_index{std::numeric_limits<int64_t>::max()};
  ParallelFor(0, static_cast<int64_t>(paths.size()), [&](int64_t i) {
    if (i > first_index.load(std::memory_order_relaxed)) return;
    try {
      images[i] = ReadImage(paths[i], read_options);
    } catch (...) {
      std::lock_guard lock(mutex);
      if (i < first_index.load()) {
        first_index = i;
        first_error = std::current_exception();
      }
    }
    if (progress) progress->Advance();
  });
  if (first_error) std::rethrow_exception(first_error);
  if (progress) progress->Finish();
  return images;
}

GridPlacement PlaceOnGrid(const std::vector<GridIndex>& named, const std::vector<fs::path>& files,
                          const fs::path& folder) {
  DRLF_CHECK(!named.empty() && named.size() == files.size());
  GridPlacement p;
  std::set<int> rows, cols;
  for (const auto& g : named) {
    rows.insert(g.row);
    cols.insert(g.col);
  }
  p.row0 = *rows.begin();
  p.col0 = *cols.begin();
  // The common step of the named indices: every k-th row or column keeps k.
  int row_gcd = 0, col_gcd = 0;
  for (int r : rows) row_gcd = std::gcd(row_gcd, r - p.row0);
  for (int c : cols) col_gcd = std::gcd(col_gcd, c - p.col0);
  p.row_step = std::max(row_gcd, 1);
  p.col_step = std::max(col_gcd, 1);
  p.grid = {(*rows.rbegin() - p.row0) / p.row_step + 1, (*cols.rbegin() - p.col0) / p.col_step + 1};
  std::vector<int> slot(static_cast<size_t>(p.grid.rows) * p.grid.cols, -1);
  p.index.resize(named.size());
  for (size_t i = 0; i < named.size(); ++i) {
    p.index[i] = {(named[i].row - p.row0) / p.row_step, (named[i].col - p.col0) / p.col_step};
    int& s = slot[static_cast<size_t>(p.index[i].row) * p.grid.cols + p.index[i].col];
    if (s >= 0)
      ThrowInputError("{}: {} and {} both give view (row {}, col {})", folder.string(),
                      files[s].filename().string(), files[i].filename().string(), named[i].row,
                      named[i].col);
    s = static_cast<int>(i);
  }
  for (int r = 0; r < p.grid.rows; ++r)
    for (int c = 0; c < p.grid.cols; ++c)
      if (slot[static_cast<size_t>(r) * p.grid.cols + c] < 0) p.holes.push_back({r, c});
  return p;
}

void WarnAboutHoles(const GridPlacement& p, const fs::path& folder) {
  if (p.holes.empty()) return;
  std::string list;
  for (size_t i = 0; i < p.holes.size() && i < 8; ++i)
    list += fmt::format("{}(row {}, col {})", i ? ", " : "", p.row0 + p.row_step * p.holes[i].row,
                        p.col0 + p.col_step * p.holes[i].col);
  if (p.holes.size() > 8) list += fmt::format(" and {} more", p.holes.size() - 8);
  DRLF_LOG_WARN("{}: no view for {} of the {}x{} grid's cells, loaded as absent cameras: {}",
                folder.string(), p.holes.size(), p.grid.rows, p.grid.cols, list);
}

std::string DescribePlacement(const GridPlacement& p) {
  std::string s = fmt::format("{}x{} grid", p.grid.rows, p.grid.cols);
  auto nth = [](int k) {
    return fmt::format("{}{}", k,
                       k % 10 == 1 && k % 100 != 11   ? "st"
                       : k % 10 == 2 && k % 100 != 12 ? "nd"
                       : k % 10 == 3 && k % 100 != 13 ? "rd"
                                                      : "th");
  };
  std::vector<std::string> parts;
  if (p.row_step > 1 || p.col_step > 1) {
    if (p.row_step == p.col_step)
      parts.push_back(fmt::format("every {} row and column of the names' grid", nth(p.row_step)));
    else
      parts.push_back(fmt::format("every {} row and {} column of the names' grid", nth(p.row_step),
                                  nth(p.col_step)));
  }
  if (p.row0 != 0 || p.col0 != 0)
    parts.push_back(fmt::format("from the names' row {}, col {}", p.row0, p.col0));
  if (!p.holes.empty())
    parts.push_back(
        fmt::format("{} absent camera{}", p.holes.size(), p.holes.size() > 1 ? "s" : ""));
  for (size_t i = 0; i < parts.size(); ++i) s += (i ? "; " : ": ") + parts[i];
  return s;
}

Mat3 ShiftOnlyIntrinsics(int width, int height) {
  const double f = std::max(width, height);
  Mat3 K;
  K << f, 0, 0.5 * (width - 1), 0, f, 0.5 * (height - 1), 0, 0, 1;
  return K;
}

DataCamera GridCamera(Image image, GridIndex index, const Mat3& K, const Vec3& centre,
                      std::string name) {
  DataCamera camera;
  camera.image = std::move(image);
  camera.grid = index;
  camera.projection = Projection::FromKRt(K, Mat3::Identity(), -centre);
  camera.name = std::move(name);
  return camera;
}

void RequireFolder(const fs::path& folder, std::string_view what) {
  std::error_code ec;
  if (!fs::exists(folder, ec)) ThrowInputError("{}: no such folder", folder.string());
  if (!fs::is_directory(folder, ec))
    ThrowInputError("{}: not a folder (expected a {} folder)", folder.string(), what);
}

bool ParseStanfordName(const fs::path& path, StanfordName* out) {
  if (!IsImageFile(path)) return false;
  static const std::regex kName(
      R"(out_(\d+)_(\d+)_([-+]?[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)_([-+]?[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)_?)");
  const std::string stem = path.stem().string();
  std::smatch m;
  if (!std::regex_match(stem, m, kName)) return false;
  try {
    out->row = std::stoi(m[1].str());
    out->col = std::stoi(m[2].str());
    out->y = std::stod(m[3].str());
    out->x = std::stod(m[4].str());
  } catch (const std::exception&) {
    return false;  // indices too large to be a grid
  }
  return true;
}

bool ParseHciViewName(const fs::path& path, int* k) {
  static const std::regex kName(R"(input_Cam(\d+)\.png)", std::regex::icase);
  const std::string name = path.filename().string();
  std::smatch m;
  if (!std::regex_match(name, m, kName)) return false;
  const std::string digits = m[1].str();
  int value = 0;
  const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (r.ec != std::errc()) return false;
  *k = value;
  return true;
}

}  // namespace internal

namespace {
constexpr LightFieldFormat kAllFormats[] = {
    LightFieldFormat::kAuto,   LightFieldFormat::kManifest, LightFieldFormat::kStanford,
    LightFieldFormat::kHci,    LightFieldFormat::kHci2013,  LightFieldFormat::kLightFieldRenderer,
    LightFieldFormat::kGrid,   LightFieldFormat::kQuilt,    LightFieldFormat::kLlff,
    LightFieldFormat::kColmap, LightFieldFormat::kPoseList};

// Whether the folder holds an old-HCI cfg (one mentioning cams_h) beside views named by number.
std::optional<fs::path> Hci2013Cfg(const fs::path& folder, const std::vector<fs::path>& images) {
  static const std::regex kNumber(R"(\d+)");
  if (!std::any_of(images.begin(), images.end(),
                   [](const fs::path& p) { return std::regex_match(p.stem().string(), kNumber); }))
    return std::nullopt;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (internal::Lower(entry.path().extension().string()) != ".cfg" || !entry.is_regular_file(ec))
      continue;
    std::ifstream in(entry.path());
    std::string line;
    for (int n = 0; n < 200 && std::getline(in, line); ++n)
      if (line.find("cams_h") != std::string::npos) return entry.path();
  }
  return std::nullopt;
}
}  // namespace

std::string ToString(LightFieldFormat f) {
  switch (f) {
    case LightFieldFormat::kAuto: return "auto";
    case LightFieldFormat::kManifest: return "manifest";
    case LightFieldFormat::kStanford: return "stanford";
    case LightFieldFormat::kHci: return "hci";
    case LightFieldFormat::kHci2013: return "hci2013";
    case LightFieldFormat::kLightFieldRenderer: return "lfr";
    case LightFieldFormat::kGrid: return "grid";
    case LightFieldFormat::kQuilt: return "quilt";
    case LightFieldFormat::kLlff: return "llff";
    case LightFieldFormat::kColmap: return "colmap";
    case LightFieldFormat::kPoseList: return "poses";
  }
  return "?";
}

std::optional<LightFieldFormat> ParseLightFieldFormat(const std::string& name) {
  const std::string l = internal::Lower(name);
  for (LightFieldFormat f : kAllFormats)
    if (ToString(f) == l) return f;
  return std::nullopt;
}

std::string LightFieldFormatNames() {
  std::string s;
  const size_t n = std::size(kAllFormats);
  for (size_t i = 0; i < n; ++i)
    s += (i == 0 ? "" : i + 1 == n ? " or " : ", ") + ToString(kAllFormats[i]);
  return s;
}

LightFieldFormat DetectFormat(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) ThrowInputError("{}: no such file or folder", path.string());
  if (!fs::is_directory(path, ec)) {
    const std::string ext = internal::Lower(path.extension().string());
    if (ext == ".json")
      return IsPoseList(path) ? LightFieldFormat::kPoseList : LightFieldFormat::kManifest;
    if (ext == ".h5" || ext == ".hdf5") return LightFieldFormat::kHci2013;
    if (ParseQuiltName(path)) return LightFieldFormat::kQuilt;
    ThrowInputError(
        "{}: not a light field (expected a folder of views, a lightfield.json file, an HDF5 file "
        "(.h5) or a quilt <stem>_qsCOLSxROWSaASPECT.png)",
        path.string());
  }
  if (fs::is_regular_file(path / "lightfield.json", ec)) return LightFieldFormat::kManifest;
  // Posed captures: their pose files name them.
  if (fs::is_regular_file(path / "poses_bounds.npy", ec)) return LightFieldFormat::kLlff;
  for (const fs::path& dir : {path / "sparse" / "0", path / "sparse", path})
    for (const char* ext : {".txt", ".bin"})
      if (fs::is_regular_file(dir / (std::string("cameras") + ext), ec) &&
          fs::is_regular_file(dir / (std::string("images") + ext), ec))
        return LightFieldFormat::kColmap;
  if (fs::is_directory(path / "poses", ec))
    for (const auto& e : fs::directory_iterator(path / "poses", ec))
      if (internal::Lower(e.path().extension().string()) == ".json" && IsPoseList(e.path()))
        return LightFieldFormat::kPoseList;
  const std::vector<fs::path> images = internal::ListImageFiles(path);
  if (images.empty())
    ThrowInputError("{}: no images found (png, jpg, tif, exr, pfm, bmp)", path.string());
  // HCI views are recognised by their names, with or without parameters.cfg.
  int k = 0;
  if (std::any_of(images.begin(), images.end(),
                  [&](const fs::path& p) { return internal::ParseHciViewName(p, &k); }))
    return LightFieldFormat::kHci;
  internal::StanfordName sn;
  if (std::any_of(images.begin(), images.end(),
                  [&](const fs::path& p) { return internal::ParseStanfordName(p, &sn); }))
    return LightFieldFormat::kStanford;
  if (std::any_of(images.begin(), images.end(),
                  [](const fs::path& p) { return ParseLightFieldRendererName(p).has_value(); }))
    return LightFieldFormat::kLightFieldRenderer;
  if (Hci2013Cfg(path, images)) return LightFieldFormat::kHci2013;
  return LightFieldFormat::kGrid;
}

LightField LoadLightField(const fs::path& path, const LoadOptions& options) {
  // A decoded cache (drlf convert --cache): the file itself, or one beside a folder's manifest.
  if (options.format == LightFieldFormat::kAuto || options.format == LightFieldFormat::kManifest) {
    if (IsLightFieldCache(path)) return OpenLightFieldCache(path);
    std::error_code ec;
    const fs::path beside = fs::is_directory(path, ec) ? path / kCacheFileName : fs::path();
    if (!beside.empty() && IsLightFieldCache(beside)) return OpenLightFieldCache(beside);
  }
  const LightFieldFormat format =
      options.format == LightFieldFormat::kAuto ? DetectFormat(path) : options.format;
  switch (format) {
    case LightFieldFormat::kManifest: {
      LightField lf = LoadManifest(path, options);
      // A manifest states every camera; its depth range is optional.
      LightFieldProvenance& p = lf.provenance;
      const Provenance manifest{Origin::kManifest, "lightfield.json cameras"};
      if (p.grid.origin == Origin::kUnknown && lf.grid())
        p.grid = {Origin::kManifest, "lightfield.json grid"};
      if (p.positions.origin == Origin::kUnknown) p.positions = manifest;
      if (p.intrinsics.origin == Origin::kUnknown) p.intrinsics = manifest;
      if (p.disparity_range.origin == Origin::kUnknown && lf.depth_range)
        p.disparity_range = {Origin::kManifest, "lightfield.json depth_range"};
      return lf;
    }
    case LightFieldFormat::kStanford: return LoadStanford(path, options);
    case LightFieldFormat::kHci: return LoadHci(path, options);
    case LightFieldFormat::kHci2013: return LoadHci2013(path, options);
    case LightFieldFormat::kLightFieldRenderer: return LoadLightFieldRenderer(path, options);
    case LightFieldFormat::kGrid: return LoadGrid(path, options);
    case LightFieldFormat::kQuilt: return LoadQuilt(path, options);
    case LightFieldFormat::kLlff: return LoadLlff(path, options);
    case LightFieldFormat::kColmap: return LoadColmap(path, options);
    case LightFieldFormat::kPoseList: return LoadPoseList(path, options);
    case LightFieldFormat::kAuto: break;
  }
  ThrowInvalidArgument("LoadLightField: unresolved format");
}

}  // namespace drlf
