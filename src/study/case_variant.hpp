// A case file with some keys set: how calibrate makes the case of each run from the base case
// (the keys are the case file's own, "section.key"; the result is checked by results::read_case).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace study {

using CaseValue = std::variant<double, std::int64_t, bool, std::string, std::vector<double>>;

struct CaseEdit {
  std::string key;  // "id" or "section.key"
  CaseValue value;
};

// The case text with the edits applied, as TOML. Throws io::InputError when the text is no TOML
// or a key names something that is not a table's key (e.g. "contact" alone).
std::string edit_case(const std::string& case_text, const std::string& source_name,
                      const std::vector<CaseEdit>& edits);

}  // namespace study
