#pragma once
// When lbfgs and newton rebuild their preconditioner. A rebuild costs as much as 15–25
// evaluations (a factorisation), and its Gauss–Newton blocks are smooth in x: a factor built where
// every vertex still nearly is serves as well as a new one (src/solver/README.md, "The rebuild rule").
#include <vector>

#include "solver/options.h"
#include "solver/preconditioner.h"

namespace rbc::solver {

class RebuildRule {
 public:
  /// `mean_length`: the mesh's mean edge length (µm), the scale of solver.precondition_move;
  /// `kind`: the preconditioner's, which a negative (auto) precondition_move follows.
  RebuildRule(const Options& o, double mean_length, PreconditionerKind kind)
      : every_(o.precondition_every), distance_(move(o, kind) * mean_length) {}

  /// Auto: a hinge factor costs ~100 ms at 40 962 vertices, where 0.1 saved 0.8 s of 4.4 at level
  /// 6 and 5 s of 35 at level 7 (src/solver/README.md, "Hinge"); the vertex one keeps every due
  /// rebuild, since 0.1 cost the Table II kink scene 1.45× the evaluations.
  static double move(const Options& o, PreconditionerKind kind) {
    if (o.precondition_move >= 0) return o.precondition_move;
    return kind == PreconditionerKind::Hinge ? 0.1 : 0.0;
  }

  /// Whether to rebuild P before iteration `iter` at x: every solver.precondition_every iterations,
  /// unless no vertex has moved solver.precondition_move mean edge lengths since the last rebuild;
  /// but never more than kMaxSkips due rebuilds in a row. Without that bound a run whose end game
  /// is at round-off, where nothing moves, keeps a factor from far back and never gets ‖∇U‖∞ down:
  /// with 0.3 edge lengths the SDE stages S II and S III went on at ~1e-2 ε/µm for 40 000 evaluations.
  bool due(long iter, const Preconditioner& P, const std::vector<double>& x) {
    if (iter == 0 || iter % every_ != 0) return false;
    if (skipped_ < kMaxSkips && !P.moved_beyond(x, distance_)) {
      ++skipped_;
      return false;
    }
    skipped_ = 0;
    return true;
  }

 private:
  static constexpr int kMaxSkips = 2;
  long every_;
  double distance_;
  int skipped_ = 0;
};

}  // namespace rbc::solver
