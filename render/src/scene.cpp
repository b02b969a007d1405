// What a picture shows: the static layer, the legend, trails, the formation, the
// controller's slots and body, and the captions of frames and figures.
#include "renderer_impl.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace formation::render {

namespace {
// What drives the robots, as captions and the legend name it: the strategy, each robot
// model but the double integrator (with its preset), and the safety filter.
std::string law_label(const World& world) {
  std::string out = controller_name(world.controller);
  std::vector<std::string> models;
  for (const Robot& r : world.robots) {
    if (!r.model.heading()) continue;
    std::string m = model_type_name(r.model.type);
    if (!r.model.preset.empty()) m += " (" + r.model.preset + ")";
    if (std::find(models.begin(), models.end(), m) == models.end()) models.push_back(m);
  }
  for (const std::string& m : models) out += ", " + m;
  if (world.safety.type != SafetyType::None) out += std::string(", ") + safety_type_name(world.safety.type);
  return out;
}

// What the world's heading models draw (headings() below), for the legend.
struct HeadingMarks {
  bool heading = false, wheels = false, dot = false;
};
HeadingMarks heading_marks(const World& world) {
  HeadingMarks m;
  for (const Robot& r : world.robots) {
    m.heading = m.heading || r.model.heading();
    m.wheels = m.wheels || r.model.type == ModelType::DifferentialDrive;
    m.dot = m.dot || (r.model.heading() && r.model.control_point > r.radius / 2);
  }
  return m;
}
}  // namespace

// ---- setup ---------------------------------------------------------------------------
std::vector<std::pair<Mark, std::string>> Renderer::Impl::legend_rows_for(const World& world, const RenderOptions& opt) {
  std::vector<std::pair<Mark, std::string>> legend_rows;
  const bool followers = world.robots.size() > 1;
  legend_rows.push_back({Mark::Controller, "controller: " + law_label(world)});
  legend_rows.push_back({Mark::Leader, "leader"});
  if (followers) legend_rows.push_back({Mark::Follower, "follower"});
  if (!world.obstacles.empty()) {
    legend_rows.push_back({Mark::Obstacle, "obstacle"});
    legend_rows.push_back({Mark::Range, "influence range"});
  }
  legend_rows.push_back({Mark::Goal, "goal"});
  if (opt.trails) legend_rows.push_back({Mark::Trail, "trail"});
  if (opt.links && followers) legend_rows.push_back({Mark::Link, "leader link"});
  // What a heading model draws: the tick, the wheels, the dot.
  if (const HeadingMarks m = heading_marks(world); m.heading)
    legend_rows.push_back({Mark::Heading, std::string("heading") + (m.wheels ? ", wheels" : "") +
                                              (m.dot ? ", control point (the law's dot)" : "")});
  if (world.formation) legend_rows.push_back({Mark::Slot, "slot (" + world.formation->shape + ")"});
  if (world.controller.type == ControllerType::VirtualStructure) legend_rows.push_back({Mark::Body, "virtual body"});
  if (world.stall.escape == Escape::VirtualObstacle) legend_rows.push_back({Mark::Virtual, "virtual obstacle"});
  if (opt.corrections && world.safety.type != SafetyType::None) legend_rows.push_back({Mark::Correction, "safety correction"});
  if (opt.heatmap_robot) legend_rows.push_back({Mark::Heat, "U of " + world.robots[*opt.heatmap_robot].name});
  bool fails = false, cuts = false;
  for (const Event& e : world.events) {
    fails = fails || e.kind == EventKind::Fail;
    cuts = cuts || e.kind == EventKind::LinkDown;
  }
  if (fails) legend_rows.push_back({Mark::Failed, "failed robot"});
  if (fails && world.succession == Succession::Virtual && world.controller.type != ControllerType::VirtualStructure)
    legend_rows.push_back({Mark::Body, "virtual leader"});
  if (cuts) legend_rows.push_back({Mark::Cut, "cut link"});
  if (!world.goal.waypoints.empty() || world.plan) {
    legend_rows.push_back({Mark::Path, world.plan ? std::string("path (") + plan_type_name(world.plan->type) + ")"
                                                  : std::string("path (waypoints)")});
    legend_rows.push_back({Mark::Carrot, "carrot"});
  }
  if (opt.sensing_ring) legend_rows.push_back({Mark::Sensing, "sensing range of " + world.robots[*opt.sensing_ring].name});
  return legend_rows;
}

void Renderer::Impl::build_legend() { legend_rows = legend_rows_for(world, opt); }

detail::LegendSize Renderer::Impl::legend_size() {
  const int px = legend_px();
  legend_line = px * 1.6;
  legend_pad = px * 0.6;
  legend_symbol = px * 1.8;
  detail::LegendSize g;
  g.line = legend_line;
  g.pad = legend_pad;
  g.spacing = px * 1.2;
  if (opt.legend)
    for (const auto& row : legend_rows) g.entry_w.push_back(std::ceil(legend_symbol + font.width(row.second, px)));
  return g;
}

