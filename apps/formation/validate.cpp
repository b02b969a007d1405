// formation validate: load worlds without running them.
#include "common.hpp"

#include <formation/plugin.hpp>
#include <formation/world_loader.hpp>

#include <iostream>
#include <memory>
#include <variant>

namespace formation::cli {

void setup_validate(CLI::App& app, int& code) {
  auto worlds = std::make_shared<std::vector<std::string>>();
  auto* cmd = app.add_subcommand("validate", "Check world files without running them");
  cmd->footer("Examples:\n"
              "  formation validate worlds/*.yaml\n"
              "  formation validate --plugin ./libpursuit.so --controllers   (the types a world may name, and their keys)\n");
  cmd->add_option("worlds", *worlds, "World files (YAML)");
  auto sets = std::make_shared<std::vector<std::string>>();
  add_set_option(cmd, *sets);
  add_plugin_option(cmd);
  auto list = std::make_shared<bool>(false);
  auto quiet = std::make_shared<bool>(false);
  cmd->add_flag("-q,--quiet", *quiet, "No warnings (errors still go to stderr)");
  cmd->add_flag("--controllers", *list,
                "List every controller.type known (the built-ins, then those of --plugin) with a plug-in's keys");
  cmd->callback([worlds, sets, list, quiet, &code] {
    if (*list) {
      for (const std::string& t : controller_types()) {
        const ControllerPlugin* p = find_controller_plugin(t);
        std::cout << t << (p ? "  (plug-in" + (p->help.empty() ? std::string(")") : "): " + p->help) : std::string())
                  << "\n";
        if (!p) continue;
        for (const ParamSpec& k : p->params) {
          std::cout << "    " << k.name << ": ";
          std::visit([](const auto& v) { std::cout << v; }, k.fallback);
          if (k.kind == ParamSpec::Kind::Number || k.kind == ParamSpec::Kind::Integer)
            std::cout << " in " << (k.above_min ? "(" : "[") << k.min << ", " << k.max << "]";
          for (std::size_t c = 0; c < k.choices.size(); ++c) std::cout << (c ? " | " : " one of ") << k.choices[c];
          if (!k.unit.empty()) std::cout << " " << k.unit;
          if (!k.help.empty()) std::cout << "  " << k.help;
          std::cout << "\n";
        }
      }
      if (worlds->empty()) {
        code = kOk;
        return;
      }
    }
    if (worlds->empty()) throw CLI::ValidationError("worlds", "name at least one world file (or --controllers)");
    int worst = kOk;
    for (const std::string& path : *worlds) {
      try {
        const World w = load_world_file(path, stop_requested, overrides(*sets));
        print_warnings(w, *quiet);
        std::cout << "OK " << path << ": " << controller_name(w.controller) << ", " << w.robots.size()
                  << " robots, " << w.obstacles.size() << " obstacles, " << w.time.steps << " steps of "
                  << fmt(w.time.dt) << " s" << (w.formation ? ", shape " + w.formation->shape : std::string());
        // The path the loader planned or was given (docs/paths.md).
        if (w.plan)
          std::cout << ", path " << plan_type_name(w.plan->type) << " " << fmt(w.planned.length, 4) << " m through "
                    << w.goal.waypoints.size() << " waypoint(s) at clearance " << fmt(w.planned.clearance, 3) << " m"
                    << (w.planned.narrowed ? " (narrowed)" : "");
        else if (!w.goal.waypoints.empty())
          std::cout << ", path through " << w.goal.waypoints.size() << " waypoint(s)";
        std::cout << "\n";
      } catch (const LoadError& e) {
        std::cerr << e.what() << "\n";
        worst = kBadInput;
      }
    }
    code = worst;
  });
}

}  // namespace formation::cli
