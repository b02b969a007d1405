#include <formation/simulation.hpp>

#include "box2d_bodies.hpp"
#include "robots/control_point.hpp"
#include "robots/model.hpp"

#include <array>

#include <cmath>
#include <string>

namespace formation {

State State::initial(const World& world) {
  State s;
  for (const Robot& r : world.robots) {
    // Box2D keeps single precision: start from exactly what it will hold.
    s.position.emplace_back(static_cast<float>(r.position.x()), static_cast<float>(r.position.y()));
    s.velocity.emplace_back(static_cast<float>(r.velocity.x()), static_cast<float>(r.velocity.y()));
  }
  if (world.has_heading_models()) {
    for (std::size_t i = 0; i < world.robots.size(); ++i) {
      const Robot& r = world.robots[i];
      const Vec2& v = s.velocity[i];
      if (r.model.heading()) {
        const double theta = static_cast<float>(r.heading);  // as Box2D holds it
        const double speed = v.x() * std::cos(theta) + v.y() * std::sin(theta);
        s.heading.push_back(theta);
        s.speed.push_back(speed);
        const bool wheels = r.model.type == ModelType::DifferentialDrive;
        s.wheel_left.push_back(wheels ? speed / r.model.wheel_radius : 0.0);
        s.wheel_right.push_back(wheels ? speed / r.model.wheel_radius : 0.0);
      } else {
        s.heading.push_back(v.norm() > 0 ? std::atan2(v.y(), v.x()) : 0.0);
        s.speed.push_back(v.norm());
        s.wheel_left.push_back(0);
        s.wheel_right.push_back(0);
      }
      s.angular_velocity.push_back(0);
    }
  }
  if (!world.dynamic_obstacles.empty()) {
    for (const Obstacle& o : world.obstacles) {
      s.obstacle_position.emplace_back(static_cast<float>(o.position.x()), static_cast<float>(o.position.y()));
      s.obstacle_present.push_back(o.present_at_start ? 1 : 0);
    }
  }
  return s;
}

const std::string& name_of_b(const World& world, const Contact& c) {
  return c.kind == ContactKind::RobotRobot ? world.robots[c.b].name : world.obstacles[c.b].name;
}

namespace {

class Listener : public b2ContactListener {
 public:
  std::vector<Contact>* out = nullptr;
  std::int64_t step = 0;

  void BeginContact(b2Contact* c) override {
    if (!c->IsTouching()) return;
    const auto a = static_cast<std::intptr_t>(c->GetFixtureA()->GetUserData().pointer);
    const auto b = static_cast<std::intptr_t>(c->GetFixtureB()->GetUserData().pointer);
    if (a > 0 && b > 0) {
      const std::size_t i = detail::robot_of_tag(a), j = detail::robot_of_tag(b);
      out->push_back(Contact{step, ContactKind::RobotRobot, std::min(i, j), std::max(i, j)});
    } else if (a > 0 || b > 0) {
      const std::intptr_t robot = a > 0 ? a : b, obstacle = a > 0 ? b : a;
      out->push_back(Contact{step, ContactKind::RobotObstacle, detail::robot_of_tag(robot),
                             detail::obstacle_of_tag(obstacle)});
    }
  }
};

}  // namespace

struct Simulation::Impl {
  const World& world;
  b2World b2{b2Vec2(0.0f, 0.0f)};
  std::vector<b2Body*> bodies;
  std::vector<b2Body*> obstacle_bodies;
  std::vector<b2Vec2> forces;
  std::vector<detail::Actuation> actuation;
  std::vector<Vec2> dir;  // each robot's (cos theta, sin theta) at the current state
  std::vector<b2Vec2> linear;
  std::vector<float> angular;
  std::vector<const detail::Model*> models;
  std::array<Saturation, 3> saturated;
  bool headings = false;
  State state;
  std::vector<Contact> contacts;
  Listener listener;

  explicit Impl(const World& w) : world(w), state(State::initial(w)) {
    detail::configure(b2);
    b2.SetContactListener(&listener);
    listener.out = &contacts;
    bodies = detail::add_bodies(b2, w, &obstacle_bodies);
    headings = w.has_heading_models();
    for (const Robot& r : w.robots) models.push_back(&detail::model_of(r.model.type));
    if (headings)
      for (double th : state.heading) dir.emplace_back(std::cos(th), std::sin(th));
  }

  detail::Motion motion(std::size_t i) const {
    return {state.heading[i], state.speed[i], state.angular_velocity[i], state.wheel_left[i], state.wheel_right[i],
            dir[i]};
  }
  void keep(std::size_t i, const detail::Motion& m) {
    state.heading[i] = m.theta;
    state.speed[i] = m.v;
    state.angular_velocity[i] = m.omega;
    state.wheel_left[i] = m.wheel_left;
    state.wheel_right[i] = m.wheel_right;
    dir[i] = Vec2(std::cos(m.theta), std::sin(m.theta));
  }

  void read_back() {
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      if (!state.is_present(i)) continue;
      const b2Vec2& p = bodies[i]->GetPosition();
      const b2Vec2& v = bodies[i]->GetLinearVelocity();
      state.position[i] = Vec2(p.x, p.y);
      state.velocity[i] = Vec2(v.x, v.y);
      if (headings) {
        detail::Motion m = motion(i);
        models[i]->read_back(m, state.velocity[i], bodies[i]->GetAngle(), bodies[i]->GetAngularVelocity());
        keep(i, m);
      }
    }
    for (std::size_t k : world.dynamic_obstacles) {
      const b2Vec2& p = obstacle_bodies[k]->GetPosition();
      state.obstacle_position[k] = Vec2(p.x, p.y);
    }
  }
};

