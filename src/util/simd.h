#pragma once
// The instruction set the build chose for the geometry's loops (CMake option RBC_SIMD; AVX2 by
// default when the machine that builds has it) and whether a processor has it. A binary built
// with AVX2 and started on a processor without it would die of an illegal instruction somewhere
// in its first evaluation; the programs ask first and say what to do instead.
#include <string>

namespace rbc {

/// Empty when a processor with (or without) AVX2, as `cpu_has_avx2` says, runs this build; else
/// the message that names the remedy.
std::string simd_mismatch(bool cpu_has_avx2);

/// simd_mismatch for this processor.
std::string simd_mismatch();

}  // namespace rbc
