#include "results/case_keys.hpp"

#include <fmt/format.h>

namespace results {

std::string describe_bounds(const io::Bounds& b) {
  const bool has_min = b.min > -1e308, has_max = b.max < 1e308;
  if (has_min && has_max) {
    return fmt::format("{}{}, {}{}", b.min_open ? "(" : "[", b.min, b.max, b.max_open ? ")" : "]");
  }
  if (has_min) return fmt::format("{} {}", b.min_open ? ">" : "≥", b.min);
  if (has_max) return fmt::format("{} {}", b.max_open ? "<" : "≤", b.max);
  return "";
}

std::string describe_integer_bounds(std::int64_t min, std::int64_t max) {
  if (max == INT64_MAX) return fmt::format("≥ {}", min);
  return fmt::format("[{}, {}]", min, max);
}

std::string describe_choices(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (k) out += k + 1 == names.size() ? " or " : ", ";
    out += "`\"" + names[k] + "\"`";
  }
  return out;
}

namespace {
// A table cell: a '|' would end the cell.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}
}  // namespace

std::string case_keys_markdown() {
  std::string out =
      "| section | key | unit | default | bounds / meaning |\n|---|---|---|---|---|\n";
  for (const CaseSection& s : case_sections()) {
    for (std::size_t k = 0; k < s.docs.size(); ++k) {
      const KeyDoc& d = s.docs[k];
      std::string meaning = d.bounds;
      if (!meaning.empty() && !d.help.empty()) meaning += "; ";
      meaning += d.help;
      out += fmt::format("| {} | `{}` | {} | {} | {} |\n",
                         k == 0 && !s.name.empty() ? "`[" + s.name + "]`" : "", d.key, cell(d.unit),
                         cell(d.fallback), cell(meaning));
    }
  }
  return out;
}

}  // namespace results
