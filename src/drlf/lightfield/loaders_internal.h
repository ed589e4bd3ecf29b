#pragma once
// Helpers shared by the loaders (private to src/drlf/lightfield).

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "drlf/image/image.h"
#include "drlf/image/image_io.h"
#include "drlf/lightfield/loaders.h"

namespace drlf::internal {

// s without leading and trailing spaces, tabs, CR and LF (cfg values, names).
std::string Trim(const std::string& s);
// s in ASCII lower case (extensions, cfg keys, format names).
std::string Lower(std::string s);

// True for the extensions the loaders take as views: png, jpg, jpeg, tif, tiff, exr, pfm, bmp
// (any case).
bool IsImageFile(const std::filesystem::path& path);

// True for image files that hold something other than a view: ground truth, masks, depth or
// disparity maps, named so by a whole word of the name (words split at _ - . and space, trailing
// digits dropped): gt, groundtruth, ground_truth, mask(s), depth(s), depthmap, disp, dispmap,
// disparity, disparities, disparitymap, occlusion(s), normals (any case).
bool IsNonViewImage(const std::filesystem::path& path);

// The view files directly in folder (not hidden, not in subfolders), in natural order of their
// names: image files that are not IsNonViewImage, and no PFM when the folder also holds other
// images (its PFMs are then depth or disparity maps). Throws InputError naming folder when it is
// not a readable folder.
std::vector<std::filesystem::path> ListImageFiles(const std::filesystem::path& folder);

// Natural order: runs of digits compare as numbers ("view9" < "view10"), the rest bytewise; ties
// broken bytewise so the order is total.
bool NaturalLess(const std::string& a, const std::string& b);

// Glob match of a whole file name: '*' matches any run of characters, '?' any one character.
bool GlobMatch(std::string_view pattern, std::string_view name);

// Decodes the files in parallel (one task per view), with a progress bar when
// options.show_progress. The first failure (lowest index) is rethrown on the calling thread;
// ReadImage's InputError already names the file.
std::vector<Image> DecodeViews(const std::vector<std::filesystem::path>& paths,
                               const LoadOptions& options, const ReadOptions& read_options = {});

// The parts of a Stanford archive name out_RR_CC_<y>_<x>[_].ext.
struct StanfordName {
  int row = 0, col = 0;
  double y = 0, x = 0;  // gantry position, archive units
};
// Parses a Stanford archive file name; false when name is not one (or not an image).
bool ParseStanfordName(const std::filesystem::path& path, StanfordName* out);

// The view number k of an HCI benchmark name input_CamKKK.png; false when it is not one.
bool ParseHciViewName(const std::filesystem::path& path, int* k);

// Views named with a (row, col), placed on the smallest regular grid that holds them all: the
// named indices minus the smallest, divided by their common step (every k-th row or column, a
// crop). Cells no view names are holes: absent cameras.
struct GridPlacement {
  GridShape grid;
  int row0 = 0, col0 = 0;          // the named index of placed row 0, col 0
  int row_step = 1, col_step = 1;  // named index = row0 + row_step * placed row (same for cols)
  std::vector<GridIndex> index;    // placed (row, col) of each view, in the order given
  std::vector<GridIndex> holes;    // cells without a view, row-major
};
// InputError naming folder and both files when two views name the same cell. files and named are
// parallel and not empty.
GridPlacement PlaceOnGrid(const std::vector<GridIndex>& named,
                          const std::vector<std::filesystem::path>& files,
                          const std::filesystem::path& folder);
// Warns, naming up to 8 of the holes in named indices, when the placement has any.
void WarnAboutHoles(const GridPlacement& placement, const std::filesystem::path& folder);
// PlaceOnGrid and WarnAboutHoles for views (each with .path and a .name holding the named .row and
// .col); each view's name then holds its placed row and col.
template <typename View>
GridPlacement PlaceViewsOnGrid(std::vector<View>& views, const std::filesystem::path& folder) {
  std::vector<GridIndex> named;
  std::vector<std::filesystem::path> files;
  for (const auto& v : views) {
    named.push_back({v.name.row, v.name.col});
    files.push_back(v.path);
  }
  GridPlacement placement = PlaceOnGrid(named, files, folder);
  WarnAboutHoles(placement, folder);
  for (size_t i = 0; i < views.size(); ++i) {
    views[i].name.row = placement.index[i].row;
    views[i].name.col = placement.index[i].col;
  }
  return placement;
}
// How the placed grid relates to the named one, for provenance: "17x17 grid", or "9x9 grid: every
// 2nd row and column of the names' grid, from row 0, col 0; 1 absent camera".
std::string DescribePlacement(const GridPlacement& placement);

// Intrinsics of an uncalibrated, rectified view (as ShiftOnlyProjection): f = max(width, height),
// principal point at the image centre.
Mat3 ShiftOnlyIntrinsics(int width, int height);

// A data camera of a grid set: its decoded view, grid index and a pinhole at centre with
// intrinsics K looking down +z (no rotation), named `name` (its file) in messages.
DataCamera GridCamera(Image image, GridIndex index, const Mat3& K, const Vec3& centre,
                      std::string name);

// Throws InputError naming folder unless it is an existing folder; what says which format.
void RequireFolder(const std::filesystem::path& folder, std::string_view what);

}  // namespace drlf::internal
