#include "schemas.hpp"

#include <nlohmann/json.hpp>

namespace formation::detail::mcap {
namespace {

using nlohmann::ordered_json;

ordered_json object(const ordered_json& properties, const char* title = nullptr) {
  ordered_json o = {{"type", "object"}, {"properties", properties}};
  ordered_json required = ordered_json::array();
  for (const auto& [k, v] : properties.items()) required.push_back(k);
  o["required"] = required;
  if (title) o["title"] = title;
  return o;
}
ordered_json number() { return {{"type", "number"}}; }
ordered_json integer() { return {{"type", "integer"}, {"minimum", 0}}; }
ordered_json text() { return {{"type", "string"}}; }
ordered_json list(const ordered_json& items) { return {{"type", "array"}, {"items", items}}; }
ordered_json time() { return object({{"sec", integer()}, {"nsec", integer()}}, "time"); }
ordered_json vector3() { return object({{"x", number()}, {"y", number()}, {"z", number()}}, "foxglove.Vector3"); }
ordered_json quaternion() {
  return object({{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}}, "foxglove.Quaternion");
}
ordered_json pose() { return object({{"position", vector3()}, {"orientation", quaternion()}}, "foxglove.Pose"); }
ordered_json color() { return object({{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}}, "foxglove.Color"); }

std::string dump(ordered_json schema, const char* title) {
  schema["title"] = title;
  schema["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  return schema.dump();
}

}  // namespace

const std::string& scene_update_schema() {
  static const std::string s = [] {
    const ordered_json arrow = object({{"pose", pose()}, {"shaft_length", number()}, {"shaft_diameter", number()},
                                       {"head_length", number()}, {"head_diameter", number()}, {"color", color()}},
                                      "foxglove.ArrowPrimitive");
    const ordered_json cube = object({{"pose", pose()}, {"size", vector3()}, {"color", color()}}, "foxglove.CubePrimitive");
    const ordered_json sphere = object({{"pose", pose()}, {"size", vector3()}, {"color", color()}}, "foxglove.SpherePrimitive");
    const ordered_json cylinder = object({{"pose", pose()}, {"size", vector3()}, {"bottom_scale", number()},
                                          {"top_scale", number()}, {"color", color()}},
                                         "foxglove.CylinderPrimitive");
    const ordered_json line = object({{"type", {{"type", "integer"}, {"enum", {0, 1, 2}}}}, {"pose", pose()},
                                      {"thickness", number()}, {"scale_invariant", {{"type", "boolean"}}},
                                      {"points", list(vector3())}, {"color", color()}, {"colors", list(color())},
                                      {"indices", list(integer())}},
                                     "foxglove.LinePrimitive");
    const ordered_json triangles = object({{"pose", pose()}, {"points", list(vector3())}, {"color", color()},
                                           {"colors", list(color())}, {"indices", list(integer())}},
                                          "foxglove.TriangleListPrimitive");
    const ordered_json kv = object({{"key", text()}, {"value", text()}}, "foxglove.KeyValuePair");
    const ordered_json entity =
        object({{"timestamp", time()}, {"frame_id", text()}, {"id", text()}, {"lifetime", time()},
                {"frame_locked", {{"type", "boolean"}}}, {"metadata", list(kv)}, {"arrows", list(arrow)},
                {"cubes", list(cube)}, {"spheres", list(sphere)}, {"cylinders", list(cylinder)}, {"lines", list(line)},
                {"triangles", list(triangles)}, {"texts", list({{"type", "object"}})}, {"models", list({{"type", "object"}})}},
               "foxglove.SceneEntity");
    const ordered_json deletion =
        object({{"timestamp", time()}, {"type", {{"type", "integer"}, {"enum", {0, 1}}}}, {"id", text()}},
               "foxglove.SceneEntityDeletion");
    return dump(object({{"deletions", list(deletion)}, {"entities", list(entity)}}), "foxglove.SceneUpdate");
  }();
  return s;
}

const std::string& frame_transforms_schema() {
  static const std::string s = dump(
      object({{"transforms", list(object({{"timestamp", time()}, {"parent_frame_id", text()}, {"child_frame_id", text()},
                                          {"translation", vector3()}, {"rotation", quaternion()}},
                                         "foxglove.FrameTransform"))}}),
      "foxglove.FrameTransforms");
  return s;
}

const std::string& log_schema() {
  static const std::string s = dump(object({{"timestamp", time()},
                                            {"level", {{"type", "integer"}, {"enum", {0, 1, 2, 3, 4, 5}}}},
                                            {"message", text()}, {"name", text()}, {"file", text()}, {"line", integer()}}),
                                    "foxglove.Log");
  return s;
}

const std::string& metrics_schema() {
  static const std::string s = [] {
    ordered_json o = object({{"t", number()}, {"step", integer()}, {"leader", text()}});
    const ordered_json maybe = {{"type", {"number", "null"}}};
    for (const char* k : {"shape_error", "tracking_error", "robot_robot", "robot_obstacle", "lambda2", "safety_interventions",
                          "safety_max_correction"})
      o["properties"][k] = maybe;
    o["properties"]["formed"] = {{"type", "boolean"}};
    o["description"] =
        "formation's metrics of a recorded state: the shape and tracking errors (m), whether the shape is formed, the "
        "leader, the smallest robot-robot and robot-obstacle clearances (m, null: no pair), the graph's lambda2, and with "
        "a safety filter the robots it changed at this state and its largest correction (m/s^2)";
    return dump(o, "formation.Metrics");
  }();
  return s;
}

const std::string& world_schema() {
  static const std::string s = [] {
    ordered_json o = object({{"name", text()}, {"robots", list({{"type", "object"}})}});
    o["description"] = "formation's world.json: the world as the run resolved it (docs/outputs.md)";
    return dump(o, "formation.World");
  }();
  return s;
}

}  // namespace formation::detail::mcap
