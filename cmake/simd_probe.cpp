// Configure-time probe (CMakeLists.txt, RBC_SIMD=auto): prints the widest SIMD level the building
// machine runs, as RBC_SIMD spells it (the AVX-512 level needs its F, VL and DQ parts).
#include <cstdio>

int main() {
  __builtin_cpu_init();
  const bool avx512 =
      __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq");
  std::puts(avx512 ? "avx512" : __builtin_cpu_supports("avx2") ? "avx2" : "off");
}
