#include "map_block.hpp"

#include "../geometry/occupancy.hpp"

#include <formation/world_loader.hpp>

#include <png.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

namespace formation::detail {

namespace {

namespace fs = std::filesystem;


const Marks kNoMarks;

// The keys of a map, from the world file (inline) or the map's own YAML file.
void read_keys(const Reader& p, const YAML::Node& v, const std::string& where, MapBlock& m) {
  for (auto& [k, x] : p.keys(v, where, schema_keys("map"))) {
    const std::string key = where + "." + k;
    if (k == "image") p.set(m.image, x, [&](auto& n) { return p.string(n, key); });
    else if (k == "resolution") p.set(m.resolution, x, [&](auto& n) { return p.number(n, key); });
    else if (k == "occupied_thresh") p.set(m.occupied_thresh, x, [&](auto& n) { return p.number(n, key); });
    else if (k == "free_thresh") p.set(m.free_thresh, x, [&](auto& n) { return p.number(n, key); });
    else if (k == "negate") p.set(m.negate, x, [&](auto& n) { return p.integer(n, key); });
    else if (k == "unknown") p.set(m.unknown, x, [&](auto& n) { return p.string(n, key); });
    else if (k == "mode") p.set(m.mode, x, [&](auto& n) { return p.string(n, key); });
    else {
      // origin: [x, y, yaw] (map_server), or [x, y].
      m.origin_at = p.loc(x);
      if (!x.IsSequence() || (x.size() != 3 && x.size() != 2))
        p.error(x, key + " must be [x, y, yaw], got " + kind_of(x));
      YAML::Node xy(YAML::NodeType::Sequence);
      xy.push_back(x[0]);
      xy.push_back(x[1]);
      m.origin.value = Vec2(p.number(x[0], key + "[0]"), p.number(x[1], key + "[1]"));
      if (std::abs(m.origin.value.x()) > 1e5 || std::abs(m.origin.value.y()) > 1e5)
        p.error(x, key + " must lie within +-1e5 (Box2D computes in single precision)");
      m.origin.at = p.loc(x);
      m.origin.set = true;
      if (x.size() == 3) p.set(m.origin_yaw, x[2], [&](auto& n) { return p.number(n, key + "[2]"); });
    }
  }
  if (!m.image.set) p.error(v, where + " needs 'image' (a PGM or PNG file)");
  if (!m.resolution.set) p.error(v, where + " needs 'resolution' (metres per cell)");
  if (!m.origin.set) p.error(v, where + " needs 'origin: [x, y, yaw]' (the image's bottom-left corner)");
}

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> grey;  // row-major from the top
};

// A binary PGM (P5), 8-bit: the header first, its size checked against the caps, then
// the pixels. Values are scaled to 0..255 when maxval is below 255.
template <class Fail>
Image read_pgm(const std::string& bytes, Fail&& bad) {
  std::size_t i = 2;
  auto skip = [&] {
    for (;;) {
      while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
      if (i < bytes.size() && bytes[i] == '#') {
        while (i < bytes.size() && bytes[i] != '\n') ++i;
        continue;
      }
      return;
    }
  };
  // A header number read whole, however many digits, and shown as written; above 1e15
  // it is only "too large" (every cap is far below).
  auto number = [&](const char* what) {
    skip();
    long long v = 0;
    const std::size_t first = i;
    while (i < bytes.size() && std::isdigit(static_cast<unsigned char>(bytes[i]))) {
      if (v <= 1000000000000000LL) v = v * 10 + (bytes[i] - '0');
      ++i;
    }
    if (i == first) bad(std::string("is not a valid PGM: its header has no ") + what);
    return std::make_pair(v, bytes.substr(first, std::min<std::size_t>(i - first, 40)));
  };
  Image img;
  const auto [w, w_text] = number("width");
  const auto [h, h_text] = number("height");
  const long long maxval = number("maximum value").first;
  if (w < 1 || h < 1) bad("is an empty image (" + w_text + " x " + h_text + ")");
  if (w > kMostMapSide || h > kMostMapSide || static_cast<std::size_t>(w) * static_cast<std::size_t>(h) > kMostMapCells)
    bad("is " + w_text + " x " + h_text + " cells; a map may have at most " +
        std::to_string(kMostMapSide) + " per side and " + std::to_string(kMostMapCells) + " in all");
  if (maxval < 1 || maxval > 255) bad("is a " + std::to_string(maxval) + "-level PGM; only 8-bit PGM (maximum value up to 255) is read");
  if (i >= bytes.size() || !std::isspace(static_cast<unsigned char>(bytes[i]))) bad("is not a valid PGM: its header does not end in a space");
  ++i;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (bytes.size() - i < n)
    bad("is truncated: " + std::to_string(w) + " x " + std::to_string(h) + " needs " + std::to_string(n) +
        " bytes of pixels, it has " + std::to_string(bytes.size() - i));
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.grey.resize(n);
  const auto* src = reinterpret_cast<const std::uint8_t*>(bytes.data() + i);
  if (maxval == 255) std::memcpy(img.grey.data(), src, n);
  else
    for (std::size_t k = 0; k < n; ++k)
      img.grey[k] = static_cast<std::uint8_t>(std::lround(std::min<long long>(src[k], maxval) * 255.0 / maxval));
  return img;
}

// A PNG, grey or colour, to grey by luminance (libpng's own conversion); alpha is ignored.
template <class Fail>
Image read_png(const std::string& bytes, Fail&& bad) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size()))
    bad(std::string("is not a readable PNG: ") + png.message);
  struct Free {
    png_image* p;
    ~Free() { png_image_free(p); }
  } guard{&png};
  const std::size_t w = png.width, h = png.height;
  if (w > static_cast<std::size_t>(kMostMapSide) || h > static_cast<std::size_t>(kMostMapSide) || w * h > kMostMapCells)
    bad("is " + std::to_string(w) + " x " + std::to_string(h) + " cells; a map may have at most " +
        std::to_string(kMostMapSide) + " per side and " + std::to_string(kMostMapCells) + " in all");
  png.format = PNG_FORMAT_GA;
  std::vector<std::uint8_t> ga(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, ga.data(), 0, nullptr)) bad(std::string("could not be decoded: ") + png.message);
  Image img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.grey.resize(w * h);
  for (std::size_t k = 0; k < w * h; ++k) img.grey[k] = ga[2 * k];
  return img;
}

}  // namespace

