#pragma once
/// @file controller.hpp
/// The control laws: the controller interface and its factory, and the single terms of
/// the paper's APF law (docs/model.md), which the other strategies share for avoidance.
/// No Box2D: a controller sees a state snapshot only.

#include <formation/clearance.hpp>
#include <formation/graph.hpp>
#include <formation/shape.hpp>
#include <formation/state.hpp>
#include <formation/world.hpp>

#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace formation {

namespace detail {
class Network;
class Sensing;
class PathFollower;
}

/// Single terms of docs/model.md, per unit mass (accelerations, m/s^2), and their potentials
/// (m^2/s^2). Exposed so each can be tested against its potential and reused.
namespace apf {

/// Attraction of robot i at p_i toward robot j at p_j: alpha_r * (p_j - p_i) (eq 0.8).
Vec2 robot_attraction(const ControllerParams& c, const Vec2& p_i, const Vec2& p_j);
/// U = alpha_r/2 |p_i - p_j|^2 (eq 0.7).
double robot_attraction_potential(const ControllerParams& c, const Vec2& p_i, const Vec2& p_j);

/// Repulsion of robot i (index i) from robot j (index j), zero beyond robot_range
/// clearance (eq 0.11 with direction n_ij). Coincident centres push along +x for i < j.
Vec2 robot_repulsion(const ControllerParams& c, const Vec2& p_i, double r_i, std::size_t i,
                     const Vec2& p_j, double r_j, std::size_t j);
/// U = beta_r/2 (1/s - 1/rho0_r)^2 for s <= rho0_r, else 0 (eq 0.10, clearance s).
double robot_repulsion_potential(const ControllerParams& c, const Vec2& p_i, double r_i,
                                 const Vec2& p_j, double r_j);

/// Repulsion of a robot at p_i (radius r_i) from an obstacle at its nearest point, in
/// the mode of c.obstacle_force (eq 0.14, or the full gradient of eq 0.13). `map`: the
/// world's map, which tells whether p_i lies inside a map component (obstacles of kind Map).
Vec2 obstacle_repulsion(const ControllerParams& c, const Vec2& p_i, double r_i,
                        const Obstacle& o, const Vec2& goal, const OccupancyMap* map = nullptr);
/// U = beta_o/2 (1/s - 1/rho0_o)^2 rho_g^sigma for s <= rho0_o, else 0 (eq 0.13), with s
/// the clearance to the obstacle's nearest point.
double obstacle_potential(const ControllerParams& c, const Vec2& p_i, double r_i,
                          const Obstacle& o, const Vec2& goal, const OccupancyMap* map = nullptr);

/// Leader's goal attraction alpha_g (p_g - p_L) (eq 0.16).
Vec2 goal_attraction(const ControllerParams& c, const Vec2& p_leader, const Vec2& goal);
/// U = alpha_g/2 |p_L - p_g|^2 (eq 0.15).
double goal_potential(const ControllerParams& c, const Vec2& p_leader, const Vec2& goal);

/// Steps 2-3 of the discrete step, every law's saturation: |a| to max_accel, then the
/// speed limit on v + h*a. Returns the commanded u, m/s^2 (a, u in m/s^2; v in m/s; h in s).
Vec2 saturate(const ControllerParams& c, const Vec2& a, const Vec2& v, double h);
/// Deprecated: saturate()'s old name, kept for one release.
[[deprecated("formation::apf::limit is now formation::apf::saturate")]] inline Vec2 limit(
    const ControllerParams& c, const Vec2& a, const Vec2& v, double h) {
  return saturate(c, a, v, h);
}

}  // namespace apf

/// Total potential U (m^2/s^2) that robot `i` would feel at `at` (m), every other robot
/// where `state` has it (attraction, repulsion, obstacles, and the goal for the
/// world's leader), as at the start of a run: every robot a member, the world's goal.
double potential(const World& world, const State& state, std::size_t i, const Vec2& at);