Simulation::Simulation(const World& world) : impl_(std::make_unique<Impl>(world)) {}
Simulation::~Simulation() = default;

const World& Simulation::world() const { return impl_->world; }
const State& Simulation::state() const { return impl_->state; }
const std::vector<Contact>& Simulation::contacts() const { return impl_->contacts; }

void Simulation::step(const std::vector<Vec2>& u) {
  Impl& m = *impl_;
  m.forces.resize(m.bodies.size());
  if (!m.headings) {
    for (std::size_t i = 0; i < m.bodies.size(); ++i)
      m.forces[i] = detail::to_b2(m.world.robots[i].mass * u[i], [&] {
        return "force on robot '" + m.world.robots[i].name + "' at step " + std::to_string(m.state.step);
      });
    for (std::size_t i = 0; i < m.bodies.size(); ++i)
      if (m.state.is_present(i)) m.bodies[i]->ApplyForceToCenter(m.forces[i], false);
  } else {
    // Each robot's model says what to set; every value is checked before any is set.
    m.actuation.resize(m.bodies.size());
    m.linear.resize(m.bodies.size());
    m.angular.resize(m.bodies.size());
    std::vector<b2Vec2>& linear = m.linear;
    std::vector<float>& angular = m.angular;
    for (std::size_t i = 0; i < m.bodies.size(); ++i) {
      if (!m.state.is_present(i)) continue;
      const Robot& r = m.world.robots[i];
      detail::Motion mo = m.motion(i);
      auto where = [&] { return "command of robot '" + r.name + "' at step " + std::to_string(m.state.step); };
      detail::to_b2(u[i], where);
      m.actuation[i] =
          m.models[i]->actuate(r, mo, u[i], m.world.time.dt, m.saturated[static_cast<std::size_t>(r.model.type)]);
      m.state.wheel_left[i] = mo.wheel_left;
      m.state.wheel_right[i] = mo.wheel_right;
      if (m.actuation[i].set_velocity) {
        linear[i] = detail::to_b2(m.actuation[i].linear, where);
        angular[i] = detail::to_float(m.actuation[i].angular, where);
      } else {
        m.forces[i] = detail::to_b2(m.actuation[i].force, where);
      }
    }
    for (std::size_t i = 0; i < m.bodies.size(); ++i) {
      if (!m.state.is_present(i)) continue;
      if (m.actuation[i].set_velocity) {
        m.bodies[i]->SetLinearVelocity(linear[i]);
        m.bodies[i]->SetAngularVelocity(angular[i]);
      } else {
        m.bodies[i]->ApplyForceToCenter(m.forces[i], false);
      }
    }
  }
  // b2World::Step updates contacts on the current positions before it integrates.
  m.listener.step = m.state.step;
  m.b2.Step(static_cast<float>(m.world.time.dt), 8, 3);
  m.state.step += 1;
  m.state.time = static_cast<double>(m.state.step) * m.world.time.dt;
  m.read_back();
}

const std::vector<Vec2>& Simulation::heading_directions() const { return impl_->dir; }

const Saturation& Simulation::saturation(ModelType type) const {
  return impl_->saturated[static_cast<std::size_t>(type)];
}

void Simulation::remove(std::size_t i) {
  Impl& m = *impl_;
  if (!m.state.is_present(i)) return;
  if (m.state.present.empty()) m.state.present.assign(m.bodies.size(), 1);
  m.state.present[i] = 0;
  m.state.velocity[i] = Vec2::Zero();
  if (m.headings) {
    m.state.speed[i] = m.state.angular_velocity[i] = 0;
    m.state.wheel_left[i] = m.state.wheel_right[i] = 0;
  }
  m.bodies[i]->SetEnabled(false);
}

void Simulation::set_obstacle(std::size_t k, bool present) {
  Impl& m = *impl_;
  if (m.state.obstacle_present.empty() || k >= m.state.obstacle_present.size()) return;
  m.state.obstacle_present[k] = present ? 1 : 0;
  m.obstacle_bodies[k]->SetEnabled(present);
}

void Simulation::push(std::size_t i, const Vec2& impulse) {
  Impl& m = *impl_;
  if (!m.state.is_present(i)) return;
  const b2Vec2 j = detail::to_b2(impulse, [&] {
    return "impulse on robot '" + m.world.robots[i].name + "' at step " + std::to_string(m.state.step);
  });
  m.bodies[i]->ApplyLinearImpulseToCenter(j, true);
  const b2Vec2& v = m.bodies[i]->GetLinearVelocity();
  m.state.velocity[i] = Vec2(v.x, v.y);
  // A heading model keeps the push's part along its heading; the sideways part is
  // dropped at the next step (no slip).
  if (m.headings && m.world.robots[i].model.heading())
    m.state.speed[i] = v.x * std::cos(m.state.heading[i]) + v.y * std::sin(m.state.heading[i]);
}

void Simulation::detect_contacts() {
  Impl& m = *impl_;
  m.listener.step = m.state.step;
  m.b2.Step(0.0f, 8, 3);
}

World law_world(const World& world) { return world.has_heading_models() ? detail::control_world(world) : world; }

State law_state(const World& world, const State& s, const std::vector<Vec2>& directions) {
  if (!world.has_heading_models()) return s;
  State out;
  detail::to_control(world, s, directions, out);
  return out;
}

}  // namespace formation
