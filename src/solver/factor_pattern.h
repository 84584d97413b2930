#pragma once
// The nonzero pattern of the Cholesky factor L of a symmetric matrix, found from the matrix's
// pattern alone (symbolic factorisation), as the compact copy of a supernodal factor needs it:
// the supernodes' dense blocks pad L with zeros, and the solves should not read them.
#include <vector>

namespace rbc::solver {

struct FactorPattern {
  std::vector<int> p, i;    // compressed columns; each column's rows sorted, the diagonal first
  std::vector<int> parent;  // the elimination tree (−1 at a root)
};

/// The pattern of L for A(perm, perm) = L Lᵀ, A given by its lower triangle in compressed
/// columns (order n, p, i: rows ≥ the column) and row k of the permuted matrix being row
/// perm[k] of A.
FactorPattern factor_pattern(int n, const int* p, const int* i, const int* perm);

}  // namespace rbc::solver
