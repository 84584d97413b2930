#pragma once
// Procedural meshes (no CGAL): the icosphere and its maps onto spheres, ellipsoids and the
// stress-free oblate spheroid (SFS) of MODEL §2.
#include <cstdint>
#include <vector>

#include "mesh/tri_mesh.h"

namespace rbc::mesh {

/// A mesh with coordinates: connectivity plus the flat 3·#V position array.
struct Surface {
  TriMesh mesh;
  std::vector<double> x;
};

/// Icosahedron subdivided `level` times (edge midpoints pushed to the unit sphere):
/// 10·4^level + 2 vertices, outward-oriented. level in 0..8.
Surface unit_icosphere(int level);

/// Maps the unit icosphere to the ellipsoid with semi-axes (a, b, c) along x, y, z.
Surface ellipsoid(int level, double a, double b, double c);

/// Semi-axes (a = b ≥ c) of the continuum oblate spheroid with area A and reduced volume v
/// = V / (4π R0³/3), R0 = √(A/4π); v in (0, 1].
struct Spheroid {
  double a, c;
};
Spheroid oblate_spheroid(double area, double reduced_volume);

/// The SFS: the oblate spheroid of (A, v), then uniformly rescaled so that the *mesh* area is
/// exactly A (MODEL §2: factor 1.000598 at level 4).
Surface stress_free_spheroid(int level, double area, double reduced_volume);

/// Scales x about the origin so that the mesh area equals `area`.
void rescale_to_area(const TriMesh& mesh, std::vector<double>& x, double area);

/// Adds independent uniform noise in [−amplitude, amplitude] to every coordinate (fixed seed).
void perturb(std::vector<double>& x, double amplitude, std::uint64_t seed);

}  // namespace rbc::mesh
