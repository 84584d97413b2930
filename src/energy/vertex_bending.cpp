#include "energy/vertex_bending.h"

#include <cmath>

#include "energy/term_templates.h"
#include "geometry/hessians.h"
#include "util/parallel.h"

namespace rbc::energy {
namespace {

// Compressed rows: for each vertex, the elements listing it.
template <class VerticesOf>
void incidence(int nv, int count, const VerticesOf& vertices_of, std::vector<int>& begin, std::vector<int>& list) {
  begin.assign(nv + 1, 0);
  for (int e = 0; e < count; ++e)
    for (int v : vertices_of(e)) ++begin[v + 1];
  for (int v = 0; v < nv; ++v) begin[v + 1] += begin[v];
  list.resize(begin[nv]);
  std::vector<int> fill(begin.begin(), begin.end() - 1);
  for (int e = 0; e < count; ++e)
    for (int v : vertices_of(e)) list[fill[v]++] = e;
}

}  // namespace

VertexBending::VertexBending(const mesh::TriMesh& mesh, double kappa, double c0) : kappa_(kappa), c0_(c0) {
  const int nv = mesh.num_vertices();
  incidence(
      nv, mesh.num_edges(),
      [&](int j) {
        const mesh::Edge& e = mesh.edges()[j];
        return std::array<int, 2>{e.v1, e.v2};
      },
      edge_begin_, edges_);
  incidence(
      nv, mesh.num_faces(), [&](int t) { return mesh.faces()[t]; }, face_begin_, faces_);
  m_.resize(nv), a_.resize(nv), dm_.resize(nv), da_.resize(nv);
}

void VertexBending::vertex_sums(const Geometry& g) const {
  parallel::for_each(g.mesh().num_vertices(), g.parallel(), [&](int v) {
    double m = 0, a = 0;
    for (int k = edge_begin_[v]; k < edge_begin_[v + 1]; ++k) m += g.length(edges_[k]) * g.angle(edges_[k]);
    for (int k = face_begin_[v]; k < face_begin_[v + 1]; ++k) a += g.area(faces_[k]);
    m_[v] = 0.25 * m, a_[v] = a / 3.0;
  });
}

double VertexBending::evaluate(const Geometry& g, Adjoint* adj, Violation*) const {
  vertex_sums(g);
  const int nv = g.mesh().num_vertices();
  // With h = 2M/A − c0: U_v = (κ/2) h² A, ∂U_v/∂M = 2κh, ∂U_v/∂A = −(κ/2) h (h + 2c0).
  const double energy = parallel::sum(nv, g.parallel(), [&](int v) {
    const double h = 2 * m_[v] / a_[v] - c0_;
    if (adj) dm_[v] = 2 * kappa_ * h, da_[v] = -0.5 * kappa_ * h * (h + 2 * c0_);
    return 0.5 * kappa_ * h * h * a_[v];
  });
  if (adj) {
    // Each edge and face collects from its own vertices, so every write is its own (parallel-safe).
    const auto& E = g.mesh().edges();
    parallel::for_each(g.mesh().num_edges(), g.parallel(), [&](int j) {
      const double c = 0.25 * (dm_[E[j].v1] + dm_[E[j].v2]);
      adj->dtheta[j] += c * g.length(j);
      adj->dl[j] += c * g.angle(j);
    });
    const auto& F = g.mesh().faces();
    parallel::for_each(g.mesh().num_faces(), g.parallel(),
                       [&](int t) { adj->da[t] += (da_[F[t][0]] + da_[F[t][1]] + da_[F[t][2]]) / 3.0; });
  }
  return energy;
}

void VertexBending::ring_gradients(const Geometry& g, int v, double dM, double dA, LocalGradient& out) const {
  LocalGradientSink sink{g, out};
  for (int k = edge_begin_[v]; k < edge_begin_[v + 1]; ++k) {
    const int j = edges_[k];
    sink.angle(j, 0.25 * dM * g.length(j));
    sink.length(j, 0.25 * dM * g.angle(j));
  }
  for (int k = face_begin_[v]; k < face_begin_[v + 1]; ++k) sink.area(faces_[k], dA / 3.0);
}

void VertexBending::gauss_newton(const Geometry& g, BlockSink& out) const {
  vertex_sums(g);
  for (int v = 0; v < g.mesh().num_vertices(); ++v) {
    const double a = a_[v], rs = std::sqrt(a), h = 2 * m_[v] / a - c0_;
    // ψ = (2M − c0 A)/√A: ∂ψ/∂M = 2/√A, ∂ψ/∂A = −(c0 + h/2)/√A.
    LocalGradient lg;
    ring_gradients(g, v, 2 / rs, -(c0_ + 0.5 * h) / rs, lg);
    detail::add_outer(lg, kappa_, out);
  }
}

void VertexBending::curvature(const Geometry& g, BlockSink& out) const {
  const int nv = g.mesh().num_vertices();
  Adjoint adj;
  adj.reset(g.mesh());
  evaluate(g, &adj, nullptr);  // also M, A and ∂U/∂M per vertex
  for (int v = 0; v < nv; ++v) {
    const double a = a_[v], rs = std::sqrt(a), h = 2 * m_[v] / a - c0_;
    LocalGradient full, gn;
    ring_gradients(g, v, 1, -m_[v] / a, full);
    detail::add_outer(full, 4 * kappa_ / a, out);
    ring_gradients(g, v, 2 / rs, -(c0_ + 0.5 * h) / rs, gn);
    detail::add_outer(gn, -kappa_, out);
  }
  // ∂U/∂M ∇²M with ∇²(lθ) = θ∇²l + l∇²θ + ∇l∇θᵀ + ∇θ∇lᵀ: the adjoint holds the first two (and
  // ∂U/∂A ∇²A), the product's cross term is added here with c_j = ∂U/∂(l_jθ_j).
  for (int j = 0; j < g.mesh().num_edges(); ++j) {
    const mesh::Edge& E = g.mesh().edges()[j];
    const double c = 0.25 * (dm_[E.v1] + dm_[E.v2]);
    double gl[12] = {}, gt[12];
    g.length_gradient(j, gl);
    g.angle_gradient(j, gt);
    const int ids[4] = {E.v1, E.v2, E.w3, E.w4};
    for (int p = 0; p < 4; ++p)
      for (int q = 0; q < 4; ++q) {
        if (ids[p] < ids[q]) continue;
        double block[9];
        for (int r = 0; r < 3; ++r)
          for (int s = 0; s < 3; ++s)
            block[3 * r + s] = c * (gl[3 * p + r] * gt[3 * q + s] + gt[3 * p + r] * gl[3 * q + s]);
        out.add(ids[p], ids[q], block);
      }
  }
  geometry::adjoint_hessian(g, adj, [&out](int a, int b, const double* m) { out.add(a, b, m); });
}

void VertexBending::vertex_energies(const Geometry& g, std::vector<double>& pv) const {
  vertex_sums(g);
  for (int v = 0; v < g.mesh().num_vertices(); ++v) {
    const double h = 2 * m_[v] / a_[v] - c0_;
    pv[v] += 0.5 * kappa_ * h * h * a_[v];
  }
}

}  // namespace rbc::energy
