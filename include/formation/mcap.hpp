#pragma once
/// @file mcap.hpp
/// MCAP logs of runs, for Foxglove and the robotics log tools (docs/mcap.md): the scene,
/// the robots' frames, metrics, events and the world, as JSON messages with JSON Schemas,
/// in zstd chunks with indexes, CRCs and a summary.

#include <string>

namespace formation {

/// How an MCAP file is made from a run.
struct McapOptions {
  int every = 1;  ///< keep every `every`-th recorded state (and the last), >= 1
};

/// The MCAP file of the run folder `run_dir` (what `formation run --out` wrote): the same
/// bytes for the same folder. Throws OutputError for a folder that is not a run's.
std::string mcap_of_run(const std::string& run_dir, const McapOptions& options = {});

/// Writes mcap_of_run(run_dir) to `file`, atomically (a temporary file renamed over it);
/// refused (OutputError) if anything stands at `file`, unless `force`.
void export_mcap(const std::string& run_dir, const std::string& file, const McapOptions& options = {}, bool force = false);

}  // namespace formation
