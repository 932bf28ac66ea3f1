#include "study/sweep_table.hpp"

#include <algorithm>
#include <fstream>

namespace study {

namespace {

std::string csv_cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  }
  return v.dump();
}

}  // namespace

nlohmann::json read_run_summary(const std::string& run_dir) {
  nlohmann::json s;
  std::ifstream in(run_dir + "/summary.json");
  if (in) s = nlohmann::json::parse(in, nullptr, false);
  if (s.is_discarded() || !s.is_object()) s = nlohmann::json::object();
  return s;
}

std::vector<std::string> sweep_columns(const std::vector<nlohmann::json>& summaries) {
  std::vector<std::string> cols = {"case_id",
                                   "seed",
                                   "n_balls",
                                   "e_c",
                                   "e_c_global",
                                   "sigma_zz_c_kPa",
                                   "k0",
                                   "k0_wall",
                                   "peak_stress_ratio",
                                   "gamma_at_peak_pct",
                                   "stress_ratio_at_5pct",
                                   "eps_v_at_5pct",
                                   "k_at_5pct",
                                   "steps_total",
                                   "wall_seconds",
                                   "particle_steps_per_second",
                                   "threads",
                                   "version"};
  std::vector<std::string> extra;
  for (const auto& s : summaries) {
    for (const auto& [k, v] : s.items()) {
      if (std::find(cols.begin(), cols.end(), k) == cols.end() &&
          std::find(extra.begin(), extra.end(), k) == extra.end()) {
        extra.push_back(k);
      }
    }
  }
  std::sort(extra.begin(), extra.end());
  cols.insert(cols.end(), extra.begin(), extra.end());
  return cols;
}

std::string sweep_csv(const std::vector<nlohmann::json>& summaries,
                      const std::vector<std::string>& cols) {
  std::string table;
  for (std::size_t c = 0; c < cols.size(); ++c) table += (c ? "," : "") + cols[c];
  table += "\n";
  for (const auto& s : summaries) {
    for (std::size_t c = 0; c < cols.size(); ++c) {
      table += (c ? "," : "") + (s.contains(cols[c]) ? csv_cell(s[cols[c]]) : std::string());
    }
    table += "\n";
  }
  return table;
}

}  // namespace study
