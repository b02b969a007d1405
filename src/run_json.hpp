#pragma once
// The JSON writers of a run (src/run_json.cpp): summary.json and world.json are declared
// in <formation/run.hpp>; the world's spellings they use are in <formation/world.hpp>.

#include <formation/run.hpp>
