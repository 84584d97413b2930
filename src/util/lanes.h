#pragma once
// Two doubles in one SIMD register (SSE2, every x86-64; GCC's and Clang's vector extension), at any
// 8-byte aligned address, for the few long reductions where the vectoriser left to itself
// shuffles and spills (solver/lbfgs.cpp, solver/monitor.cpp). Lane k of a pair sums exactly the
// elements that scalar partial sum k did, so the results are the same bit for bit.
namespace rbc {

using Lanes = double __attribute__((vector_size(16), aligned(8), may_alias));

inline Lanes* lanes(double* p) {
  return reinterpret_cast<Lanes*>(p);
}
inline const Lanes* lanes(const double* p) {
  return reinterpret_cast<const Lanes*>(p);
}

}  // namespace rbc
