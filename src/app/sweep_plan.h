#pragma once
// Which cases of a study one process runs: a continuation chain (a case, the cases that start
// from it, and so on) is the unit of distribution, because its cases must run in order on one
// file system view. Pure functions of the study, so every machine computes the same plan.
#include <cstddef>
#include <string>
#include <vector>

#include "config/study.h"

namespace rbc::app {

/// The study's cases grouped into continuation chains, each in study order (a case's start case
/// comes before it); chains are ordered by their first case.
std::vector<std::vector<std::size_t>> continuation_chains(const config::Study& st);

/// The shard (0 … shards−1) of every chain: chains are dealt, in order, to the shard with the
/// fewest cases so far (ties: the lowest shard), so shards are balanced and reproducible.
std::vector<int> chain_shards(const std::vector<std::vector<std::size_t>>& chains, int shards);

/// What one invocation of `rbcshape sweep` runs.
struct Selection {
  enum Kind { All, Index, Shard } kind = All;
  long index = 0, per_task = 1;  // Index: cases index·per_task … index·per_task + per_task − 1
  int shard = 0, shards = 1;     // Shard: the chains dealt to shard `shard` of `shards`
};

/// "K/N" → shard K of N (0 ≤ K < N). Throws InputError naming --shard.
Selection parse_shard(const std::string& text);

/// One flag per case: does this selection run it? Throws InputError when the selection is empty
/// (an index past the last case), naming the option and the study's size.
std::vector<bool> selected_cases(const config::Study& st, const Selection& sel);

}  // namespace rbc::app
