#pragma once
// The permission bits of a new output file: 0666 less the process's umask, as any tool's
// new file gets. mkstemp makes its files 0600 whatever the umask, so the writers that
// rename a temporary into place (src/output.cpp, render/src/png.cpp) set these instead;
// a fixed 0644 made every output world-readable under `umask 077`.

#include <sys/types.h>

#include <fstream>
#include <string>

namespace formation::detail {

// The umask, from /proc/self/status: umask() can only read it by setting it, which races
// with another thread creating a file. 022 where /proc does not say.
inline mode_t current_umask() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("Umask:", 0) == 0) return static_cast<mode_t>(std::stoul(line.substr(6), nullptr, 8));
  return 022;
}

inline mode_t new_file_mode() { return static_cast<mode_t>(0666 & ~current_umask()); }

}  // namespace formation::detail
