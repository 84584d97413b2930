#include "util/simd.h"

// Compiled without AVX2 whatever RBC_SIMD says: it must run on the processors it turns away.
namespace rbc {

std::string simd_mismatch(bool cpu_has_avx2) {
  if (!RBC_SIMD_AVX2 || cpu_has_avx2) return {};
  return "this build of rbcshape uses AVX2 (CMake option RBC_SIMD, which chose it because the machine "
         "that built it has it), and this processor has no AVX2: rebuild here, or with -DRBC_SIMD=off "
         "to run anywhere";
}

std::string simd_mismatch() {
  __builtin_cpu_init();
  return simd_mismatch(__builtin_cpu_supports("avx2"));
}

}  // namespace rbc
