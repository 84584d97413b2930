#pragma once
// Gauss–Newton (or curvature) blocks as the scalar triplets of a sparse matrix's lower triangle.
#include <Eigen/Sparse>
#include <vector>

#include "energy/term.h"

namespace rbc::solver {

class TripletSink final : public energy::BlockSink {
 public:
  std::vector<Eigen::Triplet<double>> t;
  void add(int a, int b, const double* m) override {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (3 * a + i >= 3 * b + j) t.emplace_back(3 * a + i, 3 * b + j, m[3 * i + j]);
  }
};

}  // namespace rbc::solver
