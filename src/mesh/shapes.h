#pragma once
// Procedural meshes (no CGAL): the icosphere and its maps onto spheres, ellipsoids and the
// stress-free oblate spheroid (SFS) of docs/model.md §2.
#include <array>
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
/// exactly A (docs/model.md §2: factor 1.000598 at level 4).
Surface stress_free_spheroid(int level, double area, double reduced_volume);

/// The procedural shapes, and their parameters (the defaults: the SFS of A = 140 µm², v = 0.94, the
/// sphere of that area, and the continuum spheroid's semi-axes).
enum class Shape { Sfs, Sphere, Ellipsoid };
struct ShapeParams {
  int level = 4;                                             // icosphere subdivisions (1..7): 42 … 163842 vertices
  double area = 140;                                         // sfs: mesh area
  double reduced_volume = 0.94;                              // sfs: reduced volume of the continuum spheroid
  double radius = 3.3377906;                                 // sphere
  std::array<double, 3> axes{3.822692, 3.822692, 2.392029};  // ellipsoid semi-axes
};
Surface generate(Shape shape, const ShapeParams& p);

/// Scales x about the origin so that the mesh area equals `area`.
void rescale_to_area(const TriMesh& mesh, std::vector<double>& x, double area);

/// Adds independent uniform noise in [−amplitude, amplitude] to every coordinate (fixed seed).
void perturb(std::vector<double>& x, double amplitude, std::uint64_t seed);

}  // namespace rbc::mesh
