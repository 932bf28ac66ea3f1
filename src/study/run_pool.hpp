// RunPool: runs a batch of `dssdem run` requests, as many at once as the machine (or the MPI job)
// allows, and says when each ends. Without MPI every run is a child process of this one; under
// mpirun or srun, rank 0 keeps the queue, runs its own share as children and hands the rest to the
// other ranks (each of which runs them as its own children and sends the result files back), so
// the results are gathered on rank 0 whether or not the nodes share a file system.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "study/mpi_session.hpp"
#include "study/run_request.hpp"

namespace study {

struct PoolOptions {
  int jobs = 0;             // runs at once on each rank; 0: the rank's cores / threads_per_run
  int threads_per_run = 1;  // OpenMP threads of each run
};

// The runs a rank starts at once: `jobs`, or its share of the node's cores. A rank bound to some
// cores (mpirun's default binding) counts those; an unbound rank counts the node's cores shared
// among the node's ranks.
int slots_for_this_rank(const PoolOptions& options, const MpiSession* mpi);

class RunPool {
 public:
  // On rank 0 (or without MPI). Under MPI it waits for every other rank to say how many runs it
  // takes at once.
  RunPool(const PoolOptions& options, MpiSession* mpi);
  ~RunPool();  // tells the other ranks to stop
  RunPool(const RunPool&) = delete;
  RunPool& operator=(const RunPool&) = delete;

  // Runs every request and returns their outcomes in the same order; `on_done(k, outcome)` is
  // called on this thread as each run ends, in the order they end. Once `stop()` says so (it is
  // asked every few milliseconds), no more runs start and the running ones are sent SIGTERM
  // (each checkpoints and ends with 130); runs never started keep the outcome exit code -1.
  using DoneFn = std::function<void(std::size_t, const RunOutcome&)>;
  using StopFn = std::function<bool()>;
  std::vector<RunOutcome> run(const std::vector<RunRequest>& requests, const DoneFn& on_done = {},
                              const StopFn& stop = {});

  int total_slots() const;
  std::string describe() const;  // e.g. "2 runs at once: 1 on rank 0, 1 on 1 other rank"

 private:
  PoolOptions options_;
  MpiSession* mpi_;
  int local_slots_;
  std::vector<int> remote_slots_;  // by rank; [0] unused
  std::vector<std::string> remote_nodes_;
};

// The loop of ranks other than 0: runs what rank 0 sends until it says stop. Returns 0.
int serve_runs(MpiSession& mpi, const PoolOptions& options);

}  // namespace study