void Renderer::Impl::goal_marker(double x, double y, double tolerance_px, double arm) {
  add_disc(x, y, tolerance_px, kGoalFill, kGoal, stroke_w());
  add_segment(x - arm, y - arm, x + arm, y + arm, 1.4 * line_w(), kGoal);
  add_segment(x - arm, y + arm, x + arm, y - arm, 1.4 * line_w(), kGoal);
}

// Everything that does not change during a run: grid, obstacles, goal, axes, labels.
void Renderer::Impl::draw_static_layer() {
  glBindFramebuffer(GL_FRAMEBUFFER, static_fbo);
  const Box& P = L.plot;
  const double lw = line_w();
  clip(true);
  // The shapes' influence bands, opaque (the faint range colour over the background, so
  // that overlapping pieces of one band do not darken), under the grid; over a heat map,
  // which shows the range itself, none.
  for (const Obstacle& o : world.obstacles)
    if (!o.dynamic && !o.disc() && !opt.heatmap_robot)
      draw_shape_range(o, o.position, world.controller.obstacle_range, over_background(kRangeFill));
  flush_all();
  for (double t : L.xticks) add_segment(px_x(t), P.y0, px_x(t), P.y1, lw, kGrid);
  for (double t : L.yticks) add_segment(P.x0, px_y(t), P.x1, px_y(t), lw, kGrid);
  flush_all();
  // Moving obstacles and those events add or remove are drawn with each state instead.
  for (const Obstacle& o : world.obstacles)
    if (!o.dynamic && o.disc())
      add_disc(px_x(o.position.x()), px_y(o.position.y()), (o.radius + world.controller.obstacle_range) * L.scale,
               kRangeFill, kRangeStroke, stroke_w());
  flush_all();
  for (const Obstacle& o : world.obstacles)
    if (!o.dynamic) draw_shape(o, o.position, 1.0);
  goal_marker(px_x(world.goal.position.x()), px_y(world.goal.position.y()),
              std::max(2.0, world.goal.tolerance * L.scale), std::max(3.0, L.tick_px * 0.4));
  flush_all();
  clip(false);

  // The axes box, outward ticks, labels.
  const double tick_len = L.tick_len, gap = L.gap;
  add_segment(P.x0, P.y0, P.x1, P.y0, lw, kAxis);
  add_segment(P.x0, P.y1, P.x1, P.y1, lw, kAxis);
  add_segment(P.x0, P.y0, P.x0, P.y1, lw, kAxis);
  add_segment(P.x1, P.y0, P.x1, P.y1, lw, kAxis);
  for (double t : L.xticks) {
    add_segment(px_x(t), P.y0, px_x(t), P.y0 - tick_len, lw, kAxis);
    add_text(detail::tick_label(t, L.xstep), px_x(t), P.y0 - tick_len - gap * 0.5 - font.cap_height(L.tick_px),
             L.tick_px, kText, Align::Center);
  }
  for (double t : L.yticks) {
    add_segment(P.x0, px_y(t), P.x0 - tick_len, px_y(t), lw, kAxis);
    add_text(detail::tick_label(t, L.ystep), P.x0 - tick_len - gap * 0.5, px_y(t) - font.cap_height(L.tick_px) / 2.0,
             L.tick_px, kText, Align::Right);
  }
  add_text("x (m)", (P.x0 + P.x1) / 2, P.y0 - tick_len - gap - 2.2 * L.tick_px, L.tick_px, kText, Align::Center);
  // Above the column of y tick labels, clear of one at the very top.
  add_text("y (m)", P.x0 - tick_len - gap * 0.5, P.y1 + font.cap_height(L.tick_px) / 2.0 + gap * 0.6, L.tick_px,
           kText, Align::Right);
  flush_all();
}