void parse_map(const Reader& p, const YAML::Node& v, const std::string& world_file, MapBlock& m) {
  m.set = true;
  m.at = p.loc(v);
  const fs::path world_dir = world_file.empty() || world_file.front() == '<' ? fs::path(".")
                                                                             : fs::path(world_file).parent_path();
  if (v.IsScalar()) {
    const std::string name = p.string(v, "map");
    const fs::path path = fs::path(name).is_absolute() ? fs::path(name) : world_dir / name;
    m.file = path.lexically_normal().string();
    m.dir = path.parent_path().string();
    std::string text;
    try {
      text = read_regular_file(m.file, "map file", std::size_t{1} << 20);
    } catch (const LoadError& e) {
      p.error(v, std::string("map: ") + e.what());
    }
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      fail(m.file, loc(e.mark), yaml_problem(e));
    }
    if (!root.IsMap()) fail(m.file, loc(root), "a map_server map file must be a mapping with image, resolution and origin");
    const Reader mr(m.file, kNoMarks);
    read_keys(mr, root, "map", m);
  } else {
    m.dir = world_dir.string();
    read_keys(p, v, "map", m);
  }
}

void compile_map(const std::string& world_file, const MapBlock& m, World& w) {
  const std::string& file = m.file.empty() ? world_file : m.file;
  OccupancyMap map;
  map.resolution = *m.resolution;
  if (!(map.resolution >= 0.01 && map.resolution <= 100))
    fail(file, m.resolution.at, "map.resolution must be from 0.01 to 100 m per cell (Box2D welds smaller cells), got " +
                                    shown(map.resolution));
  map.origin = *m.origin;
  if (m.origin_yaw.set && *m.origin_yaw != 0)
    fail(file, m.origin_yaw.at, "map.origin's yaw is " + shown(*m.origin_yaw) +
                                    ": a turned map is not supported (its yaw must be 0); rotate the image instead");
  map.occupied_thresh = m.occupied_thresh.get_or(0.65);
  map.free_thresh = m.free_thresh.get_or(0.196);
  for (const Field<double>* f : {&m.occupied_thresh, &m.free_thresh})
    if (f->set && !(**f >= 0 && **f <= 1)) fail(file, f->at, "map thresholds must be from 0 to 1, got " + shown(**f));
  if (map.free_thresh > map.occupied_thresh)
    fail(file, m.free_thresh.set ? m.free_thresh.at : m.occupied_thresh.at,
         "map.free_thresh (" + shown(map.free_thresh) + ") must not be above map.occupied_thresh (" +
             shown(map.occupied_thresh) + ")");
  if (m.negate.set && *m.negate != 0 && *m.negate != 1) fail(file, m.negate.at, "map.negate must be 0 or 1");
  map.negate = m.negate.get_or(0) == 1;
  if (m.unknown.set && *m.unknown != "occupied" && *m.unknown != "free")
    fail(file, m.unknown.at, "map.unknown must be 'occupied' or 'free', got '" + *m.unknown + "'");
  map.unknown_occupied = m.unknown.get_or("occupied") == "occupied";
  if (m.mode.set && *m.mode != "trinary")
    fail(file, m.mode.at, "map.mode '" + *m.mode + "' is not supported: cells are occupied, free or unknown (trinary)");

  const fs::path image = fs::path(*m.image).is_absolute() ? fs::path(*m.image) : fs::path(m.dir) / *m.image;
  map.image = image.lexically_normal().string();
  auto bad = [&](const std::string& what) { fail(file, m.image.at, "map image '" + map.image + "' " + what); };
  std::error_code ec;
  if (!fs::exists(image, ec)) bad("does not exist");
  std::string bytes;
  try {
    bytes = read_regular_file(map.image, "map image", kMostMapFileBytes);
  } catch (const LoadError& e) {
    bad(std::string("cannot be read: ") + e.what());
  }
  Image img;
  if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] == '5') img = read_pgm(bytes, bad);
  else if (bytes.size() >= 8 && static_cast<unsigned char>(bytes[0]) == 0x89 && bytes.compare(1, 3, "PNG") == 0)
    img = read_png(bytes, bad);
  else bad("is neither a binary PGM (P5) nor a PNG");
  bytes.clear();
  bytes.shrink_to_fit();
  map.width = img.width;
  map.height = img.height;
  const Vec2 far = map.origin + Vec2(map.width, map.height) * map.resolution;
  if (std::abs(far.x()) > 1e5 || std::abs(far.y()) > 1e5)
    fail(file, m.resolution.at, "the map reaches " + shown(far.x()) + ", " + shown(far.y()) +
                                    ": it must lie within +-1e5 m (Box2D computes in single precision)");
  std::vector<char> occupied(img.grey.size());
  for (std::size_t k = 0; k < occupied.size(); ++k) occupied[k] = occupied_pixel(img.grey[k], map) ? 1 : 0;
  img.grey.clear();
  img.grey.shrink_to_fit();
  label_components(map, occupied);
  occupied.clear();
  occupied.shrink_to_fit();
  if (map.components > kMostMapComponents)
    fail(file, m.image.at, "map image '" + map.image + "' holds " + std::to_string(map.components) +
                               " separate groups of occupied cells; at most " + std::to_string(kMostMapComponents) +
                               " are allowed (each is an obstacle): clear the scan's specks (an opening of the image) "
                               "or raise occupied_thresh");
  const std::vector<CellRect> rects = merge_rectangles(map);
  if (rects.size() > kMostMapRectangles)
    fail(file, m.image.at, "map image '" + map.image + "' merges into " + std::to_string(rects.size()) +
                               " rectangles; at most " + std::to_string(kMostMapRectangles) + " are allowed");
  map.rectangles = rects.size();
  std::vector<std::vector<Capsule>> edges = boundary_edges(map);
  map.first_obstacle = w.obstacles.size();
  for (std::size_t k = 0; k < map.components; ++k) {
    Obstacle o{"map#" + std::to_string(k + 1), Vec2::Zero(), 0.0};
    o.shape = ShapeKind::Map;
    o.component = k + 1;
    o.capsules = std::move(edges[k]);
    for (const Capsule& c : o.capsules) o.radius = std::max({o.radius, c.a.norm(), c.b.norm()});
    w.obstacles.push_back(std::move(o));
  }
  for (const CellRect& r : rects) {
    Vec2 lo, hi, lo2, hi2;
    cell_square(map, r.c0, r.r1 - 1, lo, hi);   // bottom-left cell
    cell_square(map, r.c1 - 1, r.r0, lo2, hi2); // top-right cell
    w.obstacles[map.first_obstacle + r.label - 1].pieces.push_back(
        {lo, Vec2(hi2.x(), lo.y()), hi2, Vec2(lo.x(), hi2.y())});
  }
  w.map = std::move(map);
}

}  // namespace formation::detail
