#include "drlf/lightfield/cache.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <fstream>

#include "drlf/util/atomic_file.h"
#include "drlf/util/error.h"
#include "drlf/util/log.h"
#include "drlf/util/memory.h"

namespace drlf {
namespace fs = std::filesystem;

namespace {

constexpr char kMagic[16] = {'D', 'R', 'L', 'F', 'C', 'A', 'C', 'H', 'E', 0, 0, 0, 0, 0, 0, 0};
constexpr uint32_t kVersion = 1;
constexpr uint64_t kAlign = 4096;

struct Header {
  char magic[16];
  uint32_t version;
  uint32_t reserved;
  uint64_t json_size;
  uint64_t data_offset;
};
static_assert(sizeof(Header) == 40);

uint64_t AlignUp(uint64_t v) { return (v + kAlign - 1) / kAlign * kAlign; }

nlohmann::json Vec(const Eigen::VectorXd& v) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) j.push_back(v[i]);
  return j;
}

std::string FormatName(PixelFormat f) { return ToString(f); }

PixelFormat ParseFormat(const std::string& s, const std::string& file) {
  if (s == "u8") return PixelFormat::kU8;
  if (s == "u16") return PixelFormat::kU16;
  if (s == "f32") return PixelFormat::kF32;
  ThrowInputError("{}: unknown pixel format '{}'", file, s);
}

}  // namespace

bool IsLightFieldCache(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  std::ifstream in(path, std::ios::binary);
  char magic[16] = {};
  return in.read(magic, 16) && std::memcmp(magic, kMagic, 16) == 0;
}

void WriteLightFieldCache(const LightField& lf, const fs::path& path, bool overwrite) {
  AtomicFile file(path, overwrite);
  nlohmann::json j;
  j["width"] = lf.width();
  j["height"] = lf.height();
  j["grid"] = lf.grid() ? nlohmann::json{lf.grid()->rows, lf.grid()->cols} : nlohmann::json();
  const CameraSurface& c = lf.surface();
  j["surface"] = {{"origin", Vec(c.origin())},
                  {"s_axis", Vec(c.s_axis())},
                  {"t_axis", Vec(c.t_axis())},
                  {"normal", Vec(c.normal())}};
  j["calibrated"] = lf.calibrated();
  j["source_format"] = lf.source_format();
  j["depth_range"] = lf.depth_range ? nlohmann::json{lf.depth_range->first, lf.depth_range->second}
                                    : nlohmann::json();
  // The default view and where each quantity came from, so a cache opens like its source.
  if (lf.default_focus_depth) j["default_focus_depth"] = *lf.default_focus_depth;
  if (lf.default_aperture_diameter) j["default_aperture_diameter"] = *lf.default_aperture_diameter;
  nlohmann::json prov;
  const LightFieldProvenance& lp = lf.provenance;
  for (const auto& [key, entry] :
       {std::pair{"grid", &lp.grid}, std::pair{"positions", &lp.positions},
        std::pair{"intrinsics", &lp.intrinsics}, std::pair{"baseline", &lp.baseline},
        std::pair{"disparity_range", &lp.disparity_range},
        std::pair{"default_focus", &lp.default_focus}})
    prov[key] = {ToString(entry->origin), entry->detail};
  prov["notes"] = lp.notes;
  j["provenance"] = prov;
  uint64_t offset = 0;
  nlohmann::json cams = nlohmann::json::array();
  for (const DataCamera& cam : lf.cameras()) {
    nlohmann::json p = nlohmann::json::array();
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 4; ++k) p.push_back(cam.pixel_from_world()(r, k));
    cams.push_back(
        {{"P", p},
         {"grid", cam.grid ? nlohmann::json{cam.grid->row, cam.grid->col} : nlohmann::json()},
         {"name", cam.name},
         {"channels", cam.image.channels()},
         {"format", FormatName(cam.image.format())},
         {"srgb", cam.image.encoding() == ColorEncoding::kSRGB},
         {"offset", offset},
         {"bytes", cam.image.size_bytes()}});
    offset = AlignUp(offset + cam.image.size_bytes());
  }
  j["cameras"] = std::move(cams);
  const std::string text = j.dump();
  Header h{};
  std::memcpy(h.magic, kMagic, 16);
  h.version = kVersion;
  h.json_size = text.size();
  h.data_offset = AlignUp(sizeof(Header) + text.size());

  {
    std::ofstream out(file.temp_path(), std::ios::binary | std::ios::trunc);
    if (!out) ThrowInputError("{}: cannot write the cache", path.string());
    const auto pad_to = [&](uint64_t pos) {
      static const char zeros[kAlign] = {};
      const uint64_t now = static_cast<uint64_t>(out.tellp());
      if (pos > now) out.write(zeros, static_cast<std::streamsize>(pos - now));
    };
    out.write(reinterpret_cast<const char*>(&h), sizeof(h));
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    uint64_t at = 0;
    for (const DataCamera& cam : lf.cameras()) {
      pad_to(h.data_offset + at);
      out.write(static_cast<const char*>(cam.image.raw()),
                static_cast<std::streamsize>(cam.image.size_bytes()));
      at = AlignUp(at + cam.image.size_bytes());
    }
    out.close();
    if (!out) ThrowInputError("{}: write failed (disk full?)", path.string());
  }
  file.Commit();
}

