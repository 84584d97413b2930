// libFuzzer harness for one mesh reader (RBC_FUZZ_EXTENSION: off, ply or obj). The input is
// written to a file of that extension and read back: a reader must either return a valid mesh or
// throw rbc::InputError naming the file and line; anything else (crash, other exception,
// sanitizer report, hang) is a finding. tools/fuzz builds and runs it.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "mesh/mesh_io.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/rbc-fuzz-" + std::to_string(getpid()) + "." RBC_FUZZ_EXTENSION;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    const rbc::mesh::Surface s = rbc::mesh::read_mesh(path);
    if (s.x.size() != 3 * static_cast<std::size_t>(s.mesh.num_vertices())) __builtin_trap();
  } catch (const rbc::InputError& e) {
    if (std::string(e.what()).find(path) == std::string::npos) __builtin_trap();  // must name the file
  }
  return 0;
}
