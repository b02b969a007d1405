// A run folder as an MCAP file for Foxglove (docs/mcap.md): the channels /scene, /tf,
// /metrics, /events and /world, their messages JSON under the JSON Schemas of schemas.cpp,
// made from the folder's files alone, so `formation export` and `run --mcap` give the
// same bytes.
#include <formation/mcap.hpp>
#include <formation/output_dir.hpp>
#include <formation/version.hpp>
#include <formation/world_loader.hpp>

#include "../csv_file.hpp"
#include "../geometry/polygon.hpp"
#include "../output.hpp"
#include "schemas.hpp"
#include "writer.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

namespace formation {
namespace detail::mcap {
namespace {

using nlohmann::ordered_json;
namespace fs = std::filesystem;

const ordered_json kIdentity = {{"x", 0.0}, {"y", 0.0}, {"z", 0.0}, {"w", 1.0}};

std::uint64_t nanoseconds(double t) { return static_cast<std::uint64_t>(std::llround(std::max(t, 0.0) * 1e9)); }
ordered_json stamp(std::uint64_t ns) { return {{"sec", ns / 1000000000u}, {"nsec", ns % 1000000000u}}; }
ordered_json point(double x, double y, double z = 0) { return {{"x", x}, {"y", y}, {"z", z}}; }
ordered_json yaw(double theta) {
  return {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(theta / 2)}, {"w", std::cos(theta / 2)}};
}
ordered_json pose(double x, double y, double z, const ordered_json& q = kIdentity) {
  return {{"position", point(x, y, z)}, {"orientation", q}};
}
ordered_json colour(int r, int g, int b, double a = 1.0) { return {{"r", r / 255.0}, {"g", g / 255.0}, {"b", b / 255.0}, {"a", a}}; }

// A SceneEntity with every list Foxglove's schema requires, empty.
ordered_json entity(const std::string& id, std::uint64_t ns) {
  ordered_json e;
  e["timestamp"] = stamp(ns);
  e["frame_id"] = "world";
  e["id"] = id;
  e["lifetime"] = {{"sec", 0}, {"nsec", 0}};
  e["frame_locked"] = false;
  for (const char* k : {"metadata", "arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"})
    e[k] = ordered_json::array();
  return e;
}

ordered_json cylinder(double x, double y, double r, double h, const ordered_json& c) {
  return {{"pose", pose(x, y, h / 2)}, {"size", point(2 * r, 2 * r, h)}, {"bottom_scale", 1.0}, {"top_scale", 1.0}, {"color", c}};
}

double number(const std::string& s) { return s.empty() ? NAN : std::strtod(s.c_str(), nullptr); }

// JSON text written directly for what repeats every state (each robot's entity and
// frame): a thousand robots' worth through nlohmann's tree cost twice the run.
void num(std::string& o, double v) {
  if (!std::isfinite(v)) v = 0;  // cannot happen for a run's state; JSON has no infinity
  detail::append_number(o, v);
}
void time_text(std::string& o, std::uint64_t ns) {
  o += "{\"sec\":" + std::to_string(ns / 1000000000u) + ",\"nsec\":" + std::to_string(ns % 1000000000u) + "}";
}
void vec_text(std::string& o, double x, double y, double z) {
  o += "{\"x\":";
  num(o, x);
  o += ",\"y\":";
  num(o, y);
  o += ",\"z\":";
  num(o, z);
  o += '}';
}
void yaw_text(std::string& o, double theta) {
  o += "{\"x\":0,\"y\":0,\"z\":";
  num(o, std::sin(theta / 2));
  o += ",\"w\":";
  num(o, std::cos(theta / 2));
  o += '}';
}
// An arrow's direction to six significant digits (the frame on /tf keeps every digit).
void short_yaw_text(std::string& o, double theta) {
  char b[96];
  std::snprintf(b, sizeof b, "{\"x\":0,\"y\":0,\"z\":%.6g,\"w\":%.6g}", std::sin(theta / 2), std::cos(theta / 2));
  o += b;
}
void pose_text(std::string& o, double x, double y, double z, const double* theta) {
  o += "{\"position\":";
  vec_text(o, x, y, z);
  o += ",\"orientation\":";
  if (theta) short_yaw_text(o, *theta);
  else o += "{\"x\":0,\"y\":0,\"z\":0,\"w\":1}";
  o += '}';
}
// A robot's entity: a cylinder of its radius in its role's colour, an arrow along its
// heading (or velocity), and its role.
void robot_text(std::string& o, const std::string& quoted_id, std::uint64_t ns, double x, double y, double radius,
                double theta, const char* role) {
  static const char* const kColour[] = {"{\"r\":0.588,\"g\":0.078,\"b\":0.098,\"a\":1}",   // leader
                                        "{\"r\":0.122,\"g\":0.467,\"b\":0.706,\"a\":1}",   // follower
                                        "{\"r\":0.549,\"g\":0.549,\"b\":0.549,\"a\":1}"};  // failed
  const int c = role[0] == 'l' ? 0 : role[0] == 'f' && role[1] == 'o' ? 1 : 2;
  o += "{\"timestamp\":";
  time_text(o, ns);
  o += ",\"frame_id\":\"world\",\"id\":";
  o += quoted_id;
  o += ",\"lifetime\":{\"sec\":0,\"nsec\":0},\"frame_locked\":false,\"metadata\":[{\"key\":\"role\",\"value\":\"";
  o += role;
  o += "\"}],\"arrows\":[{\"pose\":";
  pose_text(o, x, y, 0.35, &theta);
  o += ",\"shaft_length\":";
  num(o, radius * 1.2);
  o += ",\"shaft_diameter\":";
  num(o, radius * 0.2);
  o += ",\"head_length\":";
  num(o, radius * 0.5);
  o += ",\"head_diameter\":";
  num(o, radius * 0.5);
  o += ",\"color\":{\"r\":0.078,\"g\":0.078,\"b\":0.078,\"a\":1}}],\"cubes\":[],\"spheres\":[],\"cylinders\":[{\"pose\":";
  pose_text(o, x, y, 0.15, nullptr);
  o += ",\"size\":";
  vec_text(o, 2 * radius, 2 * radius, 0.3);
  o += ",\"bottom_scale\":1,\"top_scale\":1,\"color\":";
  o += kColour[c];
  o += "}],\"lines\":[],\"triangles\":[],\"texts\":[],\"models\":[]}";
}

// The obstacles of world.json as scene entities at their start (a moving one at `at`).
ordered_json obstacle_entity(const ordered_json& o, std::uint64_t ns, double x, double y) {
  const std::string name = o.value("name", std::string("obstacle"));
  ordered_json e = entity("obstacle/" + name, ns);
  const ordered_json grey = colour(154, 154, 154);
  const std::string shape = o.value("shape", std::string("disc"));
  const double dx = x - o["position"][0].get<double>(), dy = y - o["position"][1].get<double>();
  if (shape == "disc") {
    e["cylinders"].push_back(cylinder(x, y, o["radius"].get<double>(), 0.5, grey));
  } else if (shape == "box") {
    const double a = o.value("angle", 0.0) * 3.14159265358979323846 / 180;
    e["cubes"].push_back({{"pose", pose(x, y, 0.25, yaw(a))},
                          {"size", point(o["size"][0].get<double>(), o["size"][1].get<double>(), 0.5)},
                          {"color", grey}});
  } else if (shape == "wall") {
    ordered_json pts = ordered_json::array();
    for (const auto& p : o["points"]) pts.push_back(point(p[0].get<double>() + dx, p[1].get<double>() + dy, 0.25));
    e["lines"].push_back({{"type", 0}, {"pose", pose(0, 0, 0)}, {"thickness", o["thickness"].get<double>()},
                          {"scale_invariant", false}, {"points", pts}, {"color", grey},
                          {"colors", ordered_json::array()}, {"indices", ordered_json::array()}});
  } else {  // a polygon: its convex pieces, each a fan of triangles
    std::vector<Vec2> ccw;
    for (const auto& p : o["vertices"]) ccw.emplace_back(p[0].get<double>() + dx, p[1].get<double>() + dy);
    ordered_json pts = ordered_json::array();
    for (const auto& piece : convex_pieces(ccw))
      for (std::size_t k = 1; k + 1 < piece.size(); ++k)
        for (const Vec2& v : {piece[0], piece[k], piece[k + 1]}) pts.push_back(point(v.x(), v.y(), 0));
    e["triangles"].push_back({{"pose", pose(0, 0, 0)}, {"points", pts}, {"color", grey}, {"colors", ordered_json::array()},
                              {"indices", ordered_json::array()}});
  }
  return e;
}

// The map's merged rectangles, as the loader makes them: the map block of world.json
// loaded again in a world of one probe robot clear of it.
std::vector<std::array<double, 4>> map_rectangles(const ordered_json& map, const fs::path& dir) {
  std::vector<std::array<double, 4>> out;
  const double ox = map["origin"][0].get<double>(), oy = map["origin"][1].get<double>();
  std::ostringstream y;
  y.precision(17);
  y << "goal: {position: [" << ox - 20 << ", " << oy - 20 << "]}\n"
    << "robots:\n  - {name: probe, position: [" << ox - 20 << ", " << oy - 25 << "], leader: true}\n"
    << "map: {image: " << ordered_json(map["image"].get<std::string>()).dump() << ", resolution: " << map.value("resolution", 0.05)
    << ", origin: [" << ox << ", " << oy << ", 0], occupied_thresh: " << map.value("occupied_thresh", 0.65)
    << ", free_thresh: " << map.value("free_thresh", 0.196) << ", negate: " << map.value("negate", 0)
    << ", unknown: " << map.value("unknown", std::string("occupied")) << "}\n";
  const World w = load_world_string(y.str(), (dir / "world.json").string());
  for (const Obstacle& o : w.obstacles)
    if (o.shape == ShapeKind::Map)
      for (const auto& piece : o.pieces) {
        std::array<double, 4> r{INFINITY, INFINITY, -INFINITY, -INFINITY};
        for (const Vec2& p : piece) {
          r[0] = std::min(r[0], o.position.x() + p.x());
          r[1] = std::min(r[1], o.position.y() + p.y());
          r[2] = std::max(r[2], o.position.x() + p.x());
          r[3] = std::max(r[3], o.position.y() + p.y());
        }
        out.push_back(r);
      }
  return out;
}

ordered_json read_json(const fs::path& p, bool required) {
  if (!required && !fs::exists(p)) return nullptr;
  try {
    return ordered_json::parse(read_run_file(p.string()));
  } catch (const ordered_json::exception& e) {
    throw OutputError(p.string() + ": not JSON: " + e.what());
  }
}

// world.json as the export reads it: every key it uses of the kind it needs, or an
// OutputError naming the key (a hand-edited file, not a crash).
void check_world(const ordered_json& w, const std::string& file) {
  auto bad = [&](const std::string& key, const std::string& want) {
    throw OutputError(file + ": '" + key + "' must be " + want + "; not a world.json formation run wrote");
  };
  auto pair = [](const ordered_json& v) { return v.is_array() && v.size() >= 2 && v[0].is_number() && v[1].is_number(); };
  if (!w.is_object()) bad("the file", "a mapping of keys");
  if (!w.contains("robots") || !w["robots"].is_array() || w["robots"].empty()) bad("robots", "a list of robots");
  for (std::size_t i = 0; i < w["robots"].size(); ++i) {
    const ordered_json& r = w["robots"][i];
    if (!r.is_object() || !r.contains("name") || !r["name"].is_string()) bad("robots[" + std::to_string(i) + "].name", "a text");
    if (r.contains("radius") && !r["radius"].is_number()) bad("robots[" + std::to_string(i) + "].radius", "a number");
  }
  if (!w.contains("goal") || !w["goal"].is_object() || !w["goal"].contains("position") || !pair(w["goal"]["position"]))
    bad("goal.position", "[x, y]");
  if (w.contains("obstacles")) {
    if (!w["obstacles"].is_array()) bad("obstacles", "a list");
    for (std::size_t k = 0; k < w["obstacles"].size(); ++k) {
      const ordered_json& o = w["obstacles"][k];
      const std::string at = "obstacles[" + std::to_string(k) + "]";
      if (!o.is_object() || !o.contains("position") || !pair(o["position"])) bad(at + ".position", "[x, y]");
      const std::string shape = o.contains("shape") && o["shape"].is_string() ? o["shape"].get<std::string>() : "disc";
      auto points = [&](const char* key) {
        if (!o.contains(key) || !o[key].is_array() || o[key].size() < 2) bad(at + "." + key, "a list of [x, y]");
        for (const auto& p : o[key])
          if (!pair(p)) bad(at + "." + key, "a list of [x, y]");
      };
      if (shape == "disc" && !(o.contains("radius") && o["radius"].is_number())) bad(at + ".radius", "a number");
      if (shape == "box" && !(o.contains("size") && pair(o["size"]))) bad(at + ".size", "[width, height]");
      if (shape == "wall") {
        points("points");
        if (!(o.contains("thickness") && o["thickness"].is_number())) bad(at + ".thickness", "a number");
      }
      if (shape == "polygon") points("vertices");
    }
  }
  if (w.contains("map")) {
    const ordered_json& m = w["map"];
    if (!m.is_object() || !m.contains("image") || !m["image"].is_string()) bad("map.image", "the image's file name");
    if (!m.contains("origin") || !pair(m["origin"])) bad("map.origin", "[x, y] in metres");
    for (const char* k : {"resolution", "occupied_thresh", "free_thresh", "negate"})
      if (m.contains(k) && !m[k].is_number()) bad(std::string("map.") + k, "a number");
  }
}

CsvFile optional_csv(const fs::path& p) { return fs::exists(p) ? read_csv_file(p.string()) : CsvFile{}; }

// Rows of a per-state file by step.
std::map<std::int64_t, std::vector<const std::vector<std::string>*>> by_step(const CsvFile& f, const std::string& file) {
  std::map<std::int64_t, std::vector<const std::vector<std::string>*>> out;
  if (f.head.empty()) return out;
  const std::size_t s = f.column("step", file);
  for (const auto& row : f.rows) out[std::atoll(row[s].c_str())].push_back(&row);
  return out;
}

}  // namespace
}  // namespace detail::mcap

