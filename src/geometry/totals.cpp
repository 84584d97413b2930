#include "geometry/totals.h"

#include <cmath>

#include "geometry/geometry.h"

namespace rbc::geometry {

double total_area(const mesh::TriMesh& mesh, std::span<const double> x) {
  Geometry g(mesh);
  g.update(x, kAreas);
  return g.total_area();
}

double enclosed_volume(const mesh::TriMesh& mesh, std::span<const double> x) {
  Geometry g(mesh);
  g.update(x, kVolume);
  return g.volume();
}

double reduced_volume(double area, double volume) {
  const double R0 = std::sqrt(area / (4 * M_PI));
  return volume / (4.0 / 3.0 * M_PI * R0 * R0 * R0);
}

}  // namespace rbc::geometry
