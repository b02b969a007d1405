// The `formation` command: the subcommands are set up from one file each, and every
// error becomes its exit code in one place (common.cpp, exit_code).
#include "common.hpp"

#include <formation/version.hpp>

#include <csignal>
#include <signal.h>
#include <iostream>

namespace {
extern "C" void on_signal(int) { formation::cli::g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  using namespace formation::cli;
  CLI::App app{"formation: multi-robot formation control on Box2D: the paper's artificial potential fields\n"
               "and five more strategies (leader-follower, virtual structure, consensus, distance-based,\n"
               "behavior-based). Runs YAML world files headless, checks them for collisions, measures the\n"
               "formation, compares strategies, and draws PNG frames, videos and figures, off-screen."};
  app.footer(std::string("Examples:\n"
                         "  formation run worlds/paper.yaml --out out/paper\n"
                         "  formation check worlds/*.yaml\n"
                         "  formation compare worlds/compare/*.yaml --out out/compare\n"
                         "  formation validate my_world.yaml\n"
#ifdef FORMATION_HAVE_RENDERER
                         "  formation run worlds/paper.yaml --frames out/frames --frame-every 50\n"
                         "  formation figure worlds/paper.yaml -o paper.png --at 0,40,60,95\n"
                         "  formation plot out/paper --y shape_error,clearance -o series.png\n"
#endif
                         "\n") +
             kExitCodes + "\nErrors in world files are reported as FILE:LINE:COL: error: MESSAGE.\n"
                          "\nEnvironment: FORMATION_THREADS=N threads for worlds of 64 robots or more (default:\n"
                          "one per CPU this process may use, as taskset or Slurm set it, and that no other\n"
                          "formation run holds; OMP_NUM_THREADS is read too); smaller worlds, and each run\n"
                          "of a sweep with -j > 1, use one thread. Outputs are the same bytes at any N.");
  app.set_version_flag("-V,--version", std::string("formation ") + formation::version() + " (" +
                                           formation::dependency_versions() + ")");
  app.require_subcommand(1);
  // Without SA_RESTART, so a signal also ends a blocked open() or read() (a FIFO as the
  // world file); the work then sees the flag and stops (exit 130).
  struct sigaction sa = {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  // A file-size limit (ulimit -f) then fails the write with EFBIG, reported as an output
  // error, instead of killing the process.
  ::signal(SIGXFSZ, SIG_IGN);
  int code = kOk;
  setup_run(app, code);
  setup_check(app, code);
  setup_validate(app, code);
  setup_compare(app, code);
  setup_sweep(app, code);
  setup_view(app, code);
  setup_export(app, code);
#ifdef FORMATION_HAVE_RENDERER
  setup_figure(app, code);
  setup_plot(app, code);
#endif
  bool known = argc < 2 || argv[1][0] == '-';
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    known = known || sub->get_name() == argv[1];
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  if (!known) {
    std::cerr << "formation: error: unknown command '" << argv[1] << "' (known: " << names << "; see --help)\n";
    return kBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  } catch (...) {
    std::string message;
    const int c = exit_code(std::current_exception(), message);
    std::cerr << message << "\n";
    return c;
  }
  return code;
}
