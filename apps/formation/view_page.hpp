#pragma once
// formation view: one self-contained HTML page that replays runs from the folders
// `formation run --out` left (docs/view.md). The page holds its data, script and style;
// it asks for nothing over the network and opens from file://.
#include <formation/cancel.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace formation::cli {

struct ViewOptions {
  std::vector<std::string> runs;  // run folders, shown side by side in this order
  std::string title;              // empty: the runs' names
  double max_bytes = 25e6;        // the page's size cap: states are decimated to fit
  CancelCheck cancelled;          // asked while the runs' files are read (Cancelled)
};

// What build_view_page did, for the message the command prints.
struct ViewReport {
  std::int64_t states = 0, kept = 0;  // recorded states in all runs, and those the page holds
  std::int64_t stride = 1;            // one state in `stride` kept (the last always)
  std::size_t bytes = 0;              // the page's size
  bool over = false;                  // above the cap even with two states a run kept
};

// The page, or OutputError naming the file of a folder that cannot be read.
std::string build_view_page(const ViewOptions& options, ViewReport* report = nullptr);

}  // namespace formation::cli
