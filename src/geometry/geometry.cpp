#include "geometry/geometry.h"

#include <algorithm>
#include <cmath>

#include "geometry/hinge_angle.h"
#include "util/parallel.h"

namespace rbc::geometry {
namespace {

constexpr int kBatch = 128;

inline void sub(const double* a, const double* b, double* out) {
  out[0] = a[0] - b[0], out[1] = a[1] - b[1], out[2] = a[2] - b[2];
}
inline void cross(const double* a, const double* b, double* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}
inline double dot(const double* a, const double* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline void add3(double* g, const double* a) {
  g[0] += a[0], g[1] += a[1], g[2] += a[2];
}

// body(first, m) for the batches [first, first + m) of kBatch elements out of n, in parallel if `on`.
template <class Body>
void for_each_batch(int n, bool on, const Body& body) {
  parallel::for_each((n + kBatch - 1) / kBatch, on, [&](int b) { body(b * kBatch, std::min(kBatch, n - b * kBatch)); });
}
// Row i of the m × 3 array v times s[i].
inline void scale_rows(double* v, const double* s, int m) {
  for (int i = 0; i < m; ++i) v[3 * i] *= s[i], v[3 * i + 1] *= s[i], v[3 * i + 2] *= s[i];
}

}  // namespace

void Adjoint::reset(const mesh::TriMesh& m, unsigned needs) {
  if (needs & kCoordinates)
    dx.assign(3 * m.num_vertices(), 0.0);
  else
    dx.clear();
  dl.assign(m.num_edges(), 0.0);
  dtheta.assign(m.num_edges(), 0.0);
  ds.assign(m.num_edges(), 0.0);
  da.assign(m.num_faces(), 0.0);
  dV = 0;
}

Geometry::Geometry(const mesh::TriMesh& mesh)
    : mesh_(mesh),
      parallel_(mesh.num_vertices() >= parallel::kThresholdVertices && parallel::max_threads() > 1),
      ends_(mesh.num_edges()),
      wing_faces_(mesh.num_edges()),
      len_(mesh.num_edges()),
      inv_len_(mesh.num_edges()),
      area_(mesh.num_faces()),
      inv_twice_area_(mesh.num_faces()),
      normal_area_(mesh.num_faces()),
      theta_(mesh.num_edges()),
      inv_edge_area_(mesh.num_edges()) {
  for (int j = 0; j < mesh.num_edges(); ++j) {
    const mesh::Edge& E = mesh.edges()[j];
    ends_[j] = {E.v1, E.v2}, wing_faces_[j] = {E.fa, E.fb};
  }
}

bool Geometry::current_at(std::span<const double> x, unsigned needs) const {
  return (computed_ & needs) == needs && x.size() == x_.size() && std::equal(x.begin(), x.end(), x_.begin());
}

void Geometry::update(std::span<const double> x, unsigned needs) {
  x_.assign(x.begin(), x.end());
  if (needs & kAngles) needs |= kAreas | kLengths;
  computed_ = needs & (kAreas | kVolume) ? needs | kAreas | kVolume : needs;  // one face loop gives both
  computed_ |= kCoordinates;                                                  // x_ is always current
  const auto& faces = mesh_.faces();
  // The passes go through their elements in batches, one stage at a time (the gathers, then
  // every square root, then every reciprocal): the square root and the division of one element
  // form a long dependent chain, and contiguous stages of them run in SIMD lanes. The faces come
  // first, so that one edge pass can take the lengths and, when asked, the angles, whose wings'
  // normals it reads: ê, needed only there, never goes to memory.
  if (needs & (kAreas | kVolume)) {
    const int n = mesh_.num_faces();
    const double vol = parallel::sum_ranges(n, parallel_, [&](int begin, int end) {
      double s = 0, nn[kBatch];
      for (int first = begin; first < end; first += kBatch) {
        const int m = std::min(kBatch, end - first);
        NormalArea* rec = &normal_area_[first];
        double* a = &area_[first];
        double* inv = &inv_twice_area_[first];
        for (int i = 0; i < m; ++i) {
          const mesh::Face& f = faces[first + i];
          const double *p = &x[3 * f[0]], *q = &x[3 * f[1]], *r = &x[3 * f[2]];
          double u[3], w[3], qr[3];
          sub(q, p, u);
          sub(r, p, w);
          cross(u, w, rec[i].n);
          nn[i] = dot(rec[i].n, rec[i].n);
          cross(q, r, qr);
          s += dot(p, qr);
        }
        for (int i = 0; i < m; ++i) nn[i] = std::sqrt(nn[i]);
        for (int i = 0; i < m; ++i) a[i] = 0.5 * nn[i], inv[i] = 1.0 / nn[i];
        for (int i = 0; i < m; ++i) {
          for (double& c : rec[i].n) c *= inv[i];
          rec[i].a = a[i];
        }
      }
      return s;
    });
    volume_ = vol / 6.0;
  }
  if (needs & kLengths)
    for_each_batch(mesh_.num_edges(), parallel_, [&](int first, int m) {
      double e[3 * kBatch];
      double* l = &len_[first];
      double* inv = &inv_len_[first];
      for (int i = 0; i < m; ++i) {
        sub(&x[3 * ends_[first + i][1]], &x[3 * ends_[first + i][0]], &e[3 * i]);
        l[i] = dot(&e[3 * i], &e[3 * i]);
      }
      for (int i = 0; i < m; ++i) l[i] = std::sqrt(l[i]);
      for (int i = 0; i < m; ++i) inv[i] = 1.0 / l[i];
      if (!(needs & kAngles)) return;
      scale_rows(e, inv, m);
      double sine[kBatch], cosine[kBatch], t[kBatch], wings[kBatch];
      for (int i = 0; i < m; ++i) {
        const int j = first + i, fa = wing_faces_[j][0], fb = wing_faces_[j][1];
        const double *na = normal_area_[fa].n, *nb = normal_area_[fb].n;
        double c[3];
        cross(na, nb, c);
        sine[i] = dot(c, &e[3 * i]), cosine[i] = dot(na, nb);
        wings[i] = normal_area_[fa].a + normal_area_[fb].a;
      }
      for (int i = 0; i < m; ++i) t[i] = hinge_quotient(sine[i], cosine[i]);
      for (int i = 0; i < m; ++i) inv_edge_area_[first + i] = 3.0 / wings[i];
      for (int i = 0; i < m; ++i) theta_[first + i] = hinge_angle(sine[i], cosine[i], t[i]);
    });
}

double Geometry::total_area() const {
  double s = 0;
  for (double a : area_) s += a;
  return s;
}

double Geometry::mean_length() const {
  double s = 0;
  for (double l : len_) s += l;
  return s / static_cast<double>(len_.size());
}

double Geometry::delta_a(double D0) const {
  double s = 0;
  for (int j = 0; j < mesh_.num_edges(); ++j) s += len_[j] * theta_[j];
  return D0 * s;
}

double Geometry::delta_a_prime(double D0, double eps) const {
  double s = 0;
  for (int j = 0; j < mesh_.num_edges(); ++j) s += len_[j] * smooth_abs(theta_[j], eps);
  return D0 * s;
}

Geometry::EdgeSums Geometry::edge_sums(double D0, double eps) const {
  double a = 0, a_prime = 0, m = 0, l = 0;
  for (int j = 0; j < mesh_.num_edges(); ++j) {
    a += len_[j] * theta_[j];
    a_prime += len_[j] * smooth_abs(theta_[j], eps);
    m += theta_[j] * len_[j] * inv_edge_area_[j];
    l += len_[j];
  }
  return {D0 * a, D0 * a_prime, m, l};
}

void Geometry::unit_edge(int j, double e[3]) const {
  sub(&x_[3 * ends_[j][1]], &x_[3 * ends_[j][0]], e);
  for (int k = 0; k < 3; ++k) e[k] *= inv_len_[j];
}

void Geometry::length_gradient(int j, double out[6]) const {
  double e[3];
  unit_edge(j, e);
  for (int k = 0; k < 3; ++k) out[k] = -e[k], out[3 + k] = e[k];
}

namespace {

// ½ n × (x_r − x_q) for the three corners p of a face (q, r the next two).
inline void area_kernel(const double* n, const double* x, const mesh::Face& f, double out[9]) {
  for (int k = 0; k < 3; ++k) {
    double qr[3];
    sub(&x[3 * f[(k + 2) % 3]], &x[3 * f[(k + 1) % 3]], qr);
    cross(n, qr, &out[3 * k]);
    for (int i = 0; i < 3; ++i) out[3 * k + i] *= 0.5;
  }
}

inline void hinge_kernel(const double* e, double inv_l, const double* r3, const double* r4, const double* na,
                         double inv_ha, const double* nb, double inv_hb, double out[12]) {
  const double s3 = dot(r3, e) * inv_l, s4 = dot(r4, e) * inv_l;
  // n/h with h = 2a/l the wing height (the standard hinge gradient; sums to zero, no arccos).
  for (int k = 0; k < 3; ++k) {
    out[k] = (1 - s3) * inv_ha * na[k] + (1 - s4) * inv_hb * nb[k];
    out[3 + k] = s3 * inv_ha * na[k] + s4 * inv_hb * nb[k];
    out[6 + k] = -inv_ha * na[k];
    out[9 + k] = -inv_hb * nb[k];
  }
}

}  // namespace

void Geometry::area_gradient(int t, double out[9]) const {
  area_kernel(normal_area_[t].n, x_.data(), mesh_.faces()[t], out);
}

void Geometry::angle_gradient(int j, double out[12]) const {
  const mesh::Edge& E = mesh_.edges()[j];
  double r3[3], r4[3];
  sub(&x_[3 * E.w3], &x_[3 * E.v1], r3);
  sub(&x_[3 * E.w4], &x_[3 * E.v1], r4);
  const double l = len_[j];
  double e[3];
  unit_edge(j, e);
  hinge_kernel(e, inv_len_[j], r3, r4, normal_area_[E.fa].n, l * inv_twice_area_[E.fa], normal_area_[E.fb].n,
               l * inv_twice_area_[E.fb], out);
}

void hinge_gradient(const double* e, double inv_l, const double* r3, const double* r4, const double* na, double inv_ha,
                    const double* nb, double inv_hb, double out[12]) {
  hinge_kernel(e, inv_l, r3, r4, na, inv_ha, nb, inv_hb, out);
}

// One pass over the faces, which adds all of a face's contributions to each of its corners at
// once, so that every gradient entry is loaded and stored once per face. Each edge reaches its
// vertices through its two faces:
//  * its length gradient ±ê at its ends, half through each face: ½ ∂U/∂l times the face's side
//    along the edge, over l;
//  * its angle gradient through each wing, as a multiple of that wing's own unit normal at the
//    wing's three corners: the wing vertex −c n, the edge's ends c (1 − s) n and c s n, with
//    c = ∂U/∂θ / h (h = 2a/l the wing height) and s the wing vertex's projection along the edge
//    in units of l.
// So a face gathers the adjoints of its own three edges and never reads a neighbour's normal:
// at 160 000 vertices and more that was a cache miss per hinge.
//
// The faces go in batches, in three stages: the gathers (corners, normal, the edges' adjoints),
// the arithmetic, which then runs in SIMD lanes, and the adds into the vertices.
template <class Add>
void Geometry::scatter_faces(const Adjoint& adj, int begin, int end, const Add& add) const {
  const auto& faces = mesh_.faces();
  const auto& face_edges = mesh_.face_edges();  // the edge opposite corner k at k
  const bool with_ds = !adj.ds.empty();
  const bool with_lengths = computed_ & kLengths;
  const bool with_angles = computed_ & kAngles;
  const double dv = adj.dV / 6.0;  // ∂V/∂x_p = (1/6) x_q × x_r
  constexpr int kFaces = 64;       // a batch's arrays, 17 kB, stay in the first-level cache
  // Per face of the batch: its corners x (corner k, component i at 3k + i), unit normal n, ½ ∂U/∂a;
  // per edge k (opposite corner k): ½ ∂U/∂l / l, c = ∂U/∂θ l/(2a), −∂U/∂θ/(2a), 1/l; the result.
  double x[9][kFaces], n[3][kFaces], half_da[kFaces], q[3][kFaces], c[3][kFaces], w[3][kFaces], il[3][kFaces];
  double out[9][kFaces];
  for (int first = begin; first < end; first += kFaces) {
    const int m = std::min(kFaces, end - first);
    for (int b = 0; b < m; ++b) {
      const int t = first + b;
      const mesh::Face& f = faces[t];
      for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) x[3 * k + i][b] = x_[3 * f[k] + i];
      for (int i = 0; i < 3; ++i) n[i][b] = normal_area_[t].n[i];
      const auto& fe = face_edges[t];
      double d = adj.da[t];
      if (with_ds) d += adj.ds[fe[0]], d += adj.ds[fe[1]], d += adj.ds[fe[2]];
      half_da[b] = 0.5 * d;
      const double inv2a = inv_twice_area_[t];
      for (int k = 0; k < 3; ++k) {
        const int j = fe[k];
        q[k][b] = with_lengths ? 0.5 * adj.dl[j] * inv_len_[j] : 0.0;
        c[k][b] = with_angles ? adj.dtheta[j] * len_[j] * inv2a : 0.0;
        w[k][b] = with_angles ? -adj.dtheta[j] * inv2a : 0.0;
        il[k][b] = with_angles ? inv_len_[j] : 0.0;
      }
    }
    for (int b = 0; b < m; ++b) {
      double side[3][3];  // side[k]: the edge opposite corner k, from corner k + 1 to k + 2
      for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) side[k][i] = x[3 * ((k + 2) % 3) + i][b] - x[3 * ((k + 1) % 3) + i][b];
      double along[3][3] = {};            // per corner, the lengths' gradient
      double normal_part[3] = {0, 0, 0};  // per corner, the multiple of n the hinges add
      for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i)
          along[(k + 1) % 3][i] -= q[k][b] * side[k][i], along[(k + 2) % 3][i] += q[k][b] * side[k][i];
      for (int k = 0; k < 3; ++k) {
        // c s, s = (x_k − x_{k+1})·(x_{k+2} − x_{k+1}) / l²; the side from k + 1 to k is −side[k + 2].
        const double cs = w[k][b] * dot(side[(k + 2) % 3], side[k]) * il[k][b];
        normal_part[k] -= c[k][b];
        normal_part[(k + 1) % 3] += c[k][b] - cs;
        normal_part[(k + 2) % 3] += cs;
      }
      const double nb[3] = {n[0][b], n[1][b], n[2][b]};
      for (int v = 0; v < 3; ++v) {
        const double p[3] = {x[3 * ((v + 1) % 3)][b], x[3 * ((v + 1) % 3) + 1][b], x[3 * ((v + 1) % 3) + 2][b]};
        const double r[3] = {x[3 * ((v + 2) % 3)][b], x[3 * ((v + 2) % 3) + 1][b], x[3 * ((v + 2) % 3) + 2][b]};
        double area[3], qr[3];
        cross(nb, side[v], area);  // 2 ∂a/∂x_v
        cross(p, r, qr);
        for (int i = 0; i < 3; ++i)
          out[3 * v + i][b] = half_da[b] * area[i] + dv * qr[i] + normal_part[v] * nb[i] + along[v][i];
      }
    }
    for (int b = 0; b < m; ++b) {
      const int t = first + b;
      for (int v = 0; v < 3; ++v) {
        const double a[3] = {out[3 * v][b], out[3 * v + 1][b], out[3 * v + 2][b]};
        add(t, v, faces[t][v], a);
      }
    }
  }
}

