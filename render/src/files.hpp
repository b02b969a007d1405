#pragma once
// Files and folders a writer makes for its output, and removes again when it fails.
#include <formation/output_dir.hpp>

#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <string>

namespace formation::render::detail {

namespace fs = std::filesystem;

using formation::first_missing;
using formation::remove_made_folders;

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
