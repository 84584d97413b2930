#include "energy/contact.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "geometry/point_triangle.h"

namespace rbc::energy {
namespace {

// φ(s) = (1 − s)³/s = 1/s − 3 + 3s − s², φ′ = −1/s² + 3 − 2s, φ″ = 2/s³ − 2 (s < 1).
double phi(double s) {
  return std::pow(1 - s, 3) / s;
}
double dphi(double s) {
  return -1 / (s * s) + 3 - 2 * s;
}
double d2phi(double s) {
  return 2 / (s * s * s) - 2;
}

// The faces binned by the cell of their centroid (counting sort: cell_begin/cell_faces), on a grid
// whose cells are at least δ + reach wide, reach the largest centroid-to-corner distance: a face
// within δ of a vertex then lies in the vertex's cell or one of its 26 neighbours. Cells are
// widened if need be so that there are at most ~4 per face (a flat sheet in a large box).
struct FaceGrid {
  double origin[3], cell, reach;  // cell ≥ δ + reach (widened cells keep it)
  long dims[3];
  std::vector<int> cell_begin, cell_faces;
  std::vector<double> centroid;

  long key(long i, long j, long k) const { return (i * dims[1] + j) * dims[2] + k; }
  std::array<long, 3> cell_of(const double* p) const {
    std::array<long, 3> c;
    for (int k = 0; k < 3; ++k) c[k] = std::clamp(static_cast<long>((p[k] - origin[k]) / cell), 0L, dims[k] - 1);
    return c;
  }
};

FaceGrid face_grid(const mesh::TriMesh& m, std::span<const double> x, double range) {
  FaceGrid grid;
  double hi[3];
  for (int k = 0; k < 3; ++k) grid.origin[k] = hi[k] = x[k];
  for (int v = 0; v < m.num_vertices(); ++v)
    for (int k = 0; k < 3; ++k)
      grid.origin[k] = std::min(grid.origin[k], x[3 * v + k]), hi[k] = std::max(hi[k], x[3 * v + k]);
  const int nf = m.num_faces();
  grid.centroid.resize(3 * nf);
  grid.reach = 0;
  for (int t = 0; t < nf; ++t) {
    const mesh::Face& f = m.faces()[t];
    double* c = &grid.centroid[3 * t];
    for (int k = 0; k < 3; ++k) c[k] = (x[3 * f[0] + k] + x[3 * f[1] + k] + x[3 * f[2] + k]) / 3;
    for (int v : f) {
      const double r0 = x[3 * v] - c[0], r1 = x[3 * v + 1] - c[1], r2 = x[3 * v + 2] - c[2];
      grid.reach = std::max(grid.reach, r0 * r0 + r1 * r1 + r2 * r2);
    }
  }
  grid.reach = std::sqrt(grid.reach);
  grid.cell = range + grid.reach;
  auto cells = [&] {
    long n = 1;
    for (int k = 0; k < 3; ++k) n *= grid.dims[k] = static_cast<long>((hi[k] - grid.origin[k]) / grid.cell) + 1;
    return n;
  };
  while (cells() > 4L * nf + 64) grid.cell *= 1.25;
  const long n = cells();
  grid.cell_begin.assign(n + 1, 0);
  std::vector<long> key_of(nf);
  for (int t = 0; t < nf; ++t) {
    const std::array<long, 3> c = grid.cell_of(&grid.centroid[3 * t]);
    key_of[t] = grid.key(c[0], c[1], c[2]);
    ++grid.cell_begin[key_of[t] + 1];
  }
  for (long k = 0; k < n; ++k) grid.cell_begin[k + 1] += grid.cell_begin[k];
  grid.cell_faces.resize(nf);
  std::vector<int> fill(grid.cell_begin.begin(), grid.cell_begin.end() - 1);
  for (int t = 0; t < nf; ++t) grid.cell_faces[fill[key_of[t]]++] = t;  // ascending t in each cell
  return grid;
}

}  // namespace

Contact::Contact(const mesh::TriMesh& mesh, double kc, double range) : kc_(kc), range_(range) {
  const int nv = mesh.num_vertices();
  std::vector<std::vector<int>> ring1(nv);
  for (const mesh::Edge& e : mesh.edges()) ring1[e.v1].push_back(e.v2), ring1[e.v2].push_back(e.v1);
  ring_begin_.assign(nv + 1, 0);
  for (int v = 0; v < nv; ++v) {
    std::vector<int> near = {v};
    for (int w : ring1[v]) {
      near.push_back(w);
      near.insert(near.end(), ring1[w].begin(), ring1[w].end());
    }
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    ring_.insert(ring_.end(), near.begin(), near.end());
    ring_begin_[v + 1] = static_cast<int>(ring_.size());
  }
}

template <class F>
void Contact::for_each_pair(const Geometry& g, F&& f) const {
  const mesh::TriMesh& m = g.mesh();
  const std::span<const double> x = g.x();
  const FaceGrid grid = face_grid(m, x, range_);
  const double bound2 = (range_ + grid.reach) * (range_ + grid.reach);
  std::vector<int> near(m.num_vertices(), -1);  // near[w] == v: w is within two edges of v
  for (int v = 0; v < m.num_vertices(); ++v) {
    const double* p = &x[3 * v];
    const std::array<long, 3> c = grid.cell_of(p);
    for (int k = ring_begin_[v]; k < ring_begin_[v + 1]; ++k) near[ring_[k]] = v;  // v's two-ring
    for (long i = std::max(0L, c[0] - 1); i <= std::min(grid.dims[0] - 1, c[0] + 1); ++i)
      for (long j = std::max(0L, c[1] - 1); j <= std::min(grid.dims[1] - 1, c[1] + 1); ++j)
        for (long k = std::max(0L, c[2] - 1); k <= std::min(grid.dims[2] - 1, c[2] + 1); ++k) {
          const long key = grid.key(i, j, k);
          for (int e = grid.cell_begin[key]; e < grid.cell_begin[key + 1]; ++e) {
            const int t = grid.cell_faces[e];
            // No point of the face is nearer than its centroid less the reach: most candidates
            // end here, before the ring test and the nearest point.
            const double* ct = &grid.centroid[3 * t];
            const double c0 = p[0] - ct[0], c1 = p[1] - ct[1], c2 = p[2] - ct[2];
            if (c0 * c0 + c1 * c1 + c2 * c2 >= bound2) continue;
            const mesh::Face& face = m.faces()[t];
            if (near[face[0]] == v || near[face[1]] == v || near[face[2]] == v) continue;
            const geometry::Nearest n = geometry::nearest_point(p, &x[3 * face[0]], &x[3 * face[1]], &x[3 * face[2]]);
            const double u[3] = {p[0] - n.q[0], p[1] - n.q[1], p[2] - n.q[2]};
            const double d = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
            if (d >= range_) continue;
            double unit[3] = {0, 0, 0};  // d = 0: touching, which the callers report or skip
            if (d > 0) unit[0] = u[0] / d, unit[1] = u[1] / d, unit[2] = u[2] / d;
            f(v, t, d, n.beta, unit);
          }
        }
  }
}

double Contact::evaluate(const Geometry& g, Adjoint* adj, Violation* violation) const {
  double energy = 0;
  bool touching = false;
  nearest_ = range_;
  for_each_pair(g, [&](int v, int t, double d, const double* beta, const double* u) {
    nearest_ = std::min(nearest_, d);
    if (d == 0) {
      touching = true;
      if (violation) *violation = Violation{"contact", v, 0, 0, range_};
      return;
    }
    const double s = d / range_;
    energy += kc_ * phi(s);
    if (!adj) return;
    const double du = kc_ * dphi(s) / range_;
    const mesh::Face& f = g.mesh().faces()[t];
    for (int k = 0; k < 3; ++k) {
      adj->dx[3 * v + k] += du * u[k];
      for (int i = 0; i < 3; ++i) adj->dx[3 * f[i] + k] -= du * beta[i] * u[k];
    }
  });
  nearest_at_.assign(g.x().begin(), g.x().end());
  return touching ? INFINITY : energy;
}

void Contact::gauss_newton(const Geometry& g, BlockSink& out) const {
  for_each_pair(g, [&](int v, int t, double d, const double* beta, const double* u) {
    if (d == 0) return;
    const double w = 4 * kc_ * d2phi(d / range_) / (range_ * range_);
    const mesh::Face& f = g.mesh().faces()[t];
    const int vertex[4] = {v, f[0], f[1], f[2]};
    const double scale[4] = {1, -beta[0], -beta[1], -beta[2]};
    for (int a = 0; a < 4; ++a) {
      double block[9];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) block[3 * r + c] = w * scale[a] * scale[a] * u[r] * u[c];
      out.add(vertex[a], vertex[a], block);
    }
  });
}

void Contact::vertex_energies(const Geometry& g, std::vector<double>& pv) const {
  for_each_pair(g, [&](int v, int t, double d, const double* beta, const double*) {
    if (d == 0) return;
    const double u = kc_ * phi(d / range_);
    pv[v] += u / 2;
    for (int i = 0; i < 3; ++i) pv[g.mesh().faces()[t][i]] += beta[i] * u / 2;
  });
}

double Contact::step_bound(const Geometry& g) const {
  // lbfgs asks at the point it has just evaluated: the search is not run twice there.
  if (!std::equal(g.x().begin(), g.x().end(), nearest_at_.begin(), nearest_at_.end())) {
    nearest_ = range_;
    for_each_pair(g, [this](int, int, double d, const double*, const double*) { nearest_ = std::min(nearest_, d); });
    nearest_at_.assign(g.x().begin(), g.x().end());
  }
  return 0.45 * nearest_;
}

int Contact::pairs_in_range(const Geometry& g) const {
  int n = 0;
  for_each_pair(g, [&n](int, int, double, const double*, const double*) { ++n; });
  return n;
}

}  // namespace rbc::energy