namespace detail::mcap {
std::string mcap_of(const std::string& run_dir, const McapOptions& options);
}  // namespace detail::mcap

std::string mcap_of_run(const std::string& run_dir, const McapOptions& options) {
  // A key of world.json of another kind than checked (a hand-edited file) is the file's
  // error, named as such, never an internal one.
  try {
    return detail::mcap::mcap_of(run_dir, options);
  } catch (const nlohmann::json::exception& e) {
    throw OutputError((std::filesystem::path(run_dir) / "world.json").string() + ": not a world.json formation run wrote (" +
                      e.what() + ")");
  }
}

std::string detail::mcap::mcap_of(const std::string& run_dir, const McapOptions& options) {
  using namespace detail::mcap;
  using detail::CsvFile;
  namespace fs = std::filesystem;
  if (options.every < 1) throw OutputError("--mcap-every must be 1 or more");
  const fs::path dir(run_dir);
  const ordered_json world = read_json(dir / "world.json", true);
  check_world(world, (dir / "world.json").string());
  const std::string tf_file = (dir / "trajectory.csv").string();
  const CsvFile traj = detail::read_csv_file(tf_file);
  std::vector<std::string> names;
  std::string leader;
  for (const auto& r : world["robots"]) {
    names.push_back(r.value("name", std::string()));
    if (r.value("leader", false)) leader = names.back();
  }
  const std::size_t n = names.size();
  std::vector<std::string> quoted, quoted_ids;
  std::vector<double> radii;
  for (std::size_t i = 0; i < n; ++i) {
    quoted.push_back(ordered_json(names[i]).dump());
    quoted_ids.push_back(ordered_json("robot/" + names[i]).dump());
    radii.push_back(world["robots"][i].value("radius", 0.5));
  }
  if (n == 0 || traj.rows.size() % n != 0) throw OutputError(tf_file + ": its rows do not fit the world's robots");
  const std::size_t cs = traj.column("step", tf_file), ct = traj.column("t", tf_file), cx = traj.column("x", tf_file),
                    cy = traj.column("y", tf_file), cvx = traj.column("vx", tf_file), cvy = traj.column("vy", tf_file);
  const bool headings = traj.has("theta");
  const std::size_t cth = headings ? traj.column("theta", tf_file) : 0;

  const std::string ff = (dir / "formation.csv").string(), cf = (dir / "clearances.csv").string(),
                    ef = (dir / "events.csv").string(), sf = (dir / "slots.csv").string(),
                    of = (dir / "obstacles.csv").string(), xf = (dir / "escapes.csv").string(),
                    nf = (dir / "network.csv").string(), yf = (dir / "safety.csv").string(),
                    pf = (dir / "path.csv").string(), kf = (dir / "carrot.csv").string();
  const CsvFile formation = optional_csv(ff), clear = optional_csv(cf), events = optional_csv(ef), slots = optional_csv(sf),
                obstacles = optional_csv(of), escapes = optional_csv(xf), network = optional_csv(nf),
                safety = optional_csv(yf), path = optional_csv(pf), carrot = optional_csv(kf);
  const auto formation_at = by_step(formation, ff), clear_at = by_step(clear, cf), slots_at = by_step(slots, sf),
             obstacles_at = by_step(obstacles, of), network_at = by_step(network, nf), safety_at = by_step(safety, yf);
  const double tolerance =
      world.contains("formation") && world["formation"].is_object() ? world["formation"].value("formed_tolerance", 0.25) : NAN;

  Writer w(std::string("formation ") + version());
  std::error_code size_ec;
  const auto csv_bytes = fs::file_size(tf_file, size_ec);
  if (!size_ec) w.reserve(static_cast<std::size_t>(csv_bytes / 2 / static_cast<std::uintmax_t>(options.every)) + (1 << 20));
  const std::uint16_t scene_s = w.schema("foxglove.SceneUpdate", "jsonschema", scene_update_schema());
  const std::uint16_t tf_s = w.schema("foxglove.FrameTransforms", "jsonschema", frame_transforms_schema());
  const std::uint16_t log_s = w.schema("foxglove.Log", "jsonschema", log_schema());
  const std::uint16_t metrics_s = w.schema("formation.Metrics", "jsonschema", metrics_schema());
  const std::uint16_t world_s = w.schema("formation.World", "jsonschema", world_schema());
  const std::uint16_t world_c = w.channel(world_s, "/world", "json");
  const std::uint16_t scene_c = w.channel(scene_s, "/scene", "json");
  const std::uint16_t tf_c = w.channel(tf_s, "/tf", "json");
  const std::uint16_t metrics_c = w.channel(metrics_s, "/metrics", "json");
  const std::uint16_t events_c = w.channel(log_s, "/events", "json");

  // The states kept: every `every`-th recorded state and the last.
  const std::size_t states = traj.rows.size() / n;
  std::vector<std::size_t> kept;
  for (std::size_t k = 0; k < states; k += static_cast<std::size_t>(options.every)) kept.push_back(k);
  if (!kept.empty() && kept.back() != states - 1) kept.push_back(states - 1);

  // Events by time, each at the first kept state at or after it (written in time order).
  // Each one logged also changes who leads and who has failed, for the robots' roles.
  const bool any_events = !events.head.empty();
  const std::size_t es = any_events ? events.column("t", ef) : 0, ek = any_events ? events.column("event", ef) : 0,
                    esub = any_events ? events.column("subject", ef) : 0, edet = any_events ? events.column("detail", ef) : 0;
  std::set<std::string> failed;
  std::size_t next_event = 0;
  auto log_events_until = [&](double t, bool all) {
    for (; next_event < events.rows.size(); ++next_event) {
      const auto& e = events.rows[next_event];
      const double at = number(e[es]);
      if (!all && at > t + 1e-12) break;
      const std::string& kind = e[ek];
      ordered_json m;
      m["timestamp"] = stamp(nanoseconds(at));
      m["level"] = kind == "fail" || kind == "stall" ? 3 : 2;  // WARNING, INFO
      m["message"] = kind + " " + e[esub] + (e[edet].empty() ? "" : " " + e[edet]);
      m["name"] = "formation";
      m["file"] = "events.csv";
      m["line"] = static_cast<std::uint32_t>(next_event + 2);
      w.message(events_c, nanoseconds(at), m.dump());
      if (kind == "leader") leader = e[esub];
      if (kind == "fail") failed.insert(e[esub]);
    }
  };

  std::size_t next_escape = 0;
  const std::size_t xs = escapes.head.empty() ? 0 : escapes.column("t", xf);
  // The path (docs/paths.md): path.csv's paths as line strips, numbered as its `plan`
  // column (0 alone without it); carrot.csv's carrot per state, and which path held.
  std::vector<ordered_json> paths;
  if (!path.head.empty()) {
    const std::size_t px = path.column("x", pf), py = path.column("y", pf);
    const bool numbered = path.has("plan");
    for (const auto& r : path.rows) {
      const long long k = numbered ? std::atoll(r[path.column("plan", pf)].c_str()) : 0;
      if (k < 0 || k > static_cast<long long>(paths.size())) throw OutputError(pf + ": its plans are out of order");
      if (k == static_cast<long long>(paths.size())) paths.push_back(ordered_json::array());
      paths.back().push_back(point(number(r[px]), number(r[py]), 0.05));
    }
  }
  const auto carrot_at = by_step(carrot, kf);
  std::size_t path_now = 0;
  bool first = true;
  for (std::size_t k : kept) {
    const auto& row0 = traj.rows[k * n];
    const double t = number(row0[ct]);
    const std::int64_t step = std::atoll(row0[cs].c_str());
    const std::uint64_t ns = nanoseconds(t);
    if (first) w.message(world_c, ns, world.dump());
    log_events_until(t, false);  // the events up to this state

    // /tf: world -> ROBOT for each robot; /scene: each robot's entity, then the rest.
    std::string tf = "{\"transforms\":[";
    std::string robots;
    for (std::size_t i = 0; i < n; ++i) {
      const auto& r = traj.rows[k * n + i];
      const double x = number(r[cx]), y = number(r[cy]), vx = number(r[cvx]), vy = number(r[cvy]);
      const double theta = headings ? number(r[cth]) : (std::hypot(vx, vy) > 1e-9 ? std::atan2(vy, vx) : 0.0);
      if (i) tf += ',';
      tf += "{\"timestamp\":";
      time_text(tf, ns);
      tf += ",\"parent_frame_id\":\"world\",\"child_frame_id\":" + quoted[i] + ",\"translation\":";
      vec_text(tf, x, y, 0);
      tf += ",\"rotation\":";
      if (headings) yaw_text(tf, theta);
      else tf += "{\"x\":0,\"y\":0,\"z\":0,\"w\":1}";
      tf += '}';
      const bool down = failed.count(names[i]) > 0, leads = names[i] == leader && !down;
      if (i) robots += ',';
      robot_text(robots, quoted_ids[i], ns, x, y, radii[i], theta, down ? "failed" : leads ? "leader" : "follower");
    }
    tf += "]}";
    ordered_json scene;
    scene["deletions"] = ordered_json::array();
    scene["entities"] = ordered_json::array();
    ordered_json goal = entity("goal", ns);
    const ordered_json& g = world["goal"];
    goal["cylinders"].push_back(cylinder(g["position"][0].get<double>(), g["position"][1].get<double>(),
                                         g.value("tolerance", 0.5), 0.02, colour(44, 160, 44, 0.5)));
    scene["entities"].push_back(goal);
    if (!paths.empty()) {
      ordered_json e = entity("path", ns);
      if (const auto it = carrot_at.find(step); it != carrot_at.end()) {
        const auto& r = *it->second.front();
        path_now = std::min(paths.size() - 1, static_cast<std::size_t>(std::max(0LL, std::atoll(r[carrot.column("plan", kf)].c_str()))));
        e["spheres"].push_back({{"pose", pose(number(r[carrot.column("x", kf)]), number(r[carrot.column("y", kf)]), 0.05)},
                                {"size", point(0.2, 0.2, 0.1)}, {"color", colour(110, 15, 15)}});
      }
      e["lines"].push_back({{"type", 0}, {"pose", pose(0, 0, 0)}, {"thickness", 2.0}, {"scale_invariant", true},
                            {"points", paths[path_now]}, {"color", colour(214, 39, 40, 0.8)},
                            {"colors", ordered_json::array()}, {"indices", ordered_json::array()}});
      scene["entities"].push_back(e);
    }
    if (const auto it = slots_at.find(step); it != slots_at.end()) {
      ordered_json e = entity("slots", ns);
      for (const auto* r : it->second) {
        const double x = number((*r)[slots.column("x", sf)]), y = number((*r)[slots.column("y", sf)]);
        if (std::isfinite(x) && std::isfinite(y))
          e["spheres"].push_back({{"pose", pose(x, y, 0.05)}, {"size", point(0.25, 0.25, 0.1)}, {"color", colour(31, 119, 180, 0.4)}});
      }
      scene["entities"].push_back(e);
    }
    for (; next_escape < escapes.rows.size() && number(escapes.rows[next_escape][xs]) <= t + 1e-12; ++next_escape) {
      const auto& r = escapes.rows[next_escape];
      ordered_json e = entity("escape/" + std::to_string(next_escape), ns);
      e["cylinders"].push_back(cylinder(number(r[escapes.column("x", xf)]), number(r[escapes.column("y", xf)]),
                                        number(r[escapes.column("radius", xf)]), 0.1, colour(255, 127, 14, 0.3)));
      scene["entities"].push_back(e);
    }
    // Obstacles: every static one once, at the first state; a moving one each state, or
    // deleted while it is away.
    if (first) {
      for (const auto& o : world.value("obstacles", ordered_json::array()))
        if (!o.contains("velocity") && o.value("present_at_start", true))
          scene["entities"].push_back(obstacle_entity(o, ns, o["position"][0].get<double>(), o["position"][1].get<double>()));
      if (world.contains("map") && world["map"].is_object()) {
        ordered_json e = entity("map", ns);
        for (const auto& r : map_rectangles(world["map"], dir))
          e["cubes"].push_back({{"pose", pose((r[0] + r[2]) / 2, (r[1] + r[3]) / 2, 0.25)},
                                {"size", point(r[2] - r[0], r[3] - r[1], 0.5)}, {"color", colour(120, 120, 120)}});
        scene["entities"].push_back(e);
      }
    }
    if (const auto it = obstacles_at.find(step); it != obstacles_at.end())
      for (const auto* r : it->second) {
        const std::string name = (*r)[obstacles.column("obstacle", of)];
        if (number((*r)[obstacles.column("present", of)]) == 0) {
          scene["deletions"].push_back({{"timestamp", stamp(ns)}, {"type", 0}, {"id", "obstacle/" + name}});
          continue;
        }
        for (const auto& o : world.value("obstacles", ordered_json::array()))
          if (o.value("name", std::string()) == name)
            scene["entities"].push_back(obstacle_entity(o, ns, number((*r)[obstacles.column("x", of)]),
                                                        number((*r)[obstacles.column("y", of)])));
      }
    // The robots' entities go first in the entity list, as text.
    std::string text = scene.dump();
    const std::string head = "{\"deletions\":" + scene["deletions"].dump() + ",\"entities\":[";
    text = head + robots + (scene["entities"].empty() ? "" : ",") + text.substr(head.size());
    w.message(scene_c, ns, text);
    w.message(tf_c, ns, tf);
    // /metrics.
    ordered_json m;
    m["t"] = t;
    m["step"] = step;
    m["leader"] = leader;
    auto put = [&](const char* key, const std::map<std::int64_t, std::vector<const std::vector<std::string>*>>& at,
                   const CsvFile& f, const std::string& file, const char* column) {
      const auto it = at.find(step);
      if (it == at.end() || !f.has(column)) return;
      const double v = number((*it->second.front())[f.column(column, file)]);
      m[key] = std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr);
    };
    put("shape_error", formation_at, formation, ff, "shape_error");
    put("tracking_error", formation_at, formation, ff, "tracking_error");
    if (m.contains("shape_error") && m["shape_error"].is_number() && std::isfinite(tolerance))
      m["formed"] = m["shape_error"].get<double>() <= tolerance;
    put("robot_robot", clear_at, clear, cf, "robot_robot");
    put("robot_obstacle", clear_at, clear, cf, "robot_obstacle");
    put("lambda2", network_at, network, nf, "lambda2");
    put("safety_interventions", safety_at, safety, yf, "interventions");
    put("safety_max_correction", safety_at, safety, yf, "max_correction");
    w.message(metrics_c, ns, m.dump());
    first = false;
  }
  log_events_until(INFINITY, true);  // events after the last kept state, at their own times
  return w.finish();
}

void export_mcap(const std::string& run_dir, const std::string& file, const McapOptions& options, bool force) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto type = fs::symlink_status(file, ec).type();
  if (!force && type != fs::file_type::not_found && type != fs::file_type::none)
    throw OutputError(file + ": exists; pass --force to replace it");
  const std::string bytes = mcap_of_run(run_dir, options);
  write_file_atomically(file, bytes);
}

}  // namespace formation