/// The same, as faults and events have left the run (what apf's commands follow):
/// attraction to `team`'s other members (to every other robot while none has failed)
/// and to its virtual leader; repulsion from every other robot present in `state`; the
/// obstacles present, with `goal` (m) in their rho_g; the goal term at `goal` when
/// robot `i` leads `team`; and the barrier of each escape disc in `escapes` (a stall's
/// virtual obstacles, Controller::virtual_obstacles(): gain stall.obstacle_repulsion
/// within stall.obstacle_range of clearance), which every strategy's avoidance adds.
double potential(const World& world, const State& state, const Team& team, const Vec2& goal, std::size_t i,
                 const Vec2& at, const std::vector<Obstacle>& escapes = {});

/// A control law: commands for every robot from one state snapshot, all computed
/// before any robot moves. A controller may own per-run state (a heading, a virtual
/// body), advanced once per compute(), deterministically: call compute() once per step,
/// in step order, from step 0. One source file per strategy; make_controller() picks one.
class Controller {
 public:
  virtual ~Controller();
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  /// Fills u (resized to the robot count) with the commanded accelerations, m/s^2, and
  /// advances the controller's own state by one step. Failed robots get no control: a
  /// stopped one brakes at max_accel, a drifting or removed one gets 0.
  void compute(const State& state, std::vector<Vec2>& u);

  /// A fault: robot i leaves the formation in `mode` (run_world also removes a removed
  /// robot's body). The survivors re-form: the shape is rebuilt for them (a generated
  /// shape for the new count; `offsets` without the failed robots' slots) and the slots
  /// re-assigned to minimise the summed squared distance from each robot to its slot
  /// (exact up to kExactAssignment members). A failed leader is succeeded as
  /// world.succession says. Returns the new leader's index when the leader changed to a
  /// robot, or SIZE_MAX otherwise.
  std::size_t fail(std::size_t i, FailMode mode, const State& state);
  /// The formation as the faults so far have left it.
  const Team& team() const { return team_; }

  /// Robot i senses as `spec` says from now on (a `sensor` event).
  void set_sensing(std::size_t i, const SensingSpec& spec);
  /// Cuts (up = false) or restores the communication link between robots a and b.
  void set_link(std::size_t a, std::size_t b, bool up);
  /// The communication graph among the present members in `state`: its edges,
  /// components and lambda2 (the complete graph without a range or edges).
  NetworkStats network_stats(const State& state) const;
  /// Members up to which fail() re-assigns slots exactly (Hungarian method, O(n^3));
  /// above, each member in world order takes the nearest free slot.
  static constexpr std::size_t kExactAssignment = 400;

  /// The reference used by the last compute() (before its first: empty slots).
  const Reference& reference() const { return reference_; }
  const World& world() const { return world_; }
  /// What summary.json calls it: controller.type, or a custom law's own name.
  const std::string& name() const { return name_; }

  /// Escape from a stall: the point the goal term attracts to (the world's goal unless
  /// an escape moved it), m. While it differs from target(), the escape's aim wins over a
  /// path (docs/paths.md); once it is the target again, the carrot resumes from the
  /// leader's projection.
  void set_goal(const Vec2& goal);
  const Vec2& goal() const { return goal_; }
  /// The goal itself moves (a `goal` event): the goal term's point and the obstacle
  /// term's rho_g (eq 0.13) both refer to it from now on. A path keeps the waypoints not
  /// yet passed, and the new goal ends it.
  void move_goal(const Vec2& goal);
  /// A new path (a replan, docs/paths.md): start -> waypoints -> target(), m, progress 0.
  void set_path(const Vec2& start, const std::vector<Vec2>& waypoints);
  /// The path's vertices, start and goal included (empty without a path, or before the
  /// first compute()), m.
  const std::vector<Vec2>& path() const;
  /// The carrot the goal term points at this step (none without a path, on its last
  /// lookahead, or while an escape steers), m.
  std::optional<Vec2> carrot() const { return carrot_; }
  /// The point whose progress along the path is followed: the leader (robot or virtual)
  /// by default; a law whose goal term pulls another point (virtual_structure's body,
  /// behavior's unit centre) names it.
  virtual Vec2 path_point(const State& s) const { return leader_position(s); }
  /// The goal as events have moved it (escapes leave it), m.
  const Vec2& target() const { return target_; }
  /// Escape from a stall: a repulsive disc that only the controller sees (no Box2D body,
  /// no contact), with the world's `stall.obstacle_range` and `stall.obstacle_repulsion`.
  void add_virtual_obstacle(const Obstacle& o) { virtual_obstacles_.push_back(o); }
  /// Removes every virtual disc: the escape is over.
  void clear_virtual_obstacles() { virtual_obstacles_.clear(); }
  const std::vector<Obstacle>& virtual_obstacles() const { return virtual_obstacles_; }