void Renderer::Impl::draw_legend() {
  const int px = legend_px();
  const Box& B = L.legend;
  const double lw = line_w();
  add_rect(B, kLegendFill);
  flush_all();
  add_segment(B.x0, B.y0, B.x1, B.y0, lw, kLegendStroke);
  add_segment(B.x0, B.y1, B.x1, B.y1, lw, kLegendStroke);
  add_segment(B.x0, B.y0, B.x0, B.y1, lw, kLegendStroke);
  add_segment(B.x1, B.y0, B.x1, B.y1, lw, kLegendStroke);
  const double r = px * 0.42;
  for (std::size_t k = 0; k < legend_rows.size(); ++k) {
    const double y = L.legend_entry[k].y();
    const double sx = L.legend_entry[k].x() + legend_symbol / 2;
    switch (legend_rows[k].first) {
      case Mark::Controller: break;
      case Mark::Slot: add_disc(sx, y, r, {0, 0, 0, 0}, kSlot, stroke_w()); break;
      case Mark::Body: body_marker(sx, y, r); break;
      case Mark::Virtual: add_disc(sx, y, r, kVirtualFill, kVirtualStroke, stroke_w()); break;
      case Mark::Leader: add_disc(sx, y, r, kLeader, kLeaderStroke, stroke_w()); break;
      case Mark::Follower: add_disc(sx, y, r, kFollower, kFollowerStroke, stroke_w()); break;
      case Mark::Obstacle: add_disc(sx, y, r, kObstacleFill, kObstacleStroke, obstacle_stroke_w()); break;
      case Mark::Correction:
        add_segment(sx - r, y, sx + r, y, stroke_w(), kCorrection);
        add_segment(sx + r, y, sx + 0.4 * r, y + 0.5 * r, stroke_w(), kCorrection);
        add_segment(sx + r, y, sx + 0.4 * r, y - 0.5 * r, stroke_w(), kCorrection);
        break;
      case Mark::Range: add_disc(sx, y, r, kRangeFill, kRangeStroke, stroke_w()); break;
      case Mark::Goal: goal_marker(sx, y, r, r * 0.8); break;
      case Mark::Trail:
        add_segment(sx - legend_symbol * 0.4, y, sx + legend_symbol * 0.4, y, trail_w(), kFollowerTrail);
        break;
      case Mark::Link: add_segment(sx - legend_symbol * 0.4, y, sx + legend_symbol * 0.4, y, lw, kLink); break;
      case Mark::Failed:
        add_disc(sx, y, r, kFollower, kFollowerStroke, stroke_w());
        failed_marker(sx, y, r, kFailed);
        break;
      case Mark::Cut: dashed(sx - legend_symbol * 0.4, y, sx + legend_symbol * 0.4, y, lw * 1.5, kCut); break;
      case Mark::Path: dashed(sx - legend_symbol * 0.4, y, sx + legend_symbol * 0.4, y, lw * 1.5, kPath); break;
      case Mark::Carrot: carrot_marker(sx, y, r * 0.6); break;
      case Mark::Sensing: add_disc(sx, y, r, {0, 0, 0, 0}, kSensing, stroke_w()); break;
      case Mark::Heading: {
        // A follower facing right, drawn as headings() draws a robot.
        add_disc(sx, y, r, kFollower, kFollowerStroke, stroke_w());
        flush_all();
        const double w = std::max(0.75, line_w() * 0.8);
        add_segment(sx, y, sx + r, y, w, kText);
        const HeadingMarks m = heading_marks(world);
        if (m.wheels)
          for (double side : {-1.0, 1.0})
            add_segment(sx - 0.35 * r, y + side * 0.8 * r, sx + 0.35 * r, y + side * 0.8 * r, w * 1.5, kText);
        if (m.dot) add_disc(sx + 0.6 * r, y, std::max(1.5, 0.2 * r), kText, kText, 0.0);
        break;
      }
      case Mark::Heat:
        for (int i = 0; i < 5; ++i) {  // viridis, low to high
          static constexpr Rgba kRamp[5] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
          const double x0 = sx - legend_symbol * 0.4 + i * legend_symbol * 0.16;
          add_rect({x0, y - r, x0 + legend_symbol * 0.16, y + r}, kRamp[i]);
        }
        break;
    }
    const double text_x = L.legend_entry[k].x() + (legend_rows[k].first == Mark::Controller ? 0 : legend_symbol);
    add_text(legend_rows[k].second, text_x, y - font.cap_height(px) / 2.0, px, kText);
  }
}

void Renderer::Impl::trace(const State& s) {
  if (!opt.trails) return;
  for (std::size_t i = 0; i < world.robots.size(); ++i) trace(i, s.position[i]);
}

void Renderer::Impl::trace(std::size_t i, const Vec2& at) {
  if (!opt.trails) return;
  const Vec2 p(px_x(at.x()), px_y(at.y()));
  Vec2& last = trail_last[i];
  if (std::isnan(last.x())) {
    last = p;
  } else if ((p - last).squaredNorm() >= 1.0) {
    const double hw = trail_w();
    if (i == world.leader) add_segment(last.x(), last.y(), p.x(), p.y(), hw, kLeaderTrail, &leader_trail_pending);
    else add_segment(last.x(), last.y(), p.x(), p.y(), hw, kFollowerTrail, &trail_pending);
    last = p;
  }
}

// The parts every picture shares: background, heat map, static layer, trails.
void Renderer::Impl::begin(const State& heat_state, const Overlay& o) {
  glBindFramebuffer(GL_FRAMEBUFFER, static_fbo);
  clip(true);
  flush(segment, trail_pending);
  flush(segment, leader_trail_pending);
  clip(false);
  glCopyImageSubData(static_tex, GL_TEXTURE_2D, 0, 0, 0, 0, out_tex, GL_TEXTURE_2D, 0, 0, 0, 0, opt.width,
                     opt.height, 1);
  if (opt.heatmap_robot) update_heat(heat_state, o);  // under the static layer
  glBindFramebuffer(GL_FRAMEBUFFER, out_fbo);
  clip(true);  // the formation; finish() lifts it for the text around the plot
}

