#pragma once
// The instruction set the build chose for its hot loops (CMake option RBC_SIMD: by default the
// widest the machine that builds has, AVX-512 or AVX2) and whether a processor has it. A binary
// built with either and started on a processor without it would die of an illegal instruction
// somewhere in its first evaluation; the programs ask first and say what to do instead.
#include <string>

namespace rbc {

/// What a processor offers of the levels a build may choose.
struct CpuSimd {
  bool avx2 = false;
  bool avx512 = false;  // F, VL and DQ, the parts the avx512 level compiles for
};

/// Empty when a processor with `cpu` runs this build; else the message that names the remedy.
std::string simd_mismatch(CpuSimd cpu);

/// simd_mismatch for this processor.
std::string simd_mismatch();

}  // namespace rbc