void Geometry::backprop(const Adjoint& adj, std::span<double> g) const {
  const int threads = parallel_ ? parallel::free_threads() : 1;
  if (threads > 1)
    backprop_parallel(adj, g, threads);
  else
    scatter_faces(adj, 0, mesh_.num_faces(), [&](int, int, int v, const double* a) { add3(&g[3 * v], a); });
  for (std::size_t i = 0; i < adj.dx.size(); ++i) g[i] += adj.dx[i];
}

// Each chunk adds into its own vertices and defers the rest (scatter_plan.h); then the deferred
// contributions go in, chunk by chunk: the serial order for every vertex.
void Geometry::backprop_parallel(const Adjoint& adj, std::span<double> g, int threads) const {
  if (face_plan_.chunks() != threads) {
    const auto& faces = mesh_.faces();
    face_plan_ =
        ScatterPlan(mesh_.num_vertices(), mesh_.num_faces(), 3, threads, [&](int t, int s) { return faces[t][s]; });
    deferred_.assign(threads, {});
  }
  parallel::for_each(threads, true, [&](int c) {
    std::vector<Deferred>& later = deferred_[c];
    scatter_faces(adj, face_plan_.begin(c), face_plan_.end(c), [&](int t, int slot, int v, const double* a) {
      if (face_plan_.deferred(t, slot))
        later.push_back({v, {a[0], a[1], a[2]}});
      else
        add3(&g[3 * v], a);
    });
  });
  for (auto& chunk : deferred_) {
    for (const Deferred& d : chunk) add3(&g[3 * d.vertex], d.value);
    chunk.clear();
  }
}

}  // namespace rbc::geometry
