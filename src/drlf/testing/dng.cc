#include "drlf/testing/dng.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <type_traits>

namespace drlf::testing {
namespace {

namespace fs = std::filesystem;

// A little-endian baseline TIFF with DNG tags: one uncompressed 16-bit CFA strip in IFD 0.
class DngWriter {
 public:
  void Short(uint16_t tag, std::vector<uint16_t> v) { Add(tag, 3, v.size(), Bytes(v)); }
  void Long(uint16_t tag, std::vector<uint32_t> v) { Add(tag, 4, v.size(), Bytes(v)); }
  void Byte(uint16_t tag, std::vector<uint8_t> v) { Add(tag, 1, v.size(), v); }
  void Ascii(uint16_t tag, const std::string& s) {
    std::vector<uint8_t> b(s.begin(), s.end());
    b.push_back(0);
    Add(tag, 2, b.size(), b);
  }
  void Rational(uint16_t tag, const std::vector<double>& v) { Fractions<uint32_t>(tag, 5, v); }
  void SRational(uint16_t tag, const std::vector<double>& v) { Fractions<int32_t>(tag, 10, v); }
  // Writes the file with `codes` (width x height, row-major) as its one strip.
  void Write(const fs::path& path, int width, int height, const std::vector<uint16_t>& codes) {
    Long(254, {0});
    Long(256, {static_cast<uint32_t>(width)});
    Long(257, {static_cast<uint32_t>(height)});
    Short(258, {16});
    Short(259, {1});
    Short(262, {32803});  // PhotometricInterpretation: CFA
    Short(277, {1});
    Long(278, {static_cast<uint32_t>(height)});
    Long(279, {static_cast<uint32_t>(codes.size() * 2)});
    Short(284, {1});
    Long(273, {0});  // StripOffsets, patched below
    std::sort(entries_.begin(), entries_.end(),
              [](const Entry& a, const Entry& b) { return a.tag < b.tag; });
    const uint32_t ifd = 8, ifd_size = 2 + 12 * static_cast<uint32_t>(entries_.size()) + 4;
    std::vector<uint8_t> out = {'I', 'I', 42, 0};
    Put32(&out, ifd);
    std::vector<uint8_t> extra;  // values longer than 4 bytes, after the IFD
    uint32_t strip_entry = 0;
    Put16(&out, static_cast<uint16_t>(entries_.size()));
    for (const Entry& e : entries_) {
      Put16(&out, e.tag);
      Put16(&out, e.type);
      Put32(&out, e.count);
      if (e.tag == 273) strip_entry = static_cast<uint32_t>(out.size());
      std::vector<uint8_t> v = e.bytes;
      if (v.size() <= 4) {
        v.resize(4, 0);
        out.insert(out.end(), v.begin(), v.end());
      } else {
        Put32(&out, ifd + ifd_size + static_cast<uint32_t>(extra.size()));
        extra.insert(extra.end(), v.begin(), v.end());
        if (extra.size() % 2) extra.push_back(0);
      }
    }
    Put32(&out, 0);
    out.insert(out.end(), extra.begin(), extra.end());
    const uint32_t strip = static_cast<uint32_t>(out.size());
    for (int k = 0; k < 4; ++k) out[strip_entry + k] = static_cast<uint8_t>(strip >> (8 * k));
    const auto pixels = Bytes(codes);
    out.insert(out.end(), pixels.begin(), pixels.end());
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(out.size()));
    if (!f) throw std::runtime_error("WriteDng: cannot write " + path.string());
  }

 private:
  struct Entry {
    uint16_t tag, type;
    uint32_t count;
    std::vector<uint8_t> bytes;
  };
  template <typename T>
  static std::vector<uint8_t> Bytes(const std::vector<T>& v) {
    std::vector<uint8_t> b;
    for (T x : v) {
      using U = std::make_unsigned_t<T>;
      const U u = static_cast<U>(x);
      for (size_t k = 0; k < sizeof(T); ++k) b.push_back(static_cast<uint8_t>(u >> (8 * k)));
    }
    return b;
  }
  // TIFF RATIONAL (type 5, T = uint32_t) or SRATIONAL (type 10, int32_t) values: numerator and
  // denominator, to a millionth.
  template <typename T>
  void Fractions(uint16_t tag, uint16_t type, const std::vector<double>& v) {
    std::vector<T> r;
    for (double x : v) {
      r.push_back(static_cast<T>(std::lround(x * 1000000)));
      r.push_back(1000000);
    }
    Add(tag, type, v.size(), Bytes(r));
  }
  static void Put16(std::vector<uint8_t>* o, uint16_t v) {
    o->push_back(v & 0xff);
    o->push_back(v >> 8);
  }
  static void Put32(std::vector<uint8_t>* o, uint32_t v) {
    for (int k = 0; k < 4; ++k) o->push_back((v >> (8 * k)) & 0xff);
  }
  void Add(uint16_t tag, uint16_t type, size_t count, std::vector<uint8_t> bytes) {
    entries_.push_back({tag, type, static_cast<uint32_t>(count), std::move(bytes)});
  }
  std::vector<Entry> entries_;
};

}  // namespace

void WriteDng(const fs::path& path, const DngSpec& s) {
  if (s.width < 1 || s.height < 1 || s.codes.size() != static_cast<size_t>(s.width) * s.height)
    throw std::runtime_error("WriteDng: codes do not match the size");
  DngWriter d;
  d.Ascii(271, s.make);
  d.Ascii(272, s.model);
  d.Short(33421, {2, 2});
  d.Byte(33422, {s.cfa[0], s.cfa[1], s.cfa[2], s.cfa[3]});
  d.Byte(50706, {1, 4, 0, 0});
  d.Byte(50707, {1, 1, 0, 0});
  d.Ascii(50708, s.make + " " + s.model);
  d.Short(50713, {2, 2});
  d.Long(50714, {s.black[0], s.black[1], s.black[2], s.black[3]});
  d.Long(50717, {s.white});
  if (s.color_matrix) {
    d.SRational(50721, std::vector<double>(s.color_matrix->begin(), s.color_matrix->end()));
    d.Short(50778, {21});  // CalibrationIlluminant1: D65
  }
  if (s.as_shot_neutral)
    d.Rational(50728, std::vector<double>(s.as_shot_neutral->begin(), s.as_shot_neutral->end()));
  d.Write(path, s.width, s.height, s.codes);
}

}  // namespace drlf::testing
