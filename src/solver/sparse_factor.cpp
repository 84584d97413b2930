#include "solver/sparse_factor.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#ifdef RBC_HAVE_CHOLMOD
#include <cholmod.h>

#include "solver/cholmod_allocator.h"
#include "solver/factor_pattern.h"
#include "solver/triangular_solve.h"
#endif
#if defined(_OPENMP)
#include <omp.h>
#endif

namespace rbc::solver {
namespace {

// solve_rows where no solve of our own takes the rows as they are (a simplicial factor, or
// Eigen's): each three right-hand sides become columns, and the solutions rows again. Three at a
// time, as for one vector: CHOLMOD's solves take their columns in groups whose kernels differ, so
// this keeps the bits of a solve with several vectors those of one vector at a time.
void solve_rows_as_columns(const SparseFactor& f, const double* b, double* x, Eigen::Index rows, int width) {
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const Eigen::OuterStride<> stride(width);
  for (int first = 0; first < width; first += 3) {
    const Eigen::MatrixXd columns = Eigen::Map<const Rows, 0, Eigen::OuterStride<>>(b + first, rows, 3, stride);
    Eigen::Map<Rows, 0, Eigen::OuterStride<>>(x + first, rows, 3, stride) = f.solve(columns);
  }
}

}  // namespace

#ifdef RBC_HAVE_CHOLMOD
namespace {

// CHOLMOD 3's supernodal factorisation forks a fixed four OpenMP threads for its small assembly
// loops (a num_threads clause, so OMP_NUM_THREADS does not reach it): on two cores they
// oversubscribe, and measured with rbc_bench (BM_PreconditionerBuild, full Gauss–Newton) its
// builds took 80 against 42 ms at 2562 vertices, 437 against 269 ms at 10 242 and 3.47 against
// 2.81 s at 40 962, with 100 000 context switches a second. Allowing no active parallel level for
// the call makes every region inside it serial, with no effect on the loops of our own.
class SerialOpenMp {
 public:
#if defined(_OPENMP)
  SerialOpenMp() : levels_(omp_get_max_active_levels()) {
    omp_set_max_active_levels(0);
  }
  ~SerialOpenMp() {
    omp_set_max_active_levels(levels_);
  }

 private:
  int levels_;
#endif
};

// CHOLMOD's view of a compressed lower triangle (no copy; CHOLMOD only reads it).
cholmod_sparse view(const Eigen::SparseMatrix<double>& K) {
  cholmod_sparse A{};
  A.nrow = A.ncol = static_cast<std::size_t>(K.rows());
  A.nzmax = static_cast<std::size_t>(K.nonZeros());
  A.p = const_cast<int*>(K.outerIndexPtr());
  A.i = const_cast<int*>(K.innerIndexPtr());
  A.x = const_cast<double*>(K.valuePtr());
  A.stype = -1;  // symmetric, lower triangle stored
  A.itype = CHOLMOD_INT;
  A.xtype = CHOLMOD_REAL;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  return A;
}

cholmod_dense view(const double* x, Eigen::Index rows, Eigen::Index cols) {
  cholmod_dense B{};
  B.nrow = B.d = static_cast<std::size_t>(rows);
  B.ncol = static_cast<std::size_t>(cols);
  B.nzmax = B.nrow * B.ncol;
  B.x = const_cast<double*>(x);
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  return B;
}

}  // namespace

struct SparseFactor::Impl {
  cholmod_common c;
  cholmod_factor* L = nullptr;
  // Storage::Compact: the solves' copy of L without the zeros that relaxed amalgamation pads the
  // supernodes with (L keeps its supernodal form for the next factorisation). Its pattern is L's
  // true one, found once by a symbolic factorisation (factor_pattern.h; the whole copy, pattern,
  // map and solve set up, took 46 ms at 40 962 vertices, where copying the factor, converting it to
  // simplicial and pruning the copy with cholmod_resymbol took 150 ms); later factorisations only
  // gather its values from L's blocks, at `source`, straight into the solves' supernodes (no
  // allocation, no page faults: the level-4 run took 25 % longer when the copy was made afresh
  // each time; and no copy in the pattern's order between, which at 40 962 vertices with the hinge
  // pattern was 36 MB more to touch first and 36 MB more written and read at each rebuild).
  bool compact_storage = false;  // asked for Storage::Compact
  bool compact = false;          // ... and factorised supernodally, so solved from the copy
  FactorPattern pattern;
  std::vector<std::uint32_t> source;  // the pattern's value k is L's value source[k]
  // The copy's solves with three columns stored row by row (solve_rows: the vertex
  // preconditioner's x, y, z), on two threads (triangular_solve.h); the column-major solves go to
  // cholmod_solve2 with L.
  std::unique_ptr<TriangularSolve> three;

