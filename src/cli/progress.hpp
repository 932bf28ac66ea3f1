// Progress: a live status line on a terminal (rewritten in place), plain log lines otherwise.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace cli {

class Progress {
 public:
  explicit Progress(std::FILE* out = stderr, double plain_interval_s = 15.0);
  // Shows `text` (stage, % done, figures); on a terminal at most ~5 times a second, elsewhere
  // every plain_interval_s. Returns quickly when nothing is due.
  void update(const std::string& text, bool force = false);
  // Ends the live line so that later output starts on a fresh line.
  void finish();
  bool due() const;

 private:
  std::FILE* out_;
  bool terminal_;
  double interval_s_;
  std::chrono::steady_clock::time_point last_;
  bool shown_ = false;
};

// "1h02m", "3m05s", "12s"
std::string format_duration(double seconds);

}  // namespace cli
