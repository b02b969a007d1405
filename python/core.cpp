// formation._core: the C++ library seen from Python (pybind11, NumPy). The Python API
// proper is formation/__init__.py; this file only moves data across and releases the GIL
// while C++ works. Drawing is formation._render (render.cpp), imported on first use so
// that `import formation` maps no GL library.
#include <formation/clearance.hpp>
#include <formation/plugin.hpp>
#include <formation/run.hpp>
#include <formation/safety.hpp>
#include <formation/simulation.hpp>
#include <formation/sweep.hpp>
#include <formation/version.hpp>
#include <formation/world_loader.hpp>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace py = pybind11;
using namespace formation;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// An (n, 2) float64 array holding a copy of `v`.
py::array_t<double> vec2s(const std::vector<Vec2>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{2}});
  double* d = a.mutable_data();
  for (std::size_t i = 0; i < v.size(); ++i) {
    d[2 * i] = v[i].x();
    d[2 * i + 1] = v[i].y();
  }
  return a;
}

// Each robot's heading (rad), forward speed (m/s) and yaw rate (rad/s), as ControlView's:
// the model's, or a double integrator's velocity direction, |v| and 0.
py::array_t<double> per_robot(const State& s, int which) {
  const std::size_t n = s.position.size();
  py::array_t<double> a(static_cast<py::ssize_t>(n));
  double* d = a.mutable_data();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& v = s.velocity[i];
    if (which == 0) d[i] = !s.heading.empty() ? s.heading[i] : (v.norm() > 0 ? std::atan2(v.y(), v.x()) : 0.0);
    else if (which == 1) d[i] = !s.speed.empty() ? s.speed[i] : v.norm();
    else d[i] = !s.angular_velocity.empty() ? s.angular_velocity[i] : 0.0;
  }
  return a;
}

