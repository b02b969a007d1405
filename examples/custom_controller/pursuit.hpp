#pragma once
// A proportional pursuit: the leader heads for the goal, each follower for the point its
// slot takes behind the leader, both damped, with the built-in avoidance added.
namespace pursuit {
// Registers controller.type `pursuit` with its keys `pursuit_gain` and `slot_damping`.
void register_pursuit();
}
