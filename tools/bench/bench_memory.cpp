// What the machine's memory gives, to read the evaluation's cost per vertex against: the finer
// meshes' arrays outgrow the last-level cache (a level-7 evaluation touches ~80 MB), and the
// growth of BM_Evaluate's counter from level 6 on follows where these two step up.
// BM_MemoryStream: c = a + b·c over three arrays of `mb` MB in all (counter: bytes per second).
// BM_MemoryGather: the sum of an `mb`/3 MB array read in a shuffled order (counter: ns per element;
// the reads are independent, so this is what the core overlaps, not one miss's latency).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

namespace {

std::size_t doubles_per_array(const benchmark::State& state) {
  return static_cast<std::size_t>(state.range(0)) * (1u << 20) / (3 * sizeof(double));
}

void BM_MemoryStream(benchmark::State& state) {
  const std::size_t n = doubles_per_array(state);
  std::vector<double> a(n, 1.0), b(n, 0.5), c(n, 0.0);
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i) c[i] = a[i] + b[i] * c[i];
    benchmark::DoNotOptimize(c.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(
      static_cast<std::int64_t>(state.iterations() * 4 * n * sizeof(double)));  // c read and written
}

void BM_MemoryGather(benchmark::State& state) {
  const std::size_t n = doubles_per_array(state) / 4 * 4;
  std::vector<double> a(n, 1.0);
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::shuffle(order.begin(), order.end(), std::mt19937(1));
  for (auto _ : state) {
    double s[4] = {0, 0, 0, 0};  // four chains of additions, so that the adds do not set the pace
    for (std::size_t i = 0; i < n; i += 4)
      for (int k = 0; k < 4; ++k) s[k] += a[order[i + k]];
    benchmark::DoNotOptimize(s);
  }
  state.counters["ns_per_element"] = benchmark::Counter(
      static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_MemoryStream)->ArgName("mb")->RangeMultiplier(2)->Range(1, 128)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MemoryGather)->ArgName("mb")->RangeMultiplier(2)->Range(1, 128)->Unit(benchmark::kMicrosecond);
