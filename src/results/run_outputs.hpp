// Files of a DSS results folder (README.md lists them): case.toml, history.csv,
// summary.json, log.txt. Each writer flushes as it goes, so a stopped run keeps what it did.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "dss/dss_run.hpp"
#include "io/output_dir.hpp"

namespace results {

// history.csv, one row per sample, flushed per row.
class HistoryWriter {
 public:
  // A new file with its header.
  explicit HistoryWriter(const std::string& path);
  // A resumed run's: the existing file cut to `keep_bytes` (its length at the checkpoint), then
  // appended to. Throws io::InputError when the file is shorter than that.
  HistoryWriter(const std::string& path, std::uint64_t keep_bytes);
  void write(const dss::Sample& s);
  std::uint64_t bytes() const { return bytes_; }  // the file's length so far

 private:
  std::string path_;
  std::unique_ptr<std::FILE, io::FileCloser> file_;
  std::uint64_t bytes_ = 0;
};

// log.txt, plain lines, flushed per line.
class LogWriter {
 public:
  explicit LogWriter(const std::string& path, bool append = false);
  void line(const std::string& text);

 private:
  std::string path_;
  std::unique_ptr<std::FILE, io::FileCloser> file_;
};

struct RunStats {
  double wall_seconds = 0.0;
  int threads = 1;
  std::string version;
  std::string status = "complete";  // or "failed: ..."
};

nlohmann::json summary_json(const dss::DssRun& run, const RunStats& stats);

}  // namespace results
