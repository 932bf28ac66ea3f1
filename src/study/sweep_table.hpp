// sweep.csv: one row per run of a sweep, the contract's summary keys first (docs/CALIBRATION.md).
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace study {

// The run's summary.json as an object (empty where the run wrote none or it is unreadable).
nlohmann::json read_run_summary(const std::string& run_dir);

// The contract's summary keys first, in their order, then any others in name order.
std::vector<std::string> sweep_columns(const std::vector<nlohmann::json>& summaries);

// The table: a header of `columns`, then one row per summary (empty cells for missing keys).
std::string sweep_csv(const std::vector<nlohmann::json>& summaries,
                      const std::vector<std::string>& columns);

}  // namespace study
