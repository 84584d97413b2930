// The build's SIMD level (CMake RBC_SIMD) and the check that turns a processor without it away.
#include <gtest/gtest.h>

#include <string>

#include "util/simd.h"

namespace {

// RBC_EXPECTED_SIMD is what CMake resolved RBC_SIMD to (tests/CMakeLists.txt), not the library's word.
const std::string kLevel = RBC_EXPECTED_SIMD;

TEST(Simd, AProcessorWithBothLevelsRunsEveryBuild) {
  EXPECT_EQ(rbc::simd_mismatch({.avx2 = true, .avx512 = true}), "");
}

TEST(Simd, AProcessorWithoutAvx512IsTurnedAwayOnlyByAnAvx512Build) {
  const std::string m = rbc::simd_mismatch({.avx2 = true, .avx512 = false});
  if (kLevel == "avx512") {
    EXPECT_NE(m.find("no AVX-512"), std::string::npos) << m;
    EXPECT_NE(m.find("-DRBC_SIMD=off"), std::string::npos) << m;
  } else {
    EXPECT_EQ(m, "");
  }
}

TEST(Simd, AProcessorWithoutAvx2IsTurnedAwayByEverySimdBuild) {
  const std::string m = rbc::simd_mismatch({});
  if (kLevel == "off") {
    EXPECT_EQ(m, "");
  } else {
    EXPECT_NE(m.find(kLevel == "avx2" ? "no AVX2" : "no AVX-512"), std::string::npos) << m;
    EXPECT_NE(m.find("-DRBC_SIMD=off"), std::string::npos) << m;
  }
}

// The tests run where they were built, and RBC_SIMD=auto chose what this machine has.
TEST(Simd, ThisProcessorRunsThisBuild) {
  EXPECT_EQ(rbc::simd_mismatch(), "");
}

}  // namespace
