#include "cli/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>

namespace cli {

Progress::Progress(std::FILE* out, double plain_interval_s)
    : out_(out),
      terminal_(isatty(fileno(out)) != 0),
      interval_s_(terminal_ ? 0.2 : plain_interval_s),
      last_(std::chrono::steady_clock::now()) {}

bool Progress::due() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - last_).count() >=
         interval_s_;
}

void Progress::update(const std::string& text, bool force) {
  if (!force && !due()) return;
  last_ = std::chrono::steady_clock::now();
  if (terminal_) {
    fmt::print(out_, "\r\x1b[2K{}", text);
  } else {
    fmt::print(out_, "{}\n", text);
  }
  std::fflush(out_);
  shown_ = true;
}

void Progress::finish() {
  if (terminal_ && shown_) fmt::print(out_, "\n");
  shown_ = false;
}

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, (t % 3600) / 60);
  if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

}  // namespace cli
