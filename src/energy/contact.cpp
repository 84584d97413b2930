#include "energy/contact.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "geometry/point_triangle.h"
#include "geometry/segment_segment.h"
#include "util/bins.h"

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

// Items (faces or edges) binned by the cell of their centre (util/bins.h) on
// a grid whose cells are at least `min_cell` wide: with min_cell = δ + the reaches of both sides of
// a pair (centre-to-corner distances), an item within δ of a point or of another item lies in its
// cell or one of the 26 neighbours. Cells are widened if need be so that there are at most ~4 per
// item (a flat sheet in a large box).
struct CellGrid {
  double origin[3], cell;
  long dims[3];
  Bins cells;

  long key(long i, long j, long k) const { return (i * dims[1] + j) * dims[2] + k; }
  std::array<long, 3> cell_of(const double* p) const {
    std::array<long, 3> c;
    for (int k = 0; k < 3; ++k) c[k] = std::clamp(static_cast<long>((p[k] - origin[k]) / cell), 0L, dims[k] - 1);
    return c;
  }
  // Calls f(item) for every item in p's cell and its neighbours, in ascending order within a cell.
  template <class F>
  void near(const double* p, F&& f) const {
    const std::array<long, 3> c = cell_of(p);
    for (long i = std::max(0L, c[0] - 1); i <= std::min(dims[0] - 1, c[0] + 1); ++i)
      for (long j = std::max(0L, c[1] - 1); j <= std::min(dims[1] - 1, c[1] + 1); ++j)
        for (long k = std::max(0L, c[2] - 1); k <= std::min(dims[2] - 1, c[2] + 1); ++k) {
          const long at = key(i, j, k);
          for (int e = cells.begin[at]; e < cells.begin[at + 1]; ++e) f(cells.items[e]);
        }
  }
  // Calls f(a, b) once for every two items in one cell or in neighbouring cells: each cell with
  // itself (b after a in it) and with the 13 of its neighbours that come after it, calls for one a
  // consecutive.
  template <class F>
  void each_pair(F&& f) const {
    for (long i = 0; i < dims[0]; ++i)
      for (long j = 0; j < dims[1]; ++j)
        for (long k = 0; k < dims[2]; ++k) {
          const long at = key(i, j, k);
          for (int e = cells.begin[at]; e < cells.begin[at + 1]; ++e) {
            for (int o = e + 1; o < cells.begin[at + 1]; ++o) f(cells.items[e], cells.items[o]);
            for (long di = 0; di <= 1; ++di)
              for (long dj = di ? -1 : 0; dj <= 1; ++dj)
                for (long dk = di || dj ? -1 : 1; dk <= 1; ++dk) {
                  const long ni = i + di, nj = j + dj, nk = k + dk;
                  if (nj < 0 || nk < 0 || ni >= dims[0] || nj >= dims[1] || nk >= dims[2]) continue;
                  const long next = key(ni, nj, nk);
                  for (int o = cells.begin[next]; o < cells.begin[next + 1]; ++o) f(cells.items[e], cells.items[o]);
                }
          }
        }
  }
};

CellGrid bin(const std::vector<double>& centre, double min_cell, const double lo[3], const double hi[3]) {
  CellGrid grid;
  const int n_items = static_cast<int>(centre.size() / 3);
  for (int k = 0; k < 3; ++k) grid.origin[k] = lo[k];
  grid.cell = min_cell;
  auto count_cells = [&] {
    long n = 1;
    for (int k = 0; k < 3; ++k) n *= grid.dims[k] = static_cast<long>((hi[k] - lo[k]) / grid.cell) + 1;
    return n;
  };
  while (count_cells() > 4L * n_items + 64) grid.cell *= 1.25;
  std::vector<long> key_of(n_items);
  for (int t = 0; t < n_items; ++t) {
    const std::array<long, 3> c = grid.cell_of(&centre[3 * t]);
    key_of[t] = grid.key(c[0], c[1], c[2]);
  }
  grid.cells = Bins(count_cells(), n_items, [&key_of](int t, auto add) { add(key_of[t]); });
  return grid;
}

// The centres of a mesh's faces or edges (`corners` vertex ids each) and each one's reach, the
// largest distance from its centre to one of its corners; returns the largest reach.
template <int corners, class Corners>
double centres(std::span<const double> x, int n_items, Corners corner, std::vector<double>& centre,
               std::vector<double>& reach) {
  centre.assign(3 * static_cast<std::size_t>(n_items), 0.0);
  reach.assign(n_items, 0.0);
  double largest = 0;
  for (int t = 0; t < n_items; ++t) {
    double* c = &centre[3 * t];
    for (int i = 0; i < corners; ++i)
      for (int k = 0; k < 3; ++k) c[k] += x[3 * corner(t, i) + k] / corners;
    double r2 = 0;
    for (int i = 0; i < corners; ++i) {
      const double* v = &x[3 * corner(t, i)];
      r2 = std::max(r2, (v[0] - c[0]) * (v[0] - c[0]) + (v[1] - c[1]) * (v[1] - c[1]) + (v[2] - c[2]) * (v[2] - c[2]));
    }
    reach[t] = std::sqrt(r2);
    largest = std::max(largest, reach[t]);
  }
  return largest;
}

