#pragma once
// Output files: each written aside under a temporary name and renamed into place only
// when the run has completed, so a file is whole or absent.

#include <formation/controller.hpp>
#include <formation/simulation.hpp>
#include <formation/state.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace formation::detail {

// Shortest text that reads back as the same double.
void append_number(std::string& out, double v);

class OutputDir {
 public:
  // Checks the folder and creates it if missing; throws OutputError.
  OutputDir(const std::string& dir, bool force);
  ~OutputDir();  // removes whatever was not committed
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  // Opens DIR/.NAME.partial for writing and remembers to rename it to DIR/NAME.
  std::FILE* open(const std::string& name);
  // Flushes, closes and renames every opened file.
  void commit();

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

// Streams trajectory.csv rows.
class TrajectoryWriter {
 public:
  TrajectoryWriter(std::FILE* f, const World& w);
  void write(const State& s, const std::vector<Vec2>& u);

 private:
  std::FILE* f_;
  std::vector<std::string> names_;
  std::string buf_;
};

// Streams clearances.csv rows: the smallest gaps in each recorded state, empty where
// there is no such pair (the gap is then infinite).
class ClearanceWriter {
 public:
  explicit ClearanceWriter(std::FILE* f);
  void write(const State& s, const Clearances& c);

 private:
  std::FILE* f_;
  std::string buf_;
};

std::string contacts_csv(const World& w, const std::vector<Contact>& contacts);

// A name as one CSV field (quoted where it must be).
std::string csv_field(const std::string& s);

}  // namespace formation::detail
