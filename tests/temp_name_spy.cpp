// Interposes mkstemp and mkstemps: the test executable's definitions come before the C
// library's for the shared libraries it loads, so every call libformation and
// libformation_render make lands here first. See temp_name_spy.hpp.
#include "temp_name_spy.hpp"

#include <dlfcn.h>
#include <mutex>

namespace {

std::mutex& lock() {
  static std::mutex m;
  return m;
}

std::vector<std::string>& record() {
  static std::vector<std::string> r;
  return r;
}

void note(const char* t) {
  std::lock_guard<std::mutex> g(lock());
  record().emplace_back(t);
}

}  // namespace

namespace formation::test {

void clear_temp_templates() {
  std::lock_guard<std::mutex> g(lock());
  record().clear();
}

std::vector<std::string> temp_templates() {
  std::lock_guard<std::mutex> g(lock());
  return record();
}

}  // namespace formation::test

extern "C" int mkstemp(char* name) {
  note(name);
  using Fn = int (*)(char*);
  static const Fn real = reinterpret_cast<Fn>(::dlsym(RTLD_NEXT, "mkstemp"));
  return real(name);
}

extern "C" int mkstemps(char* name, int suffix) {
  note(name);
  using Fn = int (*)(char*, int);
  static const Fn real = reinterpret_cast<Fn>(::dlsym(RTLD_NEXT, "mkstemps"));
  return real(name, suffix);
}