  // False if some entry of the pattern is not in L's blocks (it always is: a supernode's rows
  // are the union of its columns'), or if L's blocks outgrow 32-bit places (4 G entries, 32 GB).
  bool make_compact_copy(const cholmod_sparse& A) {
    if (L->xsize > std::numeric_limits<std::uint32_t>::max()) return false;
    pattern = factor_pattern(static_cast<int>(A.ncol), static_cast<const int*>(A.p), static_cast<const int*>(A.i),
                             static_cast<const int*>(L->Perm));
    // Where each entry of the copy sits in L's blocks: column j of supernode s is the block's
    // column j − super[s], whose rows are s's row list. Each supernode's rows are looked up in a
    // map from row to place (scanning the list for every column instead took 0.11 s at 40 962
    // vertices with the hinge pattern, where the relaxed supernodes are tall and wide).
    const auto* super = static_cast<const int*>(L->super);
    const auto* pi = static_cast<const int*>(L->pi);
    const auto* px = static_cast<const int*>(L->px);
    const auto* rows = static_cast<const int*>(L->s);
    const std::vector<int>&sp = pattern.p, &si = pattern.i;
    source.resize(static_cast<std::size_t>(sp[L->n]));
    std::vector<int> place(L->n, -1);
    for (std::size_t s = 0; s < L->nsuper; ++s) {
      const int nrow = pi[s + 1] - pi[s];
      for (int r = 0; r < nrow; ++r) place[rows[pi[s] + r]] = r;
      for (int j = super[s]; j < super[s + 1]; ++j)
        for (int k = sp[j]; k < sp[j + 1]; ++k) {
          const int r = place[si[k]];
          if (r < j - super[s] || rows[pi[s] + r] != si[k]) return false;  // not in this supernode
          source[k] = static_cast<std::uint32_t>(px[s] + static_cast<std::size_t>(j - super[s]) * nrow + r);
        }
    }
    three = std::make_unique<TriangularSolve>(static_cast<int>(L->n), sp.data(), si.data(),
                                              static_cast<const int*>(L->Perm));
    return true;
  }
  void gather_compact_values() { three->set_values(static_cast<const double*>(L->x), source.data()); }
  // cholmod_solve2's solution and workspace, kept from one solve to the next: cholmod_solve
  // allocates them afresh each time, and at 40 962 vertices the fresh pages of those 3 MB were most
  // of a 9 ms preconditioner application (first touches cost ~12 µs a page on the benchmark
  // machine).
  cholmod_dense *X = nullptr, *Y = nullptr, *E = nullptr;
  Impl() {
    use_huge_pages_for_cholmod();
    cholmod_start(&c);
    c.print = 1;  // errors only: a matrix that is not positive definite is the caller's to report
  }
  ~Impl() {
    for (cholmod_dense** d : {&X, &Y, &E})
      if (*d) cholmod_free_dense(d, &c);
    if (L) cholmod_free_factor(&L, &c);
    cholmod_finish(&c);
  }
  // x = K⁻¹ b for the columns of b (rows × cols, column-major).
  void solve(const double* b, double* x, Eigen::Index rows, Eigen::Index cols) {
    cholmod_dense B = view(b, rows, cols);
    cholmod_solve2(CHOLMOD_A, L, &B, nullptr, &X, nullptr, &Y, &E, &c);
    const double* result = static_cast<const double*>(X->x);
    std::copy(result, result + rows * cols, x);
  }
};

SparseFactor::SparseFactor(Storage storage, int block) : impl_(std::make_unique<Impl>()), block_(block) {
  impl_->compact_storage = storage == Storage::Compact;
}

SparseFactor::~SparseFactor() = default;

// METIS nested dissection rather than CHOLMOD's default (AMD, METIS only where AMD fills badly):
// on the full Gauss–Newton matrix of the discocyte it gave 1.51 M factor entries against AMD's
// 1.87 M at 2562 vertices and 39.9 M against 55.4 M at 40 962, and the solves with the smaller
// factor are faster too. Ordered on the graph of the block×block blocks (the vertices), expanded
// to their rows: the same nested dissection on a graph a third the size and a ninth the edges
// (docs/stability.md has the measurements). A CHOLMOD built without METIS falls back to its
// default ordering.
void SparseFactor::analyse(const Eigen::SparseMatrix<double>& K) {
  cholmod_common& c = impl_->c;
  cholmod_sparse A = view(K);
  const int n = static_cast<int>(K.rows()), b = block_, m = n / b;
  // A compact matrix is factorised simplicially (LDLᵀ, no BLAS) below 10 000 rows: the level-4
  // discocyte took 0.227 s against 0.239 s supernodally, level 5 the same either way (1.23 s),
  // level 6 0.9 s less supernodally (9.9 against 10.8 s; five and three runs).
  impl_->compact = impl_->compact_storage && n >= 10000;
  const bool supernodal = !impl_->compact_storage || impl_->compact;
  c.supernodal = supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
  c.final_ll = supernodal;  // the simplicial factor stays LDLᵀ
  if (impl_->compact) {
    // Wider amalgamation than CHOLMOD's default (4, 16, 48 columns; 0.8, 0.1, 0.05 zeros): the
    // vertex matrix's supernodes are small, and the BLAS works better on fewer, larger ones. At
    // 40 962 vertices (rbc_bench, one thread) the numeric factorisation took 45 ms against
    // 121 ms with the defaults and 165 ms for CHOLMOD's simplicial LDLᵀ before (46 ms with the
    // gather into the solves' copy). The padding (4.95 M entries against L's 1.79 M) would cost
    // the memory-bound solves twice the time, so they read the compact copy instead.
    const double columns[3] = {16, 64, 128}, zeros[3] = {0.8, 0.3, 0.15};
    std::copy(columns, columns + 3, c.nrelax);
    std::copy(zeros, zeros + 3, c.zrelax);
  }
  // The block graph: column j of it has the blocks below the diagonal of scalar column b·j.
  Eigen::SparseMatrix<double> G(m, m);
  {
    std::vector<Eigen::Triplet<double>> t;
    for (int j = 0; j < m; ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(K, b * j); it; ++it)
        if (it.row() % b == 0) t.emplace_back(static_cast<int>(it.row()) / b, j, 1.0);
    G.setFromTriplets(t.begin(), t.end());
    G.makeCompressed();
  }
  cholmod_sparse Gc = view(G);
  std::vector<int> coarse(m), perm(n);
  if (cholmod_metis(&Gc, nullptr, 0, 0, coarse.data(), &c)) {
    for (int v = 0; v < m; ++v)
      for (int k = 0; k < b; ++k) perm[b * v + k] = b * coarse[v] + k;
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_GIVEN;
    impl_->L = cholmod_analyze_p(&A, perm.data(), nullptr, 0, &c);
  } else {
    c.status = CHOLMOD_OK;
    c.nmethods = 0;
    impl_->L = cholmod_analyze(&A, &c);
  }
}

bool SparseFactor::factorize(const Eigen::SparseMatrix<double>& K) {
  if (!impl_->L) analyse(K);
  if (!impl_->L) return false;
  cholmod_sparse A = view(K);
  const SerialOpenMp serial;
  cholmod_factorize(&A, impl_->L, &impl_->c);
  const cholmod_factor& L = *impl_->L;
  if (impl_->c.status != CHOLMOD_OK || L.minor != L.n) return false;
  if (!L.is_super) {  // an LDLᵀ of an indefinite matrix can exist: refuse it as the LLᵀ would
    const int* p = static_cast<const int*>(L.p);
    const double* x = static_cast<const double*>(L.x);
    for (std::size_t j = 0; j < L.n; ++j)
      if (!(x[p[j]] > 0)) return false;
  }
  // Without the copy (never seen), the solves take L itself, padding and all.
  if (impl_->compact && !impl_->three && !impl_->make_compact_copy(A)) impl_->compact = false;
  if (impl_->compact) impl_->gather_compact_values();
  return true;
}

Eigen::MatrixXd SparseFactor::solve(const Eigen::MatrixXd& b) const {
  Eigen::MatrixXd x;
  solve(b, x);
  return x;
}

void SparseFactor::solve(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) const {
  x.resize(b.rows(), b.cols());
  impl_->solve(b.data(), x.data(), b.rows(), b.cols());
}

Eigen::VectorXd SparseFactor::solve(const Eigen::VectorXd& b) const {
  Eigen::VectorXd x(b.rows());
  impl_->solve(b.data(), x.data(), b.rows(), 1);
  return x;
}

void SparseFactor::solve_rows(const double* b, double* x, Eigen::Index rows, int width) const {
  if (impl_->three) return impl_->three->solve(b, x, width);
  solve_rows_as_columns(*this, b, x, rows, width);
}

const char* SparseFactor::backend() {
  return "cholmod (METIS ordering)";
}

#else  // Eigen's simplicial LDLᵀ, AMD ordering

struct SparseFactor::Impl {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
  bool analysed = false;
};

SparseFactor::SparseFactor(Storage, int block) : impl_(std::make_unique<Impl>()), block_(block) {}
SparseFactor::~SparseFactor() = default;

void SparseFactor::analyse(const Eigen::SparseMatrix<double>& K) {
  impl_->ldlt.analyzePattern(K);
  impl_->analysed = true;
}

bool SparseFactor::factorize(const Eigen::SparseMatrix<double>& K) {
  if (!impl_->analysed) analyse(K);
  impl_->ldlt.factorize(K);
  // As with CHOLMOD's LDLᵀ above: an indefinite matrix is refused, not factorised.
  return impl_->ldlt.info() == Eigen::Success && impl_->ldlt.vectorD().minCoeff() > 0;
}

Eigen::VectorXd SparseFactor::solve(const Eigen::VectorXd& b) const {
  return impl_->ldlt.solve(b);
}
Eigen::MatrixXd SparseFactor::solve(const Eigen::MatrixXd& b) const {
  return impl_->ldlt.solve(b);
}
void SparseFactor::solve(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) const {
  x = impl_->ldlt.solve(b);
}
void SparseFactor::solve_rows(const double* b, double* x, Eigen::Index rows, int width) const {
  solve_rows_as_columns(*this, b, x, rows, width);
}
const char* SparseFactor::backend() {
  return "eigen simplicial LDLT";
}

#endif

}  // namespace rbc::solver
