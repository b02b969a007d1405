#include "model_block.hpp"

#include <cmath>
#include <sstream>

namespace formation::detail {

namespace {

constexpr double kHalfCircle = 3.14159265358979323846;

// The makers' figures (docs/robots.md cites them). Zero: not given, the default applies.
struct Preset {
  const char* name;
  double radius, wheel_radius, wheel_base, max_wheel_speed, max_speed, max_angular_speed, control_point;
};
constexpr Preset kPresets[] = {
    {"gritsbot", 0.055, 0.016, 0.105, 12.5, 0.2, 0, 0.05},
    {"turtlebot3_burger", 0.105, 0.033, 0.160, 6.67, 0.22, 2.84, 0},
    {"e_puck", 0.037, 0.0205, 0.052, 6.28, 0, 0, 0},
};

const Preset* find_preset(const std::string& name) {
  for (const Preset& p : kPresets)
    if (name == p.name) return &p;
  return nullptr;
}


// The robot's key if it has it, else robot_defaults'.
template <class T>
const Field<T>& pick(const Field<T>& own, const Field<T>& defaults) {
  return own.set ? own : defaults;
}

}  // namespace

void parse_model(const Reader& p, const YAML::Node& v, const std::string& where, ModelBlock& m) {
  m.set = true;
  m.at = p.loc(v);
  for (auto& [k, x] : p.keys(v, where, schema_keys("model"))) {
    const std::string key = where + "." + k;
    const YAML::Node& node = x;  // clang 14 cannot capture a structured binding
    auto number = [&](Field<double>& f) { p.set(f, node, [&](auto& n) { return p.number(n, key); }); };
    if (k == "type") p.set(m.type, x, [&](auto& n) { return p.string(n, key); });
    else if (k == "preset") p.set(m.preset, x, [&](auto& n) { return p.string(n, key); });
    else if (k == "wheel_saturation") p.set(m.wheel_saturation, x, [&](auto& n) { return p.string(n, key); });
    else if (k == "reverse") p.set(m.reverse, x, [&](auto& n) { return p.boolean(n, key); });
    else if (k == "control_point") number(m.control_point);
    else if (k == "max_speed") number(m.max_speed);
    else if (k == "max_angular_speed") number(m.max_angular_speed);
    else if (k == "max_linear_accel") number(m.max_linear_accel);
    else if (k == "max_angular_accel") number(m.max_angular_accel);
    else if (k == "wheel_radius") number(m.wheel_radius);
    else if (k == "wheel_base") number(m.wheel_base);
    else if (k == "max_wheel_speed") number(m.max_wheel_speed);
    else number(m.max_wheel_accel);
  }
}

RobotModel compile_model(const std::string& file, const ModelBlock& defaults, const ModelBlock& own, double& radius,
                         bool radius_explicit, double dt, const std::string& where) {
  RobotModel m;
  if (!defaults.set && !own.set) return m;
  // A robot that names its own type leaves robot_defaults' model behind when that type is
  // double_integrator (a team of GRITSbots may hold one plain disc).
  const bool own_plain = own.type.set && *own.type == "double_integrator";
  const ModelBlock none;
  const ModelBlock& base = own_plain ? none : defaults;
  const Field<std::string>& type = pick(own.type, base.type);
  const Field<std::string>& preset_name = pick(own.preset, base.preset);
  const Preset* preset = nullptr;
  if (preset_name.set) {
    preset = find_preset(*preset_name);
    if (!preset)
      fail(file, preset_name.at,
           where + ".model.preset must be gritsbot, turtlebot3_burger or e_puck, got '" + *preset_name + "'");
    m.preset = *preset_name;
  }
  if (type.set) {
    if (*type == "double_integrator") m.type = ModelType::DoubleIntegrator;
    else if (*type == "unicycle") m.type = ModelType::Unicycle;
    else if (*type == "differential_drive") m.type = ModelType::DifferentialDrive;
    else
      fail(file, type.at,
           where + ".model.type must be double_integrator, unicycle or differential_drive, got '" + *type + "'");
  } else if (preset) {
    m.type = ModelType::DifferentialDrive;  // the presets are differential-drive robots
  }
  if (!m.heading()) {
    // A double integrator takes none of the heading models' keys.
    const ModelBlock& b = own.set ? own : defaults;
    for (const Field<double>* f : {&b.control_point, &b.max_speed, &b.max_angular_speed, &b.max_linear_accel,
                                   &b.max_angular_accel, &b.wheel_radius, &b.wheel_base, &b.max_wheel_speed,
                                   &b.max_wheel_accel})
      if (f->set) fail(file, f->at, where + ".model: double_integrator takes no heading-model limits (docs/model.md's force law)");
    if (preset) fail(file, preset_name.at, where + ".model: a preset is a differential-drive or unicycle robot, not a double_integrator");
    return m;
  }
  if (preset && !radius_explicit) radius = preset->radius;
  // The defaults for a robot of this radius (docs/robots.md), then the preset's figures.
  m.control_point = radius / 2;
  m.max_speed = 1.0;
  m.max_angular_speed = kHalfCircle;
  m.max_linear_accel = 2.0;
  m.max_angular_accel = 2 * kHalfCircle;
  m.reverse = true;
  m.wheel_radius = 0.3 * radius;
  m.wheel_base = 1.6 * radius;
  if (preset) {
    m.wheel_radius = preset->wheel_radius;
    m.wheel_base = preset->wheel_base;
    if (preset->control_point > 0) m.control_point = preset->control_point;
    if (preset->max_speed > 0) m.max_speed = preset->max_speed;
    else m.max_speed = preset->wheel_radius * preset->max_wheel_speed;
    // Turning on the spot with both wheels at full speed, unless the maker says less.
    m.max_angular_speed = preset->max_angular_speed > 0
                              ? preset->max_angular_speed
                              : 2 * preset->wheel_radius * preset->max_wheel_speed / preset->wheel_base;
  }
  // Each limit within a sane range (docs/worlds.md): far outside it a robot never moves
  // (max_wheel_speed 1e-300) or its control point leaves the room (1e300 m).
  auto value = [&](const Field<double>& f, double& into, const char* key, double lo, double hi, const char* unit) {
    if (!f.set) return;
    if (!(*f >= lo && *f <= hi))
      fail(file, f.at, where + ".model." + key + " must be from " + shown(lo) + " to " + shown(hi) + " " + unit +
                           ", got " + shown(*f));
    into = *f;
  };
  value(pick(own.control_point, defaults.control_point), m.control_point, "control_point", 1e-4, 10, "m");
  value(pick(own.max_speed, defaults.max_speed), m.max_speed, "max_speed", 1e-3, 1e3, "m/s");
  value(pick(own.max_angular_speed, defaults.max_angular_speed), m.max_angular_speed, "max_angular_speed", 1e-3, 1e3, "rad/s");
  value(pick(own.max_linear_accel, defaults.max_linear_accel), m.max_linear_accel, "max_linear_accel", 1e-3, 1e4, "m/s^2");
  value(pick(own.max_angular_accel, defaults.max_angular_accel), m.max_angular_accel, "max_angular_accel", 1e-3, 1e5,
        "rad/s^2");
  const Field<bool>& reverse = pick(own.reverse, defaults.reverse);
  if (reverse.set) m.reverse = *reverse;
  const bool wheels = m.type == ModelType::DifferentialDrive;
  if (!wheels) {
    const ModelBlock& b = own.set ? own : defaults;
    for (const Field<double>* f : {&b.wheel_radius, &b.wheel_base, &b.max_wheel_speed, &b.max_wheel_accel})
      if (f->set) fail(file, f->at, where + ".model: unicycle has no wheels (wheel keys are differential_drive's)");
    if (b.wheel_saturation.set) fail(file, b.wheel_saturation.at, where + ".model: unicycle has no wheels to saturate");
  } else {
    value(pick(own.wheel_radius, defaults.wheel_radius), m.wheel_radius, "wheel_radius", 1e-4, 10, "m");
    value(pick(own.wheel_base, defaults.wheel_base), m.wheel_base, "wheel_base", 1e-4, 10, "m");
    // Wheels that allow max_speed straight ahead and max_linear_accel, unless given.
    m.max_wheel_speed = preset ? preset->max_wheel_speed : m.max_speed / m.wheel_radius;
    m.max_wheel_accel = m.max_linear_accel / m.wheel_radius;
    value(pick(own.max_wheel_speed, defaults.max_wheel_speed), m.max_wheel_speed, "max_wheel_speed", 1e-3, 1e5, "rad/s");
    value(pick(own.max_wheel_accel, defaults.max_wheel_accel), m.max_wheel_accel, "max_wheel_accel", 1e-3, 1e6, "rad/s^2");
    const Field<std::string>& sat = pick(own.wheel_saturation, defaults.wheel_saturation);
    if (sat.set) {
      if (*sat == "scale") m.wheel_saturation = WheelSaturation::Scale;
      else if (*sat == "clip") m.wheel_saturation = WheelSaturation::Clip;
      else fail(file, sat.at, where + ".model.wheel_saturation must be scale or clip, got '" + *sat + "'");
    }
  }
  // Box2D moves a body at most 2 m and turns it at most pi/2 in a step (b2_maxTranslation,
  // b2_maxRotation): no limit may ask for more; nor may a step move a body past its radius
  // (contacts are found between steps).
  const Field<double>& speed_at = pick(own.max_speed, defaults.max_speed);
  const Loc at_speed = speed_at.set ? speed_at.at : (own.set ? own.at : defaults.at);
  const double move = m.max_speed * dt;
  if (move > 2.0 || move >= radius)
    fail(file, at_speed,
         where + ".model.max_speed * time.dt = " + shown(move) + " m per step must be below the robot's radius (" +
             shown(radius) + " m) and at most 2 m; lower max_speed or time.dt");
  const Field<double>& turn_at = pick(own.max_angular_speed, defaults.max_angular_speed);
  const double turn = m.max_angular_speed * dt;
  if (turn > kHalfCircle / 2)
    fail(file, turn_at.set ? turn_at.at : (own.set ? own.at : defaults.at),
         where + ".model.max_angular_speed * time.dt = " + shown(turn) +
             " rad per step must be at most pi/2 (Box2D turns a body no further in a step); lower it or time.dt");
  return m;
}

}  // namespace formation::detail