// The virtual body: a cross of four short arms and a small ring.
void Renderer::Impl::body_marker(double x, double y, double r) {
  add_disc(x, y, r * 0.6, {0, 0, 0, 0}, kBody, stroke_w());
  add_segment(x - r, y, x + r, y, line_w() * 1.4, kBody);
  add_segment(x, y - r, x, y + r, line_w() * 1.4, kBody);
}

// The controller's slots r_i, its virtual body and escape discs.
void Renderer::Impl::overlay(const Overlay& o) {
  if (o.virtual_obstacles)
    for (const Obstacle& v : *o.virtual_obstacles)
      add_disc(px_x(v.position.x()), px_y(v.position.y()), std::max(1.5, v.radius * L.scale), kVirtualFill,
               kVirtualStroke, stroke_w());
  if (!o.reference) return;
  const Reference& ref = *o.reference;
  // A heading model's law puts its control point on the slot: the ring is drawn where
  // the body then stands, d behind along the formation's heading, and the slot itself is
  // the dot the control point takes (as headings() draws it on the robot).
  const Vec2 back(-std::cos(ref.theta), -std::sin(ref.theta));
  for (std::size_t i = 0; i < ref.slots.size() && i < world.robots.size(); ++i)
    if (!o.team || o.team->member[i]) {
      const Robot& r = world.robots[i];
      const Vec2 body = r.model.heading() ? Vec2(ref.slots[i] + r.model.control_point * back) : ref.slots[i];
      add_disc(px_x(body.x()), px_y(body.y()), robot_px(r), {0, 0, 0, 0}, kSlot, stroke_w());
      if (r.model.heading() && r.model.control_point > r.radius / 2)
        add_disc(px_x(ref.slots[i].x()), px_y(ref.slots[i].y()), std::max(1.5, 0.12 * r.radius * L.scale), kSlot,
                 kSlot, 0.0);
    }
  if (ref.virtual_body)
    body_marker(px_x(ref.position.x()), px_y(ref.position.y()), std::max(4.0, robot_px(world.robots[world.leader])));
  flush_all();
}

// Links and robots of one state, at an opacity.
void Renderer::Impl::formation(const State& s, double alpha, const Team* team) {
  const double lw = line_w();
  const std::size_t n = world.robots.size();
  // The robot that leads now (none while a virtual leader does), and who is in the formation.
  const bool virtual_lead = team && team->virtual_leader;
  const std::size_t leader = team ? team->leader : world.leader;
  auto member = [&](std::size_t i) { return !team || team->member[i]; };
  auto shown = [&](std::size_t i) { return s.is_present(i); };
  const Vec2 lp = virtual_lead ? team->virtual_position : s.position[leader];
  const double lx = px_x(lp.x()), ly = px_y(lp.y());
  dynamic_obstacles(s, alpha);
  if (opt.links)
    for (std::size_t i = 0; i < n; ++i)
      if ((virtual_lead || i != leader) && member(i) && shown(i))
        add_segment(lx, ly, px_x(s.position[i].x()), px_y(s.position[i].y()), lw, faded(kLink, alpha));
  flush_all();
  for (std::size_t i = 0; i < n; ++i) {
    if ((!virtual_lead && i == leader && member(i)) || !shown(i)) continue;
    const double x = px_x(s.position[i].x()), y = px_y(s.position[i].y()), r = robot_px(world.robots[i]);
    add_disc(x, y, r, faded(kFollower, alpha), faded(kFollowerStroke, alpha), stroke_w());
    if (!member(i)) failed_marker(x, y, r, faded(kFailed, alpha));
  }
  // The leader last, on top.
  if (!virtual_lead && member(leader) && shown(leader))
    add_disc(lx, ly, robot_px(world.robots[leader]), faded(kLeader, alpha), faded(kLeaderStroke, alpha), stroke_w());
  flush_all();
  headings(s, alpha);
  if (opt.names)
    for (std::size_t i = 0; i < n; ++i) {
      if (!shown(i)) continue;
      const double r = robot_px(world.robots[i]);
      add_text(world.robots[i].name, px_x(s.position[i].x()) + r + 2, px_y(s.position[i].y()) + r * 0.3, L.small_px,
               faded(kText, alpha));
    }
}

