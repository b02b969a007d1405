// Robot models (src/robots/, docs/robots.md): each model against closed forms, the
// limits, the wheels' saturation, the control point's first-order agreement with a
// double integrator, an independent re-computation of the step, presets, and the
// loader's errors.
#include <formation/controller.hpp>
#include <formation/run.hpp>
#include <formation/simulation.hpp>
#include <formation/world_loader.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robots/control_point.hpp"
#include "test_files.hpp"

#include <algorithm>
#include <cmath>

using formation::State;
using formation::Vec2;
using formation::World;
using formation::test::error_of;
using testing::HasSubstr;

namespace {

constexpr double kPi = 3.14159265358979323846;

World world(const std::string& model, const std::string& robot_extra = "", double dt = 0.01) {
  return formation::load_world_string("time: {dt: " + std::to_string(dt) + ", duration: 10}\ngoal: {position: [50, 50]}\n"
                                      "robot_defaults: {radius: 0.2, model: " + model + "}\n"
                                      "robots:\n  - {name: a, position: [0, 0], leader: true" + robot_extra + "}\n",
                                      "w.yaml");
}

// The command that holds a unicycle's (v, omega): the control point's acceleration with
// v_dot = omega_dot = 0 (docs/robots.md step 1 solved for u).
Vec2 holding(const State& s, double d) {
  const double th = s.heading[0], v = s.speed[0], w = s.angular_velocity[0];
  const Vec2 e(std::cos(th), std::sin(th)), ep(-std::sin(th), std::cos(th));
  return -d * w * w * e + v * w * ep;
}

}  // namespace

TEST(Robots, AStraightRunIsTheEulerSumOfItsAcceleration) {
  const World w = world("{type: unicycle, max_speed: 5, max_linear_accel: 10}");
  formation::Simulation sim(w);
  const double a = 0.5, h = 0.01;
  for (int k = 1; k <= 200; ++k) {
    sim.step({Vec2(a, 0)});
    const State& s = sim.state();
    ASSERT_NEAR(s.speed[0], a * h * k, 1e-5) << k;
    ASSERT_NEAR(s.position[0].x(), a * h * h * k * (k + 1) / 2.0, 1e-5) << k;  // p += h v', v' = v + h a
    ASSERT_NEAR(s.position[0].y(), 0, 1e-6);
    ASSERT_NEAR(s.heading[0], 0, 1e-7);
  }
  EXPECT_EQ(sim.saturation(formation::ModelType::Unicycle).speed, 0);
}

