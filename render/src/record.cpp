#include <formation/render/frame_sequence.hpp>
#include <formation/render/record.hpp>

#include "files.hpp"
#include "gl.hpp"
#include "layout.hpp"

#include <algorithm>
#include <filesystem>
#include <cmath>
#include <charconv>
#include <memory>

namespace formation::render {

Recording run_recorded(const World& world, const RunOptions& run, const FrameOutput& out) {
  const std::int64_t every = out.every > 0 ? out.every : world.record_every;
  if (out.every < 0) throw RenderOptionError("--frame-every must be at least 1");
  if (!(out.fps > 0) || !std::isfinite(out.fps)) throw RenderOptionError("--fps must be a positive number");
  Renderer renderer(world, out.render);
  std::unique_ptr<FrameSequence> sequence;
  std::unique_ptr<VideoWriter> video;
  if (!out.frames_dir.empty())
    sequence = std::make_unique<FrameSequence>(out.frames_dir, out.force, out.png, out.encoder_threads);
  if (!out.video_path.empty())
    video = std::make_unique<VideoWriter>(out.video_path, out.render.width, out.render.height, out.fps, out.force);

  Recording rec;
  // Draws states 0, every, 2 every, ... and the last, each with the controller's slots.
  std::string index = "frame,step,t\n";  // frames.csv: which state each frame shows
  FunctionRecorder frames([&](const StepView& v) {
    const State& s = v.state;
    renderer.trace(s);
    if (s.step % every != 0 && !v.last) return;
    std::vector<Vec2> corr;
    if (v.unfiltered)
      for (std::size_t i = 0; i < v.commands.size(); ++i) corr.push_back(v.commands[i] - (*v.unfiltered)[i]);
    Image frame = renderer.frame(s, {&v.reference, &v.virtual_obstacles, &v.team, nullptr, &v.events, &v.goal,
                                     v.unfiltered ? &corr : nullptr, nullptr, v.path, v.carrot});
    // t as trajectory.csv prints it: the shortest text that reads back as the same double.
    char t[64];
    const auto end = std::to_chars(t, t + sizeof t, s.time).ptr;
    index += std::to_string(rec.frames) + "," + std::to_string(s.step) + "," + std::string(t, end) + "\n";
    ++rec.frames;
    if (video) video->push(sequence ? Image(frame) : std::move(frame));  // a copy only if both want it
    if (sequence) sequence->push(std::move(frame));
  });
  // The frames and the video are finished, aside, before run_world commits --out: a
  // failure there (ffmpeg on a full disk, a frame that cannot be written) then leaves
  // neither --out nor frames. What follows --out's commit is only renames.
  struct Finish final : Recorder {
    std::function<void()> f;
    void step(const StepView&) override {}
    void finish(const Summary&) override { f(); }
  } finish;
  finish.f = [&] {
    if (sequence) {
      sequence->add_file("frames.csv", index);
      sequence->prepare();
    }
    if (video) video->prepare();
  };
  RunOptions options = run;
  options.recorders.push_back(&frames);
  options.recorders.push_back(&finish);
  const std::filesystem::path out_made = run.out_dir.empty() ? std::filesystem::path() : detail::first_missing(run.out_dir);
  try {
    rec.summary = run_world(world, options);
    if (sequence) sequence->commit();
    if (video) video->commit();
  } catch (...) {
    // run_world removes the --out folder it made only if it is empty; frames or a video
    // staged inside it are gone only now.
    sequence.reset();
    video.reset();
    if (!out_made.empty()) detail::remove_made_folders(std::filesystem::absolute(run.out_dir), out_made);
    throw;
  }
  return rec;
}

namespace {

// Every robot's path in metres, taped while a run goes, so that its figure can be framed
// once the run is over: a point is kept when its robot has moved an eighth of its radius
// (about a pixel at the figure's scale) since the last one kept, and the run's last state.
struct Tape {
  std::vector<std::vector<Vec2>> points;
  std::vector<double> tol;
  detail::Box box{INFINITY, INFINITY, -INFINITY, -INFINITY};

