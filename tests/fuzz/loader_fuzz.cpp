// libFuzzer target: any bytes as a world file. Loading either gives a World or throws
// LoadError (or Cancelled, never here); anything else, and every sanitizer report, is a bug.
#include <formation/world_loader.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    formation::load_world_string(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  } catch (const formation::LoadError&) {
  }
  return 0;
}
