// formation validate: load worlds without running them.
#include "common.hpp"

#include <formation/world_loader.hpp>

#include <iostream>
#include <memory>

namespace formation::cli {

void setup_validate(CLI::App& app, int& code) {
  auto worlds = std::make_shared<std::vector<std::string>>();
  auto* cmd = app.add_subcommand("validate", "Check world files without running them");
  cmd->add_option("worlds", *worlds, "World files (YAML)")->required();
  auto sets = std::make_shared<std::vector<std::string>>();
  add_set_option(cmd, *sets);
  add_plugin_option(cmd);
  cmd->callback([worlds, sets, &code] {
    int worst = kOk;
    for (const std::string& path : *worlds) {
      try {
        const World w = load_world_file(path, stop_requested, overrides(*sets));
        std::cout << "OK " << path << ": " << controller_name(w.controller) << ", " << w.robots.size()
                  << " robots, " << w.obstacles.size() << " obstacles, " << w.time.steps << " steps of "
                  << fmt(w.time.dt) << " s" << (w.formation ? ", shape " + w.formation->shape : std::string()) << "\n";
      } catch (const LoadError& e) {
        std::cerr << e.what() << "\n";
        worst = kBadInput;
      }
    }
    code = worst;
  });
}

}  // namespace formation::cli
