#include "solver/preconditioner.h"

#include <algorithm>

#include "util/parallel.h"

namespace rbc::solver {
namespace {

// Vertex and hinge mode: trace/3 of each block, accumulated in place into a matrix whose (lower)
// pattern is fixed once: the vertices and edges (the 1-ring), and in hinge mode each hinge's two
// wing vertices, which share no edge. Whatever falls outside the pattern (in vertex mode the
// wings, in either a vertex bending's wider 2-ring) is dropped and its magnitude added to both
// diagonals: [|m| −m; −m |m|] is positive semi-definite, so the result still dominates the
// Gauss–Newton matrix and stays positive definite. The wings are what the dihedral bending's
// stencil needs: moved to the diagonals, a smooth bend costs like a Laplacian instead of a
// biharmonic, too stiff by (k l)⁻² at wavenumber k, four times more per icosphere level; kept, the
// factor has 2.5× the entries (src/solver/README.md, "Hinge").
class VertexSink final : public energy::BlockSink {
 public:
  // Sums into `values`, in the pattern of K; a second sink, if given, is the part for the
  // second half of every term's elements (BlockSink::parts).
  VertexSink(const Eigen::SparseMatrix<double>& K, double* values, VertexSink* second = nullptr)
      : outer_(K.outerIndexPtr()), rows_(K.innerIndexPtr()), values_(values), second_(second) {}
  void add(int a, int b, const double* m) override { add_trace(a, b, (m[0] + m[4] + m[8]) / 3.0); }
  // The trace of w g_a g_bᵀ is w g_a·g_b: three products per pair, and no block formed.
  void add_outer(const int* vertex, const double* g, int count, double w) override {
    for (int a = 0; a < count; ++a)
      for (int b = 0; b < count; ++b) {
        if (vertex[a] < vertex[b]) continue;
        const double* ga = g + 3 * a;
        const double* gb = g + 3 * b;
        add_trace(vertex[a], vertex[b], w * (ga[0] * gb[0] + ga[1] * gb[1] + ga[2] * gb[2]) / 3.0);
      }
  }
  int parts() const override { return second_ ? 2 : 1; }
  BlockSink& part(int p) override { return p == 0 ? *this : *second_; }

