#include "app/sweep_plan.h"

#include <algorithm>
#include <map>

#include "util/error.h"

namespace rbc::app {

std::vector<std::vector<std::size_t>> continuation_chains(const config::Study& st) {
  std::map<std::string, std::size_t> index;
  std::vector<std::size_t> chain_of(st.cases.size());
  std::vector<std::vector<std::size_t>> chains;
  for (std::size_t i = 0; i < st.cases.size(); ++i) {
    const config::StudyCase& c = st.cases[i];
    index[c.name] = i;
    if (c.start_from.empty()) {  // load_study guarantees a start case is listed earlier
      chain_of[i] = chains.size();
      chains.emplace_back();
    } else {
      chain_of[i] = chain_of[index.at(c.start_from)];
    }
    chains[chain_of[i]].push_back(i);
  }
  return chains;
}

std::vector<int> chain_shards(const std::vector<std::vector<std::size_t>>& chains, int shards) {
  std::vector<std::size_t> load(static_cast<std::size_t>(shards), 0);
  std::vector<int> shard(chains.size());
  for (std::size_t c = 0; c < chains.size(); ++c) {
    const auto lightest = std::min_element(load.begin(), load.end());
    shard[c] = static_cast<int>(lightest - load.begin());
    *lightest += chains[c].size();
  }
  return shard;
}

Selection parse_shard(const std::string& text) {
  Selection s;
  s.kind = Selection::Shard;
  const std::size_t slash = text.find('/');
  try {
    std::size_t used = 0;
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    s.shard = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("trailing characters");
    s.shards = std::stoi(text.substr(slash + 1), &used);
    if (used != text.size() - slash - 1) throw std::invalid_argument("trailing characters");
  } catch (const std::exception&) {
    throw InputError("--shard " + text + ": expected K/N, e.g. 0/3 (shards are numbered 0 … N−1)");
  }
  if (s.shards < 1 || s.shard < 0 || s.shard >= s.shards)
    throw InputError("--shard " + text + ": K must lie in 0 … N−1 and N ≥ 1");
  return s;
}

std::vector<bool> selected_cases(const config::Study& st, const Selection& sel) {
  const std::size_t n = st.cases.size();
  std::vector<bool> chosen(n, sel.kind == Selection::All);
  if (sel.kind == Selection::Index) {
    if (sel.index < 0 || sel.per_task < 1)
      throw InputError("--index " + std::to_string(sel.index) + " --per-task " + std::to_string(sel.per_task) +
                       ": expected index ≥ 0 and per-task ≥ 1");
    const std::size_t first = static_cast<std::size_t>(sel.index * sel.per_task);
    if (first >= n)
      throw InputError("--index " + std::to_string(sel.index) + ": the study has " + std::to_string(n) +
                       " cases, so with --per-task " + std::to_string(sel.per_task) + " the last index is " +
                       std::to_string((n - 1) / static_cast<std::size_t>(sel.per_task)));
    for (std::size_t i = first; i < std::min(n, first + static_cast<std::size_t>(sel.per_task)); ++i) chosen[i] = true;
  } else if (sel.kind == Selection::Shard) {
    const auto chains = continuation_chains(st);
    const std::vector<int> shard = chain_shards(chains, sel.shards);
    for (std::size_t c = 0; c < chains.size(); ++c)
      if (shard[c] == sel.shard)
        for (std::size_t i : chains[c]) chosen[i] = true;
  }
  return chosen;
}

}  // namespace rbc::app
