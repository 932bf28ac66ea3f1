// SpecError: a case the DSS test cannot carry out although it passed the case file's checks (its
// balls cannot be placed, ...). It names the case's section and key and says what went wrong and
// what was expected; the command line reports it as bad input (exit code 2), as it does the case
// file's own errors.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace dss {

class SpecError : public std::runtime_error {
 public:
  // key may be empty when the whole section is at fault.
  SpecError(std::string section, std::string key, const std::string& problem)
      : std::runtime_error(message(section, key, problem)),
        section_(std::move(section)),
        key_(std::move(key)) {}

  const std::string& section() const { return section_; }
  const std::string& key() const { return key_; }

 private:
  // "[section] key: problem", or "[section]: problem" without a key.
  static std::string message(const std::string& section, const std::string& key,
                             const std::string& problem) {
    return "[" + section + "]" + (key.empty() ? "" : " " + key) + ": " + problem;
  }

  std::string section_;
  std::string key_;
};

}  // namespace dss
