#pragma once
// Optional OpenMP parallelism with results independent of the thread count.
//
// Loops run in parallel only when the mesh is large enough to pay for it (a decision made per
// Geometry, `parallel_threshold`). Sums are taken in fixed blocks of kBlock elements, each block
// serially, and the block sums are then added in order, in the parallel and the serial build alike.
// So energies and gradients are bit-for-bit the same for 1, 2 or any number of threads.
#include <algorithm>
#include <vector>

#if defined(_OPENMP)
#include <omp.h>
// Parallel loop when the local `on` is true (_Pragma takes no macro arguments).
#define RBC_PARALLEL_FOR_IF_ON _Pragma("omp parallel for schedule(static) if (on)")
#else
#define RBC_PARALLEL_FOR_IF_ON
#endif

namespace rbc::parallel {

inline constexpr int kBlock = 2048;

/// Vertex count from which a mesh's loops run on several threads (when built with OpenMP and
/// more than one thread is available). Below it the serial loops are faster (tools/bench/speed).
inline constexpr int kThresholdVertices = 10000;

inline int max_threads() {
#if defined(_OPENMP)
  return omp_get_max_threads();
#else
  return 1;
#endif
}

/// The threads a parallel loop started here would run on: one inside a parallel region.
inline int free_threads() {
#if defined(_OPENMP)
  return omp_in_parallel() ? 1 : omp_get_max_threads();
#else
  return 1;
#endif
}

/// Calls body(i) for i in [0, n), in parallel if `on`. The bodies must write disjoint data.
template <class Body>
void for_each(int n, [[maybe_unused]] bool on, const Body& body) {
  RBC_PARALLEL_FOR_IF_ON
  for (int i = 0; i < n; ++i) body(i);
}

/// Σ over the fixed blocks described above of range_sum(begin, end), which must return the serial
/// sum s = 0, s += term(i) for i in [begin, end): a body that works through its range in stages.
template <class RangeSum>
double sum_ranges(int n, [[maybe_unused]] bool on, const RangeSum& range_sum) {
  const int blocks = (n + kBlock - 1) / kBlock;
  if (blocks <= 1) return range_sum(0, n);
  static thread_local std::vector<double> scratch;  // grows once: no allocation per evaluation
  scratch.resize(blocks);
  double* partial = scratch.data();  // the worker threads must see the caller's buffer
  RBC_PARALLEL_FOR_IF_ON
  for (int b = 0; b < blocks; ++b) partial[b] = range_sum(b * kBlock, std::min(n, (b + 1) * kBlock));
  double s = 0;
  for (int b = 0; b < blocks; ++b) s += partial[b];
  return s;
}

/// Σ_{i<n} term(i) in the fixed block order described above.
template <class Term>
double sum(int n, bool on, const Term& term) {
  return sum_ranges(n, on, [&](int begin, int end) {
    double s = 0;
    for (int i = begin; i < end; ++i) s += term(i);
    return s;
  });
}

}  // namespace rbc::parallel
