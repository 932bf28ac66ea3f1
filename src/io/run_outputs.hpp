// Files of a DSS results folder (DESIGN.md's output contract): case.toml, history.csv,
// summary.json, log.txt. Each writer flushes as it goes, so a stopped run keeps what it did.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "dss/dss_run.hpp"
#include "io/output_dir.hpp"

namespace io {

// history.csv, one row per sample, flushed per row.
class HistoryWriter {
 public:
  explicit HistoryWriter(const std::string& path);
  void write(const dss::Sample& s);

 private:
  std::string path_;
  std::unique_ptr<std::FILE, FileCloser> file_;
};

// log.txt, plain lines, flushed per line.
class LogWriter {
 public:
  explicit LogWriter(const std::string& path);
  void line(const std::string& text);

 private:
  std::string path_;
  std::unique_ptr<std::FILE, FileCloser> file_;
};

struct RunStats {
  double wall_seconds = 0.0;
  int threads = 1;
  std::string version;
  std::string status = "complete";  // or "failed: ..."
};

nlohmann::json summary_json(const dss::DssRun& run, const RunStats& stats);

// Writes text to path via a temporary file and a rename, so a reader never sees half a file.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace io
