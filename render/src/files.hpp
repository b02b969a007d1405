#pragma once
// Files and folders a writer makes for its output, and removes again when it fails.
#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <string>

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

// Writes `size` bytes to a new file at `path`; 0 on success, else the errno that stopped it.
inline int write_bytes(const std::string& path, const void* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return errno;
  const bool written = std::fwrite(data, 1, size, f) == size;
  const int write_error = errno;
  const bool closed = std::fclose(f) == 0;
  if (written && closed) return 0;
  const int err = written ? errno : write_error;
  return err != 0 ? err : EIO;
}

}  // namespace formation::render::detail
