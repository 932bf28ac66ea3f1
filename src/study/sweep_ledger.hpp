// SweepLedger: what a sweep's folder already holds, so that a sweep run again in the same folder
// goes on where it stopped (DIR/sweep-runs.json). Each run is entered when it starts and again
// when it ends by itself; a run entered as started but never ended (Ctrl-C, kill, power cut) is
// resumed from its checkpoint, a run that ended is not run again. An entry counts only for a
// request with the same case text and options, so a changed case is run afresh.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "study/run_request.hpp"

namespace study {

class SweepLedger {
 public:
  static constexpr const char* kFileName = "sweep-runs.json";

  // Reads DIR/sweep-runs.json where it exists. Throws io::InputError when it is no ledger.
  explicit SweepLedger(std::string dir);

  bool found() const { return found_; }  // the folder held a ledger
  void clear();                          // forget every entry (--force)

  // The outcome of this request's earlier run where it ended by itself.
  std::optional<RunOutcome> ended(const RunRequest& request) const;
  // This request was started before and did not end by itself.
  bool started(const RunRequest& request) const;

  // Each writes the ledger (atomically) at once.
  void mark_started(const RunRequest& request);
  void mark_ended(const RunRequest& request, const RunOutcome& outcome);

 private:
  std::string key(const RunRequest& request) const;  // out_dir relative to the sweep's folder
  const nlohmann::json* entry_for(const RunRequest& request) const;
  void save() const;

  std::string dir_;
  bool found_ = false;
  nlohmann::json runs_ = nlohmann::json::object();
};

}  // namespace study
