// The spellings of the world's kinds (world.hpp), shared by the loader that parses them
// and the writers that print them.
#include <formation/world.hpp>

namespace formation {

const char* model_type_name(ModelType t) {
  switch (t) {
    case ModelType::Unicycle: return "unicycle";
    case ModelType::DifferentialDrive: return "differential_drive";
    default: return "double_integrator";
  }
}

const char* wheel_saturation_name(WheelSaturation s) { return s == WheelSaturation::Clip ? "clip" : "scale"; }

const char* shape_name(ShapeKind k) {
  switch (k) {
    case ShapeKind::Disc: return "disc";
    case ShapeKind::Box: return "box";
    case ShapeKind::Polygon: return "polygon";
    case ShapeKind::Wall: return "wall";
    case ShapeKind::Map: return "map";
  }
  return "disc";
}

const char* safety_type_name(SafetyType t) {
  switch (t) {
    case SafetyType::Cbf: return "cbf";
    case SafetyType::Orca: return "orca";
    default: return "none";
  }
}

const char* fail_mode_name(FailMode m) {
  static const char* names[] = {"stop", "drift", "remove"};
  return names[static_cast<int>(m)];
}

const char* succession_name(Succession s) {
  static const char* names[] = {"next_in_order", "nearest_to_goal", "virtual"};
  return names[static_cast<int>(s)];
}

const char* plan_type_name(PlanType) { return "grid_astar"; }

}  // namespace formation
