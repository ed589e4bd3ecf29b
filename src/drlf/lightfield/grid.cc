// Plain grid folders (FORMATS.md): views in row-major natural order of their names
// (lowtoys001.png..), or with the row and column at the end of the name (2067_RR_CC.png,
// 1-based). No calibration: the cameras are shift-only.

#include <algorithm>
#include <cmath>
#include <regex>

#include "drlf/lightfield/loaders.h"
#include "drlf/lightfield/loaders_internal.h"
#include "drlf/util/error.h"

namespace drlf {
namespace fs = std::filesystem;
namespace {

struct IndexedName {
  std::string prefix;
  int row = 0, col = 0;
};

// "<prefix>_RR_CC" at the end of the file's stem.
bool ParseIndexedName(const fs::path& path, IndexedName* out) {
  static const std::regex kName(R"((.*)_(\d{1,6})_(\d{1,6}))");
  const std::string stem = path.stem().string();
  std::smatch m;
  if (!std::regex_match(stem, m, kName)) return false;
  out->prefix = m[1].str();
  out->row = std::stoi(m[2].str());
  out->col = std::stoi(m[3].str());
  return true;
}

}  // namespace

LightField LoadGrid(const fs::path& folder, const LoadOptions& options) {
  internal::RequireFolder(folder, "light field");
  std::vector<fs::path> files = internal::ListImageFiles(folder);
  if (!options.pattern.empty()) {
    std::erase_if(files, [&](const fs::path& p) {
      return !internal::GlobMatch(options.pattern, p.filename().string());
    });
    if (files.empty())
      ThrowInputError("{}: no images matching '{}'", folder.string(), options.pattern);
  }
  if (files.empty())
    ThrowInputError("{}: no images found (png, jpg, tif, exr, pfm, bmp)", folder.string());
  if (options.grid && (options.grid->rows <= 0 || options.grid->cols <= 0))
    ThrowInputError("grid shape {}x{}: rows and columns must be positive", options.grid->rows,
                    options.grid->cols);

  // Row and column from the names only when every name carries them with one common prefix;
  // otherwise numbers at the end of some names could be anything.
  std::vector<IndexedName> names(files.size());
  bool indexed = true;
  for (size_t i = 0; i < files.size() && indexed; ++i)
    indexed = ParseIndexedName(files[i], &names[i]) && names[i].prefix == names[0].prefix;

  GridShape grid;
  bool guessed = false;
  std::vector<GridIndex> index(files.size());
  if (indexed) {
    int lo = names[0].row, max_row = 0, max_col = 0;
    for (const auto& n : names) {
      lo = std::min({lo, n.row, n.col});
      max_row = std::max(max_row, n.row);
      max_col = std::max(max_col, n.col);
    }
    // The convention is 1-based (Lytro decoders); a name with a 0 means the set counts from 0.
    const int base = lo == 0 ? 0 : 1;
    grid = {max_row - base + 1, max_col - base + 1};
    if (options.grid && (options.grid->rows != grid.rows || options.grid->cols != grid.cols))
      ThrowInputError(
          "{}: file names (..._RR_CC) give a {}x{} grid, but the grid option says {}x{}",
          folder.string(), grid.rows, grid.cols, options.grid->rows, options.grid->cols);
    std::vector<int> slot(static_cast<size_t>(grid.rows) * grid.cols, -1);
    for (size_t i = 0; i < files.size(); ++i) {
      index[i] = {names[i].row - base, names[i].col - base};
      int& s = slot[static_cast<size_t>(index[i].row) * grid.cols + index[i].col];
      if (s >= 0)
        ThrowInputError("{}: {} and {} both give view (row {}, col {})", folder.string(),
                        files[s].filename().string(), files[i].filename().string(), index[i].row,
                        index[i].col);
      s = static_cast<int>(i);
    }
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.cols; ++c)
        if (slot[static_cast<size_t>(r) * grid.cols + c] < 0)
          ThrowInputError(
              "{}: missing view (row {}, col {}) of the {}x{} grid (no {}_{:02d}_{:02d}.*)",
              folder.string(), r, c, grid.rows, grid.cols, names[0].prefix, r + base, c + base);
    // Store the cameras row-major, as LightField expects of a grid.
    std::vector<size_t> order(files.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return std::pair(index[a].row, index[a].col) < std::pair(index[b].row, index[b].col);
    });
    std::vector<fs::path> sorted_files;
    std::vector<GridIndex> sorted_index;
    for (size_t i : order) {
      sorted_files.push_back(files[i]);
      sorted_index.push_back(index[i]);
    }
    files = std::move(sorted_files);
    index = std::move(sorted_index);
  } else {
    const int side = static_cast<int>(std::lround(std::sqrt(static_cast<double>(files.size()))));
    if (!options.grid && (side < 2 || static_cast<size_t>(side) * side != files.size()))
      ThrowParameterError(
          "grid", "{}: the {} views' names carry no row and column; give the grid shape ROWSxCOLS",
          folder.string(), files.size());
    // A square count is taken as that square, row-major; the provenance says it was guessed.
    guessed = !options.grid;
    grid = options.grid ? *options.grid : GridShape{side, side};
    const size_t expected = static_cast<size_t>(grid.rows) * grid.cols;
    if (files.size() != expected)
      ThrowInputError("expected {} views for {}x{}, found {} in {}", expected, grid.rows, grid.cols,
                      files.size(), folder.string());
    for (size_t i = 0; i < files.size(); ++i)
      index[i] = {static_cast<int>(i) / grid.cols, static_cast<int>(i) % grid.cols};
  }

  std::vector<Image> images = internal::DecodeViews(files, options);
  const int width = images[0].width(), height = images[0].height();
  std::vector<DataCamera> cameras(files.size());
  for (size_t i = 0; i < files.size(); ++i) {
    cameras[i].image = std::move(images[i]);
    cameras[i].grid = index[i];
    cameras[i].projection = ShiftOnlyProjection(index[i].row, index[i].col, grid, width, height);
    cameras[i].name = files[i].string();
  }
  LightField lf(std::move(cameras), grid);
  lf.set_calibrated(false);
  lf.set_source_format("grid");
  LightFieldProvenance& p = lf.provenance;
  if (indexed)
    p.grid = {Origin::kFileNames, "<prefix>_RR_CC names"};
  else if (guessed)
    p.grid = {Origin::kGuessed,
              fmt::format("{} views with no row and column in their names, taken as a {}x{} grid, "
                          "row-major in natural order of the names",
                          files.size(), grid.rows, grid.cols)};
  else
    p.grid = {Origin::kGiven, "the grid shape given, row-major in natural order of the names"};
  p.positions = {Origin::kGuessed, "a unit grid"};
  p.intrinsics = {Origin::kGuessed, fmt::format("shift-only, f = max(width, height) = {} px",
                                                std::max(width, height))};
  return lf;
}

}  // namespace drlf
