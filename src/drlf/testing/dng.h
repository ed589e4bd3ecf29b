#pragma once
// A minimal DNG writer for tests: a little-endian TIFF whose IFD 0 holds one uncompressed 16-bit
// CFA strip and the DNG tags LibRaw needs (DNGVersion, UniqueCameraModel, Make/Model,
// CFARepeatPatternDim, CFAPattern, BlackLevelRepeatDim, BlackLevel, WhiteLevel, ColorMatrix1,
// AsShotNeutral, CalibrationIlluminant1).

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace drlf::testing {

struct DngSpec {
  int width = 0, height = 0;
  std::vector<uint16_t> codes;                // width * height, row-major
  std::array<uint8_t, 4> cfa = {0, 1, 1, 2};  // colours (0 R, 1 G, 2 B) of the 2x2 cell, row-major
  std::array<uint32_t, 4> black = {0, 0, 0, 0};  // per 2x2 position, row-major
  uint32_t white = 65535;
  std::optional<std::array<double, 9>> color_matrix;     // camera from XYZ, row-major
  std::optional<std::array<double, 3>> as_shot_neutral;  // camera RGB of white
  std::string make = "drlf", model = "Test Sensor";
};

// Writes the file; throws std::runtime_error when it cannot.
void WriteDng(const std::filesystem::path& path, const DngSpec& spec);

}  // namespace drlf::testing
