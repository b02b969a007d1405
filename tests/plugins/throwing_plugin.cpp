// A plug-in whose registration fails half-way, as FORMATION_TEST_PLUGIN_THROW says:
// "int" throws 42 and "runtime" a std::runtime_error, each after registering its first
// controller; unset, it registers both (tests/plugin_test.cpp, the negative control).
#include <formation/plugin.hpp>

#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace {

class Idle final : public formation::CustomController {
 public:
  void compute(const formation::ControlView&, std::vector<formation::Vec2>&) override {}
};

formation::ControllerPlugin idle(const char* name) {
  formation::ControllerPlugin p;
  p.name = name;
  p.make = [](const formation::World&) { return std::make_unique<Idle>(); };
  return p;
}

}  // namespace

FORMATION_PLUGIN {
  formation::register_controller(idle("test_half_first"));
  const char* how = std::getenv("FORMATION_TEST_PLUGIN_THROW");
  if (how && std::strcmp(how, "int") == 0) throw 42;
  if (how && std::strcmp(how, "runtime") == 0) throw std::runtime_error("the second controller's table is missing");
  formation::register_controller(idle("test_half_second"));
}
