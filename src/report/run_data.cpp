#include "report/run_data.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "io/input_error.hpp"

namespace report {

namespace fs = std::filesystem;

namespace {

// The history.csv columns a report plots (DESIGN.md names them; more may follow in the file).
constexpr std::array<const char*, 8> kHistoryColumns = {
    "stage",        "gamma_pct", "tau_xz_kPa", "sigma_zz_kPa",
    "stress_ratio", "eps_v_pct", "k_ms",       "k_wall"};

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cell);
      cell.clear();
    } else if (c != '\r' && c != ' ') {
      cell += c;
    }
  }
  out.push_back(cell);
  return out;
}

// A history number; nan and inf (a quantity not defined at that step) read as NaN.
double history_number(const std::string& s, const std::string& path, std::size_t line_no,
                      const char* column) {
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    throw io::InputError(
        fmt::format("{}:{}: column {}: found \"{}\", expected a number", path, line_no, column, s));
  }
  return std::isfinite(v) ? v : std::numeric_limits<double>::quiet_NaN();
}

void read_history(RunData& run, const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw io::InputError(
        fmt::format("{}: cannot open; expected the history.csv of a dssdem run "
                    "(is {} a results folder?)",
                    path, run.dir));
  }
  std::string line;
  if (!std::getline(in, line))
    throw io::InputError(fmt::format("{}:1: empty file, expected a header", path));
  const std::vector<std::string> header = split_csv(line);
  std::array<std::size_t, kHistoryColumns.size()> col{};
  for (std::size_t k = 0; k < kHistoryColumns.size(); ++k) {
    const auto it = std::find(header.begin(), header.end(), kHistoryColumns[k]);
    if (it == header.end()) {
      throw io::InputError(
          fmt::format("{}:1: missing column \"{}\", expected the history.csv "
                      "columns of DESIGN.md (stage,step,time_s,gamma_pct,...)",
                      path, kHistoryColumns[k]));
    }
    col[k] = static_cast<std::size_t>(it - header.begin());
  }
  // Columns of the constant-volume and cyclic modes, absent from older histories.
  constexpr std::array<const char*, 3> kModeColumns = {"delta_u_kPa", "r_u", "cycles"};
  std::array<std::ptrdiff_t, kModeColumns.size()> mode_col{};
  for (std::size_t k = 0; k < kModeColumns.size(); ++k) {
    const auto it = std::find(header.begin(), header.end(), kModeColumns[k]);
    mode_col[k] = it == header.end() ? -1 : it - header.begin();
  }
  for (std::size_t line_no = 2; std::getline(in, line); ++line_no) {
    if (line.find_first_not_of(" \r") == std::string::npos) continue;
    const std::vector<std::string> cells = split_csv(line);
    if (cells.size() != header.size()) {
      // A run still writing may leave its last line half written: say so rather than guess.
      throw io::InputError(fmt::format("{}:{}: {} fields, expected {} as in the header", path,
                                       line_no, cells.size(), header.size()));
    }
    ++run.history_rows;
    if (cells[col[0]] != "shear") continue;
    double v[7];
    for (std::size_t k = 1; k < kHistoryColumns.size(); ++k) {
      v[k - 1] = history_number(cells[col[k]], path, line_no, kHistoryColumns[k]);
    }
    ShearSample row{v[0], v[1], v[2], v[3], v[4], v[5], v[6]};
    double* mode_value[] = {&row.delta_u_kPa, &row.r_u, &row.cycles};
    for (std::size_t k = 0; k < kModeColumns.size(); ++k) {
      if (mode_col[k] >= 0)
        *mode_value[k] = history_number(cells[mode_col[k]], path, line_no, kModeColumns[k]);
    }
    run.shear.push_back(row);
  }
  if (run.shear.empty())
    run.notes.push_back("history.csv has no shear-stage rows: no curves drawn");
}

void read_summary(RunData& run, const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    run.notes.push_back("no summary.json (the run has not finished?): its table cells are empty");
    return;
  }
  try {
    run.summary = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw io::InputError(fmt::format("{}: not valid JSON: {}", path, e.what()));
  }
  if (!run.summary->is_object()) {
    throw io::InputError(fmt::format("{}: expected a JSON object of the summary keys", path));
  }
}

void read_case(RunData& run, const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    run.notes.push_back("no case.toml: K and F unknown");
    return;
  }
  std::stringstream text;
  text << in.rdbuf();
  run.case_toml = text.str();
  try {
    const toml::table t = toml::parse(run.case_toml, path);
    if (auto id = t["id"].value<std::string>()) run.case_id = *id;
    run.stiffness_N_per_m = t["contact"]["stiffness_N_per_m"].value<double>();
    run.friction = t["contact"]["friction"].value<double>();
    if (auto mode = t["shear"]["mode"].value<std::string>()) run.shear_mode = *mode;
  } catch (const toml::parse_error& e) {
    run.notes.push_back(
        fmt::format("case.toml could not be parsed ({}): K and F unknown", e.description()));
  }
}

void read_force_chain_snapshots(RunData& run, const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    run.notes.push_back("no forcechains/ folder: no force-chain figures");
    return;
  }
  for (const fs::directory_entry& e : fs::directory_iterator(folder)) {
    const std::optional<double> g = results::force_chain_gamma_pct(e.path().filename().string());
    if (!g || !e.is_regular_file()) continue;
    run.force_chains.push_back(
        {*g, e.path().string(), results::read_force_chains(e.path().string())});
  }
  std::sort(run.force_chains.begin(), run.force_chains.end(),
            [](const ForceChainSnapshot& a, const ForceChainSnapshot& b) {
              return a.gamma_pct < b.gamma_pct;
            });
  if (run.force_chains.empty())
    run.notes.push_back("forcechains/ holds no contacts_gamma_*pct.csv");
}

}  // namespace

std::optional<double> RunData::summary_number(const std::string& key) const {
  if (!summary || !summary->contains(key)) return std::nullopt;
  const nlohmann::json& v = (*summary)[key];
  if (!v.is_number()) return std::nullopt;
  return v.get<double>();
}

RunData read_run(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw io::InputError(
        fmt::format("{}: not a folder, expected a results folder of dssdem run", dir));
  }
  RunData run;
  run.dir = dir;
  const fs::path root(dir);
  read_history(run, (root / "history.csv").string());
  read_case(run, (root / "case.toml").string());
  read_summary(run, (root / "summary.json").string());
  if (run.summary && run.summary->contains("case_id") && (*run.summary)["case_id"].is_string()) {
    run.case_id = (*run.summary)["case_id"].get<std::string>();
  }
  if (run.summary && run.summary->contains("shear_mode") &&
      (*run.summary)["shear_mode"].is_string()) {
    run.shear_mode = (*run.summary)["shear_mode"].get<std::string>();
  }
  if (run.case_id.empty()) run.case_id = fs::absolute(root).lexically_normal().filename().string();
  if (run.case_id.empty())
    run.case_id = fs::absolute(root).lexically_normal().parent_path().filename().string();
  read_force_chain_snapshots(run, root / "forcechains");
  return run;
}

void assign_labels(std::vector<RunData>& runs) {
  std::map<std::string, int> count;
  for (const RunData& r : runs) ++count[r.case_id];
  for (RunData& r : runs) {
    r.label = r.case_id;
    if (count[r.case_id] > 1)
      r.label += fmt::format(" ({})", fs::path(r.dir).lexically_normal().string());
  }
}

}  // namespace report
