#pragma once
// Exact second derivatives of the two hard constraints, total area and enclosed volume, for the
// Hessian of Ipopt's Lagrangian (the energy terms give Gauss–Newton blocks; these give λ∇²c).
#include <functional>
#include <span>

#include "mesh/tri_mesh.h"

namespace rbc::geometry {

/// Receives the 3×3 block ∂²Q/∂x_a∂x_b (row-major) for a ≥ b; blocks of one pair arrive once per
/// triangle that holds both vertices and must be summed.
using HessianBlock = std::function<void(int a, int b, const double* block)>;

/// A = Σ_t |n_t|/2, n_t = (x1 − x0) × (x2 − x0).
void total_area_hessian(const mesh::TriMesh& mesh, std::span<const double> x, const HessianBlock& out);
/// V = Σ_t x0 · (x1 × x2) / 6 (outward orientation).
void volume_hessian(const mesh::TriMesh& mesh, std::span<const double> x, const HessianBlock& out);

}  // namespace rbc::geometry
