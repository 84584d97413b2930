#pragma once
// The contact patches of a stretching load (docs/model.md §12): the vertices where the two beads of
// an optical-tweezers experiment hold the cell, at opposite ends of the shape along the load axis.
#include <array>
#include <span>
#include <vector>

namespace rbc::energy {

struct ContactPatches {
  std::vector<int> plus, minus;  // vertex indices at the + and − ends, ascending
};

/// The patches of shape x (3·#V) along the unit axis: the round(fraction·#V) vertices furthest
/// out at each end, or, when diameter > 0, every vertex within diameter/2 of each end's extreme
/// vertex. Throws InputError naming the load.* key if the patches are empty or overlap.
ContactPatches contact_patches(std::span<const double> x, const std::array<double, 3>& axis, double fraction,
                               double diameter);

}  // namespace rbc::energy