double distance2(const double* a, const double* b) {
  return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]);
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
  const int nv = m.num_vertices();
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = x[k];
  for (int v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], x[3 * v + k]), hi[k] = std::max(hi[k], x[3 * v + k]);
  std::vector<int> near(nv, -1);  // near[w] == tag: w is within two edges of the tagged vertex or edge
  auto mark = [&](int v, int tag) {
    for (int k = ring_begin_[v]; k < ring_begin_[v + 1]; ++k) near[ring_[k]] = tag;
  };
  // The pair's distance d from the difference of its two nearest points; d ≥ δ is out of range.
  auto offer = [&](Pair& pr, const double* from, const double* to) {
    const double u[3] = {from[0] - to[0], from[1] - to[1], from[2] - to[2]};
    pr.d = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    if (pr.d >= range_) return;
    for (int k = 0; k < 3; ++k) pr.u[k] = pr.d > 0 ? u[k] / pr.d : 0;  // d = 0: touching, reported or skipped
    f(pr);
  };

  // Vertex–face pairs. No point of a face is nearer than its centre less its reach: most candidates
  // end there, before the ring test and the nearest point.
  std::vector<double> centre, reach;
  const double face_reach = centres<3>(
      x, m.num_faces(), [&](int t, int i) { return m.faces()[t][i]; }, centre, reach);
  const CellGrid faces = bin(centre, range_ + face_reach, lo, hi);
  for (int v = 0; v < nv; ++v) {
    const double* p = &x[3 * v];
    mark(v, v);
    faces.near(p, [&](int t) {
      if (distance2(p, &centre[3 * t]) >= (range_ + reach[t]) * (range_ + reach[t])) return;
      const mesh::Face& face = m.faces()[t];
      if (near[face[0]] == v || near[face[1]] == v || near[face[2]] == v) return;
      const geometry::Nearest n = geometry::nearest_point(p, &x[3 * face[0]], &x[3 * face[1]], &x[3 * face[2]]);
      Pair pr{{v, face[0], face[1], face[2]}, {1, -n.beta[0], -n.beta[1], -n.beta[2]}, 0, {}};
      offer(pr, p, n.q);
    });
  }

  // Edge–edge pairs, each once, the second edge's ends more than two edges from both of the first's.
  std::fill(near.begin(), near.end(), -1);
  const auto& edges = m.edges();
  const double edge_reach = centres<2>(
      x, m.num_edges(), [&](int e, int i) { return i == 0 ? edges[e].v1 : edges[e].v2; }, centre, reach);
  bin(centre, range_ + 2 * edge_reach, lo, hi).each_pair([&](int e, int o) {
    const double bound = range_ + reach[e] + reach[o];
    if (distance2(&centre[3 * e], &centre[3 * o]) >= bound * bound) return;
    const mesh::Edge &a = edges[e], &b = edges[o];
    if (near[a.v1] != e) mark(a.v1, e), mark(a.v2, e);  // once per first edge: its calls come together
    if (near[b.v1] == e || near[b.v2] == e) return;
    const double *p0 = &x[3 * a.v1], *p1 = &x[3 * a.v2], *q0 = &x[3 * b.v1], *q1 = &x[3 * b.v2];
    const geometry::SegmentNearest n = geometry::nearest_points(p0, p1, q0, q1);
    double from[3], to[3];
    for (int k = 0; k < 3; ++k) from[k] = p0[k] + n.s * (p1[k] - p0[k]), to[k] = q0[k] + n.t * (q1[k] - q0[k]);
    Pair pr{{a.v1, a.v2, b.v1, b.v2}, {1 - n.s, n.s, n.t - 1, -n.t}, 0, {}};
    offer(pr, from, to);
  });
}

double Contact::evaluate(const Geometry& g, Adjoint* adj, Violation* violation) const {
  double energy = 0;
  bool touching = false;
  nearest_ = range_;
  for_each_pair(g, [&](const Pair& pr) {
    nearest_ = std::min(nearest_, pr.d);
    if (pr.d == 0) {
      touching = true;
      if (violation) *violation = Violation{"contact", pr.vertex[0], 0, 0, range_};
      return;
    }
    const double s = pr.d / range_;
    energy += kc_ * phi(s);
    if (!adj) return;
    const double du = kc_ * dphi(s) / range_;
    for (int a = 0; a < 4; ++a)
      for (int k = 0; k < 3; ++k) adj->dx[3 * pr.vertex[a] + k] += du * pr.weight[a] * pr.u[k];
  });
  nearest_at_.assign(g.x().begin(), g.x().end());
  return touching ? INFINITY : energy;
}

void Contact::gauss_newton(const Geometry& g, BlockSink& out) const {
  for_each_pair(g, [&](const Pair& pr) {
    if (pr.d == 0) return;
    const double w = 4 * kc_ * d2phi(pr.d / range_) / (range_ * range_);
    for (int a = 0; a < 4; ++a) {
      double block[9];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) block[3 * r + c] = w * pr.weight[a] * pr.weight[a] * pr.u[r] * pr.u[c];
      out.add(pr.vertex[a], pr.vertex[a], block);
    }
  });
}

void Contact::vertex_energies(const Geometry& g, std::vector<double>& pv) const {
  // Half to each side, shared by the weights' sizes (they sum to 1 on either side).
  for_each_pair(g, [&](const Pair& pr) {
    if (pr.d == 0) return;
    const double u = kc_ * phi(pr.d / range_);
    for (int a = 0; a < 4; ++a) pv[pr.vertex[a]] += std::abs(pr.weight[a]) * u / 2;
  });
}

double Contact::step_bound(const Geometry& g) const {
  // lbfgs asks at the point it has just evaluated: the search is not run twice there.
  if (!std::equal(g.x().begin(), g.x().end(), nearest_at_.begin(), nearest_at_.end())) {
    nearest_ = range_;
    for_each_pair(g, [this](const Pair& pr) { nearest_ = std::min(nearest_, pr.d); });
    nearest_at_.assign(g.x().begin(), g.x().end());
  }
  return 0.45 * nearest_;
}

int Contact::pairs_in_range(const Geometry& g) const {
  int n = 0;
  for_each_pair(g, [&n](const Pair&) { ++n; });
  return n;
}

}  // namespace rbc::energy
