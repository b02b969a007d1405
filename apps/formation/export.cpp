// formation export: a run folder as an MCAP log for Foxglove (docs/mcap.md).
#include "common.hpp"

#include <formation/mcap.hpp>

#include <filesystem>
#include <iostream>
#include <memory>

namespace formation::cli {

void setup_export(CLI::App& app, int& code) {
  struct Args {
    std::string run, output;
    int every = 1;
    bool force = false, quiet = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("export", "Write a run folder as an MCAP log that opens in Foxglove");
  cmd->footer(
      "Reads the folder formation run --out wrote (trajectory, formation, clearances, events,\n"
      "slots, obstacles, escapes, world.json) and writes one MCAP file: the channels /scene\n"
      "(foxglove.SceneUpdate: robots, obstacles, the map, the goal, slots), /tf (world to each\n"
      "robot), /metrics, /events (foxglove.Log) and /world, JSON with their JSON Schemas, in zstd\n"
      "chunks with indexes, CRCs and a summary. The same bytes as formation run --mcap gives for\n"
      "the same run. Examples:\n"
      "  formation run worlds/paper.yaml --out out/paper && formation export out/paper -o paper.mcap\n"
      "  formation run worlds/crowd.yaml --mcap crowd.mcap --mcap-every 5\n");
  cmd->add_option("run", args->run, "Folder that formation run --out wrote")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("-o,--output", args->output, "MCAP file to write")->required();
  cmd->add_option("--mcap-every", args->every, "Keep every K-th recorded state (and the last)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1 << 30));
  cmd->add_flag("-f,--force", args->force, "Replace an existing file");
  cmd->add_flag("-q,--quiet", args->quiet, "No message");
  cmd->callback([args, &code] {
    const std::string ext = std::filesystem::path(args->output).extension().string();
    if (ext != ".mcap")
      throw CLI::ValidationError("--output", "export writes MCAP; name the file *.mcap, not '" + args->output + "'");
    refuse_existing(args->output, args->force);
    McapOptions o;
    o.every = args->every;
    export_mcap(args->run, args->output, o, true);
    if (!args->quiet)
      std::cout << "wrote " << args->output << " ("
                << fmt(static_cast<double>(std::filesystem::file_size(args->output)) / 1e6, 3) << " MB)\n";
    code = kOk;
  });
}

}  // namespace formation::cli
