// Helpers of the reliability tests: start the dssdem binary as a child process (its output in a
// file), watch its checkpoints, signal it, wait for it.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace reliability {

namespace fs = std::filesystem;

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Starts `dssdem args...` with stdout and stderr into `log`; returns its pid.
inline pid_t start(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> all = {DSSDEM_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = 0;
  const int err = posix_spawn(&pid, DSSDEM_BINARY, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return err == 0 ? pid : -1;
}

// Waits for the child; returns its exit code, or 128 + the signal that ended it.
inline int wait_for(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Runs `dssdem args...` to its end; returns its exit code.
inline int run(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = start(args, log);
  return pid > 0 ? wait_for(pid) : -1;
}

// The largest step among the checkpoint files of a results folder (-1: none yet).
inline std::int64_t newest_checkpoint_step(const fs::path& dir) {
  std::int64_t best = -1;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "checkpoint", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("step-", 0) != 0 || e.path().extension() != ".ckpt") continue;
    best = std::max<std::int64_t>(best, std::stoll(name.substr(5, 12)));
  }
  return best;
}

// Sends `sig` to the child once it has a checkpoint at or past `step`; returns its exit code
// (128 + sig when the signal ended it), or -1 if it ended before reaching the step.
inline int signal_at_checkpoint(pid_t pid, const fs::path& dir, std::int64_t step, int sig) {
  for (;;) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return -1;
    if (newest_checkpoint_step(dir) >= step) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, sig);
  return wait_for(pid);
}

}  // namespace reliability
