#pragma once
/// @file world_loader.hpp
/// Loading world files: YAML -> spec with source positions -> validated World.

#include <formation/cancel.hpp>
#include <formation/world.hpp>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace formation {

/// A problem in a world file. what() is "FILE:LINE:COL: error: MESSAGE" with 1-based
/// line and column, the form compilers and editors understand.
class LoadError : public std::runtime_error {
 public:
  LoadError(std::string file, int line, int column, std::string message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }      ///< 1-based
  int column() const { return column_; }  ///< 1-based
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string message_;
};

/// Largest world file read, bytes (64 MiB).
inline constexpr std::size_t kMaxWorldFileBytes = std::size_t{64} << 20;
/// Most YAML nodes (scalars, sequences, mappings, aliases) a world file may hold: about
/// 140,000 bodies written out one by one, and about 750 MB of parsed tree. Larger teams
/// come from generators (`robots: [{generate: grid, ...}]`), which are a few nodes each.
inline constexpr std::int64_t kMaxYamlNodes = 1000000;
/// Most bodies (robots and obstacles) a world may have.
inline constexpr std::int64_t kMaxBodies = 1000000;
/// Most steps x robots a run may ask for.
inline constexpr double kMaxRobotSteps = 1e11;

/// One change to a world before it is checked, as `--set KEY=VALUE` gives it: `key` is a
/// dotted path into the world file (`controller.beta`, `goal.position`; a list's entry by
/// its `name` or its index: `robots.follower2.mass`, `obstacles.0.radius`), `value` is
/// YAML text (`2`, `[60, 25]`, `{type: apf}`). The key and value are checked exactly as
/// if written in the file; an error names the argument (`--set KEY=VALUE:1:COL: error:`).
/// Missing mappings on the path are made; a missing list entry is an error. A null value
/// (`KEY=null` or `KEY=~`) removes the key, so it takes its default (as a JSON merge patch).
struct Override {
  std::string key;
  std::string value;
};

/// Splits "KEY=VALUE" at its first '='. Throws LoadError naming the argument without one.
Override parse_override(const std::string& argument);

/// Reads, validates and compiles a world file. Throws LoadError on any problem,
/// including a file that cannot be read, is empty, or is not YAML. `cancelled` is asked
/// while the file is read (a FIFO may block) and while bodies are generated and
/// checked, and every 64 KiB while the YAML is parsed; once it returns true, loading
/// stops with Cancelled. `overrides` apply in order, after the file is read.
World load_world_file(const std::string& path, const CancelCheck& cancelled = {},
                      const std::vector<Override>& overrides = {});

/// Same as load_world_file for YAML text; `source_name` is used in messages.
World load_world_string(const std::string& yaml, const std::string& source_name = "<string>",
                        const CancelCheck& cancelled = {}, const std::vector<Override>& overrides = {});

}  // namespace formation
