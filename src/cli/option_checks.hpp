// Checks of numeric options, worded as the program's other messages ("--threads: found 0,
// expected at least 1"): CLI11 puts the option's name in front, and a failed check exits with
// code 2 as any bad option does.
#pragma once

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cstdint>
#include <limits>
#include <string>

namespace cli {

// An integer in [min, max] (no upper end by default).
inline CLI::Validator integer_in(std::int64_t min,
                                 std::int64_t max = std::numeric_limits<std::int64_t>::max()) {
  const bool open_top = max == std::numeric_limits<std::int64_t>::max();
  const std::string range =
      open_top ? fmt::format("at least {}", min) : fmt::format("an integer in [{}, {}]", min, max);
  const std::string integer = open_top ? "an integer, " + range : range;
  return CLI::Validator(
      [min, max, range, integer](std::string& text) -> std::string {
        std::int64_t v = 0;
        if (!CLI::detail::lexical_cast(text, v)) {
          return fmt::format("found {}, expected {}", text, integer);
        }
        if (v < min || v > max) return fmt::format("found {}, expected {}", text, range);
        return {};
      },
      range);
}

// A number >= min.
inline CLI::Validator number_at_least(double min) {
  const std::string range = fmt::format("a number >= {}", min);
  return CLI::Validator(
      [min, range](std::string& text) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(text, v) || !(v >= min)) {
          return fmt::format("found {}, expected {}", text, range);
        }
        return {};
      },
      range);
}

}  // namespace cli
