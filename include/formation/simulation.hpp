#pragma once
/// @file simulation.hpp
/// The Box2D adapter: robots as dynamic discs, obstacles as static bodies of their shapes
/// (discs, boxes, polygons, walls, map cells), one fixed-dt Box2D step per call, and
/// Box2D's contact detection as the collision check. No Box2D type appears here.

#include <formation/state.hpp>
#include <formation/world.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace formation {

/// The simulation broke down: a value that is not finite in single precision reached
/// the state or a command. Thrown before Box2D sees the value (Debian's Box2D aborts on
/// invalid input); a run that throws it writes nothing.
class SimulationError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Kind of contact: between two robots, or a robot and an obstacle.
enum class ContactKind { RobotRobot, RobotObstacle };

/// A contact that Box2D saw begin.
struct Contact {
  std::int64_t step;  ///< index of the first state in which the two discs touch
  ContactKind kind;
  std::size_t a;      ///< robot index (the smaller one for robot-robot)
  std::size_t b;      ///< robot index, or obstacle index for RobotObstacle
};

/// How often each limit of a heading model bound, in robot-steps (summary.json's
/// `saturated`; docs/robots.md).
struct Saturation {
  std::int64_t linear_accel = 0;   ///< |dv/dt| clamped to max_linear_accel
  std::int64_t angular_accel = 0;  ///< |domega/dt| clamped to max_angular_accel
  std::int64_t speed = 0;          ///< v clamped to max_speed (or to 0 without reverse)
  std::int64_t angular_speed = 0;  ///< |omega| clamped to max_angular_speed
  std::int64_t wheel_speed = 0;    ///< differential_drive: a wheel past max_wheel_speed
  std::int64_t wheel_accel = 0;    ///< differential_drive: a wheel's change past max_wheel_accel
};

/// The name of a contact's second body: robot b's, or obstacle b's for RobotObstacle.
const std::string& name_of_b(const World& world, const Contact& c);

/// Owns the Box2D world built from a World. The World must outlive it.
class Simulation {
 public:
  /// Throws SimulationError if a body's position, velocity, radius or mass is not finite
  /// in single precision.
  explicit Simulation(const World& world);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const World& world() const;
  /// The current state, read back from Box2D (its single-precision values, exactly).
  const State& state() const;

  /// Advances one step of time.dt under the commands u (m/s^2): a double integrator gets
  /// the force m_i u_i (N); a robot with a heading model takes u_i as its control point's
  /// acceleration, through its limits and wheels, and its body's velocities are set
  /// (docs/robots.md). Contacts touching in the state before the step are detected by
  /// it. Throws SimulationError, before anything moves, if a value is not finite in
  /// single precision.
  void step(const std::vector<Vec2>& u);

  /// How often each limit bound so far, over the robots of model `type`.
  const Saturation& saturation(ModelType type) const;

  /// Each robot's (cos theta, sin theta) in the current state, with a heading model in
  /// the world (empty otherwise): computed once a step, for the control points.
  const std::vector<Vec2>& heading_directions() const;

  /// Removes robot i from the world (a fault of mode `remove`): its body no longer moves
  /// or touches anything; State::present marks it. Removing it twice does nothing.
  void remove(std::size_t i);

  /// Brings obstacle k into the world or takes it out (add_obstacle / remove_obstacle
  /// events; k must be one of World::dynamic_obstacles).
  void set_obstacle(std::size_t k, bool present);

  /// Applies the impulse J (N s) to robot i's centre: its velocity changes by J / m at
  /// once. Throws SimulationError if J is not finite in single precision.
  void push(std::size_t i, const Vec2& impulse);

  /// Detects contacts in the current state without advancing time (Box2D step of 0 s).
  /// Call it once after the last step so the final state is checked too.
  void detect_contacts();

  /// Every contact begun so far, in the order Box2D reported them.
  const std::vector<Contact>& contacts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The world as a law sees it (docs/robots.md, "The control point"): each robot with a
/// heading model at its control point p + d e, with radius r + d and the velocity along
/// its heading; the world unchanged when no robot has a heading model. run_world builds
/// its controller and safety filter on it; so should a loop of your own over Simulation.
World law_world(const World& world);

/// The state `s` of `world` as a law sees it: heading robots at their control points xi =
/// p + d e, moving at v e + d omega e_perp (the rest as in `s`). `directions`: each robot's
/// (cos theta, sin theta) in `s`, as Simulation::heading_directions() gives them for its
/// own state. Simulation::step takes the control points' accelerations such a law returns.
State law_state(const World& world, const State& s, const std::vector<Vec2>& directions);

}  // namespace formation
