#include "study/seed_list.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>

#include "io/input_error.hpp"

namespace study {

namespace {

[[noreturn]] void refuse(const std::string& text, const std::string& why) {
  throw io::InputError(fmt::format(
      "--seeds: found \"{}\"{}, expected a count N (seeds 1 to N), a range A-B or a list A,B,C "
      "of seeds >= 0",
      text, why));
}

std::int64_t parse_seed(const std::string& text, const std::string& part) {
  std::int64_t v = -1;
  const char* end = part.data() + part.size();
  const auto [ptr, ec] = std::from_chars(part.data(), end, v);
  if (part.empty() || ec != std::errc() || ptr != end || v < 0) {
    refuse(text, part.empty() ? std::string(" (an empty seed)")
                              : fmt::format(" (\"{}\" is no seed)", part));
  }
  return v;
}

}  // namespace

std::vector<std::int64_t> parse_seeds(const std::string& text) {
  std::vector<std::int64_t> seeds;
  if (text.find(',') != std::string::npos) {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = text.find(',', start);
      seeds.push_back(parse_seed(text, text.substr(start, comma - start)));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  } else if (const std::size_t dash = text.find('-'); dash != std::string::npos && dash > 0) {
    const std::int64_t a = parse_seed(text, text.substr(0, dash));
    const std::int64_t b = parse_seed(text, text.substr(dash + 1));
    if (b < a) refuse(text, " (the range ends before it starts)");
    if (b - a >= 100000) refuse(text, " (more than 100000 seeds)");
    for (std::int64_t s = a; s <= b; ++s) seeds.push_back(s);
  } else {
    const std::int64_t n = parse_seed(text, text);
    if (n < 1) refuse(text, " (a count of no seeds)");
    if (n > 100000) refuse(text, " (more than 100000 seeds)");
    for (std::int64_t s = 1; s <= n; ++s) seeds.push_back(s);
  }
  std::vector<std::int64_t> sorted = seeds;
  std::sort(sorted.begin(), sorted.end());
  if (const auto d = std::adjacent_find(sorted.begin(), sorted.end()); d != sorted.end()) {
    refuse(text, fmt::format(" (seed {} twice)", *d));
  }
  return seeds;
}

}  // namespace study
