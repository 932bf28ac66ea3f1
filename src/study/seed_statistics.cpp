#include "study/seed_statistics.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "report/sample_stats.hpp"

namespace study {

namespace {

bool is_run_identity(const std::string& column) {
  return column == "seed" || column == "exit_code" || column == "rank" || column == "threads";
}

ColumnStats stats_of(const std::string& column, const std::vector<double>& v) {
  const report::SampleStats s = report::sample_stats(v);
  return {column, s.n, s.mean, s.sd, s.min, s.max};
}

std::string number_cell(double v) {
  return nlohmann::json(v).dump();  // the shortest text that reads back to the same double
}

}  // namespace

std::vector<CaseStats> seed_statistics(const std::vector<nlohmann::json>& summaries,
                                       const std::vector<std::string>& columns) {
  std::vector<std::string> ids;
  for (const nlohmann::json& s : summaries) {
    const std::string id = s.value("case_id", std::string());
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
  }
  std::vector<CaseStats> out;
  for (const std::string& id : ids) {
    CaseStats cs;
    cs.case_id = id;
    std::vector<const nlohmann::json*> done;
    for (const nlohmann::json& s : summaries) {
      if (s.value("case_id", std::string()) != id) continue;
      ++cs.runs;
      if (s.contains("exit_code") && s["exit_code"].is_number() && s["exit_code"] == 0) {
        done.push_back(&s);
      }
    }
    cs.completed = static_cast<int>(done.size());
    for (const std::string& col : columns) {
      if (is_run_identity(col)) continue;
      std::vector<double> v;
      for (const nlohmann::json* s : done) {
        if (!s->contains(col)) continue;
        const nlohmann::json& x = (*s)[col];
        if (x.is_number() && std::isfinite(x.get<double>())) v.push_back(x.get<double>());
      }
      cs.columns.push_back(stats_of(col, v));
    }
    out.push_back(std::move(cs));
  }
  return out;
}

std::string seed_statistics_csv(const std::vector<CaseStats>& stats) {
  // The columns some case has numbers in, in the order given (the cases share one order).
  std::vector<std::string> cols;
  for (const CaseStats& cs : stats) {
    for (const ColumnStats& c : cs.columns) {
      if (c.n > 0 && std::find(cols.begin(), cols.end(), c.column) == cols.end()) {
        cols.push_back(c.column);
      }
    }
  }
  std::string t = "case_id,seeds,completed";
  for (const std::string& c : cols) t += fmt::format(",{0}_mean,{0}_sd,{0}_min,{0}_max", c);
  t += "\n";
  for (const CaseStats& cs : stats) {
    t += fmt::format("{},{},{}", cs.case_id, cs.runs, cs.completed);
    for (const std::string& col : cols) {
      const auto it = std::find_if(cs.columns.begin(), cs.columns.end(),
                                   [&](const ColumnStats& c) { return c.column == col; });
      if (it == cs.columns.end() || it->n == 0) {
        t += ",,,,";
        continue;
      }
      t += fmt::format(",{},{},{},{}", number_cell(it->mean), it->n > 1 ? number_cell(it->sd) : "",
                       number_cell(it->min), number_cell(it->max));
    }
    t += "\n";
  }
  return t;
}

}  // namespace study
