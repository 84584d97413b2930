#include "solver/sparse_factor.h"

#ifdef RBC_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

namespace rbc::solver {

struct SparseFactor::Impl {
#ifdef RBC_HAVE_CHOLMOD
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt;
#else
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int> > llt;
#endif
  bool analysed = false;
};

SparseFactor::SparseFactor() : impl_(std::make_unique<Impl>()) {}
SparseFactor::~SparseFactor() = default;

bool SparseFactor::factorize(const Eigen::SparseMatrix<double>& K) {
  if (!impl_->analysed) impl_->llt.analyzePattern(K);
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
  return "cholmod supernodal LLT";
#else
  return "eigen simplicial LDLT";
#endif
}

}  // namespace rbc::solver
