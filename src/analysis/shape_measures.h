#pragma once
// Whole-shape measures and diagnostics (docs/model.md §3, §9): the numbers a user compares with the
// paper (A, V, v, ΔA, ΔA′, l̄, ā, m̄, asphericity, diameter, thicknesses).
#include <span>

#include "geometry/geometry.h"
#include "geometry/totals.h"

namespace rbc::analysis {

using geometry::Geometry;

struct ShapeMeasures {
  double area, volume, reduced_volume;
  double delta_a, delta_a_prime;                     // µm²
  double mean_length, mean_area, mean_curvature;     // l̄, ā, m̄ (m_j = θ_j l_j / a_j^s)
  double asphericity_gyration, asphericity_inertia;  // Eq. 31 with gyration / inertia eigenvalues
  double diameter;                                   // 2 × largest distance from the short principal axis
  double h_min, h_max;               // thickness along that axis: dimple (minimum inside the rim) and rim maximum
  double dimple_top, dimple_bottom;  // depth of the centre below the rim on each face (> 0: concave)
  double mirror_asymmetry;  // max distance of the shape mirrored through its mid-plane to the shape, / diameter
};

/// Eq. 31 with the eigenvalues of the vertex gyration tensor (0 for a sphere); O(#V).
double asphericity(std::span<const double> x);

/// All measures at the geometry's current coordinates (geometry must be updated with angles).
ShapeMeasures measure_shape(const Geometry& g, double D0, double diad_smoothing);

}  // namespace rbc::analysis
