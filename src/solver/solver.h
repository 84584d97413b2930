#pragma once
// One problem, four solvers: all minimise (or relax) the same Model on the same flat 3·#V
// coordinate array (through solver::Problem), stop on the same rule (‖∇U‖∞ ≤ gtol) and report
// the same Result.
#include <functional>
#include <string>
#include <vector>

#include "energy/model.h"
#include "solver/options.h"

namespace rbc::solver {

/// The state a run continues from (`rbcshape run --resume`). Verlet's is complete, so a resumed
/// trajectory is the uninterrupted one bit for bit; L-BFGS resumes at x with an empty curvature
/// memory (and so ends on the same equilibrium, not on the same bits); NLopt and Ipopt restart
/// from x.
struct Checkpoint {
  std::string method;
  long iteration = 0, evaluations = 0;
  double time = 0;                       // verlet: simulated time (τ)
  double dt = 0;                         // verlet: current time step
  int good_steps = 0;                    // verlet: good steps since Δt last changed
  double t_window = 0;                   // verlet: time at the start of the stuck-at-limit window
  std::vector<double> x, v, x_previous;  // v: verlet velocities
  std::vector<mesh::Face> faces;         // regularised fluid runs: the connectivity x is on (empty: the scene's)
};
using CheckpointSink = std::function<void(const Checkpoint&)>;

/// One row of history.csv.
struct HistoryRow {
  long iteration = 0, evaluations = 0;
  double time = 0;  // verlet: simulated time (τ); minimisers: wall seconds
  double energy = 0;
  std::vector<double> per_term;
  double gnorm_inf = 0;
  double area = 0, volume = 0, delta_a = 0, delta_a_prime = 0, asphericity = 0;
  double mean_length = 0, mean_area = 0, mean_curvature = 0;
};

/// How a run that met the exact |θ| kink of the DIAD term ended (solver/kink_continuation.h).
struct KinkStop {
  bool used = false;                // the corner continuation ran, or Ipopt split |θ|
  std::string method;               // "corner smoothing" (lbfgs) | "l1 split" (Ipopt)
  std::vector<int> corner_hinges;   // edges with |θ| < 1e-5 rad at the end
  double subgradient_residual = 0;  // ‖∇U‖∞ with the best subgradient at those hinges (ε/µm)
  std::vector<double> smoothing;    // the ϵ of each stage (rad), last one last
  long evaluations = 0;             // spent in the stages
};

/// What the fluid-membrane regulariser did (solver/regularisation.h).
struct Regularisation {
  bool used = false;
  int cycles = 0;                                 // lbfgs cycles (relaxations + 1)
  double min_angle_start = 0, min_angle_end = 0;  // smallest triangle angle (degrees)
  int flips = 0;                                  // edges flipped in all
  int fresh_frames = 0;                           // cycles that only renewed a converged cycle's frame
  double held_residual = 0;  // ‖n·∇U‖∞ along the held rigid modes at the end (Problem::hold_rigid_modes)
  std::vector<std::pair<double, double>> relaxations;  // smallest angle before and after each
};

/// Whether the end state is a minimum (solver/stability.h).
struct Stability {
  bool computed = false;
  std::vector<double> lowest;  // the k lowest eigenvalues, ascending (ε/µm²)
  // λ #V / A (ε/µm⁴): the lumped-mass eigenvalues, which converge under refinement where λ falls
  // as 1/#V (a smooth mode's Σ|u|² grows with #V).
  std::vector<double> lowest_per_area;
  std::vector<double> residuals;     // ‖Hv − λv‖ of each (ε/µm²)
  std::vector<double> softest_mode;  // the eigenvector of the lowest, 3·#V, largest vertex displacement 1
  int rigid_modes_removed = 0;       // 6 (fewer for a degenerate point set)
  std::vector<std::string> held;     // measures held (constrained equilibrium): their gradients projected out too
  int corner_hinges = 0;             // exact-|θ| DIAD hinges at the corner, held flat
  double corner_smoothing = 0;       // rad: the width w of the corner's quartic in the products (0: none)
  bool normal_frame = false;         // fluid membrane: taken along the vertex normals
  bool equilibrium = true;           // the run converged (else the verdict is undecided: not an equilibrium)
  std::string verdict;               // minimum | saddle | undecided
  std::string method;
  double tolerance = 0;  // ε/µm²
  double step = 0;       // the difference step h (µm)
  bool converged = false, finite = true;
  int iterations = 0;
  long gradient_evaluations = 0;
  double wall_time = 0;
  bool is_minimum() const { return verdict == "minimum"; }
};

/// One escape from a saddle (solver.escape_saddles): a step along the softest mode, then a new minimisation.
struct Escape {
  double eigenvalue = 0;                       // λ_min at the saddle (ε/µm²)
  double energy_before = 0, energy_after = 0;  // ε
  double step = 0;                             // the displacement of the vertex that moved most (µm, signed)
  long evaluations = 0;                        // of the re-minimisation
};

struct Result {
  std::vector<double> x, x_previous;  // final iterate and the one before (for §8's relative changes)
  bool converged = false;
  // gradient | max_evaluations | t_max | interrupted | line_search | solver_error | memory_bound (ipopt)
  std::string stop_reason;
  long iterations = 0, evaluations = 0;
  int factorizations = 0;
  // lbfgs, newton: the preconditioner of the last solve (auto resolved); Auto where none was used.
  PreconditionerKind preconditioner = PreconditionerKind::Auto;
  int line_search_restarts = 0;  // lbfgs: failed line searches retried afresh (lbfgs.cpp)
  double wall_time = 0, energy = 0, gnorm_inf = 0;
  std::vector<double> per_term;
  double e_global = 0, e_local = 0;  // docs/model.md §8 relative changes between the last two iterates
  double worst_limit_fraction = 0;   // largest δ/limit over every element of every term
  std::string worst_limit_term;
  std::vector<HistoryRow> history;
  std::string message;  // solver-specific detail
  Method method = Method::Lbfgs;
  Checkpoint final_state;    // what a resumed run would continue from
  bool constrained = false;  // ipopt: gnorm_inf is ‖∇f + Jᵀλ‖∞, A (and V, ΔA) held exactly
  KinkStop kink;             // converged by the subgradient rule at a kink (then gnorm_inf is the raw ‖∇U‖∞)
  double constraint_violation = 0;
  Regularisation regularisation;
  std::vector<mesh::Face> faces;  // the connectivity x lives on, when the regulariser changed it (else empty)
  Stability stability;            // solver.stability (not computed when off)
  std::vector<Escape> escapes;    // solver.escape_saddles
};

/// Called with each recorded history row (progress display).
using Progress = std::function<void(const HistoryRow&)>;

/// Called with a line on long work that has no history rows (the stability certificate).
using Status = std::function<void(const std::string&)>;

/// What a run reports to and continues from, beside its options.
struct Hooks {
  Progress progress;                   // each recorded history row (none if empty)
  Status status;                       // the certificate's progress (none if empty)
  CheckpointSink checkpoint;           // the checkpoints (none if empty)
  const Checkpoint* resume = nullptr;  // continue from this state instead of the start
};

/// Runs options.method from x0. `model` should use the continued laws; the pure twin is made here
/// for the methods that need it. Never throws for non-convergence: the Result says.
Result solve(energy::Model& model, const std::vector<double>& x0, const Options& options, const Hooks& hooks = {});

/// ‖v‖∞.
double inf_norm(const std::vector<double>& v);
/// The largest Euclidean displacement of a vertex along d (3 entries per vertex): what a term's
/// step bound (energy::Model::step_bound) limits.
double largest_displacement(const std::vector<double>& d);
/// a·b, in four partial sums: with one, each add waits for the last (the dot products of the
/// L-BFGS two-loop recursion were 7 % of the level-4 solve).
double dot(const double* a, const double* b, std::size_t n);
double dot(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace rbc::solver
