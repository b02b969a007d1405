#include "box2d_bodies.hpp"

#include <formation/simulation.hpp>

#include <algorithm>
#include <cmath>

namespace formation::detail {

void not_finite(const std::string& what) { throw SimulationError(what + " is not finite in single precision"); }

void configure(b2World& b2) {
  b2.SetGravity(b2Vec2(0.0f, 0.0f));
  b2.SetAllowSleeping(false);
  // Discrete detection is exact here: the loader keeps every move per step below the
  // smallest robot radius, so nothing can pass through anything between two steps.
  b2.SetContinuousPhysics(false);
}

namespace {

// A frictionless, inelastic disc on `body`, tagged for the contact listener.
void add_disc(b2Body* body, float radius, std::intptr_t tag) {
  b2CircleShape shape;
  shape.m_radius = radius;
  b2FixtureDef fd;
  fd.shape = &shape;
  fd.density = 1.0f;
  fd.friction = 0.0f;
  fd.restitution = 0.0f;
  fd.userData.pointer = static_cast<std::uintptr_t>(tag);
  body->CreateFixture(&fd);
}

b2FixtureDef fixture(const b2Shape* shape, std::intptr_t tag) {
  b2FixtureDef fd;
  fd.shape = shape;
  fd.density = 1.0f;
  fd.friction = 0.0f;
  fd.restitution = 0.0f;
  fd.userData.pointer = static_cast<std::uintptr_t>(tag);
  return fd;
}

// A convex piece (at most b2_maxPolygonVertices, relative to the body) as a polygon.
void add_piece(b2Body* body, const std::vector<Vec2>& piece, std::intptr_t tag) {
  b2Vec2 v[b2_maxPolygonVertices];
  const int n = static_cast<int>(std::min<std::size_t>(piece.size(), b2_maxPolygonVertices));
  for (int i = 0; i < n; ++i) v[i].Set(static_cast<float>(piece[i].x()), static_cast<float>(piece[i].y()));
  b2PolygonShape shape;
  shape.Set(v, n);
  const b2FixtureDef fd = fixture(&shape, tag);
  body->CreateFixture(&fd);
}

// An obstacle's fixtures (docs/rooms.md "Shapes"): a disc's circle; a box's or polygon's
// convex pieces; per wall segment a box and a disc at each end; a map component's merged
// rectangles.
void add_obstacle_shape(b2Body* body, const Obstacle& o, std::intptr_t tag) {
  switch (o.shape) {
    case ShapeKind::Disc:
      add_disc(body, to_float(o.radius, [&] { return "radius of obstacle '" + o.name + "'"; }), tag);
      return;
    case ShapeKind::Box:
    case ShapeKind::Polygon:
    case ShapeKind::Map:
      for (const std::vector<Vec2>& piece : o.pieces) add_piece(body, piece, tag);
      return;
    case ShapeKind::Wall:
      for (const Capsule& c : o.capsules) {
        const Vec2 mid = (c.a + c.b) / 2, d = c.b - c.a;
        b2PolygonShape box;
        box.SetAsBox(static_cast<float>(d.norm() / 2), static_cast<float>(c.radius),
                     b2Vec2(static_cast<float>(mid.x()), static_cast<float>(mid.y())),
                     static_cast<float>(std::atan2(d.y(), d.x())));
        const b2FixtureDef fd = fixture(&box, tag);
        body->CreateFixture(&fd);
        for (const Vec2& end : {c.a, c.b}) {
          b2CircleShape disc;
          disc.m_radius = static_cast<float>(c.radius);
          disc.m_p.Set(static_cast<float>(end.x()), static_cast<float>(end.y()));
          const b2FixtureDef fe = fixture(&disc, tag);
          body->CreateFixture(&fe);
        }
      }
      return;
  }
}

}  // namespace

std::vector<b2Body*> add_bodies(b2World& b2, const World& w, std::vector<b2Body*>* obstacle_bodies) {
  for (std::size_t k = 0; k < w.obstacles.size(); ++k) {
    const Obstacle& o = w.obstacles[k];
    b2BodyDef bd;
    const bool moves = o.velocity != Vec2::Zero();
    bd.type = moves ? b2_kinematicBody : b2_staticBody;
    bd.position = to_b2(o.position, [&] { return "position of obstacle '" + o.name + "'"; });
    if (moves) bd.linearVelocity = to_b2(o.velocity, [&] { return "velocity of obstacle '" + o.name + "'"; });
    if (moves) bd.allowSleep = false;
    bd.enabled = o.present_at_start;
    b2Body* body = b2.CreateBody(&bd);
    add_obstacle_shape(body, o, tag_obstacle(k));
    if (obstacle_bodies) obstacle_bodies->push_back(body);
  }
  std::vector<b2Body*> bodies;
  for (std::size_t i = 0; i < w.robots.size(); ++i) {
    const Robot& r = w.robots[i];
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position = to_b2(r.position, [&] { return "position of robot '" + r.name + "'"; });
    bd.linearVelocity = to_b2(r.velocity, [&] { return "velocity of robot '" + r.name + "'"; });
    // A heading model turns: a disc with rotation (its velocities are set each step).
    bd.fixedRotation = !r.model.heading();
    bd.angle = r.model.heading() ? static_cast<float>(r.heading) : 0.0f;
    bd.allowSleep = false;
    bd.awake = true;
    bd.linearDamping = 0.0f;
    bd.angularDamping = 0.0f;
    bd.gravityScale = 0.0f;
    b2Body* body = b2.CreateBody(&bd);
    add_disc(body, to_float(r.radius, [&] { return "radius of robot '" + r.name + "'"; }), tag_robot(i));
    // The mass is the world's, not density * area.
    b2MassData md;
    md.mass = to_float(r.mass, [&] { return "mass of robot '" + r.name + "'"; });
    md.center.SetZero();
    // A uniform disc's inertia about its centre for a heading model, m r^2 / 2.
    md.I = r.model.heading() ? static_cast<float>(0.5 * r.mass * r.radius * r.radius) : 0.0f;
    body->SetMassData(&md);
    bodies.push_back(body);
  }
  return bodies;
}

}  // namespace formation::detail