 private:
  void add_trace(int a, int b, double v) {
    if (double* entry = find(a, b)) {
      *entry += v;
    } else {
      *find(a, a) += std::abs(v);
      *find(b, b) += std::abs(v);
    }
  }
  // Column b holds rows ≥ b, sorted.
  double* find(int a, int b) {
    const int *begin = rows_ + outer_[b], *end = rows_ + outer_[b + 1];
    const int* k = std::lower_bound(begin, end, a);
    return k != end && *k == a ? values_ + (k - rows_) : nullptr;
  }
  const int* outer_;
  const int* rows_;
  double* values_;
  VertexSink* second_;
};

Eigen::SparseMatrix<double> vertex_pattern(const mesh::TriMesh& mesh, bool wings) {
  std::vector<Eigen::Triplet<double>> t;
  auto pair = [&t](int a, int b) { t.emplace_back(std::max(a, b), std::min(a, b), 0.0); };
  for (int v = 0; v < mesh.num_vertices(); ++v) pair(v, v);
  for (const mesh::Edge& e : mesh.edges()) pair(e.v1, e.v2);
  if (wings)
    for (const mesh::Edge& e : mesh.edges()) pair(e.w3, e.w4);
  Eigen::SparseMatrix<double> K(mesh.num_vertices(), mesh.num_vertices());
  K.setFromTriplets(t.begin(), t.end());
  K.makeCompressed();
  return K;
}

}  // namespace

PreconditionerKind resolve(PreconditionerKind kind, int vertices) {
  if (kind != PreconditionerKind::Auto) return kind;
  return vertices < kHingeFromVertices ? PreconditionerKind::Vertex : PreconditionerKind::Hinge;
}

Preconditioner::Preconditioner(Problem& problem, double sigma, PreconditionerKind kind)
    : problem_(problem),
      sigma_(sigma),
      kind_(resolve(kind, problem.mesh().num_vertices())),
      blocks_(kind_ == PreconditionerKind::Full ? problem.mesh().num_vertices() : 0),
      factor_(kind_ == PreconditionerKind::Full ? SparseFactor::Storage::Supernodal : SparseFactor::Storage::Compact,
              kind_ == PreconditionerKind::Full ? 3 : 1) {
  if (kind_ != PreconditionerKind::Full) {
    K_ = vertex_pattern(problem.mesh(), kind_ == PreconditionerKind::Hinge);
    // Where the mesh's loops run on threads, the blocks are summed in two parts, one per half of
    // each term's elements (a rebuild at 40 962 vertices spent 25 of its ~100 ms in them, serially).
    if (problem.mesh().num_vertices() >= parallel::kThresholdVertices) second_half_.resize(K_.nonZeros());
  }
  // The pairs the blocks fill: the vertices, the edges and each hinge's two wing vertices (the
  // vertex bending's 2-ring has more; the entries then grow).
  if (kind_ == PreconditionerKind::Full)
    blocks_.reserve(problem.mesh().num_vertices() + 2 * static_cast<std::size_t>(problem.mesh().num_edges()));
}

bool Preconditioner::rebuild(const std::vector<double>& x) {
  const int n = problem_.dimension();
  energy::Model::RankOnes gn;
  if (kind_ != PreconditionerKind::Full) {
    double* values = K_.valuePtr();
    std::fill(values, values + K_.nonZeros(), 0.0);
    std::fill(second_half_.begin(), second_half_.end(), 0.0);
    VertexSink second(K_, second_half_.data());
    VertexSink sink(K_, values, second_half_.empty() ? nullptr : &second);
    gn = problem_.gauss_newton(x, sink);
    for (std::size_t k = 0; k < second_half_.size(); ++k) values[k] += second_half_[k];
    K_.diagonal().array() += sigma_;
  } else {
    gn = problem_.gauss_newton(x, blocks_);
    blocks_.assemble(sigma_, K_);
  }
  ready_ = factor_.factorize(K_);  // vertex, hinge: the pattern is fixed by the mesh, analysed once
  built_at_ = x;
  const int k = static_cast<int>(gn.u.size());
  U_.resize(n, k);
  w_.resize(k);
  for (int c = 0; c < k; ++c) {
    U_.col(c) = Eigen::Map<const Eigen::VectorXd>(gn.u[c].data(), n);
    w_[c] = gn.w[c];
  }
  if (ready_ && k > 0) {
    Z_.resize(n, k);
    if (kind_ == PreconditionerKind::Full) {
      Z_ = factor_.solve(U_);
    } else {
      // Up to four columns in one solve, side by side in each vertex's row (the factor read once
      // for all; the same bits as one column at a time).
      const int nv = n / 3;
      for (int first = 0; first < k; first += 4) {
        const int cols = std::min(4, k - first), width = 3 * cols;
        std::vector<double> u(static_cast<std::size_t>(n) * cols), z(u.size());
        for (int v = 0; v < nv; ++v)
          for (int c = 0; c < cols; ++c)
            for (int d = 0; d < 3; ++d) u[width * v + 3 * c + d] = U_(3 * v + d, first + c);
        factor_.solve_rows(u.data(), z.data(), nv, width);
        for (int v = 0; v < nv; ++v)
          for (int c = 0; c < cols; ++c)
            for (int d = 0; d < 3; ++d) Z_(3 * v + d, first + c) = z[width * v + 3 * c + d];
      }
    }
    small_ = Eigen::MatrixXd::Identity(k, k) + w_.asDiagonal() * (U_.transpose() * Z_);
    small_lu_.compute(small_);
  }
  return ready_;
}

bool Preconditioner::moved_beyond(const std::vector<double>& x, double distance) const {
  if (built_at_.size() != x.size()) return true;  // never built
  const double limit = distance * distance;
  for (std::size_t i = 0; i + 2 < x.size(); i += 3) {
    const double dx = x[i] - built_at_[i], dy = x[i + 1] - built_at_[i + 1], dz = x[i + 2] - built_at_[i + 2];
    if (dx * dx + dy * dy + dz * dz > limit) return true;
  }
  return false;
}

void Preconditioner::solve_base(const std::vector<double>& v, std::vector<double>& out) const {
  const int n = problem_.dimension();
  out.resize(n);
  if (kind_ != PreconditionerKind::Full) {
    // (K ⊗ I₃)⁻¹: the x, y, z components are three right-hand sides of K, solved together.
    factor_.solve_rows(v.data(), out.data(), n / 3);
  } else {
    Eigen::Map<Eigen::VectorXd>(out.data(), n) =
        factor_.solve(Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), n)));
  }
}

void Preconditioner::apply(const std::vector<double>& v, std::vector<double>& out) const {
  const int n = problem_.dimension();
  out.resize(n);
  if (!ready_) {
    for (int i = 0; i < n; ++i) out[i] = v[i] / sigma_;
    return;
  }
  solve_base(v, out);
  if (U_.cols() > 0) {
    // Woodbury: (B + U W Uᵀ)⁻¹ v = z − Z (I + W UᵀZ)⁻¹ W Uᵀ z, z = B⁻¹ v.
    Eigen::Map<Eigen::VectorXd> o(out.data(), n);
    const Eigen::VectorXd c = small_lu_.solve(w_.asDiagonal() * (U_.transpose() * o));
    o -= Z_ * c;
  }
}

void Preconditioner::apply(const Eigen::MatrixXd& V, Eigen::MatrixXd& out) const {
  if (!ready_ || kind_ != PreconditionerKind::Full) {
    out.resize(V.rows(), V.cols());
    std::vector<double> v(V.rows()), o;
    for (Eigen::Index j = 0; j < V.cols(); ++j) {
      Eigen::Map<Eigen::VectorXd>(v.data(), V.rows()) = V.col(j);
      apply(v, o);
      out.col(j) = Eigen::Map<const Eigen::VectorXd>(o.data(), V.rows());
    }
    return;
  }
  out = factor_.solve(V);
  if (U_.cols() > 0) out -= Z_ * small_lu_.solve(w_.asDiagonal() * (U_.transpose() * out));
}

}  // namespace rbc::solver
