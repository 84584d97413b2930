#include "util/share_dir.h"

#include <dlfcn.h>

#include <filesystem>

namespace rbc {

namespace fs = std::filesystem;

namespace {

// The file this code was loaded from: the shared object (Python module) or the executable.
fs::path this_image() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&share_file), &info) && info.dli_fname && info.dli_fname[0]) {
    std::error_code ec;
    const fs::path p = fs::canonical(info.dli_fname, ec);
    if (!ec) return p;
  }
  std::error_code ec;
  return fs::canonical("/proc/self/exe", ec);
}

}  // namespace

std::string share_file(const std::string& file) {
  // bin/ → ../share; src/ in the build tree → ../share; lib/python3/dist-packages → ../../../share.
  fs::path dir = this_image().parent_path();
  for (int up = 0; up < 4 && !dir.empty(); ++up, dir = dir.parent_path()) {
    const fs::path candidate = dir / "share" / "rbcshape" / file;
    if (fs::exists(candidate)) return candidate.string();
    if (dir == dir.root_path()) break;
  }
  return "";
}

}  // namespace rbc
