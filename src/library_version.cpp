#include "rbcshape.h"

extern "C" const char* rbcshape_version() {
  static const std::string v = std::string(rbc::kVersion) + " (" + rbc::kGitDescribe + ")";
  return v.c_str();
}
