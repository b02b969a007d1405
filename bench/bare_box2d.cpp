// A user's own Box2D loop over a world's bodies, for the end-to-end benchmark
// (bench/end_to_end.py): reads the world.json a run wrote and makes its bodies with the
// simulator's own code (src/box2d_bodies.cpp, compiled in: configure() and add_bodies()),
// then times STEPS calls of b2World::Step(dt, 8, 3) as the bodies move at their
// velocities. No forces and no controller: this is Box2D's share alone. It does not link
// libformation: world.json gives the bodies, so no loader is needed.
//
// Built twice: formation_bare_box2d links libbox2d alone, as a user's program does, and
// keeps Box2D's profiling timers; formation_bare_box2d_untimed also compiles
// src/box2d_timer.cpp, so it steps without them, as the simulator does.
//
//     formation_bare_box2d WORLD_JSON STEPS    prints "steps_per_second X"
#include "box2d_bodies.hpp"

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
  const nlohmann::json j = nlohmann::json::parse(in);
  const long steps = std::strtol(argv[2], nullptr, 10);
  auto vec = [](const nlohmann::json& v) { return formation::Vec2(v[0].get<double>(), v[1].get<double>()); };
  formation::World w;
  w.time.dt = j.at("time").at("dt").get<double>();
  for (const auto& r : j.at("robots"))
    w.robots.push_back(formation::Robot{r.at("name").get<std::string>(), vec(r.at("position")), vec(r.at("velocity")),
                                        r.at("radius").get<double>(), r.at("mass").get<double>()});
  for (const auto& o : j.at("obstacles")) {
    formation::Obstacle ob;
    ob.name = o.at("name").get<std::string>();
    ob.position = vec(o.at("position"));
    ob.radius = o.at("radius").get<double>();
    w.obstacles.push_back(ob);
  }
  b2World world(b2Vec2(0.0f, 0.0f));
  formation::detail::configure(world);
  formation::detail::add_bodies(world, w);
  const auto dt = static_cast<float>(w.time.dt);
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) world.Step(dt, 8, 3);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("steps_per_second %.6g\n", static_cast<double>(steps) / s);
  return 0;
}
