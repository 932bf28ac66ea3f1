#include "study/sweep_ledger.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "io/input_error.hpp"
#include "io/output_dir.hpp"
#include "study/child_runs.hpp"

namespace study {

namespace {
constexpr const char* kFormat = "dssdem sweep runs 1";
}

SweepLedger::SweepLedger(std::string dir) : dir_(std::move(dir)) {
  const std::string path = dir_ + "/" + kFileName;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return;
  const std::string text = read_text_file(path);
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("format", "") != kFormat ||
      !j.contains("runs") || !j["runs"].is_object()) {
    throw io::InputError(fmt::format(
        "{}: not a sweep ledger (expected JSON with \"format\": \"{}\"); pass --force to start "
        "the sweep over in this folder",
        path, kFormat));
  }
  runs_ = std::move(j["runs"]);
  found_ = true;
}

void SweepLedger::clear() {
  runs_ = nlohmann::json::object();
}

std::string SweepLedger::key(const RunRequest& r) const {
  return std::filesystem::path(r.out_dir).lexically_relative(dir_).generic_string();
}

const nlohmann::json* SweepLedger::entry_for(const RunRequest& r) const {
  const auto it = runs_.find(key(r));
  if (it == runs_.end()) return nullptr;
  const nlohmann::json& e = *it;
  if (e.value("case_text", "") != r.case_text) return nullptr;
  if (!e.contains("run_args") || e["run_args"] != nlohmann::json(r.run_args)) return nullptr;
  return &e;
}

std::optional<RunOutcome> SweepLedger::ended(const RunRequest& r) const {
  const nlohmann::json* e = entry_for(r);
  if (!e || !e->contains("exit_code") || !(*e)["exit_code"].is_number_integer()) return {};
  RunOutcome o;
  o.exit_code = (*e)["exit_code"].get<int>();
  o.wall_seconds = e->value("wall_seconds", 0.0);
  o.rank = e->value("rank", 0);
  if (!ended_by_itself(o.exit_code)) return {};
  return o;
}

bool SweepLedger::started(const RunRequest& r) const {
  return entry_for(r) != nullptr && !ended(r);
}

void SweepLedger::mark_started(const RunRequest& r) {
  runs_[key(r)] = {{"case_text", r.case_text}, {"run_args", r.run_args}};
  save();
}

void SweepLedger::mark_ended(const RunRequest& r, const RunOutcome& o) {
  nlohmann::json& e = runs_[key(r)];
  e["case_text"] = r.case_text;
  e["run_args"] = r.run_args;
  if (ended_by_itself(o.exit_code)) {
    e["exit_code"] = o.exit_code;
    e["wall_seconds"] = o.wall_seconds;
    e["rank"] = o.rank;
  } else {
    e.erase("exit_code");  // stopped: resumed next time
  }
  save();
}

void SweepLedger::save() const {
  const nlohmann::json j = {{"format", kFormat}, {"runs", runs_}};
  io::write_file_atomically(dir_ + "/" + kFileName, j.dump(1) + "\n");
}

}  // namespace study
