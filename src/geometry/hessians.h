#pragma once
// Second derivatives of the primitive quantities: of the two hard constraints, total area and
// enclosed volume, for the Hessian of Ipopt's Lagrangian (λ∇²c), and the curvature part of the
// chain rule, Σ ∂U/∂q ∇²q over the primitives q = l, θ, a, V, for a term's exact Hessian.
#include <functional>
#include <span>

#include "geometry/geometry.h"
#include "mesh/tri_mesh.h"

namespace rbc::geometry {

/// Receives the 3×3 block ∂²Q/∂x_a∂x_b (row-major) for a ≥ b; blocks of one pair arrive once per
/// triangle that holds both vertices and must be summed.
using HessianBlock = std::function<void(int a, int b, const double* block)>;

/// A = Σ_t |n_t|/2, n_t = (x1 − x0) × (x2 − x0).
void total_area_hessian(const mesh::TriMesh& mesh, std::span<const double> x, const HessianBlock& out);
/// V = Σ_t x0 · (x1 × x2) / 6 (outward orientation).
void volume_hessian(const mesh::TriMesh& mesh, std::span<const double> x, const HessianBlock& out);

/// Σ_j (dl_j ∇²l_j + dθ_j ∇²θ_j) + Σ_t da_t ∇²a_t + dV ∇²V at the geometry's coordinates (which
/// must be current for lengths and areas). ∇²l, ∇²a, ∇²V are exact; ∇²θ is central differences
/// of the exact hinge gradient (hessians.cpp).
void adjoint_hessian(const Geometry& g, const Adjoint& adj, const HessianBlock& out);

}  // namespace rbc::geometry
