// Loads formation_draw.so on the first drawing call (draw.hpp).
#include "draw.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>

namespace formation::cli {

const DrawApi& draw() {
  static const DrawApi* api = nullptr;
  static std::once_flag once;
  static std::string why;
  std::call_once(once, [] {
    namespace fs = std::filesystem;
    std::vector<std::string> tried;
    std::error_code ec;
    const char* env = std::getenv("FORMATION_DRAW_MODULE");
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (env && *env) {
      tried.push_back(env);  // given: that one only
    } else if (!ec) {
      tried.push_back((exe.parent_path() / "formation_draw.so").string());
      tried.push_back((exe.parent_path() / FORMATION_DRAW_RELATIVE / "formation_draw.so").lexically_normal().string());
    }
    for (const std::string& path : tried) {
      if (!fs::exists(path, ec)) continue;
      void* h = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!h) {
        const char* e = ::dlerror();
        why += "; " + path + ": " + (e ? e : "cannot be loaded");
        continue;
      }
      auto get = reinterpret_cast<const DrawApi* (*)()>(::dlsym(h, "formation_draw_api"));
      const DrawApi* a = get ? get() : nullptr;
      if (!a || a->abi != kDrawAbi) {
        why += "; " + path + ": not this formation's drawing module";
        ::dlclose(h);
        continue;
      }
      api = a;
      return;
    }
    if (why.empty()) {
      why = "; looked for";
      for (const std::string& p : tried) why += " " + p;
    }
  });
  if (!api) throw DrawError("the drawing module cannot be loaded" + why, true);
  return *api;
}

}  // namespace formation::cli
