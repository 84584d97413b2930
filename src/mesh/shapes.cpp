#include "mesh/shapes.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

#include "geometry/totals.h"

namespace rbc::mesh {

Surface unit_icosphere(int level) {
  if (level < 0 || level > 8) throw std::invalid_argument("icosphere level must be in 0..8");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<double> x = {-1, t,  0,  1, t, 0,  -1, -t, 0,  1, -t, 0, 0,  -1, t,  0,  1, t,
                           0,  -1, -t, 0, 1, -t, t,  0,  -1, t, 0,  1, -t, 0,  -1, -t, 0, 1};
  std::vector<Face> faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                             {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  auto normalise = [&x](int v) {
    double* p = &x[3 * v];
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (int k = 0; k < 3; ++k) p[k] /= r;
  };
  for (int v = 0; v < 12; ++v) normalise(v);
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      const int v = static_cast<int>(x.size() / 3);
      for (int k = 0; k < 3; ++k) x.push_back(0.5 * (x[3 * a + k] + x[3 * b + k]));
      normalise(v);
      midpoint.emplace(key, v);
      return v;
    };
    std::vector<Face> next;
    next.reserve(faces.size() * 4);
    for (const Face& f : faces) {
      int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    faces.swap(next);
  }
  const int nv = static_cast<int>(x.size() / 3);
  return {TriMesh(nv, std::move(faces), "icosphere"), std::move(x)};
}

Surface ellipsoid(int level, double a, double b, double c) {
  Surface s = unit_icosphere(level);
  for (std::size_t i = 0; i < s.x.size(); i += 3) {
    s.x[i] *= a;
    s.x[i + 1] *= b;
    s.x[i + 2] *= c;
  }
  return s;
}

Spheroid oblate_spheroid(double area, double reduced_volume) {
  if (!(reduced_volume > 0 && reduced_volume <= 1)) throw std::invalid_argument("reduced volume must be in (0, 1]");
  // For semi-axes (1, 1, k) with k = c/a ≤ 1: A = 2π(1 + k²/e · atanh e), e² = 1 − k², V = 4πk/3.
  auto unit_area = [](double k) {
    const double e = std::sqrt(1 - k * k);
    return e < 1e-8 ? 4 * M_PI : 2 * M_PI * (1 + k * k / e * std::atanh(e));
  };
  auto reduced = [&](double k) {
    const double A = unit_area(k), R0 = std::sqrt(A / (4 * M_PI));
    return k / (R0 * R0 * R0);
  };
  double lo = 1e-6, hi = 1.0;  // v(k) increases with k
  for (int it = 0; it < 200; ++it) {
    const double m = 0.5 * (lo + hi);
    (reduced(m) < reduced_volume ? lo : hi) = m;
  }
  const double k = 0.5 * (lo + hi), a = std::sqrt(area / unit_area(k));
  return {a, k * a};
}

void rescale_to_area(const TriMesh& mesh, std::vector<double>& x, double area) {
  const double s = std::sqrt(area / geometry::total_area(mesh, x));
  for (double& v : x) v *= s;
}

Surface stress_free_spheroid(int level, double area, double reduced_volume) {
  const Spheroid sp = oblate_spheroid(area, reduced_volume);
  Surface s = ellipsoid(level, sp.a, sp.a, sp.c);
  rescale_to_area(s.mesh, s.x, area);
  return s;
}

void perturb(std::vector<double>& x, double amplitude, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (double& v : x) v += u(rng);
}

Surface generate(Shape shape, const ShapeParams& p) {
  switch (shape) {
    case Shape::Sphere:
      return ellipsoid(p.level, p.radius, p.radius, p.radius);
    case Shape::Ellipsoid:
      return ellipsoid(p.level, p.axes[0], p.axes[1], p.axes[2]);
    case Shape::Sfs:
      break;
  }
  return stress_free_spheroid(p.level, p.area, p.reduced_volume);
}

}  // namespace rbc::mesh
