#pragma once
// What solve() does after the minimiser stops, when solver.stability is on: the stability
// certificate of the end state (stability.h) and, for a saddle under solver.escape_saddles, the
// escape. An escape steps along the softest mode m (both signs; the step by a line search on the
// energy along ±m), minimises again from there with the same method, and keeps the new state when
// its energy is lower; it repeats until the state is a minimum or undecided, or after kMaxEscapes.
#include <functional>

#include "solver/solver.h"

namespace rbc::solver {

inline constexpr int kMaxEscapes = 5;

/// A minimisation from a given start (solve() without certificate), for the escapes.
using Minimise = std::function<Result(const std::vector<double>& start)>;

/// Fills r.stability (and r.escapes, replacing r by a lower state when an escape finds one).
/// `status` shows the certificates' progress (none if empty).
void certify_and_escape(energy::Model& model, Result& r, const Options& o, const Minimise& minimise,
                        const Status& status = {});

}  // namespace rbc::solver
