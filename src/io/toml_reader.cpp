#include "io/toml_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string_view>

namespace io {

std::string Bounds::describe() const {
  const bool has_min = min > -1e308, has_max = max < 1e308;
  if (has_min && has_max) {
    return fmt::format("a number in {}{}, {}{}", min_open ? "(" : "[", min, max,
                       max_open ? ")" : "]");
  }
  if (has_min) return fmt::format("a number {} {}", min_open ? ">" : ">=", min);
  if (has_max) return fmt::format("a number {} {}", max_open ? "<" : "<=", max);
  return "a finite number";
}

bool Bounds::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (min_open ? v <= min : v < min) return false;
  if (max_open ? v >= max : v > max) return false;
  return true;
}

TableReader::TableReader(const toml::table& table, std::string file, std::string section)
    : table_(table), file_(std::move(file)), section_(std::move(section)) {}

std::string TableReader::where(const std::string& key) const {
  // A missing key has no line of its own: name its table's (the section header) instead.
  const toml::node* node = key.empty() ? &table_ : table_.get(key);
  if (!node) node = &table_;
  std::string out = file_;
  if (node && node->source().begin.line > 0) out += fmt::format(":{}", node->source().begin.line);
  out += ": ";
  if (!section_.empty()) out += "[" + section_ + "]";
  if (!key.empty()) out += (section_.empty() ? "" : " ") + key;
  return out;
}

void TableReader::fail(const std::string& key, const std::string& found,
                       const std::string& expected) const {
  throw InputError(fmt::format("{}: found {}, expected {}", where(key), found, expected));
}

std::string describe_node(const toml::node& node) {
  std::ostringstream s;
  if (node.is_string()) {
    s << '"' << node.as_string()->get() << '"';
  } else if (node.is_table()) {
    s << "a table";
  } else if (node.is_array()) {
    // On one line, whatever its length: a message is one line.
    s << "an array [";
    const toml::array& a = *node.as_array();
    for (std::size_t k = 0; k < a.size(); ++k) s << (k ? ", " : "") << describe_node(*a.get(k));
    s << "]";
  } else {
    node.visit([&](auto&& v) { s << v; });
  }
  return s.str();
}

const toml::node* TableReader::lookup(const std::string& key) {
  known_.insert(key);
  return table_.get(key);
}

std::optional<double> TableReader::optional_number(const std::string& key, Bounds b) {
  const toml::node* node = lookup(key);
  if (!node) return std::nullopt;
  double v;
  if (const auto* f = node->as_floating_point()) {
    v = f->get();
  } else if (const auto* i = node->as_integer()) {
    v = static_cast<double>(i->get());
  } else {
    fail(key, describe_node(*node), b.describe());
  }
  if (!std::isfinite(v)) fail(key, describe_node(*node), b.describe() + " (finite)");
  if (!b.contains(v)) fail(key, describe_node(*node), b.describe());
  return v;
}

double TableReader::number(const std::string& key, double fallback, Bounds b) {
  return optional_number(key, b).value_or(fallback);
}

double TableReader::required_number(const std::string& key, Bounds b) {
  auto v = optional_number(key, b);
  if (!v) fail(key, "nothing (the key is required)", b.describe());
  return *v;
}

std::int64_t TableReader::integer(const std::string& key, std::int64_t fallback, std::int64_t min,
                                  std::int64_t max) {
  const toml::node* node = lookup(key);
  if (!node) return fallback;
  const std::string expected = fmt::format("an integer in [{}, {}]", min, max);
  const auto* i = node->as_integer();
  if (!i) fail(key, describe_node(*node), expected);
  if (i->get() < min || i->get() > max) fail(key, describe_node(*node), expected);
  return i->get();
}

std::string TableReader::string(const std::string& key, const std::string& fallback,
                                const std::vector<std::string>& allowed) {
  const toml::node* node = lookup(key);
  std::string expected = "a string";
  if (!allowed.empty()) {
    expected = "one of";
    for (std::size_t k = 0; k < allowed.size(); ++k) {
      expected += (k ? ", \"" : " \"") + allowed[k] + "\"";
    }
  }
  if (!node) return fallback;
  const auto* s = node->as_string();
  if (!s) fail(key, describe_node(*node), expected);
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), s->get()) == allowed.end()) {
    fail(key, describe_node(*node), expected);
  }
  return s->get();
}

std::string TableReader::required_string(const std::string& key) {
  if (!table_.contains(key)) fail(key, "nothing (the key is required)", "a string");
  return string(key, "");
}

