// Which cases a split sweep runs: chains stay whole and in order, shards are balanced and
// cover every case once, array indices cover every case once, and bad selections are refused.
#include <gtest/gtest.h>

#include "app/sweep_plan.h"
#include "util/error.h"

namespace rbc::app {
namespace {

config::Study study_of(const std::vector<std::pair<std::string, std::string>>& cases) {
  config::Study st;
  for (const auto& [name, from] : cases) st.cases.push_back({name, "", {}, from});
  return st;
}

// A: A1 ← A, A2 ← A1, B, C: C1 ← C, and a branch A3 ← A (still A's chain).
const config::Study kStudy =
    study_of({{"A", ""}, {"A1", "A"}, {"B", ""}, {"A2", "A1"}, {"C", ""}, {"C1", "C"}, {"A3", "A"}});

TEST(SweepPlan, ChainsFollowStartCasesInStudyOrder) {
  const auto chains = continuation_chains(kStudy);
  ASSERT_EQ(chains.size(), 3u);
  EXPECT_EQ(chains[0], (std::vector<std::size_t>{0, 1, 3, 6}));
  EXPECT_EQ(chains[1], (std::vector<std::size_t>{2}));
  EXPECT_EQ(chains[2], (std::vector<std::size_t>{4, 5}));
}

TEST(SweepPlan, ShardsKeepChainsWholeAndCoverEveryCaseOnce) {
  for (int n = 1; n <= 5; ++n) {
    std::vector<int> seen(kStudy.cases.size(), 0);
    for (int k = 0; k < n; ++k) {
      Selection s;
      s.kind = Selection::Shard, s.shard = k, s.shards = n;
      const std::vector<bool> chosen = selected_cases(kStudy, s);
      for (std::size_t i = 0; i < chosen.size(); ++i) seen[i] += chosen[i];
      for (const auto& chain : continuation_chains(kStudy))  // all of a chain or none of it
        for (std::size_t i : chain) EXPECT_EQ(chosen[i], chosen[chain.front()]) << "shard " << k << "/" << n;
    }
    for (int c : seen) EXPECT_EQ(c, 1) << n << " shards";
  }
  // Greedy by size: the 4-case chain alone on shard 0, the two short chains together on shard 1.
  EXPECT_EQ(chain_shards(continuation_chains(kStudy), 2), (std::vector<int>{0, 1, 1}));
}

TEST(SweepPlan, IndexTasksCoverEveryCaseOnce) {
  std::vector<int> seen(kStudy.cases.size(), 0);
  for (long i = 0; i < 3; ++i) {
    Selection s;
    s.kind = Selection::Index, s.index = i, s.per_task = 3;
    const std::vector<bool> chosen = selected_cases(kStudy, s);
    for (std::size_t c = 0; c < chosen.size(); ++c) seen[c] += chosen[c];
  }
  for (int c : seen) EXPECT_EQ(c, 1);
  Selection past;
  past.kind = Selection::Index, past.index = 3, past.per_task = 3;
  try {
    selected_cases(kStudy, past);
    FAIL() << "an index past the last case must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the study has 7 cases, so with --per-task 3 the last index is 2"),
              std::string::npos)
        << e.what();
  }
}

TEST(SweepPlan, ShardTextIsParsedOrRefused) {
  const Selection s = parse_shard("2/3");
  EXPECT_EQ(s.kind, Selection::Shard);
  EXPECT_EQ(s.shard, 2);
  EXPECT_EQ(s.shards, 3);
  for (const char* bad : {"3/3", "-1/3", "1", "1/0", "a/3", "1/3x"}) EXPECT_THROW(parse_shard(bad), InputError) << bad;
}

}  // namespace
}  // namespace rbc::app
