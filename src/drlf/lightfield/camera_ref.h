#pragma once
// Naming a data camera as a person writes it: by its grid place "ROW,COL" or by its index "I".

#include <optional>
#include <string>

#include "drlf/lightfield/lightfield.h"

namespace drlf {

struct CameraRef {
  std::optional<GridIndex> grid;  // grid row and column, counted from 0
  int index = -1;                 // camera index, when grid is not given

  // "R,C" or "I" (non-negative integers, surrounding spaces allowed); nullopt otherwise.
  static std::optional<CameraRef> Parse(const std::string& text);
  static CameraRef AtIndex(int i) { return CameraRef{std::nullopt, i}; }
  static CameraRef AtGrid(int row, int col) { return CameraRef{GridIndex{row, col}, -1}; }
  // "R,C" or "I", as Parse reads it.
  std::string ToString() const;
  bool operator==(const CameraRef&) const = default;
};

// Index in lf of the camera ref names. ParameterError for `parameter` when there is no such camera
// (a grid place in a light field that is not a grid, an empty lattice cell, an index out of
// range), saying which cameras exist.
int ResolveCameraRef(const LightField& lf, const CameraRef& ref, const std::string& parameter);

}  // namespace drlf
