#pragma once
/// @file output_dir.hpp
/// Writing output files whole or not at all: each is written aside under a hidden
/// temporary name and renamed into place on commit(); anything not committed, and the
/// folders made for it, are removed again.

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace formation {

/// An output cannot be written: a folder that exists and is not empty without force,
/// one that cannot be made, a file that cannot be written or renamed into place.
class OutputError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The first ancestor of `p` (itself included) that does not exist yet, or "" if `p` exists.
std::filesystem::path first_missing(const std::filesystem::path& p);

/// After a failure: removes the empty folders from `inner` up to `created` (the outermost
/// one a writer made, as first_missing() gave it); stops at the first that is not empty.
void remove_made_folders(const std::filesystem::path& inner, const std::filesystem::path& created);

/// Writes one file whole or not at all: into a new temporary file beside it, made with
/// mkstemp (so never through a name, or a planted symlink, already there), then renamed
/// over `path`. Mode 0644, as every output. Throws OutputError with the system's reason.
void write_file_atomically(const std::filesystem::path& path, const std::string& bytes);

/// An output folder whose files appear together on commit().
class OutputDir {
 public:
  /// Checks the folder and creates it if missing. A non-empty folder is refused unless
  /// `force`. Throws formation::OutputError naming `option` (such as "--out").
  OutputDir(const std::string& dir, bool force, const std::string& option = "--out");
  /// Removes whatever was not committed, and the folders it made.
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  /// Opens a new DIR/.NAME.partial-XXXXXX (mkstemp) for writing and remembers to rename it to DIR/NAME.
  std::FILE* open(const std::string& name);
  /// Writes `bytes` as DIR/NAME on commit.
  void add(const std::string& name, const std::string& bytes);
  /// Flushes, closes and renames every opened file. Throws formation::OutputError.
  void commit();
  /// The folder's path as given.
  const std::string& path() const { return dir_; }

 private:
  struct Pending {
    std::string temp, final_path;
    std::FILE* file;
  };
  std::string dir_;
  std::filesystem::path created_;  // the outermost folder this made, if any
  bool committed_ = false;
  std::vector<Pending> files_;
};

}  // namespace formation
