#include "study/run_pool.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <deque>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "study/child_runs.hpp"

namespace study {

namespace {

// Message tags between rank 0 and the others.
constexpr int kTagHello = 1;  // worker -> 0: {"slots": n, "node": name}
constexpr int kTagWork = 2;   // 0 -> worker: {"tag": k, "request": {...}}
constexpr int kTagDone =
    3;  // worker -> 0: {"tag": k, "exit_code": c, "wall_seconds": s, "files": {...}}
constexpr int kTagStop = 4;  // 0 -> worker

constexpr auto kPollPause = std::chrono::milliseconds(20);

// The files of a results folder that rank 0 needs (the study's tables and reports read them).
const std::vector<std::string> kResultFiles = {"summary.json", "history.csv", "log.txt",
                                               "case.toml"};

std::string dump(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

nlohmann::json request_json(const RunRequest& r) {
  return {{"label", r.label},
          {"case_file", r.case_file},
          {"case_text", r.case_text},
          {"out_dir", r.out_dir},
          {"run_args", r.run_args},
          {"resume", r.resume},
          {"resume_args", r.resume_args}};
}

RunRequest request_from_json(const nlohmann::json& j) {
  RunRequest r;
  r.label = j.at("label").get<std::string>();
  r.case_file = j.at("case_file").get<std::string>();
  r.case_text = j.at("case_text").get<std::string>();
  r.out_dir = j.at("out_dir").get<std::string>();
  r.run_args = j.at("run_args").get<std::vector<std::string>>();
  r.resume = j.at("resume").get<bool>();
  r.resume_args = j.at("resume_args").get<std::vector<std::string>>();
  return r;
}

}  // namespace

int slots_for_this_rank(const PoolOptions& o, const MpiSession* mpi) {
  if (o.jobs > 0) return o.jobs;
  int cores = omp_get_num_procs();  // the cores this process may run on (its affinity mask)
  const long online = sysconf(_SC_NPROCESSORS_ONLN);
  if (mpi && mpi->ranks_on_this_node() > 1 && online > 0 && cores >= online) {
    cores = std::max(1, cores / mpi->ranks_on_this_node());  // unbound: share the node
  }
  return std::max(1, cores / std::max(1, o.threads_per_run));
}

RunPool::RunPool(const PoolOptions& options, MpiSession* mpi)
    : options_(options), mpi_(mpi), local_slots_(slots_for_this_rank(options, mpi)) {
  if (!mpi_) return;
  remote_slots_.assign(static_cast<std::size_t>(mpi_->size()), 0);
  remote_nodes_.assign(static_cast<std::size_t>(mpi_->size()), "");
  for (int k = 1; k < mpi_->size(); ++k) {
    const MpiMessage m = mpi_->receive();
    if (m.tag != kTagHello)
      throw std::runtime_error(
          fmt::format("MPI: rank {} sent tag {} before its hello", m.source, m.tag));
    const nlohmann::json j = nlohmann::json::parse(m.text);
    remote_slots_[static_cast<std::size_t>(m.source)] = j.at("slots").get<int>();
    remote_nodes_[static_cast<std::size_t>(m.source)] = j.at("node").get<std::string>();
  }
}

RunPool::~RunPool() {
  if (!mpi_) return;
  for (int k = 1; k < mpi_->size(); ++k) {
    try {
      mpi_->send(k, kTagStop, "");
    } catch (const std::exception&) {
      // A rank that cannot be told ends with the job anyway.
    }
  }
}

int RunPool::total_slots() const {
  int n = local_slots_;
  for (int s : remote_slots_) n += s;
  return n;
}

std::string RunPool::describe() const {
  if (!mpi_ || mpi_->size() == 1) {
    return fmt::format("{} run(s) at once, {} thread(s) each", local_slots_,
                       options_.threads_per_run);
  }
  int remote = 0;
  for (int s : remote_slots_) remote += s;
  return fmt::format(
      "{} run(s) at once over {} MPI ranks ({} on rank 0 at {}, {} on the other {}), "
      "{} thread(s) each",
      total_slots(), mpi_->size(), local_slots_, mpi_->node_name(), remote, mpi_->size() - 1,
      options_.threads_per_run);
}

std::vector<RunOutcome> RunPool::run(const std::vector<RunRequest>& requests, const DoneFn& on_done,
                                     const StopFn& stop) {
  std::vector<RunOutcome> outcomes(requests.size());
  std::deque<std::size_t> pending;
  for (std::size_t k = 0; k < requests.size(); ++k) pending.push_back(k);
  ChildRuns local(options_.threads_per_run);
  std::vector<int> busy(remote_slots_.size(), 0);
  std::size_t finished = 0, remote_outstanding = 0;
  auto record = [&](std::size_t k, const RunOutcome& o) {
    outcomes[k] = o;
    ++finished;
    if (on_done) on_done(k, o);
  };

  bool stopping = false;
  while (finished < requests.size()) {
    if (!stopping && stop && stop()) {
      // No more starts; the local runs are asked to checkpoint and stop. Runs on other ranks end
      // as they would (their results still come back).
      stopping = true;
      finished += pending.size();
      pending.clear();
      local.signal_all(SIGTERM);
    }
    if (finished == requests.size()) break;
    while (!pending.empty() && static_cast<int>(local.running()) < local_slots_) {
      local.start(pending.front(), requests[pending.front()]);
      pending.pop_front();
    }
    for (std::size_t r = 1; r < remote_slots_.size() && !pending.empty(); ++r) {
      while (!pending.empty() && busy[r] < remote_slots_[r]) {
        const std::size_t k = pending.front();
        pending.pop_front();
        mpi_->send(static_cast<int>(r), kTagWork,
                   dump({{"tag", k}, {"request", request_json(requests[k])}}));
        ++busy[r];
        ++remote_outstanding;
      }
    }
    bool progress = false;
    for (const ChildRuns::Finished& f : local.reap(false)) {
      record(f.tag, {f.exit_code, 0, f.wall_seconds});
      progress = true;
    }
    while (mpi_) {
      const std::optional<MpiMessage> m = mpi_->poll();
      if (!m) break;
      if (m->tag != kTagDone) continue;
      const nlohmann::json j = nlohmann::json::parse(m->text);
      const std::size_t k = j.at("tag").get<std::size_t>();
      // Gather the results on rank 0 (unchanged files of a shared file system are left alone).
      for (const auto& [name, text] : j.at("files").items()) {
        const std::string path =
            name == ".out" ? requests[k].out_dir + ".out" : requests[k].out_dir + "/" + name;
        ensure_file_content(path, text.get<std::string>());
      }
      --busy[static_cast<std::size_t>(m->source)];
      --remote_outstanding;
      record(k, {j.at("exit_code").get<int>(), m->source, j.at("wall_seconds").get<double>()});
      progress = true;
    }
    if (progress || finished == requests.size()) continue;
    if (remote_outstanding == 0 && local.running() > 0 && !stop) {
      for (const ChildRuns::Finished& f : local.reap(true))
        record(f.tag, {f.exit_code, 0, f.wall_seconds});
    } else {
      std::this_thread::sleep_for(kPollPause);
    }
  }
  return outcomes;
}

int serve_runs(MpiSession& mpi, const PoolOptions& options) {
  const int slots = slots_for_this_rank(options, &mpi);
  mpi.send(0, kTagHello, dump({{"slots", slots}, {"node", mpi.node_name()}}));
  ChildRuns children(options.threads_per_run);
  std::map<std::size_t, RunRequest> running;  // by rank 0's tag
  while (true) {
    for (const ChildRuns::Finished& f : children.reap(false)) {
      const RunRequest& r = running.at(f.tag);
      nlohmann::json files = nlohmann::json::object();
      for (const std::string& name : kResultFiles) {
        const std::string text = read_text_file(r.out_dir + "/" + name);
        if (!text.empty()) files[name] = text;
      }
      files[".out"] = read_text_file(r.out_dir + ".out");
      mpi.send(0, kTagDone,
               dump({{"tag", f.tag},
                     {"exit_code", f.exit_code},
                     {"wall_seconds", f.wall_seconds},
                     {"files", files}}));
      running.erase(f.tag);
    }
    // Nothing running: wait for rank 0; otherwise look in now and then.
    std::optional<MpiMessage> m =
        children.running() ? mpi.poll() : std::optional<MpiMessage>(mpi.receive());
    if (!m) {
      std::this_thread::sleep_for(kPollPause);
      continue;
    }
    if (m->tag == kTagStop) break;
    if (m->tag != kTagWork) continue;
    const nlohmann::json j = nlohmann::json::parse(m->text);
    const std::size_t tag = j.at("tag").get<std::size_t>();
    RunRequest r = request_from_json(j.at("request"));
    try {
      children.start(tag, r);
      running[tag] = std::move(r);
    } catch (const std::exception& e) {
      mpi.send(
          0, kTagDone,
          dump({{"tag", tag},
                {"exit_code", 127},
                {"wall_seconds", 0.0},
                {"files",
                 {{".out", std::string("rank could not start the run: ") + e.what() + "\n"}}}}));
    }
  }
  // Rank 0 stops the others only after the last result, so nothing is left running here.
  return 0;
}

}  // namespace study
