// formation check: worlds as tests of their expect blocks, one PASS/FAIL line each.
#include "common.hpp"

#include <formation/world_loader.hpp>

#include <algorithm>
#include <iostream>
#include <memory>

namespace formation::cli {

void setup_check(CLI::App& app, int& code) {
  auto worlds = std::make_shared<std::vector<std::string>>();
  auto* cmd = app.add_subcommand("check", "Run worlds as tests of their expect blocks: one PASS/FAIL line each");
  cmd->footer("Exits 0 when every world passes, 1 when any expectation failed, 2 when a world file is bad.\n"
              "Example, as a CI step:\n  formation check worlds/*.yaml\n");
  cmd->add_option("worlds", *worlds, "World files (YAML)")->required();
  auto sets = std::make_shared<std::vector<std::string>>();
  add_set_option(cmd, *sets);
  add_plugin_option(cmd);
  auto quiet = std::make_shared<bool>(false);
  cmd->add_flag("-q,--quiet", *quiet, "No warnings (the PASS/FAIL lines and errors stay)");
  cmd->callback([worlds, sets, quiet, &code] {
    const std::vector<Override> changes = overrides(*sets);
    int worst = kOk;
    for (const std::string& path : *worlds) {
      try {
        const World w = load_world_file(path, stop_requested, changes);
        print_warnings(w, *quiet);
        const Summary s = run_world(w, cancellable_run());
        if (!w.expect.any()) {
          std::cout << "PASS " << path << " (no expectations; ran " << s.steps << " steps)\n";
        } else if (s.expect_passed) {
          std::cout << "PASS " << path << " (" << s.controller << ", " << s.steps << " steps";
          if (w.expect.collision_free) std::cout << (*w.expect.collision_free ? ", no contact" : ", contact seen");
          if (s.time_to_goal) std::cout << ", goal at t=" << fmt(*s.time_to_goal) << " s";
          if (s.formation && s.formation->formed_at) std::cout << ", formed at t=" << fmt(*s.formation->formed_at) << " s";
          if (s.stall) std::cout << ", stalled at t=" << fmt(s.stall->at) << " s";
          std::cout << ")\n";
        } else {
          std::cout << "FAIL " << path << ": ";
          for (std::size_t k = 0; k < s.expect_failures.size(); ++k) std::cout << (k ? "; " : "") << s.expect_failures[k];
          std::cout << "\n";
          worst = std::max(worst, static_cast<int>(kExpectFailed));
        }
      } catch (...) {
        std::string message;
        const int c = exit_code(std::current_exception(), message);
        if (c == kInterrupted) throw;
        std::cerr << message << "\n";
        std::cout << "FAIL " << path << (c == kBadInput ? ": bad world file" : ": internal failure") << "\n";
        worst = std::max(worst, c);
      }
      std::cout.flush();
    }
    code = worst;
  });
}

}  // namespace formation::cli
