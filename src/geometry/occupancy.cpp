#include "occupancy.hpp"

#include <cmath>
#include <map>
#include <numeric>
#include <utility>

namespace formation {

std::uint32_t OccupancyMap::label_at(const Vec2& p) const {
  const double fx = std::floor((p.x() - origin.x()) / resolution), fy = std::floor((p.y() - origin.y()) / resolution);
  if (!(fx >= 0 && fy >= 0 && fx < width && fy < height)) return 0;
  const int c = static_cast<int>(fx), r = height - 1 - static_cast<int>(fy);
  return label[static_cast<std::size_t>(r) * width + c];
}

}  // namespace formation

namespace formation::detail {

bool occupied_pixel(std::uint8_t x, const OccupancyMap& m) {
  const double occ = m.negate ? x / 255.0 : (255 - x) / 255.0;
  if (occ > m.occupied_thresh) return true;
  if (occ < m.free_thresh) return false;
  return m.unknown_occupied;
}

void cell_square(const OccupancyMap& m, int c, int r, Vec2& lo, Vec2& hi) {
  const double res = m.resolution;
  lo = Vec2(m.origin.x() + c * res, m.origin.y() + (m.height - 1 - r) * res);
  hi = Vec2(m.origin.x() + (c + 1) * res, m.origin.y() + (m.height - r) * res);
}

void label_components(OccupancyMap& m, const std::vector<char>& occupied) {
  const int W = m.width, H = m.height;
  const std::size_t n = static_cast<std::size_t>(W) * H;
  // Union-find over the cells, joined to their 8 neighbours above and to the left.
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  auto join = [&](std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) parent[b] = a;
    else parent[a] = b;
  };
  m.occupied = 0;
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * W + c;
      if (!occupied[i]) continue;
      ++m.occupied;
      if (c > 0 && occupied[i - 1]) join(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i - 1));
      if (r > 0) {
        const std::size_t up = i - W;
        for (int dc = -1; dc <= 1; ++dc) {
          if (c + dc < 0 || c + dc >= W) continue;
          if (occupied[up + dc]) join(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(up + dc));
        }
      }
    }
  // Each root is its component's first cell in row-major order: number them in that order.
  m.label.assign(n, 0);
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!occupied[i]) continue;
    const std::uint32_t root = find(static_cast<std::uint32_t>(i));
    if (root == i) m.label[i] = ++next;
    else m.label[i] = m.label[root];
  }
  m.components = next;
}

std::vector<std::vector<Capsule>> boundary_edges(const OccupancyMap& m) {
  const int W = m.width, H = m.height;
  std::vector<std::vector<Capsule>> out(m.components);
  auto at = [&](int c, int r) -> std::uint32_t {
    if (c < 0 || r < 0 || c >= W || r >= H) return 0;
    return m.label[static_cast<std::size_t>(r) * W + c];
  };
  const double res = m.resolution, ox = m.origin.x(), oy = m.origin.y();
  auto X = [&](int c) { return ox + c * res; };
  auto Y = [&](int line) { return oy + (H - line) * res; };  // the line above row `line`
  // Horizontal sides: on the line above row r, between row r - 1 and row r.
  for (int line = 0; line <= H; ++line) {
    for (int pass = 0; pass < 2; ++pass) {
      // pass 0: the top sides of row `line` (solid below); pass 1: the bottom sides of row line - 1.
      int c = 0;
      while (c < W) {
        const std::uint32_t l = pass == 0 ? at(c, line) : at(c, line - 1);
        const std::uint32_t other = pass == 0 ? at(c, line - 1) : at(c, line);
        if (l == 0 || other != 0) {
          ++c;
          continue;
        }
        int e = c + 1;
        while (e < W) {
          const std::uint32_t l2 = pass == 0 ? at(e, line) : at(e, line - 1);
          const std::uint32_t o2 = pass == 0 ? at(e, line - 1) : at(e, line);
          if (l2 != l || o2 != 0) break;
          ++e;
        }
        // Solid on the left: a top side runs right to left, a bottom side left to right.
        if (pass == 0) out[l - 1].push_back({Vec2(X(e), Y(line)), Vec2(X(c), Y(line)), 0.0});
        else out[l - 1].push_back({Vec2(X(c), Y(line)), Vec2(X(e), Y(line)), 0.0});
        c = e;
      }
    }
  }
  // Vertical sides: on the line left of column c.
  for (int line = 0; line <= W; ++line) {
    for (int pass = 0; pass < 2; ++pass) {
      // pass 0: left sides of column `line` (solid right); pass 1: right sides of column line - 1.
      int r = 0;
      while (r < H) {
        const std::uint32_t l = pass == 0 ? at(line, r) : at(line - 1, r);
        const std::uint32_t other = pass == 0 ? at(line - 1, r) : at(line, r);
        if (l == 0 || other != 0) {
          ++r;
          continue;
        }
        int e = r + 1;
        while (e < H) {
          const std::uint32_t l2 = pass == 0 ? at(line, e) : at(line - 1, e);
          const std::uint32_t o2 = pass == 0 ? at(line - 1, e) : at(line, e);
          if (l2 != l || o2 != 0) break;
          ++e;
        }
        // Rows r..e-1 span y from Y(e) (bottom) to Y(r) (top). A left side runs down, a right side up.
        if (pass == 0) out[l - 1].push_back({Vec2(X(line), Y(r)), Vec2(X(line), Y(e)), 0.0});
        else out[l - 1].push_back({Vec2(X(line), Y(e)), Vec2(X(line), Y(r)), 0.0});
        r = e;
      }
    }
  }
  return out;
}

std::vector<CellRect> merge_rectangles(const OccupancyMap& m) {
  const int W = m.width, H = m.height;
  std::vector<CellRect> done;
  // The rectangles still growing, by their run (c0, c1).
  std::map<std::pair<int, int>, CellRect> open;
  for (int r = 0; r <= H; ++r) {
    std::map<std::pair<int, int>, CellRect> next;
    if (r < H) {
      const std::uint32_t* row = m.label.data() + static_cast<std::size_t>(r) * W;
      for (int c = 0; c < W;) {
        if (row[c] == 0) {
          ++c;
          continue;
        }
        int e = c + 1;
        while (e < W && row[e] != 0) ++e;
        const auto key = std::make_pair(c, e);
        auto it = open.find(key);
        if (it != open.end()) {
          CellRect grown = it->second;
          grown.r1 = r + 1;
          open.erase(it);
          next.emplace(key, grown);
        } else {
          next.emplace(key, CellRect{c, e, r, r + 1, row[c]});
        }
        c = e;
      }
    }
    for (const auto& kv : open) done.push_back(kv.second);
    open = std::move(next);
  }
  return done;
}

}  // namespace formation::detail
