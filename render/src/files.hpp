#pragma once
// Files and folders a writer makes for its output, and removes again when it fails.
#include <formation/output_dir.hpp>

#include <cerrno>
#include <fcntl.h>
#include <unistd.h>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <string>

namespace formation::render::detail {

namespace fs = std::filesystem;

using formation::first_missing;
using formation::remove_made_folders;

// Writes all `size` bytes to the open descriptor and closes it; 0 on success, else the
// errno that stopped it.
inline int write_and_close(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  int err = 0;
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      err = n < 0 ? errno : EIO;
      break;
    }
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0 && err == 0) err = errno;
  return err;
}

// Writes `size` bytes to a new file at `path`, which must not exist yet (never through
// a name, or a symlink, that was there before); 0 on success, else the errno.
inline int write_bytes(const std::string& path, const void* data, std::size_t size) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);  // less the umask
  if (fd < 0) return errno;
  return write_and_close(fd, data, size);
}

}  // namespace formation::render::detail
