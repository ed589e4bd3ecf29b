#include "drlf/render/coherent.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "drlf/math/homography.h"
#include "drlf/render/coherent_jobs.h"
#include "drlf/render/coherent_kernels.h"
#include "drlf/util/error.h"
#include "drlf/util/parallel.h"

namespace drlf {

std::string ToString(CoherentPath p) {
  switch (p) {
    case CoherentPath::kShiftAdd: return "shift-add";
    case CoherentPath::kScaledShiftAdd: return "scaled shift-add";
    case CoherentPath::kHomography: return "homography";
    case CoherentPath::kPerRay: return "per-ray";
    case CoherentPath::kPlaneSet: return "plane set";
    case CoherentPath::kReference: return "reference";
  }
  return "?";
}

namespace {

using coherent::IsOnSurface;
using coherent::ToFloat;

// (tx, ty) when H maps (x, y) to (x + tx, y + ty) to within 1e-9 per unit (a pure shift).
std::optional<Vec2> AsTranslation(const Mat3& H) {
  if (H(2, 2) == 0.0) return std::nullopt;
  const Mat3 h = H / H(2, 2);
  const double tol = 1e-9;
  if (std::abs(h(2, 0)) > tol * 1e-3 || std::abs(h(2, 1)) > tol * 1e-3) return std::nullopt;
  if (std::abs(h(0, 0) - 1) > tol || std::abs(h(1, 1) - 1) > tol || std::abs(h(0, 1)) > tol ||
      std::abs(h(1, 0)) > tol)
    return std::nullopt;
  return Vec2(h(0, 2), h(1, 2));
}

// H maps (x, y) to (a x + tx, b y + ty) with a, b > 0 (a scale and a shift, no rotation or
// perspective), to within 1e-9 relative: (a, tx, b, ty).
struct AxisMap {
  double a, tx, b, ty;
};
std::optional<AxisMap> AsAxisMap(const Mat3& H) {
  if (H(2, 2) == 0.0) return std::nullopt;
  const Mat3 h = H / H(2, 2);
  const double tol = 1e-9;
  if (std::abs(h(2, 0)) > tol * 1e-3 || std::abs(h(2, 1)) > tol * 1e-3) return std::nullopt;
  if (!(h(0, 0) > 0 && h(1, 1) > 0) || std::abs(h(0, 1)) > tol * h(0, 0) ||
      std::abs(h(1, 0)) > tol * h(1, 1))
    return std::nullopt;
  return AxisMap{h(0, 0), h(0, 2), h(1, 1), h(1, 2)};
}

// One data camera, or one unpopulated (or excluded) lattice cell that only adds to the
// normaliser, prepared for the frame.
struct Cell {
  const Image* image = nullptr;  // null: normaliser only
  Vec2 st = Vec2::Zero();
  Mat3 H = Mat3::Identity();  // camera pixel from desired pixel
  bool constant_weight = false;
  double weight = 0.0;
  std::optional<Vec2> shift;    // kShiftAdd: the view is the desired image shifted by this
  std::optional<AxisMap> axis;  // kShiftAdd: H is a scale and a shift
  bool simd = false;
  coherent::SpanJob job;
};

struct Frame {
  const LightField* lf = nullptr;
  const RenderSettings* settings = nullptr;
  int width = 0, height = 0;
  std::vector<Cell> cells;
  Mat3 S = Mat3::Identity();   // st from desired pixel (kHomography)
  std::optional<double> norm;  // constant normaliser, when it does not vary per pixel
};

// Per-pixel reconstruction in double precision for views or apertures without a SIMD form; the
// same arithmetic as ReconstructRay, applied camera by camera.
void ScalarSpan(const Frame& f, const Cell& cell, int y, int x0, int x1,
                const coherent::SpanOut& out) {
  const Aperture& aperture = f.settings->aperture;
  for (int x = x0; x < x1; ++x) {
    const int i = x - x0;
    double w = cell.weight;
    if (!cell.constant_weight) {
      const Vec3 h = f.S * Vec3(x, y, 1.0);
      if (h.z() == 0.0) continue;
      const Vec2 st0(h.x() / h.z(), h.y() / h.z());
      const Vec2 d = cell.st - st0;
      w = aperture.Weight(d.x(), d.y());
      if (!(w > 0)) continue;
      if (cell.job.accumulate_norm) out.norm[i] += static_cast<float>(w);
    }
    if (!cell.image) continue;
    const Vec3 h = cell.H * Vec3(x, y, 1.0);
    if (h.z() == 0.0) continue;
    Vec3f c;
    if (!cell.image->Bilerp(h.x() / h.z(), h.y() / h.z(), &c)) continue;
    out.r[i] += static_cast<float>(w * c[0]);
    out.g[i] += static_cast<float>(w * c[1]);
    out.b[i] += static_cast<float>(w * c[2]);
    out.used[i] += static_cast<float>(w);
  }
}

// Accumulators of one tile of the desired image, rows [y0, y1) and columns [x0, x1), each row
// padded for the SIMD kernels. Colour is interleaved RGB (shift-and-add, which adds interleaved
// source rows) or planar (the general kernel).
struct Tile {
  int x0 = 0, x1 = 0, y0 = 0, y1 = 0, pitch = 0;
  bool planar = false;
  std::vector<float> acc, used, norm;
  std::vector<float> s, t;  // planar: the aperture centre of each pixel (per-pixel weights)
  // Shift-add: per tile row, the groups' interior spans [x0, x1] and the weight each adds to used
  // there, in group order (Finish adds them up).
  struct UsedSpan {
    int x0, x1;
    double w;
  };
  std::vector<std::vector<UsedSpan>> used_spans;
  std::vector<double> used_delta;  // Finish's scratch: one row's +w at x0, -w after x1
  // Zeroed accumulators for rows [y0, y1) and columns [x0, x1); the lattice normaliser only when
  // it varies per pixel. A thread reuses its tile's storage from tile to tile (and frame to frame):
  // a tile's task never waits on other parallel work, so no other task can take the thread's
  // tile while it is in use.
  void Reset(int x0_, int x1_, int y0_, int y1_, bool planar_, bool with_norm) {
    x0 = x0_;
    x1 = x1_;
    y0 = y0_;
    y1 = y1_;
    pitch = x1 - x0 + coherent::kPadPixels;
    planar = planar_;
    const size_t rows = static_cast<size_t>(y1 - y0);
    acc.assign(rows * pitch * 3, 0.0f);
    used.assign(rows * pitch, 0.0f);
    norm.assign(with_norm ? rows * pitch : 0, 0.0f);
    s.clear();
    t.clear();
    used_spans.resize(rows);
    for (auto& r : used_spans) r.clear();
  }
  size_t row(int y) const { return static_cast<size_t>(y - y0) * pitch; }
  size_t plane() const { return static_cast<size_t>(y1 - y0) * pitch; }
  float* acc_at(int y) { return acc.data() + row(y) * 3; }  // interleaved
  float* used_at(int y) { return used.data() + row(y); }
  float* norm_at(int y) { return norm.empty() ? nullptr : norm.data() + row(y); }
  // planar: where row y's results go.
  coherent::SpanOut out_at(int y) {
    coherent::SpanOut o;
    o.r = acc.data() + row(y);
    o.g = o.r + plane();
    o.b = o.g + plane();
    o.used = used_at(y);
    o.norm = norm_at(y);
    if (!s.empty()) {
      o.s = s.data() + row(y);
      o.t = t.data() + row(y);
    }
    return o;
  }
};

// Adds cell to columns [x0, x1) of every row of a planar tile.
void Block(const Frame& f, const Cell& cell, Tile& tile, int x0, int x1) {
  coherent::SpanOut out = tile.out_at(tile.y0);
  const int dx = x0 - tile.x0;
  for (float** p : {&out.r, &out.g, &out.b, &out.used, &out.norm})
    if (*p) *p += dx;  // no offset on a null output
  if (out.s) {
    out.s += dx;
    out.t += dx;
  }
  if (cell.simd) {
    coherent::AccumulateBlock(cell.job, x0, x1, tile.y0, tile.y1, out, tile.pitch);
    return;
  }
  for (int y = tile.y0; y < tile.y1; ++y) {
    ScalarSpan(f, cell, y, x0, x1, out);
    for (float** p : {&out.r, &out.g, &out.b, &out.used, &out.norm})
      if (*p) *p += tile.pitch;
  }
}

// Shift-and-add tiles: whole rows of the desired image, so that each view is read in long
// contiguous runs (one per tile).
constexpr int kShiftTileWidth = 512, kShiftTileRows = 32;

// Cameras of a shift-and-add frame with the same integer and float fractional horizontal shift
// (a column of a regular grid): bilinear interpolation is separable, so each camera is
// interpolated vertically into a shared buffer and the group horizontally once.
struct ShiftGroup {
  std::vector<const Cell*> cells;
  int ox = 0;     // floor of the horizontal shift
  float fx = 0;   // its fraction, as the kernels use it
  double tx = 0;  // the first camera's shift, for the border tests
};

std::vector<ShiftGroup> GroupShifts(const std::vector<Cell>& cells) {
  std::vector<ShiftGroup> groups;
  for (const Cell& cell : cells) {
    const double tx = cell.shift->x();
    const int ox = static_cast<int>(std::floor(tx));
    const float fx = static_cast<float>(tx - ox);
    auto it = std::find_if(groups.begin(), groups.end(), [&](const ShiftGroup& g) {
      return g.ox == ox && g.fx == fx && g.cells.front()->image->width() == cell.image->width();
    });
    if (it == groups.end()) {
      groups.push_back({{}, ox, fx, tx});
      it = groups.end() - 1;
    }
    it->cells.push_back(&cell);
  }
  return groups;
}

// Image::Bilerp along one axis of n pixels at coordinate p (on the view: -0.5 <= p <= n - 0.5):
// the two pixels and the fraction of the second, clamped to the pixel centres at the edges.
struct Taps {
  int i0, i1;
  float f;
};
Taps BilerpTaps(double p, int n) {
  const double c = std::clamp(p, 0.0, static_cast<double>(n - 1));
  const int i0 = std::min(static_cast<int>(c), n - 1);
  return {i0, std::min(i0 + 1, n - 1), static_cast<float>(c - i0)};
}

// A camera of a shift group on the rows of a tile where its vertical taps are unclamped.
struct FastRows {
  const Cell* cell = nullptr;
  int iy = 0;                     // floor of the vertical shift: tile row y reads rows y + iy, + 1
  float w = 0, fy = 0;            // the camera's weight and vertical fraction
  uint64_t rows = 0;              // bit y - y0: tile row y takes this camera through the fast path
  const uint8_t* base = nullptr;  // the view's first source column, row 0
  int last_row = 0;               // the view's last row
};

// Up to kMaxSources consecutive FastRows [begin, end) with one decoding table, added together.
struct FastChunk {
  size_t begin = 0, end = 0;
  bool one_fraction = false;  // all with the same vertical fraction
  uint64_t rows = 0;          // the union of their rows
};

// A source row of a camera where Image::Bilerp clamps vertically (near the view's top and
// bottom), with the tile row it adds to and its weight there.
struct ClampedTap {
  int y = 0;
  const uint8_t* src = nullptr;
  const float* lut = nullptr;
  float coeff = 0;
};

// The border pixels of a group and tile (where Image::Bilerp clamps horizontally): skipped (no
// camera's sample on the view), from the group's buffer (all cameras agree that it is on the
// view) or camera by camera.
struct BorderPixel {
  int x = 0;
  enum class Mode { kNone, kShared, kPerCamera } mode = Mode::kNone;
  int ix0 = 0, ix1 = 0;
  float gx = 0;
};

// Scratch of one thread for ShiftAddGroup.
struct ShiftScratch {
  std::vector<float> vertical;  // two rows of the group's vertically interpolated buffer
  std::vector<double> weight;   // per tile row: the weights of the group's cameras on the row
  std::vector<FastRows> fast;
  std::vector<FastChunk> chunks;
  std::vector<ClampedTap> clamped;
};

// What the steps of ShiftAddGroup share: the group's views and the tile's footprint on them.
struct GroupGeometry {
  int wc = 0;            // the views' width
  int ox = 0;            // floor of the group's horizontal shift
  float fx = 0;          // its fraction
  int gxa = 0, gxb = 0;  // interior: x + ox and x + ox + 1 both on the view
  int sc0 = 0, sc1 = 0;  // source columns any pixel of the tile reads
  int64_t n = 0;         // floats in a buffer row: RGB of source columns [sc0, sc1]
  int64_t vpitch = 0;    // floats from one buffer row to the next
  size_t row_bytes = 0;  // bytes of a view row
};

GroupGeometry GeometryOf(const ShiftGroup& group, const Tile& tile) {
  GroupGeometry g;
  g.wc = group.cells.front()->image->width();
  g.ox = group.ox;
  g.fx = group.fx;
  // The rest of the views' footprint is at most two pixels per row (where Bilerp clamps at the
  // border).
  g.gxa = -g.ox;
  g.gxb = g.wc - 2 - g.ox;
  g.sc0 = std::max(0, tile.x0 + g.ox);
  g.sc1 = std::min(g.wc - 1, tile.x1 + g.ox);
  g.n = 3 * static_cast<int64_t>(g.sc1 - g.sc0 + 1);
  g.vpitch = g.n + 3 * coherent::kPadPixels;
  g.row_bytes = static_cast<size_t>(g.wc) * 3;
  return g;
}

// The tile rows whose sample is on a view of height hc shifted vertically by ty (Image::Contains,
// v = y + ty): one run [ya, yb], empty when yb < ya, as v grows with y. Its ends are found near
// their real-number values with the test itself.
std::pair<int, int> RowsOnView(const Tile& tile, double ty, int hc) {
  const auto contains = [&](int y) {
    const double v = y + ty;
    return v >= -0.5 && v <= hc - 0.5;
  };
  const auto near = [&](double y) {
    return static_cast<int>(std::clamp(y, tile.y0 - 1.0, static_cast<double>(tile.y1)));
  };
  int ya = std::max(tile.y0, near(std::ceil(-0.5 - ty)));
  while (ya > tile.y0 && contains(ya - 1)) --ya;
  while (ya < tile.y1 && !contains(ya)) ++ya;
  int yb = std::min(tile.y1 - 1, near(std::floor(hc - 0.5 - ty)));
  while (yb < tile.y1 - 1 && contains(yb + 1)) ++yb;
  while (yb >= ya && !contains(yb)) --yb;
  return {ya, yb};
}

// The group's cameras on the tile, into scratch: the sum of their weights per tile row, their
// fast rows and their clamped taps, which each tile row adds camera by camera, in the cameras'
// order.
void PrepareCameras(const ShiftGroup& group, const Tile& tile, const GroupGeometry& g,
                    ShiftScratch* scratch) {
  scratch->weight.assign(tile.y1 - tile.y0, 0.0);
  scratch->fast.clear();
  scratch->clamped.clear();
  const size_t col_bytes = 3 * static_cast<size_t>(g.sc0);
  for (const Cell* cell_ptr : group.cells) {
    const Cell& cell = *cell_ptr;
    const Image& img = *cell.image;
    const int hc = img.height();
    const double ty = cell.shift->y();
    const int iy = static_cast<int>(std::floor(ty));
    const float fy_fast = static_cast<float>(ty - iy);
    const float w = static_cast<float>(cell.weight);
    const uint8_t* base = img.data<uint8_t>() + col_bytes;
    FastRows fast{&cell, iy, w, fy_fast, 0, base, hc - 1};
    const auto [ya, yb] = RowsOnView(tile, ty, hc);
    for (int y = ya; y <= yb; ++y) scratch->weight[y - tile.y0] += cell.weight;
    // Fast rows: y + iy and y + iy + 1 both on the view.
    const int fa = std::max(ya, -iy), fb = std::min(yb, hc - 2 - iy);
    if (fa <= fb) {
      const int bits = fb - fa + 1;
      fast.rows = (bits == 64 ? ~uint64_t{0} : (uint64_t{1} << bits) - 1) << (fa - tile.y0);
    }
    for (int y = ya; y <= yb; ++y) {
      if (y >= fa && y <= fb) {
        y = fb;
        continue;
      }
      const auto [iy0, iy1, fy] = BilerpTaps(y + ty, hc);
      for (const auto& [r, c] : {std::pair{iy0, w * (1 - fy)}, std::pair{iy1, w * fy}})
        if (c != 0.0f) scratch->clamped.push_back({y, base + r * g.row_bytes, cell.job.lut, c});
    }
    if (fast.rows) scratch->fast.push_back(fast);
  }
  std::stable_sort(scratch->clamped.begin(), scratch->clamped.end(),
                   [](const ClampedTap& p, const ClampedTap& q) { return p.y < q.y; });
}

// Chunks of consecutive cameras with one decoding table, as large as kMaxSources allows and of
// balanced sizes: the more views a call streams at once, the better the memory system keeps up.
// A long run of cameras with one vertical fraction forms its own chunk, whose weighted sum is then
// interpolated once.
void MakeChunks(const std::vector<FastRows>& fast, std::vector<FastChunk>* chunks) {
  chunks->clear();
  constexpr size_t kMax = coherent::kMaxSources;
  for (size_t k0 = 0; k0 < fast.size();) {
    const float* lut = fast[k0].cell->job.lut;
    size_t run = k0 + 1, same = k0 + 1;
    while (run < fast.size() && fast[run].cell->job.lut == lut) ++run;
    while (same < run && same - k0 < kMax && fast[same].fy == fast[k0].fy) ++same;
    const bool one_fraction = same - k0 >= kMax / 2;
    const size_t pieces = (run - k0 + kMax - 1) / kMax;
    const size_t k1 = one_fraction ? same : k0 + (run - k0 + pieces - 1) / pieces;
    FastChunk chunk{k0, k1, one_fraction && k1 - k0 > 1, 0};
    for (size_t k = k0; k < k1; ++k) chunk.rows |= fast[k].rows;
    chunks->push_back(chunk);
    k0 = k1;
  }
}

// The border pixels of the tile: the same taps into the buffer when the group's cameras agree on
// whether the sample is on the view (each decides with its own shift), else camera by camera.
// Returns how many there are.
int FindBorderPixels(const ShiftGroup& group, const Tile& tile, const GroupGeometry& g,
                     std::array<BorderPixel, 4>* border) {
  int borders = 0;
  for (int x : {g.gxa - 2, g.gxa - 1, g.gxb + 1, g.gxb + 2}) {
    if (x < tile.x0 || x >= tile.x1) continue;
    int on = 0;
    for (const Cell* cell : group.cells) {
      const double u = x + cell->shift->x();
      on += u >= -0.5 && u <= g.wc - 0.5;
    }
    if (on == 0) continue;
    BorderPixel& p = (*border)[borders++];
    p.x = x;
    p.mode = on == static_cast<int>(group.cells.size()) ? BorderPixel::Mode::kShared
                                                        : BorderPixel::Mode::kPerCamera;
    const auto [ix0, ix1, gx] = BilerpTaps(x + group.tx, g.wc);
    p.ix0 = ix0;
    p.ix1 = ix1;
    p.gx = gx;
  }
  return borders;
}

// Border pixel p of tile row y, into acc (its RGB) and used: from the complete buffer row vrow
// when shared (wsum: the row's sum of weights), else Image::Bilerp camera by camera.
inline void AddBorderPixel(const ShiftGroup& group, const GroupGeometry& g, const BorderPixel& p,
                           int y, const float* vrow, double wsum, float* acc, float* used) {
  if (p.mode == BorderPixel::Mode::kShared) {
    for (int c = 0; c < 3; ++c)
      acc[c] += (1 - p.gx) * vrow[3 * (p.ix0 - g.sc0) + c] + p.gx * vrow[3 * (p.ix1 - g.sc0) + c];
    *used += static_cast<float>(wsum);
    return;
  }
  for (const Cell* cell : group.cells) {
    const double u = p.x + cell->shift->x();
    if (!(u >= -0.5 && u <= g.wc - 0.5)) continue;
    const Image& img = *cell->image;
    const int hc = img.height();
    const double v = y + cell->shift->y();
    if (!(v >= -0.5 && v <= hc - 0.5)) continue;
    const auto [ix0, ix1, gx] = BilerpTaps(u, g.wc);
    const auto [iy0, iy1, fy] = BilerpTaps(v, hc);
    const uint8_t* r0 = img.data<uint8_t>() + iy0 * g.row_bytes;
    const uint8_t* r1 = img.data<uint8_t>() + iy1 * g.row_bytes;
    const float* lut = cell->job.lut;
    const float w = static_cast<float>(cell->weight);
    for (int c = 0; c < 3; ++c) {
      const float top = (1 - gx) * lut[r0[3 * ix0 + c]] + gx * lut[r0[3 * ix1 + c]];
      const float bottom = (1 - gx) * lut[r1[3 * ix0 + c]] + gx * lut[r1[3 * ix1 + c]];
      acc[c] += w * ((1 - fy) * top + fy * bottom);
    }
    *used += w;
  }
}

// Step y of the walk down the tile (b = y - tile.y0, th its rows): every chunk whose cameras have
// fast rows at y or y - 1 adds their source rows y + iy to buffer rows y (vy) and y - 1 (vy_above);
// the first chunk sets row y rather than adding to it.
inline void AddFastRows(const std::vector<FastRows>& fast, const std::vector<FastChunk>& chunks,
                        int y, int b, int th, const GroupGeometry& g, float* vy, float* vy_above,
                        coherent::RowSources& rs) {
  const int64_t ahead = static_cast<int64_t>(g.row_bytes);  // each camera's next row
  for (size_t ci = 0; ci < chunks.size(); ++ci) {
    const FastChunk& chunk = chunks[ci];
    const bool set = ci == 0;  // sets row y, so every step of it runs
    if (!set && !((chunk.rows >> b) & 1) && !(b > 0 && ((chunk.rows >> (b - 1)) & 1))) continue;
    rs.count = static_cast<int>(chunk.end - chunk.begin);
    rs.shared = chunk.one_fraction;
    rs.a = 1 - fast[chunk.begin].fy;
    rs.b = fast[chunk.begin].fy;
    for (int s = 0; s < rs.count; ++s) {
      const FastRows& c = fast[chunk.begin + s];
      const bool here = b < th && ((c.rows >> b) & 1);
      const bool above = b > 0 && ((c.rows >> (b - 1)) & 1);
      rs.c0[s] = here ? c.w * (1 - c.fy) : 0.0f;
      rs.c1[s] = above ? c.w * c.fy : 0.0f;
      rs.w[s] = here ? c.w : 0.0f;
      rs.shared = rs.shared && here == above;
      rs.src[s] = c.base + std::clamp(y + c.iy, 0, c.last_row) * g.row_bytes;
    }
    coherent::DecodeAddRowsMulti(rs, g.n, fast[chunk.begin].cell->job.lut, vy, vy_above, set,
                                 ahead);
  }
}

// The shift-and-add of one group of views over a tile (Section 7.2 with constant weights): the
// source rows the tile needs are decoded once into linear float and interpolated vertically
// with each camera's weight and fraction into the group's buffer row, which is interpolated
// horizontally with the group's fraction into the tile.
//
// Where a camera's vertical taps are unclamped (every row of its view but the top and bottom
// one), tile row y takes w (1 - fy) of source row y + iy and w fy of row y + iy + 1. So source
// row y + iy adds to buffer rows y and y - 1. The tile is walked down once: at row y every
// camera of the group adds its row y + iy to buffer rows y and y - 1, up to kMaxSources cameras
// per DecodeAddRowsMulti (each code decoded once, the two buffer rows read and written once for
// all of them; the first such call sets row y rather than adding to it). Buffer row y - 1 is
// then complete but for the clamped rows, which are added camera by camera, and goes into the
// tile. So the buffer is two rows that stay in the L1 cache while the group's views stream past.
void ShiftAddGroup(const ShiftGroup& group, Tile& tile, ShiftScratch* scratch) {
  static_assert(kShiftTileRows <= 64, "FastRows::rows is a 64-bit mask");
  const GroupGeometry g = GeometryOf(group, tile);
  if (g.sc0 > g.sc1) return;
  scratch->vertical.resize(static_cast<size_t>(2 * g.vpitch));
  // Buffer row y (y0 - 1 and y1 take the spill of the first and last step and are dropped).
  const auto vertical = [&](int y) { return scratch->vertical.data() + (y & 1) * g.vpitch; };
  PrepareCameras(group, tile, g, scratch);
  MakeChunks(scratch->fast, &scratch->chunks);
  std::array<BorderPixel, 4> border;
  const int borders = FindBorderPixels(group, tile, g, &border);

  const int xa = std::max(tile.x0, g.gxa), xb = std::min(tile.x1 - 1, g.gxb);
  auto tap = scratch->clamped.cbegin();
  // Buffer row y is complete: the clamped taps, then into the tile.
  const auto finish_row = [&](int y) {
    float* vrow = vertical(y);
    for (; tap != scratch->clamped.cend() && tap->y == y; ++tap)
      coherent::DecodeAddRow(tap->src, g.n, tap->lut, tap->coeff, vrow);
    const double wsum = scratch->weight[y - tile.y0];
    if (wsum == 0) return;
    float* acc = tile.acc_at(y);
    float* used = tile.used_at(y);
    for (int k = 0; k < borders; ++k) {
      const int i = border[k].x - tile.x0;
      AddBorderPixel(group, g, border[k], y, vrow, wsum, acc + 3 * i, used + i);
    }
    if (xa <= xb) {
      const float* src = vrow + 3 * (xa + g.ox - g.sc0);
      coherent::AddLerp(src, src + 3, 3 * static_cast<int64_t>(xb - xa + 1), 1 - g.fx, g.fx,
                        acc + 3 * (xa - tile.x0));
      tile.used_spans[y - tile.y0].push_back({xa - tile.x0, xb - tile.x0, wsum});
    }
  };

  const int th = tile.y1 - tile.y0;
  coherent::RowSources rs;
  for (int y = tile.y0; y <= tile.y1; ++y) {
    if (scratch->chunks.empty()) std::fill_n(vertical(y), g.vpitch, 0.0f);
    AddFastRows(scratch->fast, scratch->chunks, y, y - tile.y0, th, g, vertical(y), vertical(y - 1),
                rs);
    if (y > tile.y0) finish_row(y - 1);
  }
}

// Scratch of one thread for ScaledCellTile.
struct ScaledScratch {
  std::vector<float> decoded;       // one source row, columns [c0, c1], linear RGB
  std::vector<float> rows;          // the camera's source rows resampled to the tile's columns, RGB
  std::vector<int> i0, i1;          // per tile column: the horizontal taps, relative to c0
  std::vector<float> fx;            // and the fraction of i1
  std::vector<int32_t> idx0, idx1;  // per value of [va, vb]: the taps' values in `decoded`
  std::vector<float> fv;            // and the fraction
};

// kScaledShiftAdd: one camera, whose homography is x -> a x + tx, y -> b y + ty, over a tile:
// Image::Bilerp at (a x + tx, b y + ty), separably. Each source row the tile's rows need is
// decoded once (its columns [c0, c1] only) and resampled horizontally to the tile's columns on
// the view, [va, vb]; each tile row whose sample is on the view then adds w (1 - fy) and w fy of
// its two resampled rows (contiguous: AddLerp), and w to `used` as a span. With a < 1 (a frame
// larger than the views) there are fewer source rows than tile rows, so the horizontal pass runs
// once per source row instead of once per tile row.
void ScaledCellTile(const Cell& cell, Tile& tile, ScaledScratch* s) {
  const Image& im = *cell.image;
  const AxisMap& m = *cell.axis;
  const int tw = tile.x1 - tile.x0, th = tile.y1 - tile.y0, W = im.width(), H = im.height();
  s->i0.resize(tw);
  s->i1.resize(tw);
  s->fx.resize(tw);
  int va = -1, vb = -1;
  for (int i = 0; i < tw; ++i) {
    const double sx = m.a * (tile.x0 + i) + m.tx;
    if (!(sx >= -0.5 && sx <= W - 0.5)) continue;  // Image::Contains
    if (va < 0) va = i;
    vb = i;
    const Taps t = BilerpTaps(sx, W);
    s->i0[i] = t.i0;
    s->i1[i] = t.i1;
    s->fx[i] = t.f;
  }
  if (va < 0) return;  // a > 0: the columns on the view are [va, vb]
  int jmin = H, jmax = -1;
  for (int r = 0; r < th; ++r) {
    const double sy = m.b * (tile.y0 + r) + m.ty;
    if (!(sy >= -0.5 && sy <= H - 0.5)) continue;
    const Taps v = BilerpTaps(sy, H);
    jmin = std::min(jmin, v.i0);
    jmax = std::max(jmax, v.i1);
  }
  if (jmax < 0) return;
  const int c0 = s->i0[va], c1 = s->i1[vb];
  const int64_t n = 3 * static_cast<int64_t>(c1 - c0 + 1);
  const int64_t nv = 3 * static_cast<int64_t>(vb - va + 1);
  const int64_t stride = nv + 3 * coherent::kPadPixels;
  s->decoded.resize(static_cast<size_t>(n + 3 * coherent::kPadPixels));
  s->rows.resize(static_cast<size_t>((jmax - jmin + 1) * stride));
  const int64_t pitch = static_cast<int64_t>(W) * im.channels();
  const uint8_t* pixels = cell.job.pixels + 3 * static_cast<int64_t>(c0);
  s->idx0.resize(static_cast<size_t>(nv));
  s->idx1.resize(static_cast<size_t>(nv));
  s->fv.resize(static_cast<size_t>(nv));
  for (int i = va; i <= vb; ++i)
    for (int c = 0; c < 3; ++c) {
      const size_t k = static_cast<size_t>(3 * (i - va) + c);
      s->idx0[k] = 3 * (s->i0[i] - c0) + c;
      s->idx1[k] = 3 * (s->i1[i] - c0) + c;
      s->fv[k] = s->fx[i];
    }
  for (int j = jmin; j <= jmax; ++j) {
    std::fill(s->decoded.begin(), s->decoded.begin() + n, 0.0f);
    coherent::DecodeAddRow(pixels + j * pitch, n, cell.job.lut, 1.0f, s->decoded.data());
    coherent::ResampleRow(s->decoded.data(), s->idx0.data(), s->idx1.data(), s->fv.data(), nv,
                          s->rows.data() + (j - jmin) * stride);
  }
  const float w = static_cast<float>(cell.weight);
  for (int r = 0; r < th; ++r) {
    const double sy = m.b * (tile.y0 + r) + m.ty;
    if (!(sy >= -0.5 && sy <= H - 0.5)) continue;
    const Taps v = BilerpTaps(sy, H);
    coherent::AddLerp(s->rows.data() + (v.i0 - jmin) * stride,
                      s->rows.data() + (v.i1 - jmin) * stride, nv, w * (1 - v.f), w * v.f,
                      tile.acc_at(tile.y0 + r) + 3 * va);
    tile.used_spans[r].push_back({va, vb, cell.weight});
  }
}

// Asks for the bytes of cell's view that the general kernel will read for tile: the bounding box
// of the view pixels its corners map to (a quad when the tile is on one side of the horizon), so
// that the next camera's samples arrive while the current one is being added.
void PrefetchFootprint(const Cell& cell, const Tile& tile, int tx0, int tx1) {
  if (!cell.image || !cell.simd) return;
  const Image& img = *cell.image;
  Vec2 a(HUGE_VAL, HUGE_VAL), b(-HUGE_VAL, -HUGE_VAL);
  const double sign = (cell.H * Vec3(tx0, tile.y0, 1.0)).z() < 0 ? -1.0 : 1.0;
  for (int x : {tx0, tx1 - 1})
    for (int y : {tile.y0, tile.y1 - 1}) {
      const Vec3 h = cell.H * Vec3(x, y, 1.0);
      if (!(sign * h.z() > 0)) return;
      const Vec2 uv(h.x() / h.z(), h.y() / h.z());
      a = a.cwiseMin(uv);
      b = b.cwiseMax(uv);
    }
  const int x0 = std::max(0, static_cast<int>(std::floor(a.x()))),
            y0 = std::max(0, static_cast<int>(std::floor(a.y())));
  const int x1 = std::min(img.width() - 1, static_cast<int>(std::ceil(b.x())) + 1);
  const int y1 = std::min(img.height() - 1, static_cast<int>(std::ceil(b.y())) + 1);
  if (x0 > x1 || y0 > y1 || (y1 - y0) > 64) return;
  const auto* bytes = img.data<uint8_t>();
  const size_t row_bytes = static_cast<size_t>(img.width()) * img.channels();
  for (int y = y0; y <= y1; ++y) {
    const uint8_t* p = bytes + y * row_bytes + static_cast<size_t>(x0) * img.channels();
    const uint8_t* end = bytes + y * row_bytes + static_cast<size_t>(x1 + 1) * img.channels();
    for (; p < end; p += 64) __builtin_prefetch(p);
    __builtin_prefetch(end - 1);
  }
}

// Writes a finished tile into the output: Section 4.1's normalisation and the weight image.
void Finish(const Frame& f, Tile& tile, RenderOutput* out) {
  const bool renormalize = f.settings->vignetting == Vignetting::kRenormalize;
  for (int y = tile.y0; y < tile.y1; ++y) {
    const float* acc = tile.planar ? tile.acc.data() + tile.row(y) : tile.acc_at(y);
    const size_t plane = tile.plane();
    float* used = tile.used_at(y);
    const float* norm = tile.norm_at(y);
    if (const auto& spans = tile.used_spans[y - tile.y0]; !spans.empty()) {
      const int tw = tile.x1 - tile.x0;
      tile.used_delta.assign(static_cast<size_t>(tw + 1), 0.0);
      double* delta = tile.used_delta.data();
      for (const Tile::UsedSpan& span : spans) {
        delta[span.x0] += span.w;
        delta[span.x1 + 1] -= span.w;
      }
      double run = 0;
      for (int i = 0; i < tw; ++i) {
        run += delta[i];
        used[i] += static_cast<float>(run);
      }
    }
    const int64_t row = (static_cast<int64_t>(y) * f.width + tile.x0);
    coherent::FinishRow(acc, tile.planar ? static_cast<int64_t>(plane) : 0, used,
                        f.norm ? nullptr : norm, f.norm ? static_cast<float>(*f.norm) : 0.0f,
                        renormalize, tile.x1 - tile.x0, out->color.data<float>() + 3 * row,
                        out->weight.data<float>() + row);
  }
}

void FillSimdJob(const RenderSettings& settings, Cell* cell) {
  coherent::SpanJob& job = cell->job;
  ToFloat(cell->H, job.H);
  job.constant_weight = cell->constant_weight;
  job.weight = static_cast<float>(cell->weight);
  job.cam_s = static_cast<float>(cell->st.x());
  job.cam_t = static_cast<float>(cell->st.y());
  const bool shape_ok = coherent::FillAperture(settings.aperture, &job);
  const bool weights_ok = cell->constant_weight || shape_ok;
  cell->simd = coherent::FillView(cell->image, &job) && weights_ok;
}

// kShiftAdd: every desired ray crosses C at the desired centre, so the cameras and their weights
// are those of one aperture position (exactly as ForEachApertureCamera picks them per ray).
void PrepareConstantAperture(const DesiredCamera& camera, const HPlane& plane, Frame* f) {
  const LightField& lf = *f->lf;
  const RenderSettings& s = *f->settings;
  const Vec2 st0 = lf.surface().st_from_world(camera.projection().centre());
  f->norm = ForEachApertureCamera(lf, st0, s.aperture, s.excluded, [&](int i, double w) {
    Cell cell;
    cell.image = &lf.camera(i).image;
    cell.st = lf.camera(i).st;
    cell.H = PlaneInducedHomography(lf.camera(i).projection, camera.projection(), plane);
    cell.constant_weight = true;
    cell.weight = w;
    cell.job.accumulate_norm = false;
    FillSimdJob(s, &cell);
    if (cell.simd && cell.image->channels() == 3) {
      cell.shift = AsTranslation(cell.H);
      cell.axis = AsAxisMap(cell.H);
    }
    f->cells.push_back(std::move(cell));
  });
}

// Which constant-aperture path the frame's cells take.
CoherentPath ConstantAperturePath(const Frame& f) {
  if (std::all_of(f.cells.begin(), f.cells.end(), [](const Cell& c) { return c.shift; }))
    return CoherentPath::kShiftAdd;
  if (std::all_of(f.cells.begin(), f.cells.end(), [](const Cell& c) { return c.axis; }))
    return CoherentPath::kScaledShiftAdd;
  return CoherentPath::kShiftAdd;  // some camera takes the general kernel with its weight
}

// kHomography: per-pixel aperture centres. Every lattice cell that can weigh on a covered pixel
// is a cell: populated ones sample their view, the rest (outside the grid, or excluded) only add
// to the lattice normaliser, as in ForEachApertureCamera.
void PrepareGeneral(const DesiredCamera& camera, const HPlane& plane, Frame* f) {
  const LightField& lf = *f->lf;
  const RenderSettings& s = *f->settings;
  f->S = StFromDesiredPixel(camera, lf.surface());
  const auto add = [&](int i, const Vec2& st) {
    Cell cell;
    cell.st = st;
    const bool sampled = i >= 0 && (s.excluded.empty() || !s.excluded[i]);
    if (sampled) {
      cell.image = &lf.camera(i).image;
      cell.H = PlaneInducedHomography(lf.camera(i).projection, camera.projection(), plane);
    }
    cell.job.accumulate_norm = lf.grid().has_value();
    if (!sampled && !cell.job.accumulate_norm) return;
    ToFloat(f->S, cell.job.S);
    FillSimdJob(s, &cell);
    f->cells.push_back(std::move(cell));
  };
  if (!lf.grid()) f->norm = s.aperture.Integral();
  coherent::ForEachFrameCell(lf, s.aperture.reach(), add);
}

constexpr int kTileWidth = 256, kTileHeight = 8, kBlockWidth = 64;

}  // namespace

Mat3 StFromDesiredPixel(const DesiredCamera& camera, const CameraSurface& surface) {
  const HPlane c = HPlane::FromPointNormal(surface.origin(), surface.normal());
  // st_from_world is affine: st = G (p - origin) for points p on C.
  Eigen::Matrix<double, 3, 4> st_from_world = Eigen::Matrix<double, 3, 4>::Zero();
  const Vec2 st_o = surface.st_from_world(surface.origin());
  for (int j = 0; j < 3; ++j)
    st_from_world.block<2, 1>(0, j) =
        surface.st_from_world(surface.origin() + Vec3::Unit(j)) - st_o;
  st_from_world.block<2, 1>(0, 3) = st_o - st_from_world.block<2, 3>(0, 0) * surface.origin();
  st_from_world(2, 3) = 1.0;
  return PlaneInducedHomography(st_from_world, camera.projection(), c);
}

namespace {

// kReference, kPerRay, kHomography, or kShiftAdd for every constant-aperture frame (whose cells
// then tell the shift-and-add from the scaled one: ConstantAperturePath).
CoherentPath PathBeforeCells(const LightField& lf, const DesiredCamera& camera,
                             const RenderSettings& settings) {
  if (settings.sampling.active()) return CoherentPath::kReference;  // virtual cameras, occlusion
  // Depth maps, focal surface sets and per-ray apertures (Section 4.3): a plane set with one
  // aperture band by band on the planar paths, the rest with focal points per ray.
  if (!std::holds_alternative<FocalPlane>(settings.focal) || ChoosesPerRay(settings)) {
    if (AsSet(settings.focal) && !settings.shrink_aperture && settings.aperture_scale.empty() &&
        settings.n_best >= 1)
      return CoherentPath::kPlaneSet;
    return coherent::PerRayPathCovers(lf, settings) ? CoherentPath::kPerRay
                                                    : CoherentPath::kReference;
  }
  if (!IsOnSurface(lf.surface(), camera.projection().centre())) return CoherentPath::kHomography;
  return CoherentPath::kShiftAdd;
}

}  // namespace

CoherentPath CoherentPathFor(const LightField& lf, const DesiredCamera& camera,
                             const RenderSettings& settings) {
  if (const auto size = coherent::SharedApertureSize(lf, camera, settings))
    return CoherentPathFor(lf, camera, coherent::WithSharedAperture(settings, *size));
  const CoherentPath path = PathBeforeCells(lf, camera, settings);
  if (path != CoherentPath::kShiftAdd) return path;
  Frame f;
  f.lf = &lf;
  f.settings = &settings;
  PrepareConstantAperture(camera, std::get<FocalPlane>(settings.focal).plane(), &f);
  return ConstantAperturePath(f);
}

RenderOutput RenderCoherent(const LightField& lf, const DesiredCamera& camera,
                            const RenderSettings& settings) {
  RenderOutput out;
  RenderCoherent(lf, camera, settings, &out);
  return out;
}

void RenderCoherent(const LightField& lf, const DesiredCamera& camera,
                    const RenderSettings& settings, RenderOutput* out_ptr) {
  if (!settings.excluded.empty() && settings.excluded.size() != lf.size())
    ThrowInvalidArgument("excluded mask has {} entries for {} cameras", settings.excluded.size(),
                         lf.size());
  if (const auto size = coherent::SharedApertureSize(lf, camera, settings)) {
    RenderCoherent(lf, camera, coherent::WithSharedAperture(settings, *size), out_ptr);
    coherent::FillSharedApertureOutputs(lf, camera, *size, out_ptr);
    return;
  }
  CoherentPath path = PathBeforeCells(lf, camera, settings);
  if (path == CoherentPath::kPlaneSet) {
    coherent::RenderPlaneSetCoherent(lf, camera, settings, out_ptr);
    return;
  }
  if (path == CoherentPath::kReference) {
    *out_ptr = RenderRayTraced(lf, camera, settings);
    return;
  }
  if (path == CoherentPath::kPerRay) {
    coherent::RenderPerRayCoherent(lf, camera, settings, out_ptr);
    return;
  }
  out_ptr->surface_index = Image();  // only per-ray frames have them
  out_ptr->aperture_size = Image();
  // Every pixel of the frame is written (each tile finishes all of its pixels), so images of the
  // right shape are reused as they are.
  RenderOutput& out = *out_ptr;
  const auto fits = [&](const Image& im, int channels) {
    return im.width() == camera.width() && im.height() == camera.height() &&
           im.channels() == channels && im.format() == PixelFormat::kF32 &&
           im.encoding() == ColorEncoding::kLinear;
  };
  if (!fits(out.color, 3)) out.color = MakeRgbImage(camera.width(), camera.height());
  if (!fits(out.weight, 1)) out.weight = Image(camera.width(), camera.height(), 1);
  Frame f;
  f.lf = &lf;
  f.settings = &settings;
  f.width = camera.width();
  f.height = camera.height();
  const HPlane& plane = std::get<FocalPlane>(settings.focal).plane();
  const int wd = f.width, hd = f.height;

  if (path == CoherentPath::kShiftAdd) {
    PrepareConstantAperture(camera, plane, &f);
    path = ConstantAperturePath(f);
    const bool all_shifts =
        std::all_of(f.cells.begin(), f.cells.end(), [](const Cell& c) { return c.shift; });
    if (all_shifts || path == CoherentPath::kScaledShiftAdd) {
      const std::vector<ShiftGroup> groups =
          all_shifts ? GroupShifts(f.cells) : std::vector<ShiftGroup>{};
      const int tiles_x = (wd + kShiftTileWidth - 1) / kShiftTileWidth;
      const int tiles_y = (hd + kShiftTileRows - 1) / kShiftTileRows;
      // Each tile adds the cameras in the same fixed order whatever thread runs it.
      ParallelFor(0, static_cast<int64_t>(tiles_x) * tiles_y, [&](int64_t k) {
        const int tx = static_cast<int>(k % tiles_x), ty = static_cast<int>(k / tiles_x);
        thread_local Tile tile;
        tile.Reset(tx * kShiftTileWidth, std::min(wd, (tx + 1) * kShiftTileWidth),
                   ty * kShiftTileRows, std::min(hd, (ty + 1) * kShiftTileRows), false,
                   !f.norm.has_value());
        if (all_shifts) {
          thread_local ShiftScratch scratch;
          for (const ShiftGroup& g : groups) ShiftAddGroup(g, tile, &scratch);
        } else {
          thread_local ScaledScratch scratch;
          for (const Cell& cell : f.cells) ScaledCellTile(cell, tile, &scratch);
        }
        Finish(f, tile, &out);
      });
      return;
    }
    // Some homography is not a translation: the general kernel with constant weights.
  } else {
    PrepareGeneral(camera, plane, &f);
  }

  const bool per_pixel_weights = path == CoherentPath::kHomography;
  const int tiles_x = (wd + kTileWidth - 1) / kTileWidth;
  const int tiles_y = (hd + kTileHeight - 1) / kTileHeight;
  const double h = settings.aperture.reach();
  float S[9];
  ToFloat(f.S, S);
  ParallelFor(0, static_cast<int64_t>(tiles_x) * tiles_y, [&](int64_t k) {
    const int tx = static_cast<int>(k % tiles_x), ty = static_cast<int>(k / tiles_x);
    thread_local Tile tile;
    tile.Reset(tx * kTileWidth, std::min(wd, (tx + 1) * kTileWidth), ty * kTileHeight,
               std::min(hd, (ty + 1) * kTileHeight), true, true);
    // R_K culling per block of kBlockWidth columns: the block's pixel centres map into C inside
    // the quad of its corners' images when no ray of the block is parallel to C (the
    // denominator keeps one sign); cells whose support square misses that quad's bounding box
    // contribute nothing there.
    const int blocks = (tile.x1 - tile.x0 + kBlockWidth - 1) / kBlockWidth;
    std::vector<Vec2> lo(blocks, Vec2(-HUGE_VAL, -HUGE_VAL)), hi(blocks, Vec2(HUGE_VAL, HUGE_VAL));
    if (per_pixel_weights) {
      for (int k = 0; k < blocks; ++k) {
        const int bx0 = tile.x0 + k * kBlockWidth, bx1 = std::min(tile.x1, bx0 + kBlockWidth);
        const double xs[2] = {static_cast<double>(bx0), static_cast<double>(bx1 - 1)};
        const double ys[2] = {static_cast<double>(tile.y0), static_cast<double>(tile.y1 - 1)};
        int positive = 0, negative = 0;
        Vec2 a(HUGE_VAL, HUGE_VAL), b(-HUGE_VAL, -HUGE_VAL);
        for (double x : xs)
          for (double y : ys) {
            const Vec3 p = f.S * Vec3(x, y, 1.0);
            positive += p.z() > 0;
            negative += p.z() < 0;
            const Vec2 st(p.x() / p.z(), p.y() / p.z());
            a = a.cwiseMin(st);
            b = b.cwiseMax(st);
          }
        if (positive == 4 || negative == 4) {
          const double slack = 1e-4 * (1.0 + b.cwiseAbs().maxCoeff() + a.cwiseAbs().maxCoeff());
          lo[k] = (a.array() - (h + slack)).matrix();
          hi[k] = (b.array() + (h + slack)).matrix();
        }
      }
      // The aperture centres, shared by every camera of the tile.
      tile.s.assign(tile.plane(), 0.0f);
      tile.t.assign(tile.plane(), 0.0f);
      for (int y = tile.y0; y < tile.y1; ++y)
        coherent::StSpan(S, y, tile.x0, tile.x1, tile.s.data() + tile.row(y),
                         tile.t.data() + tile.row(y));
    }
    const auto in_box = [&](const Cell& cell, int k) {
      return cell.st.x() >= lo[k].x() && cell.st.x() <= hi[k].x() && cell.st.y() >= lo[k].y() &&
             cell.st.y() <= hi[k].y();
    };
    // Each cell over the runs of blocks it may weigh on, left to right (its view's rows are
    // then read in order).
    struct Run {
      const Cell* cell;
      int x0, x1;
    };
    std::vector<Run> runs;
    for (const Cell& cell : f.cells)
      for (int k = 0; k < blocks; ++k) {
        if (!in_box(cell, k)) continue;
        const int x0 = tile.x0 + k * kBlockWidth;
        while (k + 1 < blocks && in_box(cell, k + 1)) ++k;
        runs.push_back({&cell, x0, std::min(tile.x1, tile.x0 + (k + 1) * kBlockWidth)});
      }
    for (size_t r = 0; r < runs.size(); ++r) {
      if (r + 1 < runs.size())
        PrefetchFootprint(*runs[r + 1].cell, tile, runs[r + 1].x0, runs[r + 1].x1);
      Block(f, *runs[r].cell, tile, runs[r].x0, runs[r].x1);
    }
    Finish(f, tile, &out);
  });
}

}  // namespace drlf