  explicit Tape(const World& w) : points(w.robots.size()) {
    for (const Robot& r : w.robots) tol.push_back(r.radius / 8);
  }
  void add(const World& w, const State& s, bool last) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Vec2& p = s.position[i];
      const double r = w.robots[i].radius;
      box.x0 = std::min(box.x0, p.x() - r);
      box.y0 = std::min(box.y0, p.y() - r);
      box.x1 = std::max(box.x1, p.x() + r);
      box.y1 = std::max(box.y1, p.y() + r);
      auto& path = points[i];
      if (path.empty() || last || (p - path.back()).squaredNorm() >= tol[i] * tol[i]) path.push_back(p);
    }
  }
  // The options to draw with: `options`, with the action as the view unless it has one.
  RenderOptions framed(const World& w, const RenderOptions& options, const Vec2& goal) const {
    RenderOptions o = options;
    if (!o.view && o.frame_action) {
      const detail::Box b = detail::action_extent(w, box, goal);
      o.view = std::array<double, 4>{b.x0, b.y0, b.x1, b.y1};
    }
    return o;
  }
  void replay(Renderer& r) const {
    for (std::size_t i = 0; i < points.size(); ++i)
      for (const Vec2& p : points[i]) r.trace(i, p);
  }
};

}  // namespace

