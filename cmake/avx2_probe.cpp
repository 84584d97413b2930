// Configure-time probe (CMakeLists.txt, RBC_SIMD=auto): exits 0 when the building machine has AVX2.
int main() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") ? 0 : 1;
}
