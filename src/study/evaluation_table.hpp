// evaluations.csv: one row per finished evaluation of a calibration, appended (and flushed) as
// each one ends, so that a rerun of the same spec reads it back and evaluates nothing twice.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace study {

// Per lab test, each evaluation keeps: its misfit J, the stress-ratio RMS, the eps_v RMS (%), the
// run's e_c and the modulus term's relative error (RunMisfit), in that order.
inline constexpr std::size_t kTermsPerLab = 5;

// One evaluation: the parameters' values, the misfit, and per lab test its terms (means over the
// seeds; see kTermsPerLab).
struct EvaluationRecord {
  int index = 0;                  // 1, 2, ... in the order the evaluations were asked for
  std::string phase;              // "start", "design" or the optimiser's name
  std::string status;             // "ok" or "failed" (some run did not complete)
  double misfit = 0.0;            // NaN when failed
  std::vector<double> x;          // by parameter
  std::vector<double> lab_terms;  // kTermsPerLab per lab test, in the spec's order
  double wall_seconds = 0.0;      // the slowest of its runs
  std::string dir;                // its runs' folder, relative to the calibration folder
};

class EvaluationTable {
 public:
  EvaluationTable(std::string path, std::vector<std::string> parameter_names,
                  std::vector<std::string> lab_ids);

  // The rows already in the file (none when it does not exist). A header other than this spec's
  // throws io::InputError.
  std::vector<EvaluationRecord> load() const;
  void append(const EvaluationRecord& r) const;  // writes the header first when the file is new

  std::string header() const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<std::string> parameter_names_, lab_ids_;
};

// Every value as the shortest text that reads back to the same double, so that a resumed
// optimiser sees the misfits it saw before, bit for bit.
std::string exact_number(double v);

// The key of a point in the evaluation cache.
std::string point_key(const std::vector<double>& x);

}  // namespace study
