#include <formation/simulation.hpp>

#include "box2d_bodies.hpp"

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
  State state;
  std::vector<Contact> contacts;
  Listener listener;

  explicit Impl(const World& w) : world(w), state(State::initial(w)) {
    detail::configure(b2);
    b2.SetContactListener(&listener);
    listener.out = &contacts;
    bodies = detail::add_bodies(b2, w, &obstacle_bodies);
  }

  void read_back() {
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      if (!state.is_present(i)) continue;
      const b2Vec2& p = bodies[i]->GetPosition();
      const b2Vec2& v = bodies[i]->GetLinearVelocity();
      state.position[i] = Vec2(p.x, p.y);
      state.velocity[i] = Vec2(v.x, v.y);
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
  for (std::size_t i = 0; i < m.bodies.size(); ++i)
    m.forces[i] = detail::to_b2(m.world.robots[i].mass * u[i], [&] {
      return "force on robot '" + m.world.robots[i].name + "' at step " + std::to_string(m.state.step);
    });
  for (std::size_t i = 0; i < m.bodies.size(); ++i)
    if (m.state.is_present(i)) m.bodies[i]->ApplyForceToCenter(m.forces[i], false);
  // b2World::Step updates contacts on the current positions before it integrates.
  m.listener.step = m.state.step;
  m.b2.Step(static_cast<float>(m.world.time.dt), 8, 3);
  m.state.step += 1;
  m.state.time = static_cast<double>(m.state.step) * m.world.time.dt;
  m.read_back();
}

void Simulation::remove(std::size_t i) {
  Impl& m = *impl_;
  if (!m.state.is_present(i)) return;
  if (m.state.present.empty()) m.state.present.assign(m.bodies.size(), 1);
  m.state.present[i] = 0;
  m.state.velocity[i] = Vec2::Zero();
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
}

void Simulation::detect_contacts() {
  Impl& m = *impl_;
  m.listener.step = m.state.step;
  m.b2.Step(0.0f, 8, 3);
}

}  // namespace formation
