#include "services/sim/internal/world_tile.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace altpilot::sim::internal {
namespace {

// Columns [*i0, *i1] of the cells whose centers x0 + (i + 0.5)·res lie in [xa, xb], clamped.
bool CellRange(double xa, double xb, double x0, double res, int n, int* i0, int* i1) {
  *i0 = std::max(0, static_cast<int>(std::ceil((xa - x0) / res - 0.5)));
  *i1 = std::min(n - 1, static_cast<int>(std::floor((xb - x0) / res - 0.5)));
  return *i0 <= *i1;
}

// Lowers margin[] to (distance to the segment − half width) over the rectangle that contains the
// segment's capsule of radius half_width + reach, row by row; where it lowers it, curb[] becomes
// the segment's curb height there.
void RasterizeSegment(const Segment& s, double reach, double x0, double y0, double res, int n, float* margin,
                      int16_t* curb) {
  const double r = s.half_width + reach;
  const Eigen::Vector2d ab = s.b - s.a;
  const double len = ab.norm();
  const Eigen::Vector2d u = len > 1e-9 ? Eigen::Vector2d(ab / len) : Eigen::Vector2d(1, 0);
  const Eigen::Vector2d v(-u.y(), u.x());
  const Eigen::Vector2d q[4] = {s.a - r * u - r * v, s.b + r * u - r * v, s.b + r * u + r * v, s.a - r * u + r * v};
  double ylo = q[0].y(), yhi = q[0].y();
  for (const auto& p : q) {
    ylo = std::min(ylo, p.y());
    yhi = std::max(yhi, p.y());
  }
  int j0, j1;
  if (!CellRange(ylo, yhi, y0, res, n, &j0, &j1)) return;
  for (int j = j0; j <= j1; ++j) {
    const double yc = y0 + (j + 0.5) * res;
    double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d& p = q[k];
      const Eigen::Vector2d& p2 = q[(k + 1) % 4];
      if ((p.y() <= yc) == (p2.y() <= yc)) continue;
      const double x = p.x() + (yc - p.y()) * (p2.x() - p.x()) / (p2.y() - p.y());
      xlo = std::min(xlo, x);
      xhi = std::max(xhi, x);
    }
    int i0, i1;
    if (!(xlo <= xhi) || !CellRange(xlo, xhi, x0, res, n, &i0, &i1)) continue;
    const double py = yc - s.a.y();
    float* row = margin + static_cast<size_t>(j) * n;
    int16_t* curb_row = curb + static_cast<size_t>(j) * n;
    for (int i = i0; i <= i1; ++i) {
      const double px = x0 + (i + 0.5) * res - s.a.x();
      const double t = std::clamp(px * u.x() + py * u.y(), 0.0, len);
      const double dx = px - t * u.x(), dy = py - t * u.y();
      const float m = static_cast<float>(std::sqrt(dx * dx + dy * dy) - s.half_width);
      if (m < row[i]) {
        row[i] = m;
        curb_row[i] = s.CurbAt(t);
      }
    }
  }
}

// Fills the cells of one building (even-odd scanline at the cell centers) that the road-side
// profile left as ground.
void RasterizeBuilding(const BuildingShape& b, double x0, double y0, double res, int n, Tile& tile,
                       std::vector<double>& crossings) {
  double ylo = b.ring[0].y(), yhi = ylo;
  for (const auto& p : b.ring) {
    ylo = std::min(ylo, p.y());
    yhi = std::max(yhi, p.y());
  }
  int j0, j1;
  if (!CellRange(ylo, yhi, y0, res, n, &j0, &j1)) return;
  for (int j = j0; j <= j1; ++j) {
    const double yc = y0 + (j + 0.5) * res;
    crossings.clear();
    for (size_t k = 0, l = b.ring.size() - 1; k < b.ring.size(); l = k++) {
      const Eigen::Vector2d& p = b.ring[k];
      const Eigen::Vector2d& p2 = b.ring[l];
      if ((p.y() > yc) == (p2.y() > yc)) continue;
      crossings.push_back(p.x() + (yc - p.y()) * (p2.x() - p.x()) / (p2.y() - p.y()));
    }
    std::sort(crossings.begin(), crossings.end());
    for (size_t k = 0; k + 1 < crossings.size(); k += 2) {
      int i0, i1;
      if (!CellRange(crossings[k], crossings[k + 1], x0, res, n, &i0, &i1)) continue;
      for (int i = i0; i <= i1; ++i) {
        const size_t c = static_cast<size_t>(j) * n + i;
        if (tile.surface[c] == SurfaceClass::kGround) {
          tile.surface[c] = SurfaceClass::kBuilding;
          tile.height_cm[c] = b.height_cm;
        } else if (tile.surface[c] == SurfaceClass::kBuilding) {
          tile.height_cm[c] = std::max(tile.height_cm[c], b.height_cm);
        }
      }
    }
  }
}

