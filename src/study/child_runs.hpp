// ChildRuns: `dssdem run` child processes of this process, several at once. Each run is its own
// process so that a case that fails (or crashes) takes no other case, and no MPI rank, with it.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <map>
#include <utility>
#include <vector>

#include "study/run_request.hpp"

namespace study {

class ChildRuns {
 public:
  explicit ChildRuns(int threads_per_run) : threads_per_run_(threads_per_run) {}
  ChildRuns(const ChildRuns&) = delete;
  ChildRuns& operator=(const ChildRuns&) = delete;

  // Writes the case file where it is missing or differs from the request's text, then starts
  // `dssdem run` on it (or `dssdem resume` on its folder, see RunRequest::resume); `tag` comes back
  // from reap(). Throws std::runtime_error if it cannot start.
  void start(std::size_t tag, const RunRequest& request);

  // The runs that have ended since the last call, as (tag, exit code, wall seconds); with `block`,
  // waits for at least one when any is running.
  struct Finished {
    std::size_t tag;
    int exit_code;
    double wall_seconds;
  };
  std::vector<Finished> reap(bool block);

  std::size_t running() const { return running_.size(); }

  // Sends `signal` to every run still going (SIGTERM: each writes its checkpoint and stops).
  void signal_all(int signal) const;

 private:
  struct Child {
    std::size_t tag;
    std::chrono::steady_clock::time_point start;
  };
  int threads_per_run_;
  std::map<pid_t, Child> running_;
};

// Makes sure `path` holds `text` (writing it atomically only where it differs), creating its
// folder; used for case files and for result files sent back by other ranks.
void ensure_file_content(const std::string& path, const std::string& text);

// A file's whole content; empty when it cannot be read.
std::string read_text_file(const std::string& path);

}  // namespace study