TEST(Robots, HeldSpeedsDriveACircleOfRadiusVOverOmega) {
  // v = 0.5 m/s, omega = 0.25 rad/s: a circle of radius 2 m (the discrete polygon's is
  // h v / (2 sin(h omega / 2)), within 1e-6 of it at h = 0.01).
  const World w = world("{type: unicycle, control_point: 0.1, max_speed: 2, max_angular_speed: 2, max_linear_accel: 10, "
                        "max_angular_accel: 100}",
                        ", velocity: [0.5, 0]");
  formation::Simulation sim(w);
  // Spin up omega to 0.25 rad/s in one step: omega_dot = a_l / d at v omega = 0.
  sim.step({Vec2(0, 0.25 / 0.01 * 0.1)});
  ASSERT_NEAR(sim.state().angular_velocity[0], 0.25, 1e-6);
  const Vec2 p1 = sim.state().position[0];
  std::vector<Vec2> pts;
  for (int k = 0; k < 2600; ++k) {  // a little more than a whole turn (2 pi / 0.25 = 25.1 s)
    sim.step({holding(sim.state(), 0.1)});
    pts.push_back(sim.state().position[0]);
  }
  EXPECT_NEAR(sim.state().speed[0], 0.5, 1e-5);
  EXPECT_NEAR(sim.state().angular_velocity[0], 0.25, 1e-5);
  // Centre: to the left of the heading at p1 (the heading was 0.0025 rad then).
  const double R = 0.5 / 0.25;
  Vec2 lo = pts[0], hi = pts[0];
  for (const Vec2& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Vec2 centre = (lo + hi) / 2;
  for (const Vec2& p : pts) ASSERT_NEAR((p - centre).norm(), R, 2e-3) << p.transpose();
  EXPECT_NEAR(hi.x() - lo.x(), 2 * R, 4e-3);
  (void)p1;
}

TEST(Robots, EachLimitBindsAndIsCounted) {
  using formation::ModelType;
  {
    const World w = world("{type: unicycle, max_speed: 0.3, max_linear_accel: 1}");
    formation::Simulation sim(w);
    sim.step({Vec2(100, 0)});
    EXPECT_NEAR(sim.state().speed[0], 0.01, 1e-7);  // h * max_linear_accel
    for (int k = 0; k < 100; ++k) sim.step({Vec2(100, 0)});
    EXPECT_NEAR(sim.state().speed[0], 0.3, 1e-7);  // max_speed
    const auto& q = sim.saturation(ModelType::Unicycle);
    EXPECT_EQ(q.linear_accel, 101);
    EXPECT_EQ(q.speed, 101 - 30 + 1);  // from the step v would pass 0.3 on
  }
  {
    // reverse: false holds v at 0 against a backward command; reverse: true backs up.
    const World no = world("{type: unicycle, reverse: false}");
    formation::Simulation a(no);
    for (int k = 0; k < 10; ++k) a.step({Vec2(-1, 0)});
    EXPECT_EQ(a.state().speed[0], 0);
    EXPECT_EQ(a.saturation(ModelType::Unicycle).speed, 10);
    const World yes = world("{type: unicycle, reverse: true}");
    formation::Simulation b(yes);
    for (int k = 0; k < 10; ++k) b.step({Vec2(-1, 0)});
    EXPECT_NEAR(b.state().speed[0], -0.1, 1e-6);
    EXPECT_LT(b.state().position[0].x(), 0);
  }
  {
    // A sideways command turns: omega_dot = a_l / d, limited, then omega limited.
    const World w = world("{type: unicycle, control_point: 0.1, max_angular_accel: 5, max_angular_speed: 0.2}");
    formation::Simulation sim(w);
    sim.step({Vec2(0, 10)});
    EXPECT_NEAR(sim.state().angular_velocity[0], 0.05, 1e-6);  // h * 5
    for (int k = 0; k < 10; ++k) sim.step({Vec2(0, 10)});
    EXPECT_NEAR(sim.state().angular_velocity[0], 0.2, 1e-6);
    EXPECT_EQ(sim.saturation(ModelType::Unicycle).angular_accel, 11);
    EXPECT_GT(sim.saturation(ModelType::Unicycle).angular_speed, 0);
  }
}

TEST(Robots, ScaleKeepsTheCurvatureAndClipChangesIt) {
  // Asked for v = 1 m/s and omega = 4 rad/s in one step (wheels 0.05 m, base 0.2 m:
  // w_R = 28, w_L = 12 rad/s), with wheels capped at 10 rad/s.
  auto one_step = [](const std::string& sat) {
    const World w = world("{type: differential_drive, control_point: 0.1, max_speed: 5, max_angular_speed: 10, "
                          "max_linear_accel: 1000, max_angular_accel: 1000, wheel_radius: 0.05, wheel_base: 0.2, "
                          "max_wheel_speed: 10, max_wheel_accel: 100000, wheel_saturation: " + sat + "}");
    formation::Simulation sim(w);
    // u = a_f e + a_l e_perp with a_f = v / h, a_l = d omega / h at rest, heading 0.
    sim.step({Vec2(1.0 / 0.01, 0.1 * 4.0 / 0.01)});
    return std::make_pair(sim.state().speed[0], sim.state().angular_velocity[0]);
  };
  const auto [vs, ws] = one_step("scale");
  const auto [vc, wc] = one_step("clip");
  EXPECT_NEAR(ws / vs, 4.0, 1e-5);   // curvature kept: both wheels / 2.8 -> 10 and 4.29 rad/s
  EXPECT_NEAR(vs, 0.05 * (10 + 12 / 2.8) / 2, 1e-5);
  EXPECT_NEAR(vc, 0.05 * (10 + 10) / 2, 1e-5);  // clip: both at 10 rad/s, straight on
  EXPECT_NEAR(wc, 0.0, 1e-6);
  EXPECT_GT(std::abs(wc / vc - 4.0), 3.9);
}

TEST(Robots, TheControlPointIsADoubleIntegratorToFirstOrderInTheStep) {
  // A smooth command, far from every limit; the control point against a double
  // integrator (semi-implicit Euler, as Box2D) fed the same commands, at t = 4 s.
  auto gap = [](double h, bool centre) {
    const World w = world("{type: unicycle, control_point: 0.2, max_speed: 2, max_angular_speed: 10, "
                          "max_linear_accel: 100, max_angular_accel: 100}",
                          ", velocity: [0.3, 0]", h);
    formation::Simulation sim(w);
    const double d = 0.2;
    const Vec2 p0 = sim.state().position[0];
    Vec2 xi = p0 + d * Vec2(1, 0), xi_dot(0.3, 0);
    const int n = static_cast<int>(std::lround(4.0 / h));
    for (int k = 0; k < n; ++k) {
      const double t = k * h;
      const Vec2 u(0.2 * std::cos(t), 0.3 * std::sin(0.7 * t));
      sim.step({u});
      xi_dot += h * u;
      xi += h * xi_dot;
    }
    const State& s = sim.state();
    const Vec2 got = centre ? s.position[0]
                            : Vec2(s.position[0] + d * Vec2(std::cos(s.heading[0]), std::sin(s.heading[0])));
    return (got - xi).norm();
  };
  const double g1 = gap(0.02, false), g2 = gap(0.01, false), g3 = gap(0.005, false);
  EXPECT_LT(g1, 0.05);
  EXPECT_NEAR(g1 / g2, 2.0, 0.35) << g1 << " " << g2;
  EXPECT_NEAR(g2 / g3, 2.0, 0.35) << g2 << " " << g3;
  // The control: the body's centre is no double integrator; its gap stays near d.
  const double c2 = gap(0.01, true), c3 = gap(0.005, true);
  EXPECT_GT(c3, 0.1);
  EXPECT_NEAR(c2 / c3, 1.0, 0.1);
}

TEST(Robots, LeaderFollowerOnUnicyclesFollowsTheStepEveryStep) {
  // The step of docs/robots.md recomputed here from each state and its commands: the next
  // state's speeds and pose agree with it (to Box2D's single precision).
  const World w = formation::load_world_string(R"(
time: {dt: 0.01, duration: 20}
goal: {position: [8, 2], tolerance: 0.2}
controller: {type: leader_follower, goal_gain: 0.5, max_accel: 1.5, max_speed: 0.8}
robot_defaults: {radius: 0.15, model: {type: unicycle, control_point: 0.08, max_speed: 0.6, max_angular_speed: 3,
                                       max_linear_accel: 1.5, max_angular_accel: 8, reverse: false}}
robots:
  - {name: L, position: [0, 0], leader: true, heading: 30}
  - {name: a, position: [-1, 1], heading: -45}
  - {name: b, position: [-1, -1], heading: 90}
formation: {shape: wedge, spacing: 0.8}
)");
  std::vector<State> states;
  std::vector<std::vector<Vec2>> commands;
  formation::FunctionRecorder rec([&](const formation::StepView& v) {
    states.push_back(v.state);
    commands.push_back(v.commands);
  });
  formation::RunOptions o;
  o.recorders = {&rec};
  const formation::Summary sum = formation::run_world(w, o);
  ASSERT_EQ(sum.contacts_robot_robot + sum.contacts_robot_obstacle, 0);
  const double h = 0.01;
  int clamped = 0;
  for (std::size_t k = 0; k + 1 < states.size(); ++k)
    for (std::size_t i = 0; i < 3; ++i) {
      const formation::RobotModel& m = w.robots[i].model;
      const State& s = states[k];
      const Vec2& u = commands[k][i];
      const double th = s.heading[i], v = s.speed[i], om = s.angular_velocity[i];
      const Vec2 e(std::cos(th), std::sin(th)), ep(-std::sin(th), std::cos(th));
      double vd = e.dot(u) + m.control_point * om * om, wd = (ep.dot(u) - v * om) / m.control_point;
      const double vd0 = vd, wd0 = wd;
      vd = std::clamp(vd, -m.max_linear_accel, m.max_linear_accel);
      wd = std::clamp(wd, -m.max_angular_accel, m.max_angular_accel);
      clamped += (vd != vd0) + (wd != wd0);
      const double v1 = std::clamp(v + h * vd, 0.0, m.max_speed);
      const double w1 = std::clamp(om + h * wd, -m.max_angular_speed, m.max_angular_speed);
      const State& n = states[k + 1];
      ASSERT_NEAR(n.speed[i], v1, 1e-5) << "robot " << i << " step " << k;
      ASSERT_NEAR(n.angular_velocity[i], w1, 1e-5) << "robot " << i << " step " << k;
      ASSERT_NEAR(n.heading[i], th + h * w1, 1e-5) << "robot " << i << " step " << k;
      ASSERT_NEAR((n.position[i] - (s.position[i] + h * v1 * e)).norm(), 0, 1e-5) << "robot " << i << " step " << k;
    }
  EXPECT_GT(clamped, 0) << "no limit bound: the check would not see the clamps";
  // And the controller was given the control points: the wedge is formed about them, so
  // the body centres stand d behind their slots along each heading.
  EXPECT_TRUE(sum.formation && sum.formation->formed_at);
}

TEST(Robots, PresetsResolveToTheMakersFigures) {
  const World w = formation::load_world_string(R"(
goal: {position: [5, 5]}
robots:
  - {name: g, position: [0, 0], leader: true, model: {preset: gritsbot}}
  - {name: t, position: [1, 0], model: {preset: turtlebot3_burger, wheel_saturation: clip}}
  - {name: e, position: [2, 0], model: {preset: e_puck}}
  - {name: big, position: [3, 0], radius: 0.3, model: {preset: e_puck, max_speed: 0.1}}
)");
  const auto& g = w.robots[0];
  EXPECT_EQ(g.model.type, formation::ModelType::DifferentialDrive);
  EXPECT_DOUBLE_EQ(g.radius, 0.055);
  EXPECT_DOUBLE_EQ(g.model.wheel_radius, 0.016);
  EXPECT_DOUBLE_EQ(g.model.wheel_base, 0.105);
  EXPECT_DOUBLE_EQ(g.model.max_wheel_speed, 12.5);
  EXPECT_DOUBLE_EQ(g.model.max_speed, 0.2);
  EXPECT_DOUBLE_EQ(g.model.control_point, 0.05);
  const auto& t = w.robots[1];
  EXPECT_DOUBLE_EQ(t.radius, 0.105);
  EXPECT_DOUBLE_EQ(t.model.wheel_radius, 0.033);
  EXPECT_DOUBLE_EQ(t.model.wheel_base, 0.160);
  EXPECT_DOUBLE_EQ(t.model.max_wheel_speed, 6.67);
  EXPECT_DOUBLE_EQ(t.model.max_speed, 0.22);
  EXPECT_DOUBLE_EQ(t.model.max_angular_speed, 2.84);
  EXPECT_EQ(t.model.wheel_saturation, formation::WheelSaturation::Clip);
  const auto& e = w.robots[2];
  EXPECT_DOUBLE_EQ(e.radius, 0.037);
  EXPECT_DOUBLE_EQ(e.model.wheel_radius, 0.0205);
  EXPECT_DOUBLE_EQ(e.model.wheel_base, 0.052);
  EXPECT_DOUBLE_EQ(e.model.max_wheel_speed, 6.28);
  EXPECT_DOUBLE_EQ(e.model.max_speed, 0.0205 * 6.28);
  // A radius or a key written beside the preset wins.
  EXPECT_DOUBLE_EQ(w.robots[3].radius, 0.3);
  EXPECT_DOUBLE_EQ(w.robots[3].model.max_speed, 0.1);
}

TEST(Robots, ContactsOnTurningBodiesAreStillFound) {
  // Two unicycles driven head on, turning as they go: Box2D still reports the contact.
  const World w = formation::load_world_string(R"(
time: {dt: 0.01, duration: 6}
goal: {position: [5, 0]}
controller: {type: apf, goal_gain: 1, beta: 0, alpha: 0.5, damping: 0.5}
robot_defaults: {radius: 0.2, model: {type: unicycle}}
robots:
  - {name: a, position: [0, 0], leader: true, heading: 20}
  - {name: b, position: [3, 0.1], heading: 170}
)");
  const formation::Summary s = formation::run_world(w);
  EXPECT_GT(s.contacts_robot_robot, 0);
}

TEST(Robots, LoaderRefusesWhatTheModelCannotDo) {
  const std::string base = "goal: {position: [5, 5]}\nrobots:\n  - {name: a, position: [0, 0], leader: true, ";
  EXPECT_THAT(error_of(base + "model: {type: unicycle, control_point: 0}}\n"),
              HasSubstr("w.yaml:3:86: error: robots[0].model.control_point must be from 0.0001 to 10 m, got 0"));
  EXPECT_THAT(error_of(base + "model: {type: unicycle, max_speed: 300}}\n"),
              HasSubstr("m per step must be below the robot's radius"));
  EXPECT_THAT(error_of(base + "model: {type: unicycle, max_angular_speed: 200}}\n"),
              HasSubstr("rad per step must be at most pi/2"));
  EXPECT_THAT(error_of(base + "velocity: [0, 0.2], model: {type: unicycle}, heading: 0}\n"),
              HasSubstr("w.yaml:3:57: error: robots[0].velocity (0, 0.2) is off the robot's heading (0 degrees)"));
  EXPECT_THAT(error_of(base + "velocity: [-0.2, 0], heading: 0, model: {type: unicycle, reverse: false}}\n"),
              HasSubstr("points backward, and the model has reverse: false"));
  EXPECT_THAT(error_of(base + "model: {preset: roomba}}\n"), HasSubstr("must be gritsbot, turtlebot3_burger or e_puck"));
  EXPECT_THAT(error_of(base + "model: {type: walker}}\n"), HasSubstr("must be double_integrator, unicycle or differential_drive"));
  EXPECT_THAT(error_of(base + "model: {type: unicycle, wheel_radius: 0.1}}\n"), HasSubstr("unicycle has no wheels"));
  EXPECT_THAT(error_of(base + "heading: 30}\n"), HasSubstr("heading is for a robot with a heading model"));
  EXPECT_THAT(error_of(base + "model: {type: differential_drive, wheel_saturation: squash}}\n"),
              HasSubstr("must be scale or clip"));
  // A velocity along the heading is fine, and sets the heading when none is given.
  const World w = formation::load_world_string(base + "velocity: [0, 0.2], model: {type: unicycle}}\n");
  EXPECT_NEAR(w.robots[0].heading, kPi / 2, 1e-12);
}

TEST(Robots, MixedTeamsRunEachRobotOnItsOwnModel) {
  // One of each model under leader_follower: each moves by its own law, the double
  // integrator's heading is its velocity's direction, and the outputs hold every column.
  const World w = formation::load_world_string(R"(
time: {dt: 0.01, duration: 30}
goal: {position: [6, 0], tolerance: 0.2}
controller: {type: leader_follower, goal_gain: 0.5, max_accel: 1, max_speed: 0.5}
robot_defaults: {radius: 0.2}
robots:
  - {name: L, position: [0, 0], leader: true, model: {type: differential_drive, max_speed: 0.4}}
  - {name: u, position: [-1, 1], heading: 45, model: {type: unicycle, max_speed: 0.6}}
  - {name: d, position: [-1, -1]}
formation: {shape: wedge, spacing: 0.8}
)");
  formation::test::TempDir tmp;
  formation::RunOptions o;
  o.out_dir = (tmp / "o").string();
  const formation::Summary s = formation::run_world(w, o);
  EXPECT_TRUE(s.reached_goal);
  EXPECT_EQ(s.contacts_robot_robot + s.contacts_robot_obstacle, 0);
  ASSERT_EQ(s.models.size(), 3u);
  EXPECT_EQ(s.models[0].type, "double_integrator");
  EXPECT_EQ(s.models[1].type, "unicycle");
  EXPECT_EQ(s.models[2].type, "differential_drive");
  const std::string csv = formation::test::read(tmp / "o" / "trajectory.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "step,t,robot,x,y,vx,vy,ux,uy,theta,omega,wheel_left,wheel_right");
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  const std::string summary = formation::test::read(tmp / "o" / "summary.json");
  EXPECT_THAT(summary, HasSubstr("\"differential_drive\": {\n      \"robots\": 1,\n      \"saturated\""));
  EXPECT_THAT(formation::test::read(tmp / "o" / "world.json"), HasSubstr("\"type\": \"unicycle\""));
}

TEST(Robots, ARobotMayLeaveRobotDefaultsModelForAPlainDisc) {
  const World w = formation::load_world_string(R"(
goal: {position: [5, 5]}
robot_defaults: {model: {preset: gritsbot}}
robots:
  - {name: g, position: [0, 0], leader: true}
  - {name: disc, position: [1, 0], radius: 0.1, model: {type: double_integrator}}
)");
  EXPECT_EQ(w.robots[0].model.type, formation::ModelType::DifferentialDrive);
  EXPECT_EQ(w.robots[1].model.type, formation::ModelType::DoubleIntegrator);
  EXPECT_TRUE(w.robots[1].model.preset.empty());
}

// What the laws read of a heading robot (src/robots/control_point.cpp): its control point
// xi = p + d e and xi_dot = v e + d omega e_perp, checked against the derivative of xi
// along the robot's own motion (p moving at v e, theta turning at omega), by central
// differences. The control: the other sign of the turning term, v e - d omega e_perp, is
// 2 d omega = 0.48 m/s away, far outside the tolerance.
TEST(Robots, TheControlPointMovesAtVEPlusDOmegaEPerpWhileTurning) {
  const double d = 0.16, v = 0.7, omega = 1.5, theta = 0.6;
  const World w = world("{type: unicycle, control_point: 0.16}");
  State s = State::initial(w);
  s.position[0] = Vec2(1.0, -2.0);
  s.heading[0] = theta;
  s.speed[0] = v;
  s.angular_velocity[0] = omega;
  const Vec2 e(std::cos(theta), std::sin(theta)), ep(-std::sin(theta), std::cos(theta));
  State out;
  formation::detail::to_control(w, s, {e}, out);
  // xi(t) for the robot moving on: p(t) on its circle of radius v / omega, theta + omega t.
  auto xi = [&](double t) {
    const double th = theta + omega * t, R = v / omega;
    const Vec2 p = s.position[0] + R * Vec2(std::sin(th) - std::sin(theta), std::cos(theta) - std::cos(th));
    return Vec2(p + d * Vec2(std::cos(th), std::sin(th)));
  };
  const double h = 1e-5;
  const Vec2 numeric = (xi(h) - xi(-h)) / (2 * h);
  EXPECT_NEAR((out.position[0] - xi(0)).norm(), 0, 1e-12);
  EXPECT_NEAR((out.velocity[0] - numeric).norm(), 0, 1e-8) << out.velocity[0].transpose() << " vs " << numeric.transpose();
  EXPECT_NEAR((out.velocity[0] - (v * e + d * omega * ep)).norm(), 0, 1e-15);
  EXPECT_GT((numeric - (v * e - d * omega * ep)).norm(), 0.4);  // the other sign would be caught
}
