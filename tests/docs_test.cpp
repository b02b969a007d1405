// The docs cannot rot: docs/worlds.md lists exactly the keys the loader accepts, and
// every YAML block in README.md and docs/ loads, unless it is marked as a fragment.

#include "loader/schema.hpp"

#include <formation/world_loader.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

const std::string kSource = FORMATION_SOURCE_DIR;

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// The keys each "### `block`" heading's table lists: rows whose first cell is `key`.
std::map<std::string, std::set<std::string>> page_blocks(const std::string& page) {
  std::map<std::string, std::set<std::string>> blocks;
  std::string current;
  for (const std::string& l : lines_of(page)) {
    if (l.rfind("### `", 0) == 0 && l.size() > 6 && l.back() == '`') {
      current = l.substr(5, l.size() - 6);
      blocks[current];
    } else if (l.rfind("## ", 0) == 0 || l.rfind("### ", 0) == 0) {
      current.clear();
    } else if (!current.empty() && l.rfind("| `", 0) == 0) {
      const auto end = l.find('`', 3);
      blocks[current].insert(l.substr(3, end - 3));
    }
  }
  return blocks;
}

// What differs between the loader's schema and a page, one line per difference.
std::vector<std::string> differences(const std::string& page) {
  std::vector<std::string> out;
  const auto blocks = page_blocks(page);
  std::set<std::string> schema_names;
  for (const formation::detail::SchemaBlock& b : formation::detail::world_schema()) {
    schema_names.insert(b.name);
    const auto it = blocks.find(b.name);
    if (it == blocks.end()) {
      out.push_back("block '" + std::string(b.name) + "' has no table on the page");
      continue;
    }
    std::set<std::string> keys(b.keys.begin(), b.keys.end());
    for (const std::string& k : keys)
      if (!it->second.count(k)) out.push_back("the loader accepts " + std::string(b.name) + "." + k + "; the page omits it");
    for (const std::string& k : it->second)
      if (!keys.count(k)) out.push_back("the page lists " + std::string(b.name) + "." + k + "; the loader refuses it");
  }
  for (const auto& [name, keys] : blocks)
    if (!schema_names.count(name)) out.push_back("the page has a block '" + name + "' the loader does not know");
  return out;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += x + "\n";
  return s;
}

TEST(Docs, WorldsPageListsExactlyTheLoadersKeys) {
  const std::string page = read(kSource + "/docs/worlds.md");
  ASSERT_FALSE(page.empty());
  const auto diff = differences(page);
  EXPECT_TRUE(diff.empty()) << joined(diff);
}

TEST(Docs, WorldsPageComparisonCatchesAMissingAndAnExtraKey) {
  // Negative controls: the same page with one key dropped, one key invented and one
  // block renamed must each be reported.
  const std::string page = read(kSource + "/docs/worlds.md");
  std::string dropped = page;
  const auto at = dropped.find("| `stop_at_goal` |");
  ASSERT_NE(at, std::string::npos);
  dropped.erase(at, dropped.find('\n', at) - at + 1);
  EXPECT_EQ(joined(differences(dropped)), "the loader accepts time.stop_at_goal; the page omits it\n");

  std::string invented = page;
  invented.insert(invented.find("| `stop_at_goal` |"), "| `warp` | number | 1 | | | |\n");
  EXPECT_EQ(joined(differences(invented)), "the page lists time.warp; the loader refuses it\n");

  std::string renamed = page;
  renamed.replace(renamed.find("### `record`"), 12, "### `recording`");
  EXPECT_EQ(joined(differences(renamed)),
            "block 'record' has no table on the page\nthe page has a block 'recording' the loader does not know\n");
}

// Every ```yaml block of the markdown files, with its line, unless a line
// "<!-- fragment -->" stands just before it.
struct Snippet {
  std::string file;
  int line;
  std::string text;
  bool fragment;
};

std::vector<Snippet> yaml_snippets(const std::string& file) {
  std::vector<Snippet> out;
  const auto lines = lines_of(read(file));
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i] != "```yaml") continue;
    Snippet s{file, static_cast<int>(i + 1), "", i > 0 && lines[i - 1] == "<!-- fragment -->"};
    for (++i; i < lines.size() && lines[i].rfind("```", 0) != 0; ++i) s.text += lines[i] + "\n";
    out.push_back(s);
  }
  return out;
}

std::vector<std::string> markdown_files() {
  std::vector<std::string> files = {kSource + "/README.md"};
  for (const auto& e : std::filesystem::directory_iterator(kSource + "/docs"))
    if (e.path().extension() == ".md") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(Docs, EveryYamlSnippetLoadsUnlessMarkedAFragment) {
  // Paths in snippets (maps, plug-ins) are relative to the repository's top.
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(kSource);
  int loaded = 0, found = 0;
  for (const std::string& f : markdown_files())
    for (const Snippet& s : yaml_snippets(f)) {
      ++found;
      if (s.fragment) continue;
      try {
        // Named as if it stood at the top of the repository, so paths resolve from there.
        formation::load_world_string(s.text, kSource + "/" + std::filesystem::path(s.file).filename().string() + ":" + std::to_string(s.line));
        ++loaded;
      } catch (const std::exception& e) {
        ADD_FAILURE() << s.file << ":" << s.line << ": a YAML block that is not marked <!-- fragment --> does not load: "
                      << e.what();
      }
    }
  std::filesystem::current_path(cwd);
  // So that a reader that finds no block cannot pass: the pages hold this many.
  EXPECT_GE(found, 6);
  EXPECT_GE(loaded, 3);
}

TEST(Docs, SnippetCheckRefusesABrokenWorld) {
  // Negative control: a snippet with a misspelt key is what the check above reports.
  EXPECT_THROW(formation::load_world_string("goal: {position: [1, 0]}\nrobots:\n  - {name: a, position: [0, 0], "
                                            "leader: true}\ntime: {dtt: 0.01}\n"),
               formation::LoadError);
}

}  // namespace
