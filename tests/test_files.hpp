#pragma once
// Files for the core tests: reading outputs back, hashing them, scratch folders.
#include <formation/world_loader.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace formation::test {

// The whole file's bytes ("" if it cannot be read).
inline std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// 64-bit FNV-1a: the golden hashes of output files.
inline std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

// The message of loading `yaml` as "w.yaml", or "(no error)" if it loads.
inline std::string error_of(const std::string& yaml, const std::vector<Override>& overrides = {}) {
  try {
    load_world_string(yaml, "w.yaml", {}, overrides);
  } catch (const LoadError& e) {
    return e.what();
  }
  return "(no error)";
}

// A fresh folder under the temporary directory, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    std::string t = (std::filesystem::temp_directory_path() / "formation_test_XXXXXX").string();
    path_ = ::mkdtemp(t.data());
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::filesystem::path operator/(const std::string& s) const { return path_ / s; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace formation::test
