#include <formation/simulation.hpp>

#include <box2d/box2d.h>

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
  return s;
}

namespace {

float to_float(double v, const std::string& what) {
  const auto f = static_cast<float>(v);
  if (!std::isfinite(f)) throw SimulationError(what + " is not finite in single precision");
  return f;
}

b2Vec2 to_b2(const Vec2& v, const std::string& what) { return b2Vec2(to_float(v.x(), what), to_float(v.y(), what)); }

// Fixture user data: robots are 1..N, obstacles are -1..-M.
std::intptr_t tag_robot(std::size_t i) { return static_cast<std::intptr_t>(i) + 1; }
std::intptr_t tag_obstacle(std::size_t k) { return -static_cast<std::intptr_t>(k) - 1; }

class Listener : public b2ContactListener {
 public:
  std::vector<Contact>* out = nullptr;
  std::int64_t step = 0;

  void BeginContact(b2Contact* c) override {
    if (!c->IsTouching()) return;
    const auto a = static_cast<std::intptr_t>(c->GetFixtureA()->GetUserData().pointer);
    const auto b = static_cast<std::intptr_t>(c->GetFixtureB()->GetUserData().pointer);
    if (a > 0 && b > 0) {
      const auto i = static_cast<std::size_t>(a - 1), j = static_cast<std::size_t>(b - 1);
      out->push_back(Contact{step, ContactKind::RobotRobot, std::min(i, j), std::max(i, j)});
    } else if (a > 0 || b > 0) {
      const std::intptr_t robot = a > 0 ? a : b, obstacle = a > 0 ? b : a;
      out->push_back(Contact{step, ContactKind::RobotObstacle, static_cast<std::size_t>(robot - 1),
                             static_cast<std::size_t>(-obstacle - 1)});
    }
  }
};

}  // namespace

struct Simulation::Impl {
  const World& world;
  b2World b2{b2Vec2(0.0f, 0.0f)};
  std::vector<b2Body*> bodies;
  std::vector<b2Vec2> forces;
  State state;
  std::vector<Contact> contacts;
  Listener listener;

  explicit Impl(const World& w) : world(w), state(State::initial(w)) {
    b2.SetContactListener(&listener);
    b2.SetAllowSleeping(false);
    // Discrete detection is exact here: the loader keeps every move per step below the
    // smallest robot radius, so nothing can pass through anything between two steps.
    b2.SetContinuousPhysics(false);
    listener.out = &contacts;

    for (std::size_t k = 0; k < w.obstacles.size(); ++k) {
      const Obstacle& o = w.obstacles[k];
      b2BodyDef bd;
      bd.type = b2_staticBody;
      bd.position = to_b2(o.position, "position of obstacle '" + o.name + "'");
      b2Body* body = b2.CreateBody(&bd);
      b2CircleShape shape;
      shape.m_radius = to_float(o.radius, "radius of obstacle '" + o.name + "'");
      b2FixtureDef fd;
      fd.shape = &shape;
      fd.friction = 0.0f;
      fd.restitution = 0.0f;
      fd.userData.pointer = static_cast<std::uintptr_t>(tag_obstacle(k));
      body->CreateFixture(&fd);
    }
    for (std::size_t i = 0; i < w.robots.size(); ++i) {
      const Robot& r = w.robots[i];
      b2BodyDef bd;
      bd.type = b2_dynamicBody;
      bd.position = to_b2(r.position, "position of robot '" + r.name + "'");
      bd.linearVelocity = to_b2(r.velocity, "velocity of robot '" + r.name + "'");
      bd.fixedRotation = true;
      bd.allowSleep = false;
      bd.awake = true;
      bd.linearDamping = 0.0f;
      bd.angularDamping = 0.0f;
      bd.gravityScale = 0.0f;
      b2Body* body = b2.CreateBody(&bd);
      b2CircleShape shape;
      shape.m_radius = to_float(r.radius, "radius of robot '" + r.name + "'");
      b2FixtureDef fd;
      fd.shape = &shape;
      fd.density = 1.0f;
      fd.friction = 0.0f;
      fd.restitution = 0.0f;
      fd.userData.pointer = static_cast<std::uintptr_t>(tag_robot(i));
      body->CreateFixture(&fd);
      // The mass is the world's, not density * area.
      b2MassData md;
      md.mass = to_float(r.mass, "mass of robot '" + r.name + "'");
      md.center.SetZero();
      md.I = 0.0f;
      body->SetMassData(&md);
      bodies.push_back(body);
    }
  }

  void read_back() {
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const b2Vec2& p = bodies[i]->GetPosition();
      const b2Vec2& v = bodies[i]->GetLinearVelocity();
      state.position[i] = Vec2(p.x, p.y);
      state.velocity[i] = Vec2(v.x, v.y);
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
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    const Vec2 f = m.world.robots[i].mass * u[i];
    const auto fx = static_cast<float>(f.x()), fy = static_cast<float>(f.y());
    if (!std::isfinite(fx) || !std::isfinite(fy))
      throw SimulationError("force on robot '" + m.world.robots[i].name + "' at step " +
                            std::to_string(m.state.step) + " is not finite in single precision");
    m.forces[i] = b2Vec2(fx, fy);
  }
  for (std::size_t i = 0; i < m.bodies.size(); ++i) m.bodies[i]->ApplyForceToCenter(m.forces[i], false);
  // b2World::Step updates contacts on the current positions before it integrates.
  m.listener.step = m.state.step;
  m.b2.Step(static_cast<float>(m.world.time.dt), 8, 3);
  m.state.step += 1;
  m.state.time = static_cast<double>(m.state.step) * m.world.time.dt;
  m.read_back();
}

void Simulation::detect_contacts() {
  Impl& m = *impl_;
  m.listener.step = m.state.step;
  m.b2.Step(0.0f, 8, 3);
}

}  // namespace formation
