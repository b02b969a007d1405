// formation view: reads what runs left in their folders and writes one HTML page that
// replays them (docs/view.md). The states travel as base64 Float32 arrays, which the
// page decodes in a few milliseconds; everything else is JSON.
#include "view_page.hpp"

#include "csv.hpp"
#include "view_assets.hpp"

#include <formation/output_dir.hpp>
#include <formation/world_loader.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace formation::cli {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json read_json(const fs::path& path, bool required) {
  std::ifstream in;
  if (regular_file_there(path)) in.open(path);
  if (!in.is_open() || !in) {
    if (required) throw OutputError(path.string() + ": cannot read it (is this a folder formation run --out wrote?)");
    return nullptr;
  }
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw OutputError(path.string() + ": not JSON: " + e.what());
  }
}

std::string base64(const std::vector<float>& v) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* b = reinterpret_cast<const unsigned char*>(v.data());
  const std::size_t n = v.size() * sizeof(float);
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  for (std::size_t i = 0; i < n; i += 3) {
    const unsigned x = static_cast<unsigned>(b[i]) << 16 | (i + 1 < n ? static_cast<unsigned>(b[i + 1]) << 8 : 0u) |
                       (i + 2 < n ? static_cast<unsigned>(b[i + 2]) : 0u);
    out += k[x >> 18 & 63];
    out += k[x >> 12 & 63];
    out += i + 1 < n ? k[x >> 6 & 63] : '=';
    out += i + 2 < n ? k[x & 63] : '=';
  }
  return out;
}

