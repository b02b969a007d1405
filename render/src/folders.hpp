#pragma once
// Folders a writer makes for its output, and removes again when it fails.
#include <filesystem>

namespace formation::render::detail {

namespace fs = std::filesystem;

// The first ancestor of `p` (itself included) that does not exist yet, or "" if it does.
inline fs::path first_missing(const fs::path& p) {
  std::error_code ec;
  fs::path missing;
  for (fs::path q = fs::absolute(p, ec); !q.empty() && !fs::exists(q, ec); q = q.parent_path()) {
    missing = q;
    if (q == q.parent_path()) break;
  }
  return missing;
}

// Removes the empty folders from `inner` up to `created` (the outermost one a writer made),
// after a failure; stops at the first that is not empty.
inline void remove_made_folders(const fs::path& inner, const fs::path& created) {
  std::error_code ec;
  if (created.empty()) return;
  for (fs::path p = inner; p.string().size() >= created.string().size(); p = p.parent_path())
    if (!fs::remove(p, ec)) break;
}

}  // namespace formation::render::detail
