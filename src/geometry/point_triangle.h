#pragma once
// The point of a triangle nearest to a point, with its barycentric weights: what the contact term
// (energy/contact.h) measures a vertex's distance to a face of another part of the membrane by.

namespace rbc::geometry {

struct Nearest {
  double q[3];     // the nearest point of the triangle
  double beta[3];  // q = Σ beta_i x_i, beta_i ≥ 0, Σ beta_i = 1
};

/// The nearest point to p of the triangle (a, b, c), found by the Voronoi region of p (the three
/// corners, the three edges or the inside). With d = |p − q|: ∂d/∂p = (p − q)/d and
/// ∂d/∂x_i = −beta_i (p − q)/d, in every region (q is where the distance is smallest).
Nearest nearest_point(const double* p, const double* a, const double* b, const double* c);

}  // namespace rbc::geometry
