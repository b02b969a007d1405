// A user's own Box2D loop over a world's bodies, for the end-to-end benchmark
// (bench/end_to_end.py): reads the world.json a run wrote, makes the same bodies the
// simulator makes (src/box2d_bodies.cpp: static discs for obstacles, frictionless
// fixed-rotation dynamic discs of the world's mass for robots, no gravity, no sleeping,
// discrete contacts), and times STEPS calls of b2World::Step(dt, 8, 3) as the bodies
// move at their velocities. No forces and no controller: this is Box2D's share alone.
//
// Built twice: formation_bare_box2d links libbox2d alone, as a user's program does, and
// keeps Box2D's profiling timers; formation_bare_box2d_untimed also compiles
// src/box2d_timer.cpp, so it steps without them, as the simulator does.
//
//     formation_bare_box2d WORLD_JSON STEPS    prints "steps_per_second X"
#include <box2d/box2d.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s WORLD_JSON STEPS\n", argv[0]);
    return 2;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::fprintf(stderr, "%s: cannot read\n", argv[1]);
    return 2;
  }
  const nlohmann::json w = nlohmann::json::parse(in);
  const long steps = std::strtol(argv[2], nullptr, 10);
  b2World world(b2Vec2(0.0f, 0.0f));
  world.SetAllowSleeping(false);
  world.SetContinuousPhysics(false);
  auto disc = [](b2Body* body, double radius) {
    b2CircleShape shape;
    shape.m_radius = static_cast<float>(radius);
    b2FixtureDef fd;
    fd.shape = &shape;
    fd.density = 1.0f;
    fd.friction = 0.0f;
    fd.restitution = 0.0f;
    body->CreateFixture(&fd);
  };
  auto vec = [](const nlohmann::json& v) { return b2Vec2(v[0].get<float>(), v[1].get<float>()); };
  for (const auto& o : w.at("obstacles")) {
    b2BodyDef bd;
    bd.position = vec(o.at("position"));
    disc(world.CreateBody(&bd), o.at("radius").get<double>());
  }
  for (const auto& r : w.at("robots")) {
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position = vec(r.at("position"));
    bd.linearVelocity = vec(r.at("velocity"));
    bd.fixedRotation = true;
    bd.allowSleep = false;
    bd.awake = true;
    bd.gravityScale = 0.0f;
    b2Body* body = world.CreateBody(&bd);
    disc(body, r.at("radius").get<double>());
    b2MassData md;
    md.mass = r.at("mass").get<float>();
    md.center.SetZero();
    md.I = 0.0f;
    body->SetMassData(&md);
  }
  const auto dt = w.at("time").at("dt").get<float>();
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) world.Step(dt, 8, 3);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("steps_per_second %.6g\n", static_cast<double>(steps) / s);
  return 0;
}
