#include "analysis/shape_measures.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

namespace rbc::analysis {

using geometry::Geometry;
using geometry::reduced_volume;

namespace {

// Eq. 31 applied to three eigenvalues.
double deformation_index(const Eigen::Vector3d& I) {
  const double s = I.sum();
  return (std::pow(I[0] - I[1], 2) + std::pow(I[1] - I[2], 2) + std::pow(I[2] - I[0], 2)) / (2 * s * s);
}

struct Frame {
  Eigen::Vector3d centre, u, v, axis;
};

// The outermost crossings (bottom, top) of the line along the axis through (a, b) of the (u, v)
// plane with the surface; {NaN, NaN} if it crosses fewer than twice.
std::pair<double, double> crossings_at(const mesh::TriMesh& mesh, const std::vector<Eigen::Vector3d>& local, double a,
                                       double b) {
  double zmin = INFINITY, zmax = -INFINITY;
  int hits = 0;
  for (const mesh::Face& f : mesh.faces()) {
    const Eigen::Vector3d &p = local[f[0]], &q = local[f[1]], &r = local[f[2]];
    const double d = (q.x() - p.x()) * (r.y() - p.y()) - (r.x() - p.x()) * (q.y() - p.y());
    if (std::abs(d) < 1e-300) continue;
    const double s = ((a - p.x()) * (r.y() - p.y()) - (r.x() - p.x()) * (b - p.y())) / d;
    const double t = ((q.x() - p.x()) * (b - p.y()) - (a - p.x()) * (q.y() - p.y())) / d;
    if (s < 0 || t < 0 || s + t > 1) continue;
    const double z = p.z() + s * (q.z() - p.z()) + t * (r.z() - p.z());
    zmin = std::min(zmin, z);
    zmax = std::max(zmax, z);
    ++hits;
  }
  if (hits < 2) return {NAN, NAN};
  return {zmin, zmax};
}

// Largest distance from a point of `pts` mirrored through z = 0 to the nearest point of `pts`
// (a uniform grid keeps it near-linear in #V).
double mirror_distance(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d lo = pts[0], hi = pts[0];
  for (const auto& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double cell = std::max((hi - lo).maxCoeff() / std::cbrt(static_cast<double>(pts.size())), 1e-12);
  auto key = [&](const Eigen::Vector3d& p, int k) { return static_cast<long>(std::floor((p[k] - lo[k]) / cell)); };
  std::map<std::array<long, 3>, std::vector<int>> grid;
  for (int i = 0; i < static_cast<int>(pts.size()); ++i)
    grid[{key(pts[i], 0), key(pts[i], 1), key(pts[i], 2)}].push_back(i);
  double worst = 0;
  for (const auto& p : pts) {
    const Eigen::Vector3d q(p.x(), p.y(), -p.z());
    double best = INFINITY;
    for (int r = 1; best == INFINITY || r <= 2; ++r) {  // widen until something is found, then one ring more
      for (long i = -r; i <= r; ++i)
        for (long j = -r; j <= r; ++j)
          for (long k = -r; k <= r; ++k) {
            auto it = grid.find({key(q, 0) + i, key(q, 1) + j, key(q, 2) + k});
            if (it == grid.end()) continue;
            for (int v : it->second) best = std::min(best, (pts[v] - q).norm());
          }
      if (r > 64) break;
    }
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace

namespace {

// Centroid c and gyration tensor G = (1/#V) Σ (x_i − c)(x_i − c)ᵀ of the vertices.
std::pair<Eigen::Vector3d, Eigen::Matrix3d> gyration(std::span<const double> x) {
  const int nv = static_cast<int>(x.size() / 3);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i = 0; i < nv; ++i) c += Eigen::Vector3d(x[3 * i], x[3 * i + 1], x[3 * i + 2]) / nv;
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
  for (int i = 0; i < nv; ++i) {
    const Eigen::Vector3d r = Eigen::Vector3d(x[3 * i], x[3 * i + 1], x[3 * i + 2]) - c;
    G += r * r.transpose() / nv;
  }
  return {c, G};
}

}  // namespace

double asphericity(std::span<const double> x) {
  const Eigen::Matrix3d G = gyration(x).second;
  return deformation_index(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(G, Eigen::EigenvaluesOnly).eigenvalues());
}

ShapeMeasures measure_shape(const Geometry& g, double D0, double diad_smoothing) {
  const mesh::TriMesh& mesh = g.mesh();
  ShapeMeasures m{};
  m.area = g.total_area();
  m.volume = g.volume();
  m.reduced_volume = reduced_volume(m.area, m.volume);
  m.delta_a = g.delta_a(D0);
  m.delta_a_prime = g.delta_a_prime(D0, diad_smoothing);
  for (int j = 0; j < mesh.num_edges(); ++j) {
    m.mean_length += g.length(j);
    m.mean_curvature += g.angle(j) * g.length(j) / g.edge_area(j);
  }
  m.mean_length /= mesh.num_edges();
  m.mean_curvature /= mesh.num_edges();
  m.mean_area = m.area / mesh.num_faces();

  const int nv = mesh.num_vertices();
  const auto x = g.x();
  const auto [c, G] = gyration(x);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(G);  // ascending eigenvalues
  const Eigen::Vector3d lambda = eig.eigenvalues();
  m.asphericity_gyration = deformation_index(lambda);
  m.asphericity_inertia = deformation_index(Eigen::Vector3d::Constant(lambda.sum()) - lambda);

  // Disc frame: the axis is the principal direction of least spread.
  const Eigen::Vector3d axis = eig.eigenvectors().col(0), u = eig.eigenvectors().col(1), v = eig.eigenvectors().col(2);
  std::vector<Eigen::Vector3d> local(nv);
  double rmax = 0;
  for (int i = 0; i < nv; ++i) {
    const Eigen::Vector3d r = Eigen::Vector3d(x[3 * i], x[3 * i + 1], x[3 * i + 2]) - c;
    local[i] = {r.dot(u), r.dot(v), r.dot(axis)};
    rmax = std::max(rmax, std::hypot(local[i].x(), local[i].y()));
  }
  m.diameter = 2 * rmax;
  // Thickness profile t(ρ), averaged over 8 azimuths; h_max its maximum, h_min its minimum inside
  // the radius of that maximum (the dimple; for a convex shape the centre).
  constexpr int kRadii = 48, kAzimuths = 8;
  std::vector<double> profile(kRadii, -1.0), top(kRadii, NAN), bottom(kRadii, NAN);
  for (int k = 0; k < kRadii; ++k) {
    const double rho = 0.98 * rmax * k / (kRadii - 1);
    double sum = 0, zt = 0, zb = 0;
    int count = 0;
    for (int a = 0; a < (k == 0 ? 1 : kAzimuths); ++a) {
      const double phi = 2 * M_PI * a / kAzimuths;
      const auto [z0, z1] = crossings_at(mesh, local, rho * std::cos(phi), rho * std::sin(phi));
      if (std::isfinite(z0)) sum += z1 - z0, zt += z1, zb += z0, ++count;
    }
    if (count) profile[k] = sum / count, top[k] = zt / count, bottom[k] = zb / count;
  }
  double top_max = -INFINITY, bottom_min = INFINITY;
  for (int k = 0; k < kRadii; ++k)
    if (std::isfinite(top[k])) top_max = std::max(top_max, top[k]), bottom_min = std::min(bottom_min, bottom[k]);
  m.dimple_top = std::isfinite(top[0]) ? top_max - top[0] : 0;
  m.dimple_bottom = std::isfinite(bottom[0]) ? bottom[0] - bottom_min : 0;
  // Mirror through the mid-plane of the axis extent.
  double zlo = INFINITY, zhi = -INFINITY;
  for (const auto& p : local) zlo = std::min(zlo, p.z()), zhi = std::max(zhi, p.z());
  std::vector<Eigen::Vector3d> centred = local;
  for (auto& p : centred) p.z() -= 0.5 * (zlo + zhi);
  m.mirror_asymmetry = mirror_distance(centred) / m.diameter;
  const int kmax = static_cast<int>(std::max_element(profile.begin(), profile.end()) - profile.begin());
  m.h_max = profile[kmax];
  m.h_min = m.h_max;
  for (int k = 0; k <= kmax; ++k)
    if (profile[k] >= 0) m.h_min = std::min(m.h_min, profile[k]);
  return m;
}

}  // namespace rbc::analysis
