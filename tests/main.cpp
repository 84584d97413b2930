// The test runner. With RBC_TRAP_FP (the sanitize preset) invalid operations, divisions by zero
// and overflows raise SIGFPE where they happen, so a NaN or inf is caught where it is born rather
// than where a test finally sees it.
#include <gtest/gtest.h>

#include "solver/sparse_factor.h"

#if defined(RBC_TRAP_FP)
#include <cfenv>
#endif

int main(int argc, char** argv) {
#if defined(RBC_TRAP_FP)
  feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
#endif
  // CHOLMOD's allocator as the command-line tool sets it, so that every factorisation the tests
  // make runs on it.
  rbc::solver::SparseFactor::use_huge_pages();
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
