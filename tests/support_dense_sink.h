#pragma once
// The dense 3·#V matrix of the Gauss–Newton blocks a model reports (both triangles filled).
#include <vector>

#include "energy/term.h"

namespace rbc::test {

class DenseSink final : public energy::BlockSink {
 public:
  explicit DenseSink(int n) : n_(n), H(static_cast<std::size_t>(n) * n, 0.0) {}
  void add(int a, int b, const double* m) override {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        H[(3 * a + i) * n_ + 3 * b + j] += m[3 * i + j];
        if (a != b) H[(3 * b + j) * n_ + 3 * a + i] += m[3 * i + j];
      }
  }
  int n_;
  std::vector<double> H;
};

}  // namespace rbc::test