// A number for JSON: null where it is not finite (JSON has no infinity).
json finite(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// A file's rows as JSON objects keyed by its header: `t` (or, with all_numbers, every
// field) a number, the rest text. An empty array without the file.
json rows_json(const fs::path& file, bool all_numbers, const CancelCheck& cancelled) {
  const CsvTable t = read_csv_table(file, false, cancelled);
  json out = json::array();
  for (const auto& row : t.rows) {
    json o;
    for (std::size_t k = 0; k < t.head.size(); ++k)
      o[t.head[k]] = all_numbers || t.head[k] == "t" ? json(csv_number(row[k], file)) : json(row[k]);
    out.push_back(std::move(o));
  }
  return out;
}

// One run folder, read whole.
struct Run {
  fs::path dir;
  json world, summary;
  std::vector<std::string> names;
  std::vector<std::int64_t> steps;
  std::vector<double> times;
  std::vector<double> pos, vel, cmd, theta;  // per state, per robot (x, y interleaved)
  bool headings = false;
  // Per recorded state, aligned with `steps`.
  std::vector<double> shape_error, tracking_error, robot_robot, robot_obstacle;
  std::vector<double> ref;  // x, y, virtual per state
  std::vector<double> slots;  // per state, per robot x, y; NaN for non-members
  std::vector<std::string> dynamic;  // moving, added or removed obstacles
  std::vector<double> dyn;           // per state, per dynamic obstacle x, y, present
  json contacts = json::array(), events = json::array(), escapes = json::array();
  std::vector<double> map_rects;  // x0, y0, x1, y1 of each merged rectangle of the map's cells
  json paths = json::array();     // path.csv: each path the run followed, [[x, y], ...]
  std::vector<double> carrot;     // per state: path index, x, y (NaN without a carrot)
};

// The index of each recorded step.
std::map<std::int64_t, std::size_t> index_of(const Run& r) {
  std::map<std::int64_t, std::size_t> at;
  for (std::size_t k = 0; k < r.steps.size(); ++k) at[r.steps[k]] = k;
  return at;
}

// The map's cells as the loader merges them: the same map block, loaded again in a world
// of one robot standing clear of it.
std::vector<double> map_rectangles(const json& map, const fs::path& dir) {
  std::vector<double> out;
  if (!map.is_object() || !map.contains("image")) return out;
  const double res = map.value("resolution", 0.05), ox = map["origin"][0], oy = map["origin"][1];
  std::ostringstream y;
  y.precision(17);
  y << "goal: {position: [" << ox - 20 << ", " << oy - 20 << "]}\n"
    << "robots:\n  - {name: probe, position: [" << ox - 20 << ", " << oy - 25 << "], leader: true}\n"
    << "map: {image: " << json(map["image"].get<std::string>()).dump() << ", resolution: " << res << ", origin: [" << ox
    << ", " << oy << ", 0], occupied_thresh: " << map.value("occupied_thresh", 0.65)
    << ", free_thresh: " << map.value("free_thresh", 0.196) << ", negate: " << map.value("negate", 0)
    << ", unknown: " << map.value("unknown", std::string("occupied")) << "}\n";
  World w;
  try {
    w = load_world_string(y.str(), (dir / "world.json").string());
  } catch (const std::exception& e) {
    throw OutputError((dir / "world.json").string() + ": its map cannot be read again to draw it: " + e.what());
  }
  for (const Obstacle& o : w.obstacles) {
    if (o.shape != ShapeKind::Map) continue;
    for (const auto& piece : o.pieces) {
      double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
      for (const Vec2& p : piece) {
        x0 = std::min(x0, o.position.x() + p.x());
        y0 = std::min(y0, o.position.y() + p.y());
        x1 = std::max(x1, o.position.x() + p.x());
        y1 = std::max(y1, o.position.y() + p.y());
      }
      out.insert(out.end(), {x0, y0, x1, y1});
    }
  }
  return out;
}

// world.json as the page reads it here: each key it uses of the kind it needs, or an
// OutputError naming the file and the key (a hand-edited file, not a crash or an
// "internal error").
void check_world(const json& w, const fs::path& file) {
  auto bad = [&](const std::string& key, const std::string& want) {
    throw OutputError(file.string() + ": '" + key + "' must be " + want + "; not a world.json formation run wrote");
  };
  if (!w.is_object()) bad("the file", "a mapping of keys");
  if (w.contains("name") && !w["name"].is_string()) bad("name", "a text");
  if (!w.contains("robots") || !w["robots"].is_array() || w["robots"].empty()) bad("robots", "a list of robots");
  for (std::size_t i = 0; i < w["robots"].size(); ++i) {
    const json& rb = w["robots"][i];
    if (!rb.is_object() || !rb.contains("name") || !rb["name"].is_string())
      bad("robots[" + std::to_string(i) + "].name", "a text");
  }
  if (!w.contains("map")) return;
  const json& m = w["map"];
  if (!m.is_object()) bad("map", "a mapping of keys");
  if (!m.contains("image") || !m["image"].is_string()) bad("map.image", "the image's file name");
  if (!m.contains("origin") || !m["origin"].is_array() || m["origin"].size() < 2 || !m["origin"][0].is_number() ||
      !m["origin"][1].is_number())
    bad("map.origin", "[x, y] in metres");
  for (const char* k : {"resolution", "occupied_thresh", "free_thresh", "negate"})
    if (m.contains(k) && !m[k].is_number()) bad(std::string("map.") + k, "a number");
  if (m.contains("unknown") && !m["unknown"].is_string()) bad("map.unknown", "'occupied' or 'free'");
}

Run read_run(const fs::path& dir, const CancelCheck& cancelled) {
  Run r;
  r.dir = dir;
  r.world = read_json(dir / "world.json", true);
  r.summary = read_json(dir / "summary.json", false);
  // The wall-clock figures differ from run to run; the page keeps only what the run measured,
  // so that the same runs give the same page.
  if (r.summary.is_object())
    for (const char* k : {"wall_seconds", "steps_per_second", "timing"}) r.summary.erase(k);
  check_world(r.world, dir / "world.json");
  for (const auto& rb : r.world["robots"]) r.names.push_back(rb.value("name", std::string()));
  const std::size_t n = r.names.size();

  const fs::path tf = dir / "trajectory.csv";
  const CsvTable traj = read_csv_table(tf, true, cancelled);
  const long cs = traj.column("step"), ct = traj.column("t"), cx = traj.column("x"), cy = traj.column("y"),
             cvx = traj.column("vx"), cvy = traj.column("vy"), cux = traj.column("ux"), cuy = traj.column("uy"),
             cth = traj.column("theta");
  if (cs < 0 || ct < 0 || cx < 0 || cy < 0 || cvx < 0 || cvy < 0 || cux < 0 || cuy < 0)
    throw OutputError(tf.string() + ": not a trajectory.csv formation run wrote (its header lacks step,t,x,y,vx,vy,ux,uy)");
  if (n == 0 || traj.rows.size() % n != 0)
    throw OutputError(tf.string() + ": " + std::to_string(traj.rows.size()) + " rows for " + std::to_string(n) +
                      " robots; the folder's files do not belong together");
  r.headings = cth >= 0;
  for (std::size_t k = 0; k < traj.rows.size(); ++k) {
    const auto& row = traj.rows[k];
    if (k % n == 0) {
      r.steps.push_back(std::atoll(row[cs].c_str()));
      r.times.push_back(csv_number(row[ct], tf));
    }
    r.pos.insert(r.pos.end(), {csv_number(row[cx], tf), csv_number(row[cy], tf)});
    r.vel.insert(r.vel.end(), {csv_number(row[cvx], tf), csv_number(row[cvy], tf)});
    r.cmd.insert(r.cmd.end(), {csv_number(row[cux], tf), csv_number(row[cuy], tf)});
    if (r.headings) r.theta.push_back(csv_number(row[cth], tf));
  }
  const std::size_t states = r.steps.size();
  const auto at = index_of(r);
  auto per_state = [&](const CsvTable& c, const fs::path& file, const std::vector<std::string>& cols,
                       std::vector<std::vector<double>*> into) {
    for (auto* v : into) v->assign(states, std::numeric_limits<double>::quiet_NaN());
    if (!c.present) return;
    std::vector<std::size_t> idx;
    for (const std::string& name : cols) idx.push_back(required_column(c, name, file));
    const std::size_t step = required_column(c, "step", file);
    for (const auto& row : c.rows) {
      const auto it = at.find(std::atoll(row[step].c_str()));
      if (it == at.end()) continue;
      for (std::size_t j = 0; j < cols.size(); ++j) (*into[j])[it->second] = csv_number(row[idx[j]], file);
    }
  };
  std::vector<double> formation_theta;
  per_state(read_csv_table(dir / "formation.csv", false, cancelled), dir / "formation.csv",
            {"shape_error", "tracking_error", "theta"}, {&r.shape_error, &r.tracking_error, &formation_theta});
  per_state(read_csv_table(dir / "clearances.csv", false, cancelled), dir / "clearances.csv", {"robot_robot", "robot_obstacle"},
            {&r.robot_robot, &r.robot_obstacle});

  const CsvTable ref = read_csv_table(dir / "reference.csv", false, cancelled);
  if (ref.present) {
    std::vector<double> x, y, virt;
    per_state(ref, dir / "reference.csv", {"x", "y", "virtual"}, {&x, &y, &virt});
    for (std::size_t k = 0; k < states; ++k) r.ref.insert(r.ref.end(), {x[k], y[k], virt[k]});
  }
  const CsvTable slots = read_csv_table(dir / "slots.csv", false, cancelled);
  if (slots.present) {
    std::map<std::string, std::size_t> robot;
    for (std::size_t i = 0; i < n; ++i) robot[r.names[i]] = i;
    r.slots.assign(states * n * 2, std::numeric_limits<double>::quiet_NaN());
    const fs::path sf = dir / "slots.csv";
    const std::size_t s = required_column(slots, "step", sf), rc = required_column(slots, "robot", sf),
                      x = required_column(slots, "x", sf), y = required_column(slots, "y", sf);
    for (const auto& row : slots.rows) {
      const auto it = at.find(std::atoll(row[s].c_str()));
      const auto who = robot.find(row[rc]);
      if (it == at.end() || who == robot.end()) continue;
      r.slots[(it->second * n + who->second) * 2] = csv_number(row[x], dir / "slots.csv");
      r.slots[(it->second * n + who->second) * 2 + 1] = csv_number(row[y], dir / "slots.csv");
    }
    // A heading model's law puts its control point on the slot: the ring is drawn where the
    // body then stands, control_point behind it along the formation's heading theta.
    for (std::size_t i = 0; i < n; ++i) {
      // Read as leniently as the page reads world.json: a hand-edited model draws plain slots.
      const json& robot = r.world["robots"][i];
      if (!robot.is_object() || !robot.contains("model") || !robot["model"].is_object()) continue;
      const json& m = robot["model"];
      const bool heading = m.contains("type") && m["type"].is_string() && m["type"] != "double_integrator";
      const double d = m.contains("control_point") && m["control_point"].is_number() ? m["control_point"].get<double>() : 0.0;
      if (!heading || !std::isfinite(d)) continue;
      for (std::size_t k = 0; k < states && k < formation_theta.size(); ++k) {
        if (!std::isfinite(formation_theta[k])) continue;
        r.slots[(k * n + i) * 2] -= d * std::cos(formation_theta[k]);
        r.slots[(k * n + i) * 2 + 1] -= d * std::sin(formation_theta[k]);
      }
    }
  }
  const CsvTable obst = read_csv_table(dir / "obstacles.csv", false, cancelled);
  if (obst.present && !obst.rows.empty()) {
    const fs::path of = dir / "obstacles.csv";
    const std::size_t s = required_column(obst, "step", of), oc = required_column(obst, "obstacle", of),
                      x = required_column(obst, "x", of), y = required_column(obst, "y", of),
                      p = required_column(obst, "present", of);
    std::map<std::string, std::size_t> which;
    for (const auto& row : obst.rows)
      if (!which.count(row[oc])) which[row[oc]] = r.dynamic.size(), r.dynamic.push_back(row[oc]);
    const std::size_t d = r.dynamic.size();
    r.dyn.assign(states * d * 3, 0.0);
    for (const auto& row : obst.rows) {
      const auto it = at.find(std::atoll(row[s].c_str()));
      if (it == at.end()) continue;
      const std::size_t base = (it->second * d + which[row[oc]]) * 3;
      r.dyn[base] = csv_number(row[x], dir / "obstacles.csv");
      r.dyn[base + 1] = csv_number(row[y], dir / "obstacles.csv");
      r.dyn[base + 2] = csv_number(row[p], dir / "obstacles.csv");
    }
  }
  // The path (docs/paths.md): path.csv's paths, and carrot.csv's carrot per state.
  const CsvTable path = read_csv_table(dir / "path.csv", false, cancelled);
  if (path.present) {
    const fs::path pf = dir / "path.csv";
    const long pc = path.column("plan");
    const std::size_t x = required_column(path, "x", pf), y = required_column(path, "y", pf);
    for (const auto& row : path.rows) {
      const std::size_t k = pc >= 0 ? static_cast<std::size_t>(std::max(0LL, std::atoll(row[static_cast<std::size_t>(pc)].c_str()))) : 0;
      if (k > r.paths.size() || k > 100000) throw OutputError(pf.string() + ": plan " + row[static_cast<std::size_t>(pc)] + " out of order");
      if (k == r.paths.size()) r.paths.push_back(json::array());
      r.paths[k].push_back({csv_number(row[x], pf), csv_number(row[y], pf)});
    }
    const CsvTable carrot = read_csv_table(dir / "carrot.csv", false, cancelled);
    if (carrot.present) {
      std::vector<double> plan, cx, cy;
      per_state(carrot, dir / "carrot.csv", {"plan", "x", "y"}, {&plan, &cx, &cy});
      for (std::size_t k = 0; k < states; ++k) r.carrot.insert(r.carrot.end(), {plan[k], cx[k], cy[k]});
    }
  }
  r.contacts = rows_json(dir / "contacts.csv", false, cancelled);
  r.events = rows_json(dir / "events.csv", false, cancelled);
  r.escapes = rows_json(dir / "escapes.csv", true, cancelled);
  if (r.world.contains("map")) r.map_rects = map_rectangles(r.world["map"], dir);
  return r;
}

// The states a page keeps: every `stride`-th and the last.
std::vector<std::size_t> kept_indices(std::size_t states, std::size_t stride) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < states; k += stride) out.push_back(k);
  if (!out.empty() && out.back() != states - 1) out.push_back(states - 1);
  return out;
}

