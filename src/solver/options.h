#pragma once
// The solver options: one struct, read by every solver and filled by the config schema, which is
// built from describe_options() below. A new option is a field here, one line in
// describe_options(), and its use in a solver.
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "util/units.h"

namespace rbc::solver {

enum class Method { Lbfgs, Nlopt, Ipopt, Verlet, Newton };
/// The L-BFGS preconditioner (preconditioner.h): the isotropic vertex matrix K ⊗ I₃ on the 1-ring
/// (vertex) or with the bending hinges' wing couplings as well (hinge), or the full 3·#V
/// Gauss–Newton matrix; auto takes vertex below kHingeFromVertices vertices and hinge from there.
enum class PreconditionerKind { Auto, Vertex, Hinge, Full };
/// Tangential mesh regularisation between minimisation cycles (regularisation.h): auto = on for a
/// fluid membrane (no spring, no local-area term), off with a skeleton.
enum class Regularise { Auto, On, Off };
/// The stability certificate of the end state (stability.h): auto = on for `rbcshape run` and
/// Python, off inside sweeps (the caller resolves it; solve() treats auto as off).
enum class StabilityMode { Auto, On, Off };

struct Options {
  Method method = Method::Lbfgs;
  double gtol = 3e-4;  // ε/µm: stop when ‖∇U‖∞ ≤ gtol
  long max_evaluations = 200000;
  int memory = 10;                // L-BFGS curvature pairs
  long checkpoint_every = 10000;  // iterations (verlet: steps) between checkpoints; 0: only the final one
  int precondition_every = 20;    // iterations between preconditioner rebuilds
  double precondition_move = -1;  // mean edge lengths a vertex moves before a due rebuild (< 0: auto)
  double sigma = 1.0;             // ε/µm²: shift of the Gauss–Newton preconditioner
  PreconditionerKind preconditioner = PreconditionerKind::Auto;
  bool constrain_delta_a = false;    // ipopt: ΔA = ΔA0 as a hard constraint too
  bool ipopt_warm_start = true;      // ipopt: start from the L-BFGS penalty equilibrium
  long ipopt_max_iterations = 1000;  // ipopt: its own iterations (each costs several evaluations)
  double ipopt_memory = -1;          // ipopt: GiB the process may grow by during Ipopt (−1 auto, 0 unbounded)
  bool kink_continuation = true;     // the DIAD |θ| kink: lbfgs's corner continuation, Ipopt's ℓ1 split
  int stall_iterations = 200;        // lbfgs: the stall test's window (set by the solver, not a config key)
  bool line_search_restart = true;   // lbfgs: retry a failed line search once (set by the solver, not a config key)
  int target_stages = -1;            // lbfgs: V0, ΔA0, ΔA0′ stepped from the start's values (−1 auto, 0 never)
  Regularise regularise = Regularise::Auto;
  StabilityMode stability = StabilityMode::Auto;
  int stability_modes = 2;     // k lowest eigenvalues
  bool escape_saddles = true;  // step off a certified saddle along its softest mode and minimise again
  bool multilevel = false;  // `rbcshape run`: solve at icosphere level 3 first, then each level up (app/multilevel.h)
  double min_angle_floor = 0;  // lbfgs: stop ("mesh_quality") below this angle, degrees (set by the solver only)
  double dt = 2e-3, mass = 1, damping = 49.14, t_max = 1000;  // verlet (τ, m, m/τ, τ)

