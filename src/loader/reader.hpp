#pragma once
// The loader's readers of YAML values: each key checked, each value converted with its
// place in the file, errors at FILE:LINE:COL. World blocks that live in their own files
// (src/loader/) parse with these, as world_loader.cpp does.

#include "../world_spec.hpp"
#include "schema.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace formation::detail {

// A number as messages show it: six significant digits.
inline std::string shown(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

// yaml-cpp marks -1 where it knows no position.
inline Loc loc(const YAML::Mark& m) { return Loc{std::max(m.line, 0), std::max(m.column, 0)}; }
inline Loc loc(const YAML::Node& n) { return loc(n.Mark()); }

inline std::string kind_of(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "an undefined value";
  }
}

// Nodes that came from --set arguments, and where in them each stands.
using Marks = std::vector<std::pair<YAML::Node, Loc>>;

class Reader {
 public:
  explicit Reader(std::string file, const Marks& marks = {}) : file_(std::move(file)), marks_(marks) {}
  const std::string& file() const { return file_; }

  // Where n stands: in the file, or in the --set argument it came from.
  Loc loc(const YAML::Node& n) const {
    for (const auto& [node, at] : marks_)
      if (n.is(node)) return at;
    return formation::detail::loc(n);
  }

  [[noreturn]] void error(const YAML::Node& n, const std::string& msg) const { fail(file_, loc(n), msg); }

  // The keys of a mapping, each checked against `allowed`; unknown and repeated keys are errors.
  std::vector<std::pair<std::string, YAML::Node>> keys(const YAML::Node& map, const std::string& where,
                                                       std::initializer_list<const char*> allowed) const {
    return keys(map, where, std::vector<const char*>(allowed));
  }
  std::vector<std::pair<std::string, YAML::Node>> keys(const YAML::Node& map, const std::string& where,
                                                       const std::vector<const char*>& allowed) const {
    if (!map.IsMap()) error(map, where + " must be a mapping of keys, got " + kind_of(map));
    std::vector<std::pair<std::string, YAML::Node>> out;
    std::set<std::string> seen;
    for (const auto& kv : map) {
      const YAML::Node& k = kv.first;
      if (!k.IsScalar()) error(k, "keys in " + where + " must be plain names");
      const std::string key = k.Scalar();
      bool ok = false;
      for (const char* a : allowed) ok = ok || key == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        error(k, "unknown key '" + key + "' in " + where + " (allowed: " + list + ")");
      }
      if (!seen.insert(key).second) error(k, "key '" + key + "' appears twice in " + where);
      out.emplace_back(key, kv.second);
    }
    return out;
  }

  // Where each key of a mapping stands (its name, not its value).
  std::map<std::string, Loc> key_places(const YAML::Node& map) const {
    std::map<std::string, Loc> at;
    for (const auto& kv : map)
      if (kv.first.IsScalar()) at.emplace(kv.first.Scalar(), loc(kv.first));
    return at;
  }

  template <class T, class F>
  void set(Field<T>& f, const YAML::Node& n, F&& convert) const {
    f.value = convert(n);
    f.at = loc(n);
    f.set = true;
  }

  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) error(n, key + " must be a number, got " + kind_of(n));
    std::string s = n.Scalar();
    std::string low;
    for (char ch : s) low += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    for (const char* bad : {".inf", "+.inf", "-.inf", ".nan", "inf", "-inf", "+inf", "nan", "infinity",
                            "-infinity"})
      if (low == bad) error(n, key + " must be a finite number, got '" + s + "'");
    if (s.empty()) error(n, key + " must be a number, got nothing");
    if (low.find("0x") != std::string::npos) error(n, key + " must be a decimal number, got '" + s + "'");
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0') error(n, key + " must be a number, got '" + s + "'");
    if (!std::isfinite(v) || errno == ERANGE) error(n, key + " must be a finite number, got '" + s + "'");
    return v;
  }

  // An angle in degrees, within one turn either way: far beyond, its radians overflow the
  // single precision Box2D keeps a body's angle in (1e41 degrees aborted inside Box2D).
  double degrees(const YAML::Node& n, const std::string& key) const {
    const double v = number(n, key);
    if (!(std::abs(v) <= 360)) error(n, key + " must be within -360 to 360 degrees, got " + n.Scalar());
    return v;
  }

  std::int64_t integer(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) error(n, key + " must be a whole number, got " + kind_of(n));
    const std::string& s = n.Scalar();
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || end == s.c_str() || *end != '\0') error(n, key + " must be a whole number, got '" + s + "'");
    if (errno == ERANGE) error(n, key + " is out of range: '" + s + "'");
    return v;
  }

  bool boolean(const YAML::Node& n, const std::string& key) const {
    if (n.IsScalar()) {
      const std::string& s = n.Scalar();
      if (s == "true" || s == "True" || s == "TRUE") return true;
      if (s == "false" || s == "False" || s == "FALSE") return false;
    }
    error(n, key + " must be true or false, got " + kind_of(n));
  }

  std::string string(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar() || n.Scalar().empty()) error(n, key + " must be a non-empty text, got " + kind_of(n));
    return n.Scalar();
  }

  // A name (of the world, a robot, an obstacle): text without control characters, which
  // would split a CSV record over two lines or a printed summary's line.
  std::string name(const YAML::Node& n, const std::string& key) const {
    const std::string s = string(n, key);
    for (char c : s)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
        error(n, key + " must not hold a control character (a line break, a tab, ...), got byte " +
                     std::to_string(static_cast<unsigned char>(c)));
    return s;
  }

  Vec2 vec2(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 2) error(n, key + " must be a pair [x, y], got " + kind_of(n));
    const Vec2 v(number(n[0], key + "[0]"), number(n[1], key + "[1]"));
    // Box2D holds single precision: beyond this, steps of a centimetre are lost.
    if (std::abs(v.x()) > 1e5 || std::abs(v.y()) > 1e5)
      error(n, key + " must lie within +-1e5 (Box2D computes in single precision)");
    return v;
  }

  // A number s or a pair [sx, sy].
  Vec2 spacing(const YAML::Node& n, const std::string& key) const {
    if (n.IsScalar()) {
      const double v = number(n, key);
      return Vec2(v, v);
    }
    return vec2(n, key);
  }

 protected:
  std::string file_;
  const Marks& marks_;
};

}  // namespace formation::detail
