// Box2D 2.4's profiling timers, replaced by no-ops.
//
// b2World::Step and b2Island::Solve construct a b2Timer and read it for every island,
// which with fixed-rotation discs that rarely touch means every robot, every step: at
// 10,000 robots about 80,000 gettimeofday calls a step, a third or more of Box2D's own
// time. The times only fill b2World::GetProfile, which the simulator never reads.
//
// libbox2d calls these three members through its PLT, so the dynamic linker binds them
// to the first definition in the process's lookup order. libformation comes before
// libbox2d there in every program that links it (the command, a user's program against
// the installed package, the Python module), so these definitions take their place.
// tests/box2d_timers.sh (ctest cli.box2d_timers_are_no_ops, with box2d_timer_probe.cpp) checks
// that they are in force in each, with a program that does not load libformation as its
// negative control. A program that links libbox2d
// ahead of libformation keeps Box2D's own timers: its steps are slower, not different.
//
// Nothing else changes: the timers never feed back into the solver, so every position
// and every golden hash is the same with or without them. GetProfile() reads all zeros.

#include <box2d/b2_timer.h>

b2Timer::b2Timer() = default;

void b2Timer::Reset() {}

float b2Timer::GetMilliseconds() const { return 0.0f; }