void Renderer::Impl::dynamic_obstacles(const State& s, double alpha) {
  if (s.obstacle_position.empty()) return;
  for (std::size_t k : world.dynamic_obstacles)
    if (s.has_obstacle(k) && !world.obstacles[k].disc() && !opt.heatmap_robot)
      draw_shape_range(world.obstacles[k], s.obstacle_position[k], world.controller.obstacle_range,
                       faded(over_background(kRangeFill), alpha));
  flush_all();
  for (std::size_t k : world.dynamic_obstacles)
    if (s.has_obstacle(k) && world.obstacles[k].disc())
      add_disc(px_x(s.obstacle_position[k].x()), px_y(s.obstacle_position[k].y()),
               (world.obstacles[k].radius + world.controller.obstacle_range) * L.scale, faded(kRangeFill, alpha),
               faded(kRangeStroke, alpha), stroke_w());
  flush_all();
  for (std::size_t k : world.dynamic_obstacles)
    if (s.has_obstacle(k)) draw_shape(world.obstacles[k], s.obstacle_position[k], alpha);
}

void Renderer::Impl::corrections(const State& s, const std::vector<Vec2>& c, double alpha) {
  const Rgba col = faded(kCorrection, alpha);
  const double w = std::max(0.75, stroke_w() * 0.75);
  for (std::size_t i = 0; i < c.size() && i < s.position.size(); ++i) {
    if (!s.is_present(i) || c[i].squaredNorm() == 0) continue;
    // 0.5 m of arrow per m/s^2 of correction, at least 6 px so that a small one shows.
    const Vec2 from(px_x(s.position[i].x()), px_y(s.position[i].y()));
    Vec2 d = 0.5 * c[i] * L.scale;
    if (d.norm() < 6) d *= 6 / d.norm();
    const Vec2 to = from + d, u = d.normalized(), n(-u.y(), u.x());
    const double head = std::min(8.0, 0.35 * d.norm());
    add_segment(from.x(), from.y(), to.x(), to.y(), w, col);
    for (double side : {1.0, -1.0}) {
      const Vec2 tip = to - head * u + side * 0.5 * head * n;
      add_segment(to.x(), to.y(), tip.x(), tip.y(), w, col);
    }
  }
  flush_all();
}

void Renderer::Impl::draw_shape(const Obstacle& o, const Vec2& at, double alpha) {
  const Rgba fill = faded(kObstacleFill, alpha), stroke = faded(kObstacleStroke, alpha);
  const double sw = obstacle_stroke_w();
  auto px = [&](const Vec2& p) { return Vec2(px_x(p.x()), px_y(p.y())); };
  switch (o.shape) {
    case ShapeKind::Disc:
      add_disc(px_x(at.x()), px_y(at.y()), o.radius * L.scale, fill, stroke, sw);
      break;
    case ShapeKind::Box:
    case ShapeKind::Polygon: {
      for (const std::vector<Vec2>& piece : o.pieces) {
        std::vector<Vec2> v;
        for (const Vec2& q : piece) v.push_back(px(at + q));
        add_convex(v, fill);
      }
      flush_all();
      for (const Capsule& c : o.capsules) {
        const Vec2 a = px(at + c.a), b = px(at + c.b);
        add_segment(a.x(), a.y(), b.x(), b.y(), sw / 2, stroke);
      }
      break;
    }
    case ShapeKind::Map: {
      for (const std::vector<Vec2>& r : o.pieces) {
        const Vec2 lo = px(at + r[0]), hi = px(at + r[2]);
        add_rect(Box{lo.x(), lo.y(), hi.x(), hi.y()}, fill);
      }
      flush_all();
      for (const Capsule& c : o.capsules) {
        const Vec2 a = px(at + c.a), b = px(at + c.b);
        add_segment(a.x(), a.y(), b.x(), b.y(), std::max(0.5, sw / 3), stroke);
      }
      break;
    }
    case ShapeKind::Wall: {
      // Capsules: the outline as a wider capsule in the stroke colour, then the fill, so
      // that the segments of one wall join without seams.
      for (const Capsule& c : o.capsules) {
        const Vec2 a = px(at + c.a), b = px(at + c.b);
        add_segment(a.x(), a.y(), b.x(), b.y(), std::max(0.75, c.radius * L.scale), stroke);
      }
      flush_all();
      for (const Capsule& c : o.capsules) {
        const Vec2 a = px(at + c.a), b = px(at + c.b);
        const double inner = c.radius * L.scale - sw;
        if (inner > 0.5) add_segment(a.x(), a.y(), b.x(), b.y(), inner, fill);
      }
      break;
    }
  }
  flush_all();
}

void Renderer::Impl::draw_shape_range(const Obstacle& o, const Vec2& at, double range, Rgba c) {
  auto px = [&](const Vec2& p) { return Vec2(px_x(p.x()), px_y(p.y())); };
  for (const std::vector<Vec2>& piece : o.pieces) {
    std::vector<Vec2> v;
    for (const Vec2& q : piece) v.push_back(px(at + q));
    add_convex(v, c);
  }
  for (const Capsule& k : o.capsules) {
    const Vec2 a = px(at + k.a), b = px(at + k.b);
    add_segment(a.x(), a.y(), b.x(), b.y(), (k.radius + range) * L.scale, c);
  }
}

