#pragma once
// The nearest points of two segments, by their parameters: what the contact term measures the
// distance between two edges of different parts of the membrane by (energy/contact.h). Two
// triangles can only start to cross where a vertex meets a face or an edge meets an edge, so the
// term needs both distances.

namespace rbc::geometry {

struct SegmentNearest {
  double s, t;  // the nearest points p0 + s (p1 − p0) and q0 + t (q1 − q0), s, t ∈ [0, 1]
};

/// The parameters of the nearest points of the segments p0p1 and q0q1. With d the distance and u
/// the unit vector from the second point to the first: ∂d/∂p0 = (1 − s) u, ∂d/∂p1 = s u,
/// ∂d/∂q0 = −(1 − t) u, ∂d/∂q1 = −t u, wherever the nearest points are unique (for parallel
/// segments one pair of them is chosen; the distance is the same for all).
SegmentNearest nearest_points(const double* p0, const double* p1, const double* q0, const double* q1);

}  // namespace rbc::geometry
