// The spread over seeds: for each case of a sweep, the mean, standard deviation and range of
// every numeric summary number over its completed runs (sweep-stats.csv).
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace study {

struct ColumnStats {
  std::string column;
  int n = 0;  // completed runs that have a number in this column
  double mean = 0.0;
  double sd = 0.0;  // sample standard deviation (n - 1); not defined for n < 2
  double min = 0.0, max = 0.0;
};

struct CaseStats {
  std::string case_id;
  int runs = 0;       // seeds asked for
  int completed = 0;  // of them, runs that ended with exit code 0
  std::vector<ColumnStats> columns;
};

// Groups `summaries` (each with "case_id" and "exit_code", as sweep.csv's rows) by case id, in
// the order cases first appear, and takes the statistics of `columns` over the completed runs.
// Columns that say which run it was ("seed", "exit_code", "rank", "threads") and columns that
// are not numbers (strings, booleans) are left out.
std::vector<CaseStats> seed_statistics(const std::vector<nlohmann::json>& summaries,
                                       const std::vector<std::string>& columns);

// One row per case: case_id, seeds, completed, then <column>_mean, _sd, _min, _max for each
// column any case has numbers in (empty cells where a case has none, and sd where n < 2).
std::string seed_statistics_csv(const std::vector<CaseStats>& stats);

}  // namespace study
