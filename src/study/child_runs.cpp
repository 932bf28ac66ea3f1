#include "study/child_runs.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "results/checkpoint.hpp"
#include "results/run_outputs.hpp"

extern char** environ;

namespace study {

namespace fs = std::filesystem;

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void ensure_file_content(const std::string& path, const std::string& text) {
  std::error_code ec;
  if (fs::exists(path, ec) && read_text_file(path) == text) return;  // e.g. a shared file system
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) {
    fs::create_directories(parent, ec);
    if (ec)
      throw std::runtime_error(
          fmt::format("{}: cannot create the folder: {}", parent.string(), ec.message()));
  }
  io::write_file_atomically(path, text);
}

void ChildRuns::start(std::size_t tag, const RunRequest& r) {
  ensure_file_content(r.case_file, r.case_text);
  std::error_code ec;
  const fs::path parent = fs::path(r.out_dir).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  const std::string threads = std::to_string(threads_per_run_);
  std::vector<std::string> args;
  if (r.resume && results::has_checkpoint(r.out_dir)) {
    args = {"/proc/self/exe", "resume", r.out_dir, "--threads", threads, "--quiet"};
    args.insert(args.end(), r.resume_args.begin(), r.resume_args.end());
  } else {
    args = {"/proc/self/exe", "run",   r.case_file, "--out",  r.out_dir,
            "--threads",      threads, "--quiet",   "--force"};
    args.insert(args.end(), r.run_args.begin(), r.run_args.end());
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  // A resumed run adds to the output of its first part.
  const std::string out = r.out_dir + ".out";
  const int mode = O_WRONLY | O_CREAT | (args[1] == "resume" ? O_APPEND : O_TRUNC);
  posix_spawn_file_actions_addopen(&actions, 2, out.c_str(), mode, 0644);
  posix_spawn_file_actions_adddup2(&actions, 2, 1);
  pid_t pid = 0;
  // posix_spawn (a vfork-like clone in glibc) rather than fork: an MPI rank's registered memory
  // is never copied, which is what OpenMPI's warning about fork() is about.
  const int err = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) {
    throw std::runtime_error(
        fmt::format("cannot start a run for {}: {}", r.label, std::strerror(err)));
  }
  running_[pid] = {tag, std::chrono::steady_clock::now()};
}

void ChildRuns::signal_all(int signal) const {
  for (const auto& [pid, child] : running_) kill(pid, signal);
}

std::vector<ChildRuns::Finished> ChildRuns::reap(bool block) {
  std::vector<Finished> done;
  while (!running_.empty()) {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, (block && done.empty()) ? 0 : WNOHANG);
    if (pid == 0) break;  // none has ended yet
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = running_.find(pid);
    if (it == running_.end()) continue;  // not one of ours (e.g. gnuplot of an earlier report)
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.start).count();
    done.push_back({it->second.tag, code, wall});
    running_.erase(it);
  }
  return done;
}

}  // namespace study