void Renderer::Impl::headings(const State& s, double alpha) {
  if (s.heading.empty()) return;
  const Rgba ink = faded(kText, alpha);
  for (std::size_t i = 0; i < world.robots.size(); ++i) {
    const Robot& r = world.robots[i];
    if (!r.model.heading() || !s.is_present(i)) continue;
    const Vec2& p = s.position[i];
    const Vec2 e(std::cos(s.heading[i]), std::sin(s.heading[i])), ep(-e.y(), e.x());
    const Vec2 rim = p + r.radius * e;
    add_segment(px_x(p.x()), px_y(p.y()), px_x(rim.x()), px_y(rim.y()), std::max(0.75, line_w() * 0.8), ink);
    if (r.model.type == ModelType::DifferentialDrive) {
      const double half = std::max(0.75, 0.25 * r.model.wheel_radius * L.scale);
      for (double side : {-1.0, 1.0}) {
        const Vec2 c = p + side * std::min(r.model.wheel_base / 2, r.radius) * ep;
        const Vec2 a = c - r.model.wheel_radius * e, b = c + r.model.wheel_radius * e;
        add_segment(px_x(a.x()), px_y(a.y()), px_x(b.x()), px_y(b.y()), half, ink);
      }
    }
    if (r.model.control_point > r.radius / 2) {
      const Vec2 xi = p + r.model.control_point * e;
      add_disc(px_x(xi.x()), px_y(xi.y()), std::max(1.5, 0.12 * r.radius * L.scale), ink, ink, 0.0);
    }
  }
  flush_all();
}

void Renderer::Impl::failed_marker(double x, double y, double r, Rgba c) {
  const double a = r * 0.75, w = std::max(1.5, line_w() * 1.6);
  add_segment(x - a, y - a, x + a, y + a, w, c);
  add_segment(x - a, y + a, x + a, y - a, w, c);
}

void Renderer::Impl::dashed(double x0, double y0, double x1, double y1, double w, Rgba c) {
  const double len = std::hypot(x1 - x0, y1 - y0), dash = std::max(3.0, w * 3.0);
  const int pieces = std::max(1, static_cast<int>(len / (2 * dash)));
  for (int k = 0; k < pieces; ++k) {
    const double a = (2.0 * k) * dash / len, b = std::min(1.0, (2.0 * k + 1) * dash / len);
    add_segment(x0 + a * (x1 - x0), y0 + a * (y1 - y0), x0 + b * (x1 - x0), y0 + b * (y1 - y0), w, c);
  }
}

void Renderer::Impl::faults(const State& s, const Overlay& o) {
  if (o.team)
    for (const auto& [a, b] : o.team->cut_links)
      if (s.is_present(a) && s.is_present(b))
        dashed(px_x(s.position[a].x()), px_y(s.position[a].y()), px_x(s.position[b].x()), px_y(s.position[b].y()),
               line_w() * 1.5, kCut);
  if (opt.sensing_ring && *opt.sensing_ring < world.sensing.size()) {
    const std::size_t i = *opt.sensing_ring;
    const double range = world.sensing[i].range;
    if (std::isfinite(range) && s.is_present(i))
      add_disc(px_x(s.position[i].x()), px_y(s.position[i].y()), (range + world.robots[i].radius) * L.scale,
               {0, 0, 0, 0}, kSensing, stroke_w());
  }
  if (o.goal && *o.goal != world.goal.position)
    goal_marker(px_x(o.goal->x()), px_y(o.goal->y()), std::max(2.0, world.goal.tolerance * L.scale),
                std::max(4.0, world.goal.tolerance * L.scale * 0.8));
  flush_all();
  path_marks(o);
}

// A small diamond, outlined: where the goal term points (docs/paths.md).
void Renderer::Impl::carrot_marker(double x, double y, double r, double alpha) {
  const double w = std::max(1.0, line_w() * 1.2);
  const Vec2 v[4] = {Vec2(x + r, y), Vec2(x, y + r), Vec2(x - r, y), Vec2(x, y - r)};
  add_convex({v[0], v[1], v[2], v[3]}, faded(kBackground, alpha));
  flush_all();
  for (int k = 0; k < 4; ++k)
    add_segment(v[k].x(), v[k].y(), v[(k + 1) % 4].x(), v[(k + 1) % 4].y(), w, faded(kCarrot, alpha));
}

void Renderer::Impl::path_marks(const Overlay& o) {
  std::vector<Vec2> own;
  const std::vector<Vec2>* path = o.path;
  if (!path && (!world.goal.waypoints.empty() || world.plan)) {
    own.push_back(world.robots[world.leader].position);
    own.insert(own.end(), world.goal.waypoints.begin(), world.goal.waypoints.end());
    own.push_back(o.goal ? *o.goal : world.goal.position);
    path = &own;
  }
  if (!path || path->size() < 2) return;
  const double w = std::max(1.0, line_w() * 1.5);
  for (std::size_t k = 1; k < path->size(); ++k)
    dashed(px_x((*path)[k - 1].x()), px_y((*path)[k - 1].y()), px_x((*path)[k].x()), px_y((*path)[k].y()), w, kPath);
  flush_all();
  if (o.carrot) carrot_marker(px_x(o.carrot->x()), px_y(o.carrot->y()), std::max(3.0, L.tick_px * 0.3));
  flush_all();
}