// The kept states' blocks of `width` values, as floats.
std::vector<float> kept(const std::vector<double>& v, std::size_t width, const std::vector<std::size_t>& idx) {
  std::vector<float> out;
  out.reserve(idx.size() * width);
  for (std::size_t k : idx)
    for (std::size_t j = 0; j < width; ++j) out.push_back(static_cast<float>(v[k * width + j]));
  return out;
}

// Bytes a kept state costs the page, base64 (4/3) of 4-byte floats.
double state_bytes(const Run& r) {
  const double n = static_cast<double>(r.names.size());
  const double floats = n * 6 + (r.headings ? n : 0) + (r.slots.empty() ? 0 : 2 * n) + (r.ref.empty() ? 0 : 3) +
                        (r.carrot.empty() ? 0 : 3) +
                        3.0 * static_cast<double>(r.dynamic.size());
  return floats * 4 * 4 / 3 + 60;  // and its time, step and the charts' share
}

// JSON safe inside a <script> element: "</script" would end it and "<!--" would turn the
// rest of the page into script data, so every <, > and & becomes its \u escape (they
// stand only inside JSON strings, where JSON.parse reads the escape back as the
// character), and so do U+2028 and U+2029, which older parsers take for line ends.
std::string script_safe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (std::size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (c == '<') out += "\\u003c";
    else if (c == '>') out += "\\u003e";
    else if (c == '&') out += "\\u0026";
    else if (c == '\xE2' && i + 2 < json.size() && json[i + 1] == '\x80' && (json[i + 2] == '\xA8' || json[i + 2] == '\xA9')) {
      out += json[i + 2] == '\xA8' ? "\\u2028" : "\\u2029";
      i += 2;
    } else {
      out += c;
    }
  }
  return out;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

}  // namespace

