#include "geometry/point_triangle.h"

namespace rbc::geometry {
namespace {

double dot(const double* u, const double* v) {
  return u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
}

Nearest at(const double* a, const double* b, const double* c, double wa, double wb, double wc) {
  Nearest n{{}, {wa, wb, wc}};
  for (int k = 0; k < 3; ++k) n.q[k] = wa * a[k] + wb * b[k] + wc * c[k];
  return n;
}

}  // namespace

Nearest nearest_point(const double* p, const double* a, const double* b, const double* c) {
  double ab[3], ac[3], ap[3], bp[3], cp[3];
  for (int k = 0; k < 3; ++k)
    ab[k] = b[k] - a[k], ac[k] = c[k] - a[k], ap[k] = p[k] - a[k], bp[k] = p[k] - b[k], cp[k] = p[k] - c[k];
  // Projections of p's offsets from each corner on the two edges out of a.
  const double d1 = dot(ab, ap), d2 = dot(ac, ap), d3 = dot(ab, bp), d4 = dot(ac, bp), d5 = dot(ab, cp),
               d6 = dot(ac, cp);
  if (d1 <= 0 && d2 <= 0) return at(a, b, c, 1, 0, 0);
  if (d3 >= 0 && d4 <= d3) return at(a, b, c, 0, 1, 0);
  if (d6 >= 0 && d5 <= d6) return at(a, b, c, 0, 0, 1);
  // Signed areas (times the triangle's) of the sub-triangles opposite c, b, a.
  const double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double t = d1 / (d1 - d3);
    return at(a, b, c, 1 - t, t, 0);
  }
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double t = d2 / (d2 - d6);
    return at(a, b, c, 1 - t, 0, t);
  }
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return at(a, b, c, 0, 1 - t, t);
  }
  const double s = 1 / (va + vb + vc);
  return at(a, b, c, va * s, vb * s, vc * s);
}

}  // namespace rbc::geometry