void Renderer::Impl::event_labels(const std::vector<EventRecord>& events, double up_to, std::size_t most) {
  std::vector<const EventRecord*> shown;
  for (const EventRecord& e : events)
    if (e.t <= up_to + 1e-9 && e.event != "recovered") shown.push_back(&e);
  if (shown.size() > most) shown.erase(shown.begin(), shown.end() - static_cast<std::ptrdiff_t>(most));
  const double h = font.cap_height(L.small_px) * 1.7;
  double y = L.plot.y1 - h;
  for (const EventRecord* e : shown) {
    char when[32];
    std::snprintf(when, sizeof when, "%.2f s", e->t);
    std::string text = std::string(when) + "  " + e->event + (e->subject.empty() ? "" : " " + e->subject);
    if (e->event == "fail" || e->event == "leader") text += " (" + e->detail + ")";
    add_text(text, L.plot.x0 + L.gap * 0.5, y, L.small_px, kText);
    y -= h;
  }
}

// Draws what is queued for the plot, then the time or title line queued in `caption`,
// the legend, and reads the picture back.
void Renderer::Impl::finish(const std::string& caption, Image& out) {
  flush_all();
  clip(false);
  // The title on the left of the line above the plot, the caption on its right, never
  // running over each other (detail::fit_title_line).
  const double y = L.plot.y1 + L.gap * 0.6;
  const detail::TitleLine line = detail::fit_title_line(
      opt.title.empty() ? world.name : opt.title, caption, L.plot.x1 - L.plot.x0 - 2 * L.gap, L.title_px, L.tick_px,
      L.small_px, [&](const std::string& text, int px) { return static_cast<double>(font.width(text, px)); });
  const std::string& title = line.title;
  const int caption_px = line.caption_px;
  if (!title.empty()) add_text(title, L.plot.x0, y, L.title_px, kText);
  add_text(caption, L.plot.x1, y, caption_px, kText, Align::Right);
  if (L.legend_place != detail::LegendPlace::None) draw_legend();
  flush_all();
  detail::read_pixels(opt.width, opt.height, scratch, out);
}

Image Renderer::Impl::frame(const State& s, const Overlay& o) {
  check_state(s);
  gl.make_current();  // another Renderer on this thread may have made its context current
  begin(s, o);
  overlay(o);
  faults(s, o);
  formation(s, 1.0, o.team);
  if (opt.corrections && o.corrections) corrections(s, *o.corrections, 1.0);
  if (o.events) event_labels(*o.events, s.time, 4);
  char stamp[64];
  std::snprintf(stamp, sizeof stamp, "t = %.2f s", s.time);
  Image out;
  finish(stamp, out);
  return out;
}