 protected:
  /// `world` must outlive the controller.
  explicit Controller(const World& world);

  /// The strategy's law for the members (the other robots' u is overwritten).
  virtual void commands(const State& state, std::vector<Vec2>& u) = 0;
  /// The virtual leader's law before the limits, m/s^2: by default goal_gain (g - p) - damping v.
  virtual Vec2 virtual_leader_command(const Vec2& p, const Vec2& v) const;
  /// What the strategy takes from the communication graph when a `communication` block
  /// models it: nothing (apf, virtual_structure), its neighbours' states (consensus,
  /// distance) or the leader's state relayed hop by hop (leader_follower, behavior).
  enum class Listens { Nothing, Neighbours, Leader };
  virtual Listens listens() const { return Listens::Nothing; }
  /// The messages of this step (valid during commands() when a communication block is given).
  const detail::Network* messages() const { return listening_ ? network_.get() : nullptr; }
  /// What each robot senses (updated before every commands()).
  const detail::Sensing& sensing() const { return *sensing_; }
  /// Where the leader is and how it moves: the robot leader's state, or the virtual leader's.
  Vec2 leader_position(const State& s) const { return team_.virtual_leader ? team_.virtual_position : s.position[team_.leader]; }
  Vec2 leader_velocity(const State& s) const { return team_.virtual_leader ? team_.virtual_velocity : s.velocity[team_.leader]; }
  bool member(std::size_t i) const { return team_.member[i] != 0; }
  /// What the goal term pulls along, in place of (goal - p): goal - p without a path or
  /// while an escape steers; with one, R unit(c - p), R the path length left and c the
  /// carrot (docs/paths.md), so its magnitude is the distance still to go.
  Vec2 goal_vector(const Vec2& p) const;

  const World& world_;
  Team team_;
  std::string name_;

 private:
  void reform(const State& s);
  double first_heading(const State& s) const;
  std::unique_ptr<detail::Network> network_;
  std::unique_ptr<detail::Sensing> sensing_;
  bool listening_ = false;
  void follow_path(const State& s);
  /// With goal.waypoints or a plan; it starts where the leader stands at the first compute().
  std::unique_ptr<detail::PathFollower> path_;
  bool resume_ = false;          ///< an escape is over: project afresh
  std::optional<Vec2> carrot_;   ///< this step's, when the goal term points at it
  Vec2 path_at_ = Vec2::Zero();  ///< the path point at the last compute()

 protected:
  Reference reference_;
  Vec2 goal_;
  Vec2 target_;  ///< the goal as events moved it; rho_g is measured to it
  std::vector<Obstacle> virtual_obstacles_;
};

/// The controller of `world.controller.type`.
std::unique_ptr<Controller> make_controller(const World& world);

/// The `apf` law by direct O(N^2 + N*M) sums: the reference and baseline for its grid.
void compute_controls_naive(const World& world, const State& state, std::vector<Vec2>& u);

}  // namespace formation
