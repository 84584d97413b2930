#include "analysis/shape_measures.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "util/bins.h"

namespace rbc::analysis {

using geometry::Geometry;
using geometry::reduced_volume;

namespace {

// Eq. 31 applied to three eigenvalues.
double deformation_index(const Eigen::Vector3d& I) {
  const double s = I.sum();
  return (std::pow(I[0] - I[1], 2) + std::pow(I[1] - I[2], 2) + std::pow(I[2] - I[0], 2)) / (2 * s * s);
}

// The lines along the disc axis on which the thickness profile is read, against the surface.
// The faces are binned by the box of their projection onto the (u, v) plane, so that a line tests
// only the faces of the cell it passes through: a scan of every face for each of the profile's
// 377 lines took ~0.2 s at 40 962 vertices. Each box is widened by a hair before binning, so a
// line that the test below lets through a face's edge by rounding still finds the face in its
// cell: the crossings are those of the full scan, bit for bit.
class ProfileLines {
 public:
  ProfileLines(const mesh::TriMesh& mesh, const std::vector<Eigen::Vector3d>& local) : mesh_(mesh), local_(local) {
    for (const auto& p : local) lo_ = lo_.cwiseMin(p.head<2>()), hi_ = hi_.cwiseMax(p.head<2>());
    side_ = std::max(1, static_cast<int>(std::sqrt(mesh.num_faces() / 2.0)));
    width_ = ((hi_ - lo_) / side_).cwiseMax(1e-300);
    const double pad = 1e-9 * (hi_ - lo_).maxCoeff();
    std::vector<std::array<int, 4>> span(mesh.num_faces());  // i0, i1, j0, j1 of each face
    for (int t = 0; t < mesh.num_faces(); ++t) {
      Eigen::Vector2d b0 = local[mesh.faces()[t][0]].head<2>(), b1 = b0;
      for (int v : mesh.faces()[t]) b0 = b0.cwiseMin(local[v].head<2>()), b1 = b1.cwiseMax(local[v].head<2>());
      const auto [i0, j0] = cell((b0.array() - pad).matrix());
      const auto [i1, j1] = cell((b1.array() + pad).matrix());
      span[t] = {i0, i1, j0, j1};
    }
    faces_ = Bins(static_cast<long>(side_) * side_, mesh.num_faces(), [&](int t, auto add) {
      for (int i = span[t][0]; i <= span[t][1]; ++i)
        for (int j = span[t][2]; j <= span[t][3]; ++j) add(i * side_ + j);
    });
  }

