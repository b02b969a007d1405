#pragma once
// The JSON Schemas of the MCAP channels: Foxglove's published message types, as far as
// the fields formation writes (their names and kinds as Foxglove publishes them), and
// the project's own /metrics and /world.

#include <string>

namespace formation::detail::mcap {

const std::string& scene_update_schema();
const std::string& frame_transforms_schema();
const std::string& log_schema();
const std::string& metrics_schema();
const std::string& world_schema();

}  // namespace formation::detail::mcap