  /// History rows every this many iterations (verlet: steps, whose rows would otherwise dominate).
  int record_every() const { return method == Method::Verlet ? 100 : 1; }
};

inline constexpr std::pair<std::string_view, Method> kMethodNames[] = {{"lbfgs", Method::Lbfgs},
                                                                       {"nlopt", Method::Nlopt},
                                                                       {"ipopt", Method::Ipopt},
                                                                       {"verlet", Method::Verlet},
                                                                       {"newton", Method::Newton}};
inline constexpr std::pair<std::string_view, PreconditionerKind> kPreconditionerNames[] = {
    {"auto", PreconditionerKind::Auto},
    {"vertex", PreconditionerKind::Vertex},
    {"hinge", PreconditionerKind::Hinge},
    {"full", PreconditionerKind::Full}};
inline constexpr std::pair<std::string_view, Regularise> kRegulariseNames[] = {
    {"auto", Regularise::Auto}, {"on", Regularise::On}, {"off", Regularise::Off}};
inline constexpr std::pair<std::string_view, StabilityMode> kStabilityNames[] = {
    {"auto", StabilityMode::Auto}, {"on", StabilityMode::On}, {"off", StabilityMode::Off}};

inline std::string_view method_name(Method m) {
  for (const auto& [name, value] : kMethodNames)
    if (value == m) return name;
  return "?";
}

inline std::string_view preconditioner_name(PreconditionerKind k) {
  for (const auto& [name, value] : kPreconditionerNames)
    if (value == k) return name;
  return "?";
}

/// The method called `name`, or none.
inline std::optional<Method> method_named(std::string_view name) {
  for (const auto& [word, value] : kMethodNames)
    if (word == name) return value;
  return std::nullopt;
}

/// Calls the visitor once per configurable option with its config key, documentation, unit,
/// range and a pointer to the member: v.real(key, doc, dim, &Options::x, lo, hi, open_lo),
/// v.integer(key, doc, &Options::n, lo, hi), v.boolean(key, doc, &Options::b),
/// v.choice(key, doc, &Options::e, names).
template <class Visitor>
void describe_options(Visitor& v) {
  using units::Dim;
  constexpr double big = 1e300;
  v.choice("solver.method",
           "minimiser (lbfgs: preconditioned L-BFGS; newton: truncated Newton–CG) or the damped dynamics (verlet)",
           &Options::method, kMethodNames);
  v.real("solver.gtol", "stop when the largest gradient component ‖∇U‖∞ is at most this", Dim::Force, &Options::gtol, 0,
         big, true);
  v.integer("solver.max_evaluations", "give up (not converged) after this many energy evaluations",
            &Options::max_evaluations, 1, 1000000000);
  v.integer("solver.memory", "L-BFGS history length", &Options::memory, 1, 100);
  v.integer("solver.checkpoint_every",
            "iterations (verlet: steps) between checkpoints in the run folder, for run --resume; 0: only the final one",
            &Options::checkpoint_every, 0, 1000000000);
  v.integer("solver.precondition_every", "iterations between preconditioner rebuilds", &Options::precondition_every, 1,
            100000);
  v.real("solver.precondition_move",
         "a due rebuild is skipped until some vertex has moved this many mean edge lengths since the last one "
         "(0: rebuild every precondition_every iterations; -1, auto: 0.1 with the hinge preconditioner, 0 "
         "with the others)",
         Dim::None, &Options::precondition_move, -1, big);
  v.real("solver.sigma", "shift σ of the Gauss–Newton preconditioner (P = GN + σI)", Dim::Stiffness, &Options::sigma, 0,
         big, true);
  v.choice("solver.preconditioner",
           "lbfgs preconditioner: vertex (isotropic K ⊗ I₃ of the Gauss–Newton matrix on the 1-ring; "
           "cheap), hinge (the same with the bending hinges' wing couplings), full, or auto (vertex "
           "below 20 000 vertices, hinge from there)",
           &Options::preconditioner, kPreconditionerNames);
  v.boolean("solver.constrain_delta_a", "ipopt: also hold ΔA = ΔA0 exactly (bilayer couple)",
            &Options::constrain_delta_a);
  v.boolean("solver.ipopt_warm_start",
            "ipopt: first find the penalty equilibrium by lbfgs, then hold A and V exactly (much faster)",
            &Options::ipopt_warm_start);
  v.integer("solver.ipopt_max_iterations",
            "ipopt: give up (not converged) after this many Ipopt iterations (besides solver.max_evaluations)",
            &Options::ipopt_max_iterations, 1, 1000000000);
  v.real("solver.ipopt_memory",
         "ipopt: GiB of address space the process may add while Ipopt runs; past it MUMPS's allocations fail and "
         "the run ends, not converged, saying so (-1, auto: three quarters of the memory available when Ipopt "
         "starts, or what the process's memory cgroup leaves where that is tighter; 0: no bound)",
         Dim::None, &Options::ipopt_memory, -1, big);
  v.boolean("solver.kink_continuation",
            "the exact-|θ| kink of DIAD: lbfgs (and ipopt's warm start), when stopped there, minimises "
            "corner-smoothed twins (w = 1e-3 … 1e-7 rad); ipopt splits |θ| = p + n at every hinge when DIAD pushes ΔA′ "
            "down; both "
            "stop on the subgradient rule (docs/model.md §6)",
            &Options::kink_continuation);
  v.integer("solver.target_stages",
            "lbfgs: reach V0, dA0, dA0_prime through this many intermediate targets (-1: auto, staged only for starts "
            "far from the stress-free reference, <= 15 % in V and 25 % in dA0, dA0_prime per stage; 0: never)",
            &Options::target_stages, -1, 100);
  v.choice("solver.regularise",
           "fluid membranes: between lbfgs cycles, move vertices along the surface (vertex averaging) whenever "
           "the smallest triangle angle falls below 20 degrees (auto: on when neither spring nor local_area is on)",
           &Options::regularise, kRegulariseNames);
  v.choice(
      "solver.stability",
      "the stability certificate: the lowest Hessian eigenvalues at the end state (rigid modes removed), its "
      "verdict minimum | saddle | undecided in summary.json (auto: on for `rbcshape run` and Python, off in sweeps)",
      &Options::stability, kStabilityNames);
  v.integer("solver.stability_modes", "how many of the lowest Hessian eigenvalues the certificate computes",
            &Options::stability_modes, 1, 50);
  v.boolean("solver.escape_saddles",
            "when the certificate finds a saddle: step along its softest mode (both ways, the step by a line search "
            "on the energy), minimise again, keep the lower state; repeat until a minimum (at most 5 times)",
            &Options::escape_saddles);
  v.boolean("solver.multilevel",
            "coarse-to-fine: solve the scene at icosphere level 3 first, prolong each solution to the next level by "
            "midpoint subdivision and solve there, up to mesh.level (generated icosphere meshes only)",
            &Options::multilevel);
  v.real("dynamics.dt", "verlet time step", Dim::Time, &Options::dt, 0, big, true);
  v.real("dynamics.mass", "verlet particle mass", Dim::Mass, &Options::mass, 0, big, true);
  v.real("dynamics.damping", "verlet drag coefficient μ (docs/model.md §7)", Dim::Damping, &Options::damping, 0, big);
  v.real("dynamics.t_max", "verlet: give up after this much time", Dim::Time, &Options::t_max, 0, big, true);
}

}  // namespace rbc::solver