// A 1-D array that owns `v` (no copy): NumPy frees it with the array.
template <class T>
py::array_t<T> owned(std::vector<T>&& v, std::vector<py::ssize_t> shape = {}) {
  auto* heap = new std::vector<T>(std::move(v));
  py::capsule free(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  if (shape.empty()) shape = {static_cast<py::ssize_t>(heap->size())};
  return py::array_t<T>(shape, heap->data(), free);
}

// u from an (n, 2) array-like, checked.
std::vector<Vec2> commands_of(const py::handle& obj, std::size_t n, const char* what) {
  const Array a = Array::ensure(obj);
  const std::string want = std::string(what) + " must be an (N, 2) array of accelerations with N = " + std::to_string(n);
  // A ragged list ([[0, 0], [0]]) or non-numbers make no float array at all: say so, as
  // there is no shape to report (asking for one dereferenced a null handle).
  if (!a)
    throw py::value_error(want + " robots, got a " + std::string(py::str(py::type::handle_of(obj).attr("__name__"))) +
                          " that is not a rectangular array of numbers (ragged rows, or entries that are not numbers)");
  if (a.ndim() != 2 || a.shape(0) != static_cast<py::ssize_t>(n) || a.shape(1) != 2)
    throw py::value_error(want + " robots, got shape " + std::string(py::str(a.attr("shape"))));
  std::vector<Vec2> u(n);
  const double* d = a.data();
  for (std::size_t i = 0; i < n; ++i) u[i] = Vec2(d[2 * i], d[2 * i + 1]);
  return u;
}

std::vector<Override> overrides_of(const std::vector<std::pair<std::string, std::string>>& sets) {
  std::vector<Override> out;
  for (const auto& [k, v] : sets) out.push_back({k, v});
  return out;
}

py::dict contacts_dict(const World& w, const std::vector<Contact>& contacts) {
  std::vector<std::int64_t> step, a, b, kind;
  std::vector<double> t;
  for (const Contact& c : contacts) {
    step.push_back(c.step);
    t.push_back(static_cast<double>(c.step) * w.time.dt);
    a.push_back(static_cast<std::int64_t>(c.a));
    b.push_back(static_cast<std::int64_t>(c.b));
    kind.push_back(c.kind == ContactKind::RobotRobot ? 0 : 1);
  }
  py::dict d;
  d["step"] = owned(std::move(step));
  d["t"] = owned(std::move(t));
  d["a"] = owned(std::move(a));
  d["b"] = owned(std::move(b));
  d["kind"] = owned(std::move(kind));  // 0 robot-robot, 1 robot-obstacle (b an obstacle index)
  return d;
}

// What a run's recorded states were, as contacts.csv, trajectory.csv, clearances.csv and
// formation.csv have them, in columns.
class ArrayRecorder final : public Recorder {
 public:
  void step(const StepView& v) override {
    if (!v.recorded) return;
    const std::size_t n = v.state.position.size();
    step_.push_back(v.state.step);
    t_.push_back(v.state.time);
    for (std::size_t i = 0; i < n; ++i)
      for (double x : {v.state.position[i].x(), v.state.position[i].y(), v.state.velocity[i].x(),
                       v.state.velocity[i].y(), v.commands[i].x(), v.commands[i].y()})
        rows_.push_back(x);
    // With a heading model: theta (within (-pi, pi], as trajectory.csv), omega and the wheels.
    if (!v.state.heading.empty())
      for (std::size_t i = 0; i < n; ++i)
        for (double x : {std::atan2(std::sin(v.state.heading[i]), std::cos(v.state.heading[i])),
                         v.state.angular_velocity[i], v.state.wheel_left[i], v.state.wheel_right[i]})
          motion_.push_back(x);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    rr_.push_back(std::isfinite(v.clearances.robot_robot) ? v.clearances.robot_robot : nan);
    ro_.push_back(std::isfinite(v.clearances.robot_obstacle) ? v.clearances.robot_obstacle : nan);
    if (v.shape_error) {
      shape_.push_back(*v.shape_error);
      tracking_.push_back(*v.tracking_error);
      theta_.push_back(v.reference.theta);
    }
    if (v.path) {
      if (paths_.empty() || paths_.back() != *v.path) paths_.push_back(*v.path);
      carrots_.push_back(v.carrot ? *v.carrot : Vec2(nan, nan));
    }
    if (v.last) contacts_ = v.contacts;
  }

  py::dict take(const World& w) {
    const auto states = static_cast<py::ssize_t>(step_.size());
    const auto n = static_cast<py::ssize_t>(w.robots.size());
    py::dict out;
    // trajectory: (states, robots, 6) = x, y, vx, vy, ux, uy, owned by NumPy, no copy.
    out["trajectory"] = owned(std::move(rows_), {states, n, 6});
    // motion: (states, robots, 4) = theta, omega, wheel_left, wheel_right.
    if (!motion_.empty()) out["motion"] = owned(std::move(motion_), {states, n, 4});
    out["step"] = owned(std::move(step_));
    out["t"] = owned(std::move(t_));
    out["robot_robot"] = owned(std::move(rr_));
    out["robot_obstacle"] = owned(std::move(ro_));
    if (w.formation) {
      out["shape_error"] = owned(std::move(shape_));
      out["tracking_error"] = owned(std::move(tracking_));
      out["theta"] = owned(std::move(theta_));
    }
    out["contacts"] = contacts_dict(w, contacts_);
    if (!paths_.empty()) {
      // Each path the run followed (docs/paths.md), (vertices, 2); the carrot per state, NaN where none.
      py::list paths;
      for (const std::vector<Vec2>& p : paths_) paths.append(vec2s(p));
      out["paths"] = paths;
      out["carrots"] = vec2s(carrots_);
    }
    return out;
  }

 private:
  std::vector<std::int64_t> step_;
  std::vector<double> t_, rows_, rr_, ro_, shape_, tracking_, theta_, motion_;
  std::vector<Contact> contacts_;
  std::vector<std::vector<Vec2>> paths_;
  std::vector<Vec2> carrots_;
};

// What a Python controller sees at one step (valid during its call only).
struct PyView {
  const ControlView* view = nullptr;
  const ControlView& v() const {
    if (!view) throw py::value_error("this view belongs to a step that is over; use it inside compute() only");
    return *view;
  }
};

// A control law written in Python: `compute(view) -> (N, 2)`. Its errors are kept, with
// their traceback, to be raised again once the run has unwound.
class PyController final : public CustomController {
 public:
  PyController(py::object compute, std::shared_ptr<std::optional<py::error_already_set>> error)
      : compute_(std::move(compute)), error_(std::move(error)) {}
  ~PyController() override {
    py::gil_scoped_acquire gil;
    compute_ = py::object();
  }

  void compute(const ControlView& view, std::vector<Vec2>& u) override {
    py::gil_scoped_acquire gil;
    try {
      py::object pv = py::cast(PyView{&view});
      struct Expire {  // a view kept past its step refuses to be read
        py::object& pv;
        ~Expire() { pv.cast<PyView&>().view = nullptr; }
      } expire{pv};
      py::object r = compute_(pv);
      const std::vector<Vec2> c = commands_of(r, u.size(), "a controller's result");
      for (std::size_t i = 0; i < u.size(); ++i)
        if (view.member(i)) u[i] = c[i];
    } catch (py::error_already_set& e) {
      error_->emplace(std::move(e));
      throw PluginError("the Python controller raised an exception");
    }
  }

 private:
  py::object compute_;
  std::shared_ptr<std::optional<py::error_already_set>> error_;
};

// Runs with the GIL released; a Python controller's own exception comes back as itself.
py::dict run(std::shared_ptr<World> world, const std::string& out, bool force, py::object controller,
             const std::string& name) {
  auto error = std::make_shared<std::optional<py::error_already_set>>();
  RunOptions o;
  o.out_dir = out;
  o.force = force;
  // Ctrl-C reaches Python's main thread only: there, ask for it every 50 ms (taking the
  // GIL each step would stall the run behind any other Python thread).
  const py::module_ threading = py::module_::import("threading");
  const bool main_thread =
      threading.attr("main_thread")().attr("ident").cast<long long>() == threading.attr("get_ident")().cast<long long>();
  if (main_thread)
    o.cancelled = [next = std::chrono::steady_clock::now()]() mutable {
      const auto now = std::chrono::steady_clock::now();
      if (now < next) return false;
      next = now + std::chrono::milliseconds(50);
      py::gil_scoped_acquire gil;
      return PyErr_CheckSignals() != 0;
    };
  if (!controller.is_none())
    o.controller = [controller, error, name](const World& w) {
      py::gil_scoped_acquire gil;
      return make_custom_controller(w, std::make_unique<PyController>(controller, error), name);
    };
  ArrayRecorder arrays;
  o.recorders = {&arrays};
  Summary s;
  try {
    py::gil_scoped_release release;
    s = run_world(*world, o);
  } catch (const Cancelled&) {
    throw py::error_already_set();  // the KeyboardInterrupt PyErr_CheckSignals raised
  } catch (const PluginError&) {
    if (error->has_value()) {
      (*error)->restore();
      throw py::error_already_set();
    }
    throw;
  }
  py::dict d = arrays.take(*world);
  d["summary"] = summary_json(s);
  return d;
}

// One Simulation may be used from several Python threads: step() and compute() release
// the GIL while Box2D or the controller runs, so every method takes mutex_, with the GIL
// released (a thread holding mutex_ never waits for the GIL while it does), and reads
// copy what they return under it.
class PySimulation {
 public:
  // The law and the filter see the world and its states as run_world's do: robots with a
  // heading model at their control points (law_world, law_state).
  explicit PySimulation(std::shared_ptr<World> w)
      : world_(std::move(w)), law_world_(law_world(*world_)), sim_(*world_), meter_(*world_), safety_(law_world_) {}
  State state() const {
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(mutex_);
    return sim_.state();
  }
  void step(py::object u) {
    const bool own = u.is_none();
    std::vector<Vec2> c;
    if (!own) c = commands_of(u, world_->robots.size(), "u");
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (own) c = compute_locked(sim_.state(), sim_.heading_directions());  // the command of the state it steps
    // A command that is not finite is refused before any filter could make it finite.
    for (std::size_t i = 0; i < c.size(); ++i)
      if (!std::isfinite(c[i].x()) || !std::isfinite(c[i].y()))
        throw SimulationError("non-finite command for robot '" + world_->robots[i].name + "' at step " +
                              std::to_string(sim_.state().step));
    // The world's safety filter (docs/safety.md) under any command, given or computed.
    if (safety_.active()) safety_.filter(law_state(*world_, sim_.state(), sim_.heading_directions()), c);
    sim_.step(c);
  }
  py::array_t<double> compute(const std::optional<State>& state) {
    std::vector<Vec2> u;
    {
      py::gil_scoped_release release;
      const std::lock_guard<std::mutex> lock(mutex_);
      u = state ? compute_locked(*state, directions(*state)) : compute_locked(sim_.state(), sim_.heading_directions());
    }
    return vec2s(u);
  }
  py::dict contacts() const {
    std::vector<Contact> c;
    {
      py::gil_scoped_release release;
      const std::lock_guard<std::mutex> lock(mutex_);
      c = sim_.contacts();
    }
    return contacts_dict(*world_, c);
  }
  py::dict clearances() {
    Clearances c;
    {
      py::gil_scoped_release release;
      const std::lock_guard<std::mutex> lock(mutex_);
      c = meter_.measure(sim_.state());
    }
    py::dict d;
    d["robot_robot"] = std::isfinite(c.robot_robot) ? py::cast(c.robot_robot) : py::none();
    d["robot_obstacle"] = std::isfinite(c.robot_obstacle) ? py::cast(c.robot_obstacle) : py::none();
    return d;
  }
  std::shared_ptr<World> world() const { return world_; }

 private:
  // The world's controller's u at `s` (heading directions `dirs`); mutex_ held, the GIL not.
  std::vector<Vec2> compute_locked(const State& s, const std::vector<Vec2>& dirs) {
    if (!controller_) controller_ = make_controller(law_world_);
    if (s.position.size() != world_->robots.size() || s.velocity.size() != world_->robots.size())
      throw py::value_error("the state is of another world");
    if (world_->has_heading_models() && (s.heading.size() != world_->robots.size() || s.speed.size() != world_->robots.size() ||
                                         s.angular_velocity.size() != world_->robots.size()))
      throw py::value_error("the state lacks the headings, speeds or turn rates of the world's heading robots");
    std::vector<Vec2> u;
    controller_->compute(law_state(*world_, s, dirs), u);
    return u;
  }
  // A given state's heading directions (Simulation keeps its own state's).
  std::vector<Vec2> directions(const State& s) const {
    std::vector<Vec2> d;
    if (!world_->has_heading_models()) return d;
    for (std::size_t i = 0; i < world_->robots.size() && i < s.heading.size(); ++i)
      d.emplace_back(std::cos(s.heading[i]), std::sin(s.heading[i]));
    return d;
  }
  std::shared_ptr<World> world_;
  World law_world_;
  Simulation sim_;
  ClearanceMeter meter_;
  SafetyFilter safety_;
  std::unique_ptr<Controller> controller_;
  mutable std::mutex mutex_;
};

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "formation's C++ core (use the formation package, not this module)";
  m.attr("__version__") = version();

  static py::exception<LoadError> load_error(m, "LoadError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const LoadError& e) {
      py::object err = py::reinterpret_borrow<py::object>(load_error.ptr())(e.what());
      err.attr("file") = e.file();
      err.attr("line") = e.line();
      err.attr("column") = e.column();
      err.attr("message") = e.message();
      PyErr_SetObject(load_error.ptr(), err.ptr());
    }
  });
  py::register_exception<PluginError>(m, "ControllerError", PyExc_RuntimeError);
  py::register_exception<OutputError>(m, "OutputError", PyExc_OSError);
  py::register_exception<SimulationError>(m, "SimulationError", PyExc_RuntimeError);

  py::class_<World, std::shared_ptr<World>>(m, "World")
      .def_property_readonly("name", [](const World& w) { return w.name; })
      .def_property_readonly("source", [](const World& w) { return w.source; })
      .def_property_readonly("seed", [](const World& w) { return w.seed; })
      .def_property_readonly("warnings", [](const World& w) { return w.warnings; })
      .def_property_readonly("dt", [](const World& w) { return w.time.dt; })
      .def_property_readonly("steps", [](const World& w) { return w.time.steps; })
      .def_property_readonly("duration", [](const World& w) { return w.time.duration; })
      .def_property_readonly("controller", [](const World& w) { return controller_name(w.controller); })
      .def_property_readonly("robots", [](const World& w) {
        std::vector<std::string> names;
        for (const Robot& r : w.robots) names.push_back(r.name);
        return names;
      })
      .def_property_readonly("leader", [](const World& w) { return w.leader; })
      .def_property_readonly("radii", [](const World& w) {
        std::vector<double> r;
        for (const Robot& b : w.robots) r.push_back(b.radius);
        return owned(std::move(r));
      })
      .def_property_readonly("goal", [](const World& w) { return vec2s({w.goal.position}).attr("reshape")(2); })
      .def_property_readonly("obstacles", [](const World& w) {
        py::array_t<double> a({static_cast<py::ssize_t>(w.obstacles.size()), py::ssize_t{3}});
        for (std::size_t k = 0; k < w.obstacles.size(); ++k) {
          a.mutable_at(k, 0) = w.obstacles[k].position.x();
          a.mutable_at(k, 1) = w.obstacles[k].position.y();
          a.mutable_at(k, 2) = w.obstacles[k].radius;
        }
        return a;
      })
      .def_property_readonly("shapes", [](const World& w) {
        // Every obstacle as docs/rooms.md resolves it: its kind and its capsules in world
        // coordinates at the start, (K, 5) rows of ax, ay, bx, by, radius; a box's or
        // polygon's outline (counter-clockwise, (M, 2)); a map component's number.
        static const char* kinds[] = {"disc", "box", "polygon", "wall", "map"};
        py::list out;
        for (const Obstacle& o : w.obstacles) {
          py::dict d;
          d["name"] = o.name;
          d["shape"] = kinds[static_cast<int>(o.shape)];
          d["position"] = vec2s({o.position}).attr("reshape")(2);
          std::vector<Capsule> caps = o.capsules;
          if (caps.empty()) caps.push_back({Vec2::Zero(), Vec2::Zero(), o.radius});
          py::array_t<double> c({static_cast<py::ssize_t>(caps.size()), py::ssize_t{5}});
          for (std::size_t k = 0; k < caps.size(); ++k) {
            const Vec2 a = o.position + caps[k].a, b = o.position + caps[k].b;
            for (int j = 0; j < 5; ++j)
              c.mutable_at(k, j) = j == 0 ? a.x() : j == 1 ? a.y() : j == 2 ? b.x() : j == 3 ? b.y() : caps[k].radius;
          }
          d["capsules"] = c;
          std::vector<Vec2> outline;
          for (const Vec2& v : o.outline) outline.push_back(o.position + v);
          d["outline"] = vec2s(outline);
          if (o.shape == ShapeKind::Map) d["component"] = o.component;
          d["moves"] = o.dynamic;
          out.append(d);
        }
        return out;
      }, "Every obstacle's shape: a dict of name, shape (disc, box, polygon, wall, map), position, "
         "capsules (K, 5: ax, ay, bx, by, radius, world coordinates), outline (M, 2), and for a map component its number")
      .def("json", [](const World& w) { return world_json(w); })
      .def("__len__", [](const World& w) { return w.robots.size(); })
      .def("__repr__", [](const World& w) {
        return "<formation.World '" + w.name + "': " + controller_name(w.controller) + ", " +
               std::to_string(w.robots.size()) + " robots, " + std::to_string(w.obstacles.size()) + " obstacles>";
      });

  py::class_<State>(m, "State")
      .def_property_readonly("positions", [](const State& s) { return vec2s(s.position); })
      .def_property_readonly("velocities", [](const State& s) { return vec2s(s.velocity); })
      .def_property_readonly("headings", [](const State& s) { return per_robot(s, 0); })
      .def_property_readonly("speeds", [](const State& s) { return per_robot(s, 1); })
      .def_property_readonly("angular_velocities", [](const State& s) { return per_robot(s, 2); })
      .def_readonly("step", &State::step)
      .def_readonly("time", &State::time)
      .def("__repr__", [](const State& s) { return "<formation.State step " + std::to_string(s.step) + ">"; });

  py::class_<PyView>(m, "View", "What a Python controller sees at one step")
      .def_property_readonly("positions", [](const PyView& p) { return vec2s(p.v().state().position); })
      .def_property_readonly("velocities", [](const PyView& p) { return vec2s(p.v().state().velocity); })
      .def_property_readonly("headings", [](const PyView& p) { return per_robot(p.v().state(), 0); },
                             "heading per robot, rad (a heading model's; a double integrator's velocity direction)")
      .def_property_readonly("speeds", [](const PyView& p) { return per_robot(p.v().state(), 1); },
                             "forward speed per robot, m/s (a double integrator's |v|)")
      .def_property_readonly("angular_velocities", [](const PyView& p) { return per_robot(p.v().state(), 2); },
                             "yaw rate per robot, rad/s (0 for a double integrator)")
      .def_property_readonly("step", [](const PyView& p) { return p.v().state().step; })
      .def_property_readonly("time", [](const PyView& p) { return p.v().state().time; })
      .def_property_readonly("dt", [](const PyView& p) { return p.v().world().time.dt; })
      .def_property_readonly("goal", [](const PyView& p) { return vec2s({p.v().goal()}).attr("reshape")(2); })
      .def_property_readonly("carrot",
                             [](const PyView& p) -> py::object {
                               const std::optional<Vec2> c = p.v().carrot();
                               if (!c) return py::none();
                               return vec2s({*c}).attr("reshape")(2);
                             })
      .def_property_readonly("leader", [](const PyView& p) -> py::object {
        const Team& t = p.v().team();
        return t.virtual_leader ? py::none() : py::cast(t.leader);
      })
      .def_property_readonly("leader_position", [](const PyView& p) { return vec2s({p.v().leader_position()}).attr("reshape")(2); })
      .def_property_readonly("leader_velocity", [](const PyView& p) { return vec2s({p.v().leader_velocity()}).attr("reshape")(2); })
      .def_property_readonly("members", [](const PyView& p) {
        const Team& t = p.v().team();
        py::array_t<bool> a(static_cast<py::ssize_t>(t.member.size()));
        for (std::size_t i = 0; i < t.member.size(); ++i) a.mutable_at(i) = t.member[i] != 0;
        return a;
      })
      .def_property_readonly("slots", [](const PyView& p) -> py::object {
        const Reference& r = p.v().reference();
        if (r.slots.empty()) return py::none();
        return vec2s(r.slots);
      })
      .def("avoidance", [](const PyView& p) {
        const ControlView& v = p.v();
        std::vector<Vec2> a(v.world().robots.size(), Vec2::Zero());
        for (std::size_t i = 0; i < a.size(); ++i)
          if (v.member(i)) a[i] = v.avoidance(i);
        return vec2s(a);
      }, "The built-in avoidance (robot and obstacle repulsion, docs/model.md items 2-3) of every member, (N, 2)")
      .def("neighbours", [](const PyView& p, std::size_t i, double within) {
        std::vector<std::size_t> out;
        p.v().neighbours(i, within, out);
        return out;
      }, py::arg("i"), py::arg("within"));

  m.def("load_file", [](const std::string& path, const std::vector<std::pair<std::string, std::string>>& sets) {
    const std::vector<Override> o = overrides_of(sets);
    py::gil_scoped_release release;
    return std::make_shared<World>(load_world_file(path, {}, o));
  });
  m.def("load_string", [](const std::string& text, const std::string& name,
                          const std::vector<std::pair<std::string, std::string>>& sets) {
    const std::vector<Override> o = overrides_of(sets);
    py::gil_scoped_release release;
    return std::make_shared<World>(load_world_string(text, name, {}, o));
  });
  m.def("run", &run, py::arg("world"), py::arg("out"), py::arg("force"), py::arg("controller"), py::arg("name"));
  m.def("load_plugin", [](const std::string& path) { load_plugin(path); });
  m.def("controller_types", &controller_types);

  py::class_<PySimulation>(m, "Simulation")
      .def(py::init<std::shared_ptr<World>>())
      .def_property_readonly("state", &PySimulation::state)
      .def_property_readonly("world", &PySimulation::world)
      .def("step", &PySimulation::step, py::arg("u") = py::none())
      .def("compute", &PySimulation::compute, py::arg("state") = py::none())
      .def_property_readonly("contacts", &PySimulation::contacts)
      .def_property_readonly("clearances", &PySimulation::clearances);

  m.def("compare_sweep", &compare_sweep, py::arg("dir"), py::arg("key"), py::arg("a"), py::arg("b"),
        py::call_guard<py::gil_scoped_release>());
  m.def("sweep_table", &sweep_table, py::arg("dir"), py::arg("format"), py::arg("metrics"),
        py::call_guard<py::gil_scoped_release>());
  m.def("sweep", [](const std::string& path, const std::string& out, int jobs, bool resume, bool force) {
    // Ctrl-C, as in run(): only Python's main thread sees signals, while the sweep asks
    // from each of its workers; the calling thread (which runs runs too) asks Python every
    // 50 ms, and every worker reads what it found.
    struct Interrupt {
      std::thread::id caller = std::this_thread::get_id();
      std::atomic<bool> seen{false};
      std::chrono::steady_clock::time_point next = std::chrono::steady_clock::now();
    };
    const auto interrupt = std::make_shared<Interrupt>();
    const py::module_ threading = py::module_::import("threading");
    const bool main_thread =
        threading.attr("main_thread")().attr("ident").cast<long long>() == threading.attr("get_ident")().cast<long long>();
    CancelCheck cancelled;
    if (main_thread)
      cancelled = [interrupt] {
        if (interrupt->seen.load()) return true;
        if (std::this_thread::get_id() != interrupt->caller) return false;
        const auto now = std::chrono::steady_clock::now();
        if (now < interrupt->next) return false;
        interrupt->next = now + std::chrono::milliseconds(50);
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) interrupt->seen = true;
        return interrupt->seen.load();
      };
    SweepResult r;
    try {
      py::gil_scoped_release release;
      const Sweep s = load_sweep_file(path, cancelled);
      SweepOptions o;
      o.out_dir = out;
      o.jobs = jobs;
      o.resume = resume;
      o.force = force;
      o.cancelled = cancelled;
      r = run_sweep(s, o);
    } catch (const Cancelled&) {
      if (interrupt->seen) throw py::error_already_set();  // the KeyboardInterrupt PyErr_CheckSignals raised
      throw;
    }
    for (const std::string& w : r.warnings)
      if (PyErr_WarnEx(PyExc_RuntimeWarning, w.c_str(), 1) != 0) throw py::error_already_set();
    return std::make_pair(r.ran, r.complete);
  });

#ifdef FORMATION_HAVE_RENDERER
  m.attr("has_renderer") = true;  // in formation._render, imported on first use
#else
  m.attr("has_renderer") = false;
#endif
}
