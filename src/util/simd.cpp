#include "util/simd.h"

#include <string_view>

// Compiled without AVX2 whatever RBC_SIMD says: it must run on the processors it turns away.
namespace rbc {

std::string simd_mismatch(CpuSimd cpu) {
  constexpr std::string_view level = RBC_SIMD_NAME;
  if (level == "off" || (level == "avx2" && cpu.avx2) || (level == "avx512" && cpu.avx512)) return {};
  const std::string isa = level == "avx2" ? "AVX2" : "AVX-512 (F, VL and DQ)";
  return "this build of rbcshape uses " + isa +
         " (CMake option RBC_SIMD, which chose it because the machine that built it has it), and this "
         "processor has no " +
         isa + ": rebuild here, or with -DRBC_SIMD=off to run anywhere";
}

}  // namespace rbc
