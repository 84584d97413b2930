// `rbcshape sweep --mpi`: a manager–worker sweep. Rank 0 owns the sweep folder and hands out
// continuation chains, one at a time, to whichever rank asks; each worker runs its chain exactly
// as the local sweep would (child processes, checkpoints, skips). Chains are handed out
// dynamically because their lengths and costs differ widely (a cold discocyte against a
// 13-step stretch). The folders on the shared file system are the result, so results.csv is
// the serial sweep's.
#include <cstdio>

#include "app/mpi_link.h"
#include "app/sweep_plan.h"
#include "app/sweep_runner.h"

namespace rbc::app {
namespace {

// Messages are one long: a worker sends kReady (first), the chain it finished, or kStopping
// (interrupted: it takes no more work); rank 0 answers with a chain or kNoWork.
constexpr long kReady = -1, kStopping = -2, kNoWork = -1;

// Rank 0: hands out every chain that has an unfinished case, then gathers results.csv.
int manage(const SweepArgs& a, const MpiLink& mpi) {
  SweepRunner runner(a);
  mpi.barrier();  // the folder exists: the workers may start
  const config::Study& st = runner.study();
  const std::vector<io::CaseOutcome> before = runner.scan(true);
  std::vector<long> todo;
  const auto chains = continuation_chains(st);
  for (std::size_t c = 0; c < chains.size(); ++c)
    for (std::size_t i : chains[c])
      if (before[i].state != "done") {
        todo.push_back(static_cast<long>(c));
        break;
      }
  if (!a.quiet)
    std::fprintf(stderr, "sweep %s --mpi: %zu cases in %zu chains, %zu chains to run on %d worker ranks\n",
                 st.name.c_str(), st.cases.size(), chains.size(), todo.size(), mpi.size() - 1);
  std::size_t next = 0, done = 0;
  int active = mpi.size() - 1;
  while (active > 0) {
    int from = 0;
    const long msg = mpi.receive(from);
    if (msg == kStopping) {
      --active;
      continue;
    }
    if (msg >= 0 && !a.quiet)
      std::fprintf(stderr, "chain %ld (%zu case%s) done on rank %d [%zu/%zu chains]\n", msg,
                   chains[static_cast<std::size_t>(msg)].size(),
                   chains[static_cast<std::size_t>(msg)].size() == 1 ? "" : "s", from, ++done, todo.size());
    const long reply = next < todo.size() ? todo[next++] : kNoWork;
    if (reply == kNoWork) --active;
    mpi.send(reply, from);
  }
  const std::vector<io::CaseOutcome> out = runner.scan(false);
  runner.write_results(out);
  const int code = runner.tally(out, std::vector<bool>(out.size(), true), " (mpi)");
  if (!a.quiet) std::fprintf(stderr, "%s\n", runner.results_path().c_str());
  return code;
}

// Any other rank: runs the chains rank 0 hands it until there are none.
void work(const SweepArgs& a, const MpiLink& mpi) {
  mpi.barrier();  // wait for rank 0 to create the sweep folder
  SweepRunner runner(a, /*owner=*/false);
  const auto chains = continuation_chains(runner.study());
  const std::string tag = "rank " + std::to_string(mpi.rank()) + ": ";
  long msg = kReady;
  for (;;) {
    mpi.send(msg, 0);
    if (msg == kStopping) return;
    int from = 0;
    const long chain = mpi.receive(from);
    if (chain == kNoWork) return;
    std::vector<bool> selected(runner.study().cases.size(), false);
    for (std::size_t i : chains[static_cast<std::size_t>(chain)]) selected[i] = true;
    std::vector<io::CaseOutcome> out = runner.scan(true);
    runner.run(out, selected, /*write_results=*/false, tag);
    msg = runner.interrupted() ? kStopping : chain;
  }
}

}  // namespace

int sweep_mpi(const SweepArgs& a) {
  MpiLink mpi;
  int code = kOk;
  try {
    if (mpi.size() == 1) {  // no workers: rank 0 runs the whole sweep itself
      SweepArgs serial = a;
      serial.mpi = false;
      code = sweep(serial);
    } else if (mpi.rank() == 0) {
      code = manage(a, mpi);
    } else {
      work(a, mpi);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rbcshape sweep --mpi (rank %d): %s\n", mpi.rank(), e.what());
    mpi.abort(kBadInput);
  }
  return mpi.broadcast(code);  // every rank exits as rank 0 does
}

}  // namespace rbc::app
