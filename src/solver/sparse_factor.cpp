#include "solver/sparse_factor.h"

#ifdef RBC_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

namespace rbc::solver {

struct SparseFactor::Impl {
#ifdef RBC_HAVE_CHOLMOD
  Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Lower> llt;
#else
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int> > llt;
#endif
  bool analysed = false;
};

SparseFactor::SparseFactor([[maybe_unused]] Storage storage) : impl_(std::make_unique<Impl>()) {
#ifdef RBC_HAVE_CHOLMOD
  impl_->llt.setMode(storage == Storage::Supernodal ? Eigen::CholmodSupernodalLLt : Eigen::CholmodLDLt);
#endif
}

void SparseFactor::analyse(const Eigen::SparseMatrix<double>& K) {
#ifdef RBC_HAVE_CHOLMOD
  // METIS nested dissection rather than CHOLMOD's default (AMD, METIS only where AMD fills
  // badly): on the full Gauss–Newton matrix of the discocyte it gave 1.51 M factor entries
  // against AMD's 1.87 M at 2562 vertices (analysis 31 + factorisation 135 ms against 13 + 170)
  // and 39.9 M against 55.4 M at 40 962 (0.63 + 2.74 s against 0.20 + 4.34 s); the solves with
  // the smaller factor are faster too. A CHOLMOD built without METIS falls back to its default.
  cholmod_common& c = impl_->llt.cholmod();
  c.nmethods = 1;
  c.method[0].ordering = CHOLMOD_METIS;
  impl_->llt.analyzePattern(K);
  if (c.status == CHOLMOD_OK && c.selected >= 0) return;
  c.nmethods = 0;
  c.status = CHOLMOD_OK;
#endif
  impl_->llt.analyzePattern(K);
}
SparseFactor::~SparseFactor() = default;

bool SparseFactor::factorize(const Eigen::SparseMatrix<double>& K) {
  if (!impl_->analysed) analyse(K);
  impl_->analysed = true;
  impl_->llt.factorize(K);
  return impl_->llt.info() == Eigen::Success;
}

Eigen::VectorXd SparseFactor::solve(const Eigen::VectorXd& b) const {
  return impl_->llt.solve(b);
}

Eigen::MatrixXd SparseFactor::solve(const Eigen::MatrixXd& b) const {
  return impl_->llt.solve(b);
}

const char* SparseFactor::backend() {
#ifdef RBC_HAVE_CHOLMOD
  return "cholmod (METIS ordering)";
#else
  return "eigen simplicial LDLT";
#endif
}

}  // namespace rbc::solver
