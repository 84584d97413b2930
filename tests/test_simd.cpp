// The build's SIMD level (CMake RBC_SIMD) and the check that turns a processor without it away.
#include <gtest/gtest.h>

#include <string>

#include "util/simd.h"

namespace {

TEST(Simd, AProcessorWithAvx2RunsEveryBuild) {
  EXPECT_EQ(rbc::simd_mismatch(true), "");
}

// RBC_EXPECTED_SIMD is what CMake resolved RBC_SIMD to (tests/CMakeLists.txt), not the library's word.
TEST(Simd, AProcessorWithoutAvx2IsTurnedAwayOnlyByAnAvx2Build) {
  const std::string m = rbc::simd_mismatch(false);
  if (std::string(RBC_EXPECTED_SIMD) == "avx2") {
    EXPECT_NE(m.find("no AVX2"), std::string::npos) << m;
    EXPECT_NE(m.find("-DRBC_SIMD=off"), std::string::npos) << m;
  } else {
    EXPECT_EQ(m, "");
  }
}

// The tests run where they were built, and RBC_SIMD=auto chose what this machine has.
TEST(Simd, ThisProcessorRunsThisBuild) {
  EXPECT_EQ(rbc::simd_mismatch(), "");
}

}  // namespace