std::string build_view_page(const ViewOptions& o, ViewReport* report) {
  if (o.runs.empty()) throw OutputError("formation view needs at least one run folder");
  std::vector<Run> runs;
  for (const std::string& d : o.runs) runs.push_back(read_run(d, o.cancelled));

  // One stride for every run, the smallest that fits the cap (at least two states a run).
  const double fixed = static_cast<double>(view_assets::kScript.size() + view_assets::kStyle.size()) + 20000;
  double per_stride1 = 0, fixed_runs = 0;
  std::int64_t states = 0;
  for (const Run& r : runs) {
    per_stride1 += state_bytes(r) * static_cast<double>(r.steps.size());
    fixed_runs += static_cast<double>(r.world.dump().size() + r.summary.dump().size() + r.contacts.dump().size() +
                                      r.events.dump().size()) +
                  static_cast<double>(r.map_rects.size()) * 12;
    states += static_cast<std::int64_t>(r.steps.size());
  }
  const double budget = std::max(1.0, o.max_bytes - fixed - fixed_runs);
  std::size_t stride = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(per_stride1 / budget)));
  std::size_t most = 1;
  for (const Run& r : runs) most = std::max(most, r.steps.size());
  stride = std::min(stride, std::max<std::size_t>(1, most - 1));

  // The page for one stride; the stride grows until the page fits.
  std::int64_t kept_states = 0;
  auto page_for = [&](std::size_t every) {
    json data;
    data["title"] = o.title;
    data["stride"] = every;
    data["max_bytes"] = o.max_bytes;
    data["runs"] = json::array();
    kept_states = 0;
    for (const Run& r : runs) {
      const std::size_t n = r.names.size(), st = r.steps.size();
      const auto idx = kept_indices(st, every);
      kept_states += static_cast<std::int64_t>(idx.size());
      json j;
      j["name"] = r.world.value("name", r.dir.filename().string());
      j["dir"] = r.dir.filename().string();
      j["world"] = r.world;
      j["summary"] = r.summary;
      j["states"] = st;
      json steps = json::array(), times = json::array();
      for (std::size_t k : idx) steps.push_back(r.steps[k]), times.push_back(r.times[k]);
      j["step"] = steps;
      j["t"] = times;
      j["pos"] = base64(kept(r.pos, n * 2, idx));
      j["vel"] = base64(kept(r.vel, n * 2, idx));
      j["cmd"] = base64(kept(r.cmd, n * 2, idx));
      j["theta"] = r.headings ? json(base64(kept(r.theta, n, idx))) : json(nullptr);
      j["slots"] = r.slots.empty() ? json(nullptr) : json(base64(kept(r.slots, n * 2, idx)));
      j["ref"] = r.ref.empty() ? json(nullptr) : json(base64(kept(r.ref, 3, idx)));
      j["paths"] = r.paths;
      j["carrot"] = r.carrot.empty() ? json(nullptr) : json(base64(kept(r.carrot, 3, idx)));
      j["dynamic"] = r.dynamic;
      j["dyn"] = r.dynamic.empty() ? json(nullptr) : json(base64(kept(r.dyn, r.dynamic.size() * 3, idx)));
      // The charts keep every recorded state up to 20,000 points, and are decimated as the
      // scene is when the page must be smaller.
      const std::size_t chart_stride = std::max<std::size_t>({1, (st + 19999) / 20000, every});
      json series;
      json ct = json::array(), se = json::array(), te = json::array(), rr = json::array(), ro = json::array();
      for (std::size_t k : kept_indices(st, chart_stride)) {
        ct.push_back(r.times[k]);
        se.push_back(finite(r.shape_error[k]));
        te.push_back(finite(r.tracking_error[k]));
        rr.push_back(finite(r.robot_robot[k]));
        ro.push_back(finite(r.robot_obstacle[k]));
      }
      series["t"] = ct;
      series["shape_error"] = se;
      series["tracking_error"] = te;
      series["robot_robot"] = rr;
      series["robot_obstacle"] = ro;
      j["series"] = series;
      j["contacts"] = r.contacts;
      j["events"] = r.events;
      j["escapes"] = r.escapes;
      j["map_rects"] = r.map_rects;
      data["runs"].push_back(std::move(j));
    }

    std::string title = o.title;
    if (title.empty())
      for (const Run& r : runs) title += (title.empty() ? "" : " | ") + r.world.value("name", std::string("run"));
    std::string page;
    page += "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
    page += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
    // Nothing may leave the file: no network, no frames, scripts only from the page itself.
    page += "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src 'unsafe-inline'; "
            "style-src 'unsafe-inline'; img-src data: blob:\">\n";
    page += "<title>" + html_escape(title) + " - formation view</title>\n<style>\n" + std::string(view_assets::kStyle) +
            "</style>\n</head>\n<body>\n";
    page += "<script id=\"formation-data\" type=\"application/json\">" + script_safe(data.dump()) + "</script>\n";
    page += "<script>\n" + std::string(view_assets::kScript) + "</script>\n</body>\n</html>\n";

    return page;
  };
  std::string page = page_for(stride);
  while (static_cast<double>(page.size()) > o.max_bytes && stride < std::max<std::size_t>(1, most - 1)) {
    stride = std::min(std::max<std::size_t>(1, most - 1),
                      std::max(stride + 1, static_cast<std::size_t>(std::ceil(static_cast<double>(stride) *
                                                                            static_cast<double>(page.size()) / o.max_bytes))));
    page = page_for(stride);
  }
  if (report) {
    report->over = static_cast<double>(page.size()) > o.max_bytes;
    report->states = states;
    report->kept = kept_states;
    report->stride = static_cast<std::int64_t>(stride);
    report->bytes = page.size();
  }
  return page;
}

}  // namespace formation::cli
