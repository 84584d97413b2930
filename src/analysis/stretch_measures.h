#pragma once
// What the optical-tweezers experiment measures of a stretched cell (docs/model.md §12): its
// extent along the load axis and its largest extent across it.
#include <array>
#include <span>

namespace rbc::analysis {

struct StretchDiameters {
  double axial;       // D_A: max − min of x·ê over the vertices (µm)
  double transverse;  // D_T: the largest width of the shape projected onto the plane ⊥ ê (µm)
};

/// D_A and D_T of shape x (3·#V) for the unit axis ê. D_T is the maximum over 720 directions in
/// the plane, so it is at most 2.4e-6·D_T below the exact width.
StretchDiameters stretch_diameters(std::span<const double> x, const std::array<double, 3>& axis);

}  // namespace rbc::analysis