Image Renderer::Impl::figure(const std::vector<State>& snapshots, const Overlay& o) {
  if (snapshots.empty()) throw RenderError("a figure needs at least one state");
  gl.make_current();
  for (const State& s : snapshots) check_state(s);
  Overlay last = o;  // the heat map is the last snapshot's, with its team
  if (o.snapshot_teams && o.snapshot_teams->size() == snapshots.size()) last.team = &o.snapshot_teams->back();
  begin(snapshots.back(), last);
  overlay(o);
  faults(snapshots.back(), o);
  if (o.events) event_labels(*o.events, snapshots.back().time, 8);
  const std::size_t n = snapshots.size();
  std::string times;
  // Each snapshot's time beside its leader, where it covers no robot of any snapshot, no
  // trail's end and no other label (detail::place_labels); the caption names the times
  // left unlabelled.
  std::vector<detail::LabelRequest> requests;
  std::vector<Box> avoid;
  for (std::size_t k = 0; k < n; ++k) {
    const Team* team = o.snapshot_teams && o.snapshot_teams->size() == n ? &(*o.snapshot_teams)[k] : o.team;
    const Vec2 p = !team ? snapshots[k].position[world.leader]
                         : team->virtual_leader ? team->virtual_position : snapshots[k].position[team->leader];
    const std::string label = "t = " + format_time(snapshots[k].time) + " s";
    requests.push_back({Vec2(px_x(p.x()), px_y(p.y())), robot_px(world.robots[world.leader]) + 3,
                        static_cast<double>(font.width(label, L.small_px)),
                        static_cast<double>(font.cap_height(L.small_px))});
    for (std::size_t i = 0; i < world.robots.size(); ++i) {
      const double x = px_x(snapshots[k].position[i].x()), y = px_y(snapshots[k].position[i].y()),
                   r = robot_px(world.robots[i]) + 1;
      avoid.push_back({x - r, y - r, x + r, y + r});
    }
  }
  if (opt.trails)
    for (const Vec2& e : trail_last)
      if (!std::isnan(e.x())) avoid.push_back({e.x() - 3, e.y() - 3, e.x() + 3, e.y() + 3});
  // And the goal's marker, where the world put it and where an event moved it.
  for (const Vec2& g : {world.goal.position, o.goal ? *o.goal : world.goal.position}) {
    const double r = std::max({2.0, world.goal.tolerance * L.scale, L.tick_px * 0.4});
    avoid.push_back({px_x(g.x()) - r, px_y(g.y()) - r, px_x(g.x()) + r, px_y(g.y()) + r});
  }
  const std::vector<std::optional<Box>> spots = detail::place_labels(requests, avoid, L.plot);
  label_boxes.clear();
  std::string unlabelled;
  for (std::size_t k = 0; k < n; ++k) {
    const double alpha = n == 1 ? 1.0 : 0.25 + 0.75 * static_cast<double>(k) / static_cast<double>(n - 1);
    const Team* team = o.snapshot_teams && o.snapshot_teams->size() == n ? &(*o.snapshot_teams)[k] : o.team;
    formation(snapshots[k], alpha, team);
    if (o.snapshot_carrots && o.snapshot_carrots->size() == n && (*o.snapshot_carrots)[k]) {
      const Vec2& c = *(*o.snapshot_carrots)[k];
      carrot_marker(px_x(c.x()), px_y(c.y()), std::max(3.0, L.tick_px * 0.3), alpha);
      flush_all();
    }
    if (opt.corrections && o.snapshot_corrections && o.snapshot_corrections->size() == n)
      corrections(snapshots[k], (*o.snapshot_corrections)[k], alpha);
    times += (k ? ", " : "") + format_time(snapshots[k].time);
    if (spots[k]) {
      add_text("t = " + format_time(snapshots[k].time) + " s", spots[k]->x0, spots[k]->y0, L.small_px,
               faded(kText, std::max(alpha, 0.6)));
      label_boxes.push_back(*spots[k]);
    } else {
      unlabelled += (unlabelled.empty() ? "" : ", ") + format_time(snapshots[k].time);
    }
  }
  Image out;
  finish(law_label(world) + ": formation at t = " + times + " s" +
             (unlabelled.empty() ? "" : " (unlabelled: " + unlabelled + " s)"),
         out);
  return out;
}

// The legend alone, its entries flowed into rows across the picture and centred in it:
// this world's and then those of `others` it lacks, without the controller's line.
Image Renderer::Impl::legend_strip(const std::vector<const World*>& others) {
  gl.make_current();
  if (!opt.legend) throw RenderOptionError("there is no legend to draw (legend off)");
  std::vector<std::pair<Mark, std::string>> entries;
  auto take = [&entries](const std::vector<std::pair<Mark, std::string>>& from) {
    for (const auto& r : from)
      if (r.first != Mark::Controller && std::find(entries.begin(), entries.end(), r) == entries.end())
        entries.push_back(r);
  };
  take(legend_rows);
  for (const World* w : others) take(legend_rows_for(*w, opt));
  legend_rows = entries;
  const detail::LegendSize g = legend_size();
  if (g.entry_w.empty()) throw RenderOptionError("there is no legend to draw (legend off)");
  // Flowed as the layout flows a legend below a plot: once to size the box, once placed.
  const double avail = opt.width - 4 * g.pad;
  std::vector<Vec2> at;
  const int rows = detail::flow_rows(g, avail, &at);
  double widest = 0;
  for (std::size_t k = 0; k < at.size(); ++k) widest = std::max(widest, at[k].x() - g.pad + g.entry_w[k]);
  const double bw = widest + 2 * g.pad, bh = rows * g.line + 2 * g.pad;
  if (bh > opt.height)
    throw RenderOptionError("the legend needs " + std::to_string(static_cast<int>(std::ceil(bh))) + " px of height, not " +
                            std::to_string(opt.height));
  const double x0 = std::floor((opt.width - bw) / 2) + 0.5, y1 = std::floor((opt.height + bh) / 2) + 0.5;
  L.legend = {x0, y1 - bh, x0 + bw, y1};
  L.legend_entry.clear();
  detail::flow_rows(g, avail, &L.legend_entry, x0, y1);
  glBindFramebuffer(GL_FRAMEBUFFER, out_fbo);
  glViewport(0, 0, opt.width, opt.height);
  clip(false);
  glClearColor(1, 1, 1, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  draw_legend();
  flush_all();
  Image out;
  detail::read_pixels(opt.width, opt.height, scratch, out);
  detail::check_gl("drawing a legend");
  return out;
}

void Renderer::Impl::check_state(const State& s) const {
  if (s.position.size() != world.robots.size())
    throw RenderError("a state of " + std::to_string(s.position.size()) + " robots for a world of " +
                      std::to_string(world.robots.size()));
}

}  // namespace formation::render