bool TableReader::boolean(const std::string& key, bool fallback) {
  const toml::node* node = lookup(key);
  if (!node) return fallback;
  const auto* b = node->as_boolean();
  if (!b) fail(key, describe_node(*node), "true or false");
  return b->get();
}

dem::Vec3 TableReader::vec3(const std::string& key, const dem::Vec3& fallback) {
  const toml::node* node = lookup(key);
  if (!node) return fallback;
  const auto* a = node->as_array();
  const char* expected = "an array of three finite numbers, e.g. [0.0, 0.0, 1.0]";
  if (!a || a->size() != 3) fail(key, describe_node(*node), expected);
  double v[3];
  for (std::size_t k = 0; k < 3; ++k) {
    const toml::node& e = *a->get(k);
    if (const auto* f = e.as_floating_point()) {
      v[k] = f->get();
    } else if (const auto* i = e.as_integer()) {
      v[k] = static_cast<double>(i->get());
    } else {
      fail(key, describe_node(*node), expected);
    }
    if (!std::isfinite(v[k])) fail(key, describe_node(*node), expected);
  }
  return {v[0], v[1], v[2]};
}

std::vector<double> TableReader::numbers(const std::string& key,
                                         const std::vector<double>& fallback, Bounds b) {
  const toml::node* node = lookup(key);
  if (!node) return fallback;
  const auto* a = node->as_array();
  const std::string expected = "an array of numbers, each " + b.describe();
  if (!a) fail(key, describe_node(*node), expected);
  std::vector<double> out;
  for (std::size_t k = 0; k < a->size(); ++k) {
    const toml::node& e = *a->get(k);
    double v = 0.0;
    if (const auto* f = e.as_floating_point()) {
      v = f->get();
    } else if (const auto* i = e.as_integer()) {
      v = static_cast<double>(i->get());
    } else {
      fail(key, describe_node(*node), expected);
    }
    if (!b.contains(v)) fail(key, describe_node(*node), expected);
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> TableReader::strings(const std::string& key,
                                              const std::vector<std::string>& fallback) {
  const toml::node* node = lookup(key);
  if (!node) return fallback;
  if (const auto* s = node->as_string()) return {s->get()};
  const auto* a = node->as_array();
  const char* expected = "a string or an array of strings";
  if (!a) fail(key, describe_node(*node), expected);
  std::vector<std::string> out;
  for (std::size_t k = 0; k < a->size(); ++k) {
    const auto* s = a->get(k)->as_string();
    if (!s) fail(key, describe_node(*node), expected);
    out.push_back(s->get());
  }
  return out;
}

TableReader TableReader::table(const std::string& key) {
  static const toml::table empty;
  const toml::node* node = lookup(key);
  const std::string section = section_.empty() ? key : section_ + "." + key;
  if (!node) return TableReader(empty, file_, section);
  const auto* t = node->as_table();
  if (!t) fail(key, describe_node(*node), "a table [" + section + "]");
  return TableReader(*t, file_, section);
}

std::vector<TableReader> TableReader::array_of_tables(const std::string& key) {
  std::vector<TableReader> out;
  const toml::node* node = lookup(key);
  if (!node) return out;
  const auto* a = node->as_array();
  const std::string section = section_.empty() ? key : section_ + "." + key;
  if (!a) fail(key, describe_node(*node), "an array of tables [[" + section + "]]");
  for (std::size_t k = 0; k < a->size(); ++k) {
    const auto* t = a->get(k)->as_table();
    if (!t) fail(key, describe_node(*a->get(k)), "an array of tables [[" + section + "]]");
    out.emplace_back(*t, file_, fmt::format("{}[{}]", section, k));
  }
  return out;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

void TableReader::finish() const {
  for (const auto& [k, node] : table_) {
    const std::string key(k.str());
    if (known_.count(key)) continue;
    std::string best;
    std::size_t best_d = 1000;
    for (const std::string& candidate : known_) {
      const std::size_t d = edit_distance(key, candidate);
      if (d < best_d) best_d = d, best = candidate;
    }
    std::string hint = "a known key";
    if (!best.empty() && best_d <= std::max<std::size_t>(3, key.size() / 3)) {
      hint = fmt::format("a known key (did you mean \"{}\"?)", best);
    }
    std::string loc = file_;
    if (node.source().begin.line > 0) loc += fmt::format(":{}", node.source().begin.line);
    throw InputError(fmt::format("{}: {}unknown key \"{}\", expected {}", loc,
                                 section_.empty() ? "" : "[" + section_ + "] ", key, hint));
  }
}

namespace {

std::string_view trimmed(std::string_view s) {
  const std::size_t b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

// Line `line` (from 1) of the text, without its line break.
std::string_view line_of(std::string_view text, std::size_t line) {
  std::size_t begin = 0;
  for (std::size_t k = 1; k < line && begin != std::string_view::npos; ++k) {
    begin = text.find('\n', begin);
    if (begin != std::string_view::npos) ++begin;
  }
  if (begin == std::string_view::npos || begin > text.size()) return {};
  std::string_view out = text.substr(begin, text.find('\n', begin) - begin);
  if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
  return out;
}

bool is_key_text(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ||
           c == ' ' || c == '\t' || c == '"' || c == '\'';
  });
}

// The table a `[table]` or `[[table]]` line opens, or the key a `key = ...` line sets; empty for
// any other line (a value's continuation, a comment).
struct LineSubject {
  std::string table, key;
};
LineSubject subject_of(std::string_view line) {
  const std::string_view t = trimmed(line);
  if (t.empty() || t.front() == '#') return {};
  if (t.front() == '[') {
    const std::size_t name_at = t.find_first_not_of('[');
    if (name_at == std::string_view::npos) return {};  // a line of brackets only: no name
    std::string_view inner = t.substr(name_at);
    inner = inner.substr(0, std::min(inner.find(']'), inner.find('#')));
    inner = trimmed(inner);
    if (is_key_text(inner)) return {std::string(inner), {}};
    return {};
  }
  const std::size_t eq = t.find('=');
  if (eq == std::string_view::npos) return {};
  const std::string_view key = trimmed(t.substr(0, eq));
  if (!is_key_text(key)) return {};
  return {{}, std::string(key)};
}

// Text on one line: control characters (a line break toml++ quotes as it saw it) written as
// escapes; tabs kept where asked, so that a caret line can line up with them.
std::string one_line(std::string_view text, bool keep_tabs = false) {
  std::string out;
  for (char c : text) {
    if (c == '\t' && keep_tabs) {
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
    } else {
      out += c;
    }
  }
  return out;
}

// The line, and a caret under the column (tabs kept, so that it lines up wherever the line is
// shown; a UTF-8 character counts as one column, as toml++ counts).
std::string excerpt(std::string_view line, std::size_t line_no, std::size_t column) {
  const std::string number = std::to_string(line_no);
  std::string under;
  std::size_t col = 1;
  for (std::size_t k = 0; k < line.size() && col < column; ++k) {
    const unsigned char c = static_cast<unsigned char>(line[k]);
    if ((c & 0xC0) == 0x80) continue;  // a UTF-8 continuation byte
    under += c == '\t' ? '\t' : ' ';
    ++col;
  }
  for (; col < column && col <= line.size() + 1; ++col) under += ' ';
  return fmt::format("  {} | {}\n  {} | {}^", number, one_line(line, true),
                     std::string(number.size(), ' '), under);
}

}  // namespace

std::string syntax_error_message(const std::string& text, const std::string& name, std::size_t line,
                                 std::size_t column, std::string_view description) {
  const std::string_view source_line = line_of(text, line);
  const LineSubject subject = subject_of(source_line);
  // toml++ says "Error while parsing <construct>: <what>"; the construct is worth naming only
  // when the line's key or table does not already place the error.
  std::string what = one_line(description), construct;
  const std::string_view prefix = "Error while parsing ";
  if (what.rfind(prefix, 0) == 0 && what.find(": ") != std::string::npos) {
    construct = what.substr(prefix.size(), what.find(": ") - prefix.size());
    what = what.substr(what.find(": ") + 2);
  }
  if (construct == "key-value pair" || construct == "table header") construct.clear();
  const std::string in = construct.empty() ? "" : " (while parsing " + construct + ")";
  std::string summary;
  if (!subject.key.empty() && what.rfind("expected value", 0) == 0) {
    summary = fmt::format(": `{} =` has no value", subject.key);
  } else if (!subject.key.empty()) {
    summary = fmt::format(" at `{}`: {}{}", subject.key, what, in);
  } else if (!subject.table.empty()) {
    summary = fmt::format(" in [{}]: {}{}", subject.table, what, in);
  } else {
    summary = fmt::format(": {}{}", what, in);
  }
  std::string out = fmt::format("{}:{}:{}: TOML syntax error{}", name, line, column, summary);
  if (line > 0) {
    out += '\n';
    out += excerpt(source_line, line, column);
  }
  return out;
}

toml::table parse_toml_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the file (does it exist?)", path));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_toml_text(buffer.str(), path);
}

toml::table parse_toml_text(const std::string& text, const std::string& name) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    const toml::source_position at = e.source().begin;
    throw InputError(syntax_error_message(text, name, at.line, at.column, e.description()));
  }
}

}  // namespace io
