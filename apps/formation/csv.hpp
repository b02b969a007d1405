#pragma once
// The CSV files a run writes, read back by the subcommands that draw them (plot, view,
// sweep --figure): RFC 4180 fields, a header, numbers with empty meaning unbounded.
#include <formation/cancel.hpp>
#include <formation/output_dir.hpp>

#include <sys/stat.h>


#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace formation::cli {

// A file of a run folder must be a regular file, or a link to one: a FIFO would block its
// open and /dev/zero never end. False where nothing is there; OutputError where something
// else is.
inline bool regular_file_there(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  if (!S_ISREG(st.st_mode))
    throw OutputError(path.string() + ": not a regular file (a folder, a FIFO or a device); formation run writes files");
  return true;
}

// One CSV record: fields split at commas, a quoted field ("a,b", "a""b") kept whole.
inline std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') out.back() += '"', ++i;
      else if (c == '"') quoted = false;
      else out.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  return out;
}

struct CsvTable {
  std::vector<std::string> head;
  std::vector<std::vector<std::string>> rows;
  bool present = false;  // the file was there
  // The index of a column, or -1.
  long column(const std::string& name) const {
    for (std::size_t k = 0; k < head.size(); ++k)
      if (head[k] == name) return static_cast<long>(k);
    return -1;
  }
};

// The index of a column the file must have, or OutputError naming the file and the column.
inline std::size_t required_column(const CsvTable& t, const std::string& name, const std::filesystem::path& file) {
  const long k = t.column(name);
  if (k < 0) throw OutputError(file.string() + ": no column '" + name + "'; not a file formation run wrote");
  return static_cast<std::size_t>(k);
}

// The file, or OutputError when it is `required` and cannot be read, is empty, or has a
// row of another width than its header (naming the line).
inline CsvTable read_csv_table(const std::filesystem::path& path, bool required, const CancelCheck& cancelled = {}) {
  CsvTable t;
  std::ifstream in;
  if (regular_file_there(path)) in.open(path);
  if (!in.is_open() || !in) {
    if (required) throw OutputError(path.string() + ": cannot read it (is this a folder formation run --out wrote?)");
    return t;
  }
  t.present = true;
  std::string line;
  if (!std::getline(in, line)) throw OutputError(path.string() + ": empty");
  t.head = csv_fields(line);
  std::size_t row = 1;
  while (std::getline(in, line)) {
    // Every so many lines, whether to stop (Ctrl-C, SIGTERM: exit 130).
    if (++row % 4096 == 0 && cancelled && cancelled()) throw Cancelled("stopped while reading " + path.string());
    if (line.empty()) continue;
    t.rows.push_back(csv_fields(line));
    if (t.rows.back().size() != t.head.size())
      throw OutputError(path.string() + ":" + std::to_string(row) + ": " + std::to_string(t.rows.back().size()) +
                        " fields, the header has " + std::to_string(t.head.size()));
  }
  return t;
}

// A field as a number: empty (an unbounded clearance, no barrier row) is NaN; anything
// else that is not a number is an OutputError naming the file.
inline double csv_number(const std::string& s, const std::filesystem::path& file) {
  if (s.empty()) return std::numeric_limits<double>::quiet_NaN();
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (*end != '\0') throw OutputError(file.string() + ": '" + s + "' is not a number");
  return v;
}

}  // namespace formation::cli
