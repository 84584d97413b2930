#pragma once
// The instruction set the build chose for its hot loops (CMake option RBC_SIMD: by default the
// widest the machine that builds has, AVX-512 or AVX2) and whether a processor has it. A binary
// built with either and started on a processor without it would die of an illegal instruction
// somewhere in its first evaluation; the programs ask first and say what to do instead. Include
// it only from files compiled without the SIMD options: its inline functions must run anywhere.
#include <string>

namespace rbc {

/// What a processor offers of the levels a build may choose.
struct CpuSimd {
  bool avx2 = false;
  bool avx512 = false;  // F, VL and DQ, the parts the avx512 level compiles for
};

/// What this processor offers. Inline, so that the configure-time probe (cmake/simd_probe.cpp)
/// asks exactly what the programs ask.
inline CpuSimd this_cpu() {
  __builtin_cpu_init();
  return {__builtin_cpu_supports("avx2") != 0, __builtin_cpu_supports("avx512f") &&
                                                   __builtin_cpu_supports("avx512vl") &&
                                                   __builtin_cpu_supports("avx512dq")};
}

/// Empty when a processor with `cpu` runs this build; else the message that names the remedy.
std::string simd_mismatch(CpuSimd cpu);

/// simd_mismatch for this processor.
inline std::string simd_mismatch() {
  return simd_mismatch(this_cpu());
}

}  // namespace rbc