void SummarizeBlocks(Tile& tile) {
  const int n = tile.cells, nb = tile.blocks;
  tile.block.assign(static_cast<size_t>(nb) * nb,
                    {std::numeric_limits<int16_t>::min(), std::numeric_limits<int16_t>::max(), 0});
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int16_t h = tile.height_cm[static_cast<size_t>(j) * n + i];
      Tile::Block& b = tile.block[static_cast<size_t>(j / kBlockCells) * nb + i / kBlockCells];
      b.max_cm = std::max(b.max_cm, h);
      b.min_cm = std::min(b.min_cm, h);
    }
  }
}

// Chessboard distance from each open block to the nearest block that is not open (or to the
// outside of the tile), by the two-pass distance transform of Rosenfeld & Pfaltz (1966).
void OpenRadii(const WorldGeometry& g, Tile& tile) {
  const int nb = tile.blocks;
  auto at = [&](int i, int j) -> int { return i < 0 || j < 0 || i >= nb || j >= nb ? 0 : tile.block[j * nb + i].open; };
  for (int j = 0; j < nb; ++j) {
    for (int i = 0; i < nb; ++i) {
      Tile::Block& b = tile.block[j * nb + i];
      const bool open = b.max_cm <= g.low_cm && tile.block_primitive_begin[j * nb + i] == tile.block_primitive_begin[j * nb + i + 1];
      b.open = open ? std::numeric_limits<uint8_t>::max() : 0;
    }
  }
  for (int j = 0; j < nb; ++j) {
    for (int i = 0; i < nb; ++i) {
      Tile::Block& b = tile.block[j * nb + i];
      if (b.open == 0) continue;
      b.open = static_cast<uint8_t>(
          std::min<int>(b.open, 1 + std::min({at(i - 1, j), at(i - 1, j - 1), at(i, j - 1), at(i + 1, j - 1)})));
    }
  }
  for (int j = nb - 1; j >= 0; --j) {
    for (int i = nb - 1; i >= 0; --i) {
      Tile::Block& b = tile.block[j * nb + i];
      if (b.open == 0) continue;
      b.open = static_cast<uint8_t>(
          std::min<int>(b.open, 1 + std::min({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1), at(i - 1, j + 1)})));
    }
  }
}

// Registers every primitive in the blocks its bounding box overlaps (compressed rows).
void RegisterPrimitives(const WorldGeometry& g, const TileSources& src, double x0, double y0, Tile& tile) {
  const int nb = tile.blocks;
  const double bs = g.resolution * kBlockCells;
  auto range = [&](double lo, double hi, double origin, int* b0, int* b1) {
    *b0 = std::max(0, static_cast<int>(std::floor((lo - origin) / bs)));
    *b1 = std::min(nb - 1, static_cast<int>(std::floor((hi - origin) / bs)));
    return *b0 <= *b1;
  };
  std::vector<uint32_t> count(static_cast<size_t>(nb) * nb + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    for (int p : src.primitives) {
      const WorldPrimitive& prim = g.primitives[p];
      int bx0, bx1, by0, by1;
      if (!range(prim.lo.x(), prim.hi.x(), x0, &bx0, &bx1) || !range(prim.lo.y(), prim.hi.y(), y0, &by0, &by1)) continue;
      for (int by = by0; by <= by1; ++by) {
        for (int bx = bx0; bx <= bx1; ++bx) {
          const size_t b = static_cast<size_t>(by) * nb + bx;
          if (pass == 0) {
            ++count[b + 1];
          } else {
            tile.block_primitives[count[b]++] = static_cast<uint32_t>(p);
          }
        }
      }
    }
    if (pass == 0) {
      for (size_t b = 1; b < count.size(); ++b) count[b] += count[b - 1];
      tile.block_primitive_begin = count;
      tile.block_primitives.resize(count.back());
    }
  }
}

}  // namespace

std::shared_ptr<const Tile> RasterizeTile(const WorldGeometry& g, int64_t tx, int64_t ty, const TileSources& src) {
  auto tile = std::make_shared<Tile>();
  const int n = g.tile_cells;
  const size_t cells = static_cast<size_t>(n) * n;
  tile->cells = n;
  tile->blocks = n / kBlockCells;
  const double x0 = tx * g.tile_size, y0 = ty * g.tile_size, res = g.resolution;

  std::vector<float> margin(cells, std::numeric_limits<float>::infinity());
  std::vector<int16_t> curb(cells, g.profile.curb_cm);
  for (int s : src.segments) {
    RasterizeSegment(g.segments[s], g.profile.reach, x0, y0, res, n, margin.data(), curb.data());
  }
  tile->surface.resize(cells);
  tile->height_cm.resize(cells);
  for (size_t c = 0; c < cells; ++c) {
    tile->surface[c] = g.profile.ClassOf(margin[c]);
    tile->height_cm[c] = g.profile.HeightOf(tile->surface[c], curb[c]);
  }
  std::vector<double> crossings;
  for (int b : src.buildings) RasterizeBuilding(g.buildings[b], x0, y0, res, n, *tile, crossings);
  SummarizeBlocks(*tile);
  RegisterPrimitives(g, src, x0, y0, *tile);
  OpenRadii(g, *tile);
  return tile;
}

}  // namespace altpilot::sim::internal
