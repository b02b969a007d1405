// Steps 1,000 overlapping discs 100 times and prints the sum of b2World::GetProfile().step
// over the steps, in milliseconds. Built twice (tests/CMakeLists.txt): linked with
// libformation ahead of libbox2d, where the project's no-op b2Timer must be in force and
// the sum must be exactly 0, and with libbox2d alone, the negative control, where Box2D's
// own timers give a sum above 0. tests/box2d_timers.sh reads both.
#include <box2d/box2d.h>

#include <cstdio>

#ifdef FORMATION_PROBE_WITH_CORE
#include <formation/version.hpp>
#endif

int main() {
#ifdef FORMATION_PROBE_WITH_CORE
  std::printf("formation %s\n", formation::version());  // libformation is loaded and used
#endif
  b2World world(b2Vec2(0.0f, 0.0f));
  world.SetAllowSleeping(false);
  b2CircleShape disc;
  disc.m_radius = 0.5f;
  for (int i = 0; i < 1000; ++i) {
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position.Set(0.9f * static_cast<float>(i % 40), 0.9f * static_cast<float>(i / 40));  // overlapping: contacts
    bd.linearVelocity.Set(static_cast<float>(i % 7) - 3.0f, static_cast<float>(i % 5) - 2.0f);
    bd.fixedRotation = true;
    world.CreateBody(&bd)->CreateFixture(&disc, 1.0f);
  }
  double total = 0;
  for (int k = 0; k < 100; ++k) {
    world.Step(0.01f, 8, 3);
    const b2Profile& p = world.GetProfile();
    total += static_cast<double>(p.step) + p.solve + p.solveInit + p.collide + p.broadphase;
  }
  std::printf("profile_ms %.9g\n", total);
  return 0;
}
