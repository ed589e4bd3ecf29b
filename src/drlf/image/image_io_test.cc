#include "drlf/image/image_io.h"

#include <gtest/gtest.h>

#include <fstream>

#include "drlf/testing/testing.h"

namespace drlf {
namespace fs = std::filesystem;

Image Gradient(int w, int h) {
  Image im(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      im.at(x, y, 0) = x / float(w - 1);
      im.at(x, y, 1) = y / float(h - 1);
      im.at(x, y, 2) = 0.25f;
    }
  return im;
}

TEST(ImageIo, RoundTripsPngAndFloatFormats) {
  testing::TempDir dir;
  const Image im = Gradient(17, 9);
  for (const char* name : {"a.png", "b.exr", "c.pfm", "d.tif"}) {
    WriteOptions opt;
    opt.bits = 16;
    WriteImage(dir.path() / name, im, opt);
    const Image back = ReadImage(dir.path() / name);
    ASSERT_EQ(back.width(), 17) << name;
    ASSERT_EQ(back.height(), 9) << name;
    // 16-bit sRGB codes and float formats keep linear values to well below 1e-4.
    for (int y = 0; y < 9; ++y)
      for (int x = 0; x < 17; ++x)
        EXPECT_NEAR(back.LinearAt(x, y, 1), im.at(x, y, 1), 1e-4) << name << " " << x << "," << y;
  }
}

TEST(ImageIo, PfmRowsAreTopToBottom) {
  testing::TempDir dir;
  Image im(3, 2, 1);
  im.at(0, 0, 0) = 1.0f;  // top-left
  WriteImage(dir.path() / "t.pfm", im);
  const Image back = ReadImage(dir.path() / "t.pfm", ReadOptions{std::nullopt, false});
  EXPECT_EQ(back.LinearAt(0, 0, 0), 1.0f);
  EXPECT_EQ(back.LinearAt(0, 1, 0), 0.0f);
}

// A PFM built byte by byte from the format's definition (not by drlf's writer): "Pf", width
// height, a negative scale for little-endian floats, then rows from the BOTTOM of the image up.
// drlf's images are top row first (docs/conventions.md), so the file's first row is our last.
TEST(ImageIo, PfmWrittenByHandReadsBottomRowFirst) {
  testing::TempDir dir;
  std::string bytes = "Pf\n3 2\n-1.0\n";
  const float rows[2][3] = {{1, 2, 3}, {4, 5, 6}};  // file order: bottom row, then top row
  for (const auto& row : rows)
    for (float v : row) bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  std::ofstream(dir.path() / "hand.pfm", std::ios::binary) << bytes;
  const Image im = ReadImage(dir.path() / "hand.pfm", ReadOptions{std::nullopt, false});
  ASSERT_EQ(im.width(), 3);
  ASSERT_EQ(im.height(), 2);
  EXPECT_EQ(im.LinearAt(0, 0, 0), 4.0f);  // top-left: the file's second row
  EXPECT_EQ(im.LinearAt(2, 0, 0), 6.0f);
  EXPECT_EQ(im.LinearAt(0, 1, 0), 1.0f);  // bottom-left: the file's first row
  EXPECT_EQ(im.LinearAt(2, 1, 0), 3.0f);
}

TEST(ImageIo, TruncatedPngIsAnInputErrorNamingTheFile) {
  testing::TempDir dir;
  WriteImage(dir.path() / "full.png", Gradient(64, 64));
  std::ifstream f(dir.path() / "full.png", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), {});
  std::ofstream(dir.path() / "cut.png", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  try {
    ReadImage(dir.path() / "cut.png");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.png"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadImage(dir.path() / "missing.png"), InputError);
}

// libjpeg only warns on a cut file and decodes the missing rows as grey; OpenImageIO's read then
// succeeds. Every format must refuse a truncated file, naming it.
TEST(ImageIo, TruncatedFilesOfEveryFormatAreInputErrors) {
  testing::TempDir dir;
  const Image im = Gradient(96, 80);
  for (const char* name : {"a.jpg", "b.png", "c.tif", "d.exr", "e.pfm"}) {
    const fs::path full = dir.path() / (std::string("full_") + name);
    WriteImage(full, im);
    std::ifstream f(full, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(f)), {});
    const fs::path cut = dir.path() / (std::string("cut_") + name);
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() * 2 / 3);
    EXPECT_NO_THROW(ReadImage(full)) << name;
    try {
      ReadImage(cut);
      ADD_FAILURE() << name << ": expected InputError for a file cut to 2/3 of its bytes";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(cut.filename().string()), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
    }
  }
}

// A header claiming far more pixels than the file holds is refused before anything is allocated:
// a PFM written by hand claiming 20000x20000 RGB floats (4.8 GB) in 30 bytes, and the aperture
// fuzz target's 35-byte WebP claiming 16166x15421 (fuzz/regressions/aperture_image/).
TEST(ImageIo, HeadersClaimingHugeImagesAreRefusedBeforeAllocating) {
  testing::TempDir dir;
  std::ofstream(dir.path() / "huge.pfm", std::ios::binary) << "PF\n20000 20000\n-1.0\n12345678";
  const unsigned char webp[] = {0x2f, 0x25, 0x3f, 0x0f, 0x0f, 0x0f, 0x07, 0x0f, 0x0f,
                                0x0f, 0x0f, 0x0f, 0x0f, 0x0f, 0x0f, 0x0f, 0x0f, 0x0f,
                                0x25, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x5d,
                                0x00, 0x93, 0x89, 0x2f, 0x2f, 0x2f, 0x47, 0x2f};
  std::ofstream(dir.path() / "huge.webp", std::ios::binary)
      .write(reinterpret_cast<const char*>(webp), sizeof webp);
  // A raw format shorter than its pixels is cut, whatever the ratio: 80 MB claimed in 120 bytes
  // (OpenImageIO allocated 10 GB reading it; the pfm fuzz target).
  std::ofstream(dir.path() / "cut.pfm", std::ios::binary) << "Pf\n10000000 2\n-1.0\n"
                                                          << std::string(100, '\x3f');
  for (const char* name : {"huge.pfm", "huge.webp", "cut.pfm"}) {
    try {
      ReadImage(dir.path() / name);
      ADD_FAILURE() << name << ": expected InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("its header claims"), std::string::npos) << e.what();
    }
  }
}

TEST(ImageIo, RefusesToOverwriteAndLeavesNoPartialFile) {
  testing::TempDir dir;
  const fs::path p = dir.path() / "out.png";
  WriteImage(p, Gradient(4, 4));
  EXPECT_THROW(WriteImage(p, Gradient(4, 4)), OutputExistsError);
  {
    WriteOptions o;
    o.overwrite = true;
    WriteImage(p, Gradient(4, 4), o);
  }
  EXPECT_THROW(WriteImage(dir.path() / "x.xyz", Gradient(4, 4)), InputError);
  EXPECT_THROW(WriteImage(dir.path() / "nodir" / "x.png", Gradient(4, 4)), InputError);
  int files = 0;
  for (auto& e : fs::directory_iterator(dir.path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

}  // namespace drlf