LightField OpenLightFieldCache(const fs::path& path) {
  const std::string name = path.string();
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) ThrowInputError("{}: cannot open ({})", name, std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || st.st_size < static_cast<off_t>(sizeof(Header))) {
    ::close(fd);
    ThrowInputError("{}: not a drlf cache (too short)", name);
  }
  const size_t size = static_cast<size_t>(st.st_size);
  // Private and writable: pages are shared with the page cache until written, and writes to an
  // image never reach the file.
  void* map = ::mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE, fd, 0);
  // A cache larger than the memory left: turn the kernel's read-around off. The renderers touch
  // every view of the aperture at once, so with read-around the pages read ahead for one view
  // evict those of the others before they are used, and a frame re-reads the file many times
  // over (measured: 25 s instead of 6.5 s for a 236 MB cache under a 100 MB limit). With room to
  // spare, read-around makes cold reads 4x faster, so it stays on.
  if (map != MAP_FAILED && static_cast<int64_t>(size) > AvailableMemoryBytes() / 2) {
    ::madvise(map, size, MADV_RANDOM);
    DRLF_LOG_INFO(
        "{}: {:.0f} MB, more than half the memory available: paging views in without "
        "read-ahead",
        name, size / 1e6);
  }
  ::close(fd);
  if (map == MAP_FAILED) ThrowInputError("{}: cannot map ({})", name, std::strerror(errno));
  const std::shared_ptr<void> owner(map, [size](void* p) { ::munmap(p, size); });
  auto* base = static_cast<uint8_t*>(map);
  Header h;
  std::memcpy(&h, base, sizeof(h));
  if (std::memcmp(h.magic, kMagic, 16) != 0) ThrowInputError("{}: not a drlf cache", name);
  if (h.version != kVersion)
    throw CacheVersionError(
        fmt::format("{}: cache version {}, this drlf reads {}", name, h.version, kVersion));
  if (h.json_size > size - sizeof(Header) || h.data_offset > size)
    ThrowInputError("{}: truncated cache header", name);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(reinterpret_cast<const char*>(base + sizeof(Header)),
                              reinterpret_cast<const char*>(base + sizeof(Header) + h.json_size));
    const auto vec3 = [&](const nlohmann::json& a) {
      return Vec3(a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>());
    };
    const int width = j.at("width").get<int>(), height = j.at("height").get<int>();
    std::vector<DataCamera> cams;
    for (const auto& jc : j.at("cameras")) {
      DataCamera cam;
      Mat34 P;
      const auto& p = jc.at("P");
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 4; ++k) P(r, k) = p.at(4 * r + k).get<double>();
      cam.projection = Projection(P);
      if (!jc.at("grid").is_null())
        cam.grid = GridIndex{jc.at("grid").at(0).get<int>(), jc.at("grid").at(1).get<int>()};
      cam.name = jc.at("name").get<std::string>();
      const int channels = jc.at("channels").get<int>();
      const PixelFormat format = ParseFormat(jc.at("format").get<std::string>(), name);
      const uint64_t offset = jc.at("offset").get<uint64_t>();
      const uint64_t bytes = jc.at("bytes").get<uint64_t>();
      if (width <= 0 || height <= 0 || channels <= 0 ||
          bytes != static_cast<uint64_t>(width) * height * channels * BytesPerChannel(format))
        ThrowInputError("{}: {}: inconsistent view size", name, cam.name);
      if (h.data_offset + offset + bytes > size)
        ThrowInputError("{}: truncated: {} lies past the end of the file", name, cam.name);
      cam.image =
          Image::View(width, height, channels, format,
                      jc.at("srgb").get<bool>() ? ColorEncoding::kSRGB : ColorEncoding::kLinear,
                      owner, base + h.data_offset + offset);
      cams.push_back(std::move(cam));
    }
    std::optional<GridShape> grid;
    if (!j.at("grid").is_null())
      grid = GridShape{j.at("grid").at(0).get<int>(), j.at("grid").at(1).get<int>()};
    const auto& js = j.at("surface");
    CameraSurface surface(vec3(js.at("origin")), vec3(js.at("s_axis")), vec3(js.at("t_axis")));
    surface.OrientNormalToward(vec3(js.at("normal")));
    LightField lf(std::move(cams), grid, surface);
    lf.set_calibrated(j.at("calibrated").get<bool>());
    lf.set_source_format(j.at("source_format").get<std::string>());
    if (!j.at("depth_range").is_null())
      lf.depth_range = std::pair{j.at("depth_range").at(0).get<double>(),
                                 j.at("depth_range").at(1).get<double>()};
    // Optional: caches written before these keys existed have none.
    if (j.contains("default_focus_depth"))
      lf.default_focus_depth = j.at("default_focus_depth").get<double>();
    if (j.contains("default_aperture_diameter"))
      lf.default_aperture_diameter = j.at("default_aperture_diameter").get<double>();
    if (j.contains("provenance")) {
      const auto& jp = j.at("provenance");
      LightFieldProvenance& lp = lf.provenance;
      for (const auto& [key, entry] :
           {std::pair{"grid", &lp.grid}, std::pair{"positions", &lp.positions},
            std::pair{"intrinsics", &lp.intrinsics}, std::pair{"baseline", &lp.baseline},
            std::pair{"disparity_range", &lp.disparity_range},
            std::pair{"default_focus", &lp.default_focus}}) {
        if (!jp.contains(key)) continue;
        const std::string origin = jp.at(key).at(0).get<std::string>();
        std::optional<Origin> o;
        for (int k = 0; k <= static_cast<int>(Origin::kGuessed); ++k)
          if (ToString(static_cast<Origin>(k)) == origin) o = static_cast<Origin>(k);
        if (!o) ThrowInputError("{}: provenance.{}: unknown origin '{}'", name, key, origin);
        *entry = {*o, jp.at(key).at(1).get<std::string>()};
      }
      if (jp.contains("notes")) lp.notes = jp.at("notes").get<std::vector<std::string>>();
    }
    return lf;
  } catch (const nlohmann::json::exception& e) {
    ThrowInputError("{}: malformed cache header: {}", name, e.what());
  } catch (const std::invalid_argument& e) {
    ThrowInputError("{}: {}", name, e.what());
  }
}

}  // namespace drlf
