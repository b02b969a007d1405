#pragma once
// Robots from which run_world observes each state on a second thread while Box2D steps
// the next (run.cpp). A variable only so that tests can run one world both ways.
#include <cstddef>

namespace formation::detail {
std::size_t& overlap_robots();
}
