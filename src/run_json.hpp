#pragma once
// The world-file spellings the run loop and the JSON writers (src/run_json.cpp) share.

#include <formation/world.hpp>

namespace formation::detail {

/// "stop", "drift" or "remove".
const char* fail_mode_name(FailMode m);
/// "next_in_order", "nearest_to_goal" or "virtual".
const char* succession_name(Succession s);

}  // namespace formation::detail
