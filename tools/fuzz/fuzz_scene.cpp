// libFuzzer harness for a TOML reader: the scene reader, or with RBC_FUZZ_STUDY the study reader
// (rbcshape sweep, which also validates every case with the scene reader). The input is a file;
// it must load or be refused with rbc::InputError naming the file. Anything else is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "config/scene.h"
#include "config/study.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/rbc-fuzz-" + std::to_string(getpid()) + ".toml";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
#ifdef RBC_FUZZ_STUDY
    rbc::config::load_study(path);
#else
    rbc::config::load_scene(path);
#endif
  } catch (const rbc::InputError& e) {
    if (std::string(e.what()).find(path) == std::string::npos) __builtin_trap();
  }
  return 0;
}
