#pragma once
// Totals of a closed surface at given coordinates: area, enclosed volume, reduced volume.
#include <span>

#include "mesh/tri_mesh.h"

namespace rbc::geometry {

double total_area(const mesh::TriMesh& mesh, std::span<const double> x);
double enclosed_volume(const mesh::TriMesh& mesh, std::span<const double> x);
/// v = V / (4π R0³/3), R0 = √(A/4π).
double reduced_volume(double area, double volume);

}  // namespace rbc::geometry
