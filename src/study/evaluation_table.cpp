#include "study/evaluation_table.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>

#include "io/input_error.hpp"
#include "io/output_dir.hpp"

namespace study {

namespace {

constexpr const char* kLabTermNames[kTermsPerLab] = {"misfit", "stress_ratio_rms", "eps_v_rms_pct",
                                                     "e_c", "modulus_rel_error"};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(
        line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

double parse(const std::string& s, const std::string& where) {
  if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    throw io::InputError(fmt::format("{}: found \"{}\", expected a number", where, s));
  }
  return v;
}

}  // namespace

std::string exact_number(double v) {
  if (std::isnan(v)) return "nan";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  return std::string(buf, r.ptr);
}

std::string point_key(const std::vector<double>& x) {
  std::string k;
  for (double v : x) k += exact_number(v) + ";";
  return k;
}

EvaluationTable::EvaluationTable(std::string path, std::vector<std::string> parameter_names,
                                 std::vector<std::string> lab_ids)
    : path_(std::move(path)),
      parameter_names_(std::move(parameter_names)),
      lab_ids_(std::move(lab_ids)) {}

std::string EvaluationTable::header() const {
  std::string h = "evaluation,phase,status,misfit";
  for (const std::string& p : parameter_names_) h += "," + p;
  for (const std::string& l : lab_ids_) {
    for (const char* t : kLabTermNames) h += fmt::format(",{}_{}", l, t);
  }
  return h + ",wall_seconds,dir";
}

std::vector<EvaluationRecord> EvaluationTable::load() const {
  std::vector<EvaluationRecord> rows;
  std::ifstream in(path_);
  if (!in) return rows;
  std::string line;
  std::size_t line_no = 1;
  if (!std::getline(in, line)) return rows;
  if (line != header()) {
    throw io::InputError(
        fmt::format("{}:1: found the header \"{}\", expected this spec's \"{}\" (the "
                    "table belongs to another calibration; choose another --out, or "
                    "--force to start over)",
                    path_, line, header()));
  }
  const std::size_t n_params = parameter_names_.size(), n_terms = kTermsPerLab * lab_ids_.size();
  const std::size_t n_cols = 4 + n_params + n_terms + 2;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const std::vector<std::string> f = split(line);
    const std::string where = fmt::format("{}:{}", path_, line_no);
    // A last row cut short by an interruption is dropped: that evaluation is simply redone.
    if (f.size() != n_cols) {
      if (in.peek() == EOF) break;
      throw io::InputError(fmt::format("{}: {} fields, expected {}", where, f.size(), n_cols));
    }
    EvaluationRecord r;
    r.index = static_cast<int>(parse(f[0], where));
    r.phase = f[1];
    r.status = f[2];
    r.misfit = parse(f[3], where);
    for (std::size_t k = 0; k < n_params; ++k) r.x.push_back(parse(f[4 + k], where));
    for (std::size_t k = 0; k < n_terms; ++k)
      r.lab_terms.push_back(parse(f[4 + n_params + k], where));
    r.wall_seconds = parse(f[4 + n_params + n_terms], where);
    r.dir = f[5 + n_params + n_terms];
    rows.push_back(std::move(r));
  }
  return rows;
}

void EvaluationTable::append(const EvaluationRecord& r) const {
  const bool fresh = !std::filesystem::exists(path_) || std::filesystem::file_size(path_) == 0;
  std::unique_ptr<std::FILE, io::FileCloser> f(io::open_for_writing(path_, "a"));
  std::string row;
  if (fresh) row += header() + "\n";
  row += fmt::format("{},{},{},{}", r.index, r.phase, r.status, exact_number(r.misfit));
  for (double v : r.x) row += "," + exact_number(v);
  for (double v : r.lab_terms) row += "," + exact_number(v);
  row += fmt::format(",{:.3f},{}\n", r.wall_seconds, r.dir);
  if (std::fputs(row.c_str(), f.get()) < 0 || std::fflush(f.get()) != 0) {
    throw std::runtime_error(path_ + ": write failed (disk full?)");
  }
}

}  // namespace study
