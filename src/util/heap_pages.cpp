#include "util/heap_pages.h"

#include <cstdlib>
#include <string>

namespace rbc::heap_pages {

void ask_for_next_program() {
  constexpr const char* kTunable = "glibc.malloc.hugetlb";
  const char* now = std::getenv("GLIBC_TUNABLES");
  std::string value = now ? now : "";
  if (value.find(kTunable) != std::string::npos) return;
  value += (value.empty() ? "" : ":") + std::string(kTunable) + "=1";
  ::setenv("GLIBC_TUNABLES", value.c_str(), 1);
}

}  // namespace rbc::heap_pages
