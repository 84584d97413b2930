// The test runner. With RBC_TRAP_FP (the sanitize preset) invalid operations, divisions by zero
// and overflows raise SIGFPE where they happen, so a NaN or inf is caught where it is born rather
// than where a test finally sees it.
#include <gtest/gtest.h>

#if defined(RBC_TRAP_FP)
#include <cfenv>
#endif

int main(int argc, char** argv) {
#if defined(RBC_TRAP_FP)
  feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
#endif
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
