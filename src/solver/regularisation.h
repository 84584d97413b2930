#pragma once
// Mesh regularisation for fluid membranes. Without springs or a local-area term nothing in the
// energy holds a vertex at its place on the surface, and a minimiser drifts vertices sideways
// until triangles collapse (docs/model.md §13). So lbfgs runs in cycles, as Surface Evolver's
// users run `g; u; V`: a cycle stops when the smallest triangle angle falls below kMinAngle; the
// edges are then flipped to the Delaunay criterion (mesh/equiangulation.h) and the vertices
// averaged along the surface (mesh/tangential_relaxation.h), which change the shape at second
// order only; and a fresh lbfgs (new model on the new connectivity, new curvature memory, new
// preconditioner) goes on. Every cycle holds the rigid motions as its frame makes them
// (Problem::hold_rigid_modes), and a cycle that converged after moving is checked on a frame taken
// where it ended. A run converges only on an iterate that meets the gradient rule in its own
// normals with every angle at or above kMinAngle. Ipopt then starts from that equilibrium (A, V
// held hard, the rigid modes as linear constraints).
#include "solver/solver.h"

namespace rbc::solver {

/// Smallest triangle angle an lbfgs cycle may reach before the mesh is regularised (degrees).
inline constexpr double kMinAngle = 20;

/// Whether the regulariser runs for this model under these options (Regularise::Auto: when
/// neither spring nor local area is on). lbfgs and ipopt use it; nlopt and verlet never do.
bool regularise(const energy::Model& model, const Options& o);

/// Solves a fluid membrane by lbfgs cycles (and ipopt after them when o.method is Ipopt). The
/// result's x lives on r.faces, the final connectivity, when that differs from the model's.
Result solve_regularised(const energy::Model& model, const std::vector<double>& x0, const Options& o,
                         const Hooks& hooks);

}  // namespace rbc::solver