Image run_figure(const World& world, const std::vector<double>& times, const RenderOptions& options,
                 const RunOptions& run, Summary* summary, std::vector<double>* drawn, std::array<double, 4>* shown,
                 std::vector<std::array<double, 4>>* labels) {
  // What can be refused without a GL context is, before the run: the Renderer comes after it.
  detail::check_options(world, options);
  detail::check_gallium_driver();
  std::vector<std::int64_t> steps;
  for (double t : times) {
    if (!std::isfinite(t) || t < 0 || t > world.time.duration + 0.5 * world.time.dt)
      throw RenderOptionError("figure time " + std::to_string(t) + " s is outside the run (0 to " +
                              std::to_string(world.time.duration) + " s)");
    steps.push_back(std::llround(t / world.time.dt));
  }
  std::sort(steps.begin(), steps.end());
  steps.erase(std::unique(steps.begin(), steps.end()), steps.end());

  // Without times, candidates every `stride` steps (about 200 of them, to bound memory)
  // are kept, and five are picked once the run has said when the leader arrived.
  const std::int64_t stride = std::max<std::int64_t>(1, (world.time.steps + 199) / 200);
  Tape tape(world);
  std::vector<State> snapshots;
  std::vector<Team> teams;  // each snapshot's
  std::vector<std::vector<Vec2>> corrections;  // each snapshot's safety corrections (with a filter)
  std::vector<std::optional<Vec2>> carrots;     // each snapshot's carrot (with a path)
  Reference last_reference;
  std::vector<Obstacle> last_virtual;
  Team last_team;
  std::vector<EventRecord> events;
  Vec2 last_goal = world.goal.position;
  std::vector<Vec2> last_path;  // the path as the run ended (after any replan)
  // Each state's time and shape error, for the default times' end (the re-forming).
  std::vector<std::pair<double, double>> shape_errors;
  FunctionRecorder keep([&](const StepView& v) {
    const State& s = v.state;
    const bool last = v.last;
    tape.add(world, s, last);
    if (times.empty() && v.shape_error) shape_errors.emplace_back(s.time, *v.shape_error);
    if (last) {
      last_reference = v.reference;
      last_virtual = v.virtual_obstacles;
      last_team = v.team;
      events = v.events;
      last_goal = v.goal;
      if (v.path) last_path = *v.path;
    }
    auto correction = [&] {
      std::vector<Vec2> c;
      if (v.unfiltered)
        for (std::size_t i = 0; i < v.commands.size(); ++i) c.push_back(v.commands[i] - (*v.unfiltered)[i]);
      return c;
    };
    if (times.empty()) {
      if (s.step % stride == 0 || last) {
        snapshots.push_back(s);
        teams.push_back(v.team);
        corrections.push_back(correction());
        carrots.push_back(v.carrot);
      }
      return;
    }
    // The last state stands in for times a run that stopped early did not reach.
    const bool asked = std::binary_search(steps.begin(), steps.end(), s.step);
    const bool stands_in = last && steps.back() > s.step && (snapshots.empty() || snapshots.back().step != s.step);
    if (asked || stands_in) {
      snapshots.push_back(s);
      teams.push_back(v.team);
      corrections.push_back(correction());
      carrots.push_back(v.carrot);
    }
  });
  RunOptions o = run;
  o.recorders.push_back(&keep);
  const Summary s = run_world(world, o);
  if (summary) *summary = s;
  if (times.empty()) {
    // Up to the goal, and on to when the shape is formed again there (a team arrives
    // stretched and re-forms at the goal); the end of the run if it never re-forms.
    double end = s.time_to_goal ? *s.time_to_goal : snapshots.back().time;
    if (s.time_to_goal && world.formation) {
      end = snapshots.back().time;
      for (const auto& [t, e] : shape_errors)
        if (t >= *s.time_to_goal && e <= world.formation->formed_tolerance) {
          end = t;
          break;
        }
    }
    std::vector<State> picked;
    std::vector<Team> picked_teams;
    std::vector<std::vector<Vec2>> picked_corrections;
    std::vector<std::optional<Vec2>> picked_carrots;
    for (int k = 0; k <= 4; ++k) {
      const double t = end * k / 4;
      const auto nearest = std::min_element(snapshots.begin(), snapshots.end(), [t](const State& a, const State& b) {
        return std::fabs(a.time - t) < std::fabs(b.time - t);
      });
      if (picked.empty() || picked.back().step != nearest->step) {
        picked.push_back(*nearest);
        picked_teams.push_back(teams[static_cast<std::size_t>(nearest - snapshots.begin())]);
        picked_corrections.push_back(corrections[static_cast<std::size_t>(nearest - snapshots.begin())]);
        picked_carrots.push_back(carrots[static_cast<std::size_t>(nearest - snapshots.begin())]);
      }
    }
    snapshots = std::move(picked);
    teams = std::move(picked_teams);
    corrections = std::move(picked_corrections);
    carrots = std::move(picked_carrots);
  }
  if (drawn) {
    drawn->clear();
    for (const State& snap : snapshots) drawn->push_back(snap.time);
  }
  Renderer renderer(world, tape.framed(world, options, last_goal));
  tape.replay(renderer);
  Image image = renderer.figure(snapshots, {&last_reference, &last_virtual, &last_team, &teams, &events, &last_goal,
                                            nullptr, &corrections, last_path.empty() ? nullptr : &last_path,
                                            std::nullopt, &carrots});
  if (shown) *shown = renderer.shown();
  if (labels) *labels = renderer.figure_labels();
  return image;
}

Image run_panel(const World& world, const RenderOptions& options, const RunOptions& run, Summary* summary,
                std::array<double, 4>* shown) {
  detail::check_options(world, options);
  detail::check_gallium_driver();
  Tape tape(world);
  State last;
  Reference reference;
  std::vector<Obstacle> virtual_obstacles;
  Vec2 goal = world.goal.position;
  std::vector<Vec2> path;
  FunctionRecorder keep([&](const StepView& v) {
    tape.add(world, v.state, v.last);
    if (!v.last) return;
    last = v.state;
    reference = v.reference;
    virtual_obstacles = v.virtual_obstacles;
    goal = v.goal;
    if (v.path) path = *v.path;
  });
  RunOptions o = run;
  o.recorders.push_back(&keep);
  const Summary s = run_world(world, o);
  if (summary) *summary = s;
  Renderer renderer(world, tape.framed(world, options, goal));
  tape.replay(renderer);
  Overlay overlay{&reference, &virtual_obstacles};
  if (!path.empty()) overlay.path = &path;
  Image image = renderer.figure({last}, overlay);
  if (shown) *shown = renderer.shown();
  return image;
}

}  // namespace formation::render
