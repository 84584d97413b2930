#include "rbcshape.h"

extern "C" const char* rbcshape_version() {
  return rbc::version();
}
