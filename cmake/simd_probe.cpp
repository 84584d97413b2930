// Configure-time probe (CMakeLists.txt, RBC_SIMD=auto): prints the widest SIMD level the building
// machine runs, as RBC_SIMD spells it, by the test the programs make (util/simd.h).
#include <cstdio>

#include "util/simd.h"

int main() {
  const rbc::CpuSimd cpu = rbc::this_cpu();
  std::puts(cpu.avx512 ? "avx512" : cpu.avx2 ? "avx2" : "off");
}
