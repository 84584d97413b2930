#include "geometry/segment_segment.h"

#include <algorithm>

namespace rbc::geometry {
namespace {

double dot(const double* u, const double* v) {
  return u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
}

double unit_interval(double x) {
  return std::clamp(x, 0.0, 1.0);
}

}  // namespace

SegmentNearest nearest_points(const double* p0, const double* p1, const double* q0, const double* q1) {
  double dp[3], dq[3], r[3];
  for (int k = 0; k < 3; ++k) dp[k] = p1[k] - p0[k], dq[k] = q1[k] - q0[k], r[k] = p0[k] - q0[k];
  const double a = dot(dp, dp), e = dot(dq, dq), b = dot(dp, dq), c = dot(dp, r), f = dot(dq, r);
  // A mesh edge has a positive length, so a, e > 0. The nearest point of the first line to the
  // second, clamped to the segment; then the second segment's point nearest to it, and, if that
  // had to be clamped, the first's nearest to the clamped point (the minimum of a convex quadratic
  // over the square [0, 1]²). For parallel segments (a e = b²) any s will do: take 0.
  const double det = a * e - b * b;
  double s = det > 1e-14 * a * e ? unit_interval((b * f - c * e) / det) : 0.0;
  double t = (b * s + f) / e;
  if (t < 0)
    t = 0, s = unit_interval(-c / a);
  else if (t > 1)
    t = 1, s = unit_interval((b - c) / a);
  return {s, t};
}

}  // namespace rbc::geometry
