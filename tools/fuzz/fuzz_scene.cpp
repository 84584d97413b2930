// libFuzzer harness for the TOML scene reader: the input is a scene file; it must load or be
// refused with rbc::InputError naming the file. Anything else is a finding (tools/fuzz).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "config/scene.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/rbc-fuzz-" + std::to_string(getpid()) + ".toml";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    rbc::config::load_scene(path);
  } catch (const rbc::InputError& e) {
    if (std::string(e.what()).find(path) == std::string::npos) __builtin_trap();
  }
  return 0;
}