  // The outermost crossings (bottom, top) of the line along the axis through (a, b) of the (u, v)
  // plane with the surface; {NaN, NaN} if it crosses fewer than twice.
  std::pair<double, double> crossings_at(double a, double b) const {
    double zmin = INFINITY, zmax = -INFINITY;
    int hits = 0;
    const auto [i, j] = cell(Eigen::Vector2d(a, b));
    for (int k = faces_.begin[i * side_ + j]; k < faces_.begin[i * side_ + j + 1]; ++k) {
      const mesh::Face& f = mesh_.faces()[faces_.items[k]];
      const Eigen::Vector3d &p = local_[f[0]], &q = local_[f[1]], &r = local_[f[2]];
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

 private:
  std::pair<int, int> cell(const Eigen::Vector2d& p) const {
    auto index = [this](double v, int k) {
      return std::clamp(static_cast<int>(std::floor((v - lo_[k]) / width_[k])), 0, side_ - 1);
    };
    return {index(p.x(), 0), index(p.y(), 1)};
  }
  const mesh::TriMesh& mesh_;
  const std::vector<Eigen::Vector3d>& local_;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Constant(INFINITY), hi_ = Eigen::Vector2d::Constant(-INFINITY), width_;
  int side_ = 1;
  Bins faces_;  // by cell
};

// Largest distance from a point of `pts` mirrored through z = 0 to the nearest point of `pts`.
// The points are binned in a uniform grid of ~#V cells (a dense array: looking the cells up in a
// std::map took ~0.3 s at 40 962 vertices); a mirrored point's nearest is sought in the 5×5×5
// cells around its own, widened ring by ring while none is found.
double mirror_distance(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d lo = pts[0], hi = pts[0];
  for (const auto& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double cell = std::max((hi - lo).maxCoeff() / std::cbrt(static_cast<double>(pts.size())), 1e-12);
  auto key = [&](const Eigen::Vector3d& p, int k) { return static_cast<long>(std::floor((p[k] - lo[k]) / cell)); };
  const std::array<long, 3> dim = {key(hi, 0) + 1, key(hi, 1) + 1, key(hi, 2) + 1};
  auto flat = [&dim](long i, long j, long k) {
    return i < 0 || j < 0 || k < 0 || i >= dim[0] || j >= dim[1] || k >= dim[2] ? -1 : (i * dim[1] + j) * dim[2] + k;
  };
  const Bins grid(dim[0] * dim[1] * dim[2], static_cast<int>(pts.size()),
                  [&](int i, auto add) { add(flat(key(pts[i], 0), key(pts[i], 1), key(pts[i], 2))); });
  double worst = 0;
  for (const auto& p : pts) {
    const Eigen::Vector3d q(p.x(), p.y(), -p.z());
    const long qi = key(q, 0), qj = key(q, 1), qk = key(q, 2);
    double best = INFINITY;
    auto scan = [&](long r) {
      for (long i = -r; i <= r; ++i)
        for (long j = -r; j <= r; ++j)
          for (long k = -r; k <= r; ++k) {
            const long c = flat(qi + i, qj + j, qk + k);
            if (c < 0) continue;
            for (int n = grid.begin[c]; n < grid.begin[c + 1]; ++n)
              best = std::min(best, (pts[grid.items[n]] - q).norm());
          }
    };
    scan(2);
    for (long r = 3; best == INFINITY && r <= 65; ++r) scan(r);
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace

namespace {

// Centroid c and gyration tensor G = (1/#V) Σ (x_i − c)(x_i − c)ᵀ of the vertices.
std::pair<Eigen::Vector3d, Eigen::Matrix3d> gyration(std::span<const double> x) {
  // Sums first, one scaling at the end: the monitor takes this at every iteration.
  const int nv = static_cast<int>(x.size() / 3);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i = 0; i < nv; ++i) c += Eigen::Vector3d(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
  c /= nv;
  double s[6] = {0, 0, 0, 0, 0, 0};  // xx, yy, zz, xy, xz, yz
  for (int i = 0; i < nv; ++i) {
    const double r0 = x[3 * i] - c[0], r1 = x[3 * i + 1] - c[1], r2 = x[3 * i + 2] - c[2];
    s[0] += r0 * r0, s[1] += r1 * r1, s[2] += r2 * r2, s[3] += r0 * r1, s[4] += r0 * r2, s[5] += r1 * r2;
  }
  Eigen::Matrix3d G;
  G << s[0], s[3], s[4], s[3], s[1], s[5], s[4], s[5], s[2];
  return {c, G / nv};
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
  for (int j = 0; j < mesh.num_edges(); ++j) m.mean_curvature += g.angle(j) * g.length(j) / g.edge_area(j);
  m.mean_length = g.mean_length();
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
  const ProfileLines lines(mesh, local);
  std::vector<double> profile(kRadii, -1.0), top(kRadii, NAN), bottom(kRadii, NAN);
  for (int k = 0; k < kRadii; ++k) {
    const double rho = 0.98 * rmax * k / (kRadii - 1);
    double sum = 0, zt = 0, zb = 0;
    int count = 0;
    for (int a = 0; a < (k == 0 ? 1 : kAzimuths); ++a) {
      const double phi = 2 * M_PI * a / kAzimuths;
      const auto [z0, z1] = lines.crossings_at(rho * std::cos(phi), rho * std::sin(phi));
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
