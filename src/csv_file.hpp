#pragma once
// A CSV file formation wrote, read back whole: its header and rows, RFC 4180 quoting (a
// quoted field may hold commas, quotes and line breaks). For the readers inside the
// library (sweep tables, MCAP export); the command line has its own in apps/.

#include <formation/output_dir.hpp>

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace formation::detail {

struct CsvFile {
  std::vector<std::string> head;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const std::string& name, const std::string& file) const {
    for (std::size_t k = 0; k < head.size(); ++k)
      if (head[k] == name) return k;
    throw OutputError(file + ": no column '" + name + "'");
  }
  bool has(const std::string& name) const { return std::find(head.begin(), head.end(), name) != head.end(); }
};

// The file's bytes; it must be a regular file (or a link to one): a FIFO would block,
// /dev/zero never end.
inline std::string read_run_file(const std::string& file) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) throw OutputError(file + ": cannot read it: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw OutputError(file + ": not a regular file (a folder, a FIFO or a device)");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw OutputError(file + ": cannot read it");
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

inline CsvFile read_csv_file(const std::string& file) {
  const std::string text = read_run_file(file);
  std::vector<std::vector<std::string>> records(1, std::vector<std::string>(1));
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    auto& field = records.back().back();
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') field += '"', ++i;
      else if (c == '"') quoted = false;
      else field += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      records.back().emplace_back();
    } else if (c == '\n') {
      records.emplace_back(1);
    } else if (c != '\r') {
      field += c;
    }
  }
  if (records.back().size() == 1 && records.back()[0].empty()) records.pop_back();
  if (records.empty()) throw OutputError(file + ": empty");
  CsvFile t;
  t.head = records.front();
  for (std::size_t k = 1; k < records.size(); ++k) {
    if (records[k].size() != t.head.size())
      throw OutputError(file + ": row " + std::to_string(k + 1) + " has " + std::to_string(records[k].size()) +
                        " fields, the header " + std::to_string(t.head.size()));
    t.rows.push_back(std::move(records[k]));
  }
  return t;
}

}  // namespace formation::detail
