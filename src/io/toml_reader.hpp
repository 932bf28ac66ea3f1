// TableReader: typed, checked access to one TOML table. Every getter states the key's default and
// bounds in one place; every failure throws io::InputError with file, line, key, what was found
// and what was expected; finish() refuses keys nobody asked for, suggesting the nearest known one.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "dem/vec3.hpp"
#include "io/input_error.hpp"

namespace io {

// Closed or open interval for a number; infinite ends by default.
struct Bounds {
  double min = -1e308, max = 1e308;
  bool min_open = false, max_open = false;
  static Bounds positive() { return {0.0, 1e308, true, false}; }
  static Bounds non_negative() { return {0.0, 1e308, false, false}; }
  static Bounds unit() { return {0.0, 1.0, false, false}; }
  std::string describe() const;
  bool contains(double v) const;
};

class TableReader {
 public:
  TableReader(const toml::table& table, std::string file, std::string section);

  double number(const std::string& key, double fallback, Bounds b = {});
  double required_number(const std::string& key, Bounds b = {});
  std::optional<double> optional_number(const std::string& key, Bounds b = {});
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t min,
                       std::int64_t max);
  std::string string(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& allowed = {});
  std::string required_string(const std::string& key);
  bool boolean(const std::string& key, bool fallback);
  dem::Vec3 vec3(const std::string& key, const dem::Vec3& fallback);
  std::vector<double> numbers(const std::string& key, const std::vector<double>& fallback,
                              Bounds b = {});
  // A string or an array of strings (a lone string reads as a one-element array).
  std::vector<std::string> strings(const std::string& key,
                                   const std::vector<std::string>& fallback);
  bool has(const std::string& key) const { return table_.contains(key); }

  // A sub-table (absent: an empty one) and an array of tables.
  TableReader table(const std::string& key);
  std::vector<TableReader> array_of_tables(const std::string& key);

  // Throws for any key present in the table that no getter asked for.
  void finish() const;

  // "file:line: [section] key" for a message about `key` (or the table itself when empty).
  std::string where(const std::string& key = {}) const;
  const std::string& file() const { return file_; }

 private:
  const toml::node* lookup(const std::string& key);
  [[noreturn]] void fail(const std::string& key, const std::string& found,
                         const std::string& expected) const;

  const toml::table& table_;
  std::string file_, section_;
  std::set<std::string> known_;
};

// Parses a TOML file; a syntax error becomes an InputError (syntax_error_message).
toml::table parse_toml_file(const std::string& path);
// The same for text already read; `name` stands for the file in messages.
toml::table parse_toml_text(const std::string& text, const std::string& name);

// "case.toml:11:12: TOML syntax error: `friction =` has no value" (or "... error at `key`: what",
// "... error in [table]: what"), naming the key or table of the offending line where it is a
// `key = ...` or `[table]` line, then that line and a caret under the column (lines and columns
// from 1, as toml++ gives them).
std::string syntax_error_message(const std::string& text, const std::string& name, std::size_t line,
                                 std::size_t column, std::string_view description);

// Levenshtein distance, for "did you mean" suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);

// Text of a value as TOML would show it, for messages.
std::string describe_node(const toml::node& node);

}  // namespace io
