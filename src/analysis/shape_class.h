#pragma once
// Which red-cell shape class a closed mesh is: stomatocyte (a cup: one concave region), discocyte
// (biconcave: two concave regions facing opposite ways), echinocyte (crenated: separated regions
// of high positive curvature), with the subclass S I–IV / D / E I–IV. Every criterion is a
// measurable number stored beside the verdict, so a reader can check or redo the call.
//
// Curvatures are made dimensionless with R = √(A/4π) (a sphere has h = H·R = 1), so the same
// thresholds serve any cell size and any mesh resolution that resolves the shape.
#include <span>
#include <string>

#include "mesh/tri_mesh.h"

namespace rbc::analysis {

struct ShapeClass {
  std::string family;    // stomatocyte | discocyte | echinocyte | spherocyte | other
  std::string subclass;  // S I … S IV, D, E I … E IV, sphere, or what "other" is
  int spicules = 0;      // regions of smoothed h > kSpiculeRegion that reach h > kSpiculePeak, small and compact
  // Medians over the spicules whose feet are their own (shape_class.cpp says how), µm; NaN if none.
  double spicule_height = 0, spicule_base_width = 0;
  int spicules_measured = 0;
  int concave_regions = 0;        // regions of smoothed h < kConcave covering ≥ kConcaveArea of the area
  bool opposite_dimples = false;  // the two largest concave regions face opposite ways
  double cup_depth = 0;           // deepest concave point below the rim, / height along the cup axis (0 if no cup)
  double cup_opening = 0;         // widest concave point from the axis, / widest point of the cell
  double crenation = 0;           // (max − min)/mean outline radius, 24 sectors, orders 1–2 removed
  double asphericity = 0;         // Eq. 31 (gyration), 0 for a sphere
  double reduced_volume = 0;
  double h_max = 0, h_min = 0;  // extreme dimensionless vertex mean curvatures (before smoothing)
  double roughness = 0;         // median |r − ⟨r⟩|, r = h − ⟨h⟩ (1-ring averages): vertex-scale crumpling
};

/// The thresholds (documented in README, "Shape classes").
inline constexpr double kSpiculeRegion = 3.5, kSpiculePeak = 5.0, kSpiculeMaxArea = 0.05, kSpiculeMaxExtent = 0.5;
inline constexpr double kConcave = -0.2, kConcaveArea = 0.02;
inline constexpr double kCrenated = 0.08, kRough = 0.5;
inline constexpr double kCrease = -6, kPlate = 0.10, kPlateCorners = 0.3;
inline constexpr double kShallowCup = 0.5, kDeepCup = 0.85, kFlatCup = 0.08, kRoundCup = 0.035;
inline constexpr int kSmoothing = 2;

ShapeClass classify_shape(const mesh::TriMesh& mesh, std::span<const double> x);

/// "S II", "D", "E IV": the subclass alone; "stomatocyte (S II)" for people.
std::string describe(const ShapeClass& c);

}  // namespace rbc::analysis
