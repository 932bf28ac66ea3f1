// Case-file keys as data. Each section of a case file is one table (results/case_table.cpp) that
// lists every key once: its name, unit, default, bounds, help text and the dss::CaseSpec member it
// fills. The reader (read_case), the writer (case_to_toml) and the key table of
// docs/CASE-FILES.md are all produced from these tables, so adding a key is one line there.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "dss/case_spec.hpp"
#include "io/toml_reader.hpp"

namespace results {

// A unit of a case file: its name in the docs and its factor to SI (SI value = to_si x file value).
struct Unit {
  const char* name;
  double to_si;
};
inline constexpr Unit kNoUnit{"", 1.0}, kMm{"mm", 1.0e-3}, kMmPerS{"mm/s", 1.0e-3},
    kKPa{"kPa", 1.0e3}, kPct{"%", 1.0e-2}, kMs{"ms", 1.0e-3}, kSeconds{"s", 1.0},
    kNPerM{"N/m", 1.0}, kHz{"Hz", 1.0}, kPerS{"1/s", 1.0}, kRadPerS{"rad/s", 1.0},
    kPascal{"Pa", 1.0}, kKgPerM2S{"kg/(m²·s)", 1.0};

// One row of the docs' key table.
struct KeyDoc {
  std::string key, unit, fallback, bounds, help;
};

// One key of a section whose values live in S: how it is read (checked, into S), how it is
// written (its "key = value" lines in the file's units; empty for a key another key writes) and
// its docs row.
template <class S>
struct Key {
  std::function<void(io::TableReader&, S&)> read;
  std::function<std::string(const S&)> write;
  KeyDoc doc;
};

// A section of a case file ("" for the top level), type-erased over its part of CaseSpec.
struct CaseSection {
  std::string name;
  std::function<void(io::TableReader&, dss::CaseSpec&)>
      read;  // every key; finish() is the caller's
  std::function<std::string(const dss::CaseSpec&)> write;
  std::vector<KeyDoc> docs;
};

// The sections of a case file, in file order.
std::vector<CaseSection> case_sections();

// docs/CASE-FILES.md's key table (Markdown), from case_sections().
std::string case_keys_markdown();

// How bounds read in the docs: "> 0", "≥ 0", "(0, 1]", ...; "" for none.
std::string describe_bounds(const io::Bounds& b);
std::string describe_integer_bounds(std::int64_t min, std::int64_t max);
// `"a"`, `"b"` or `"c"`.
std::string describe_choices(const std::vector<std::string>& names);

// A real number as the case writer writes it: the shortest text that reads back as the same
// double, with a decimal point where it would have none ("500000.0"), so that a reader of the
// TOML (Python's tomllib among them) types it as a real number, not an integer.
inline std::string real_text(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// A real number: SI value = unit.to_si x file value. `check`, if given, refuses what the bounds
// cannot express (it gets the file value).
template <class S>
Key<S> number(double S::*m, std::string name, Unit unit, double fallback, io::Bounds bounds,
              std::string help = {},
              void (*check)(const io::TableReader&, const std::string&, double) = nullptr) {
  return {[=](io::TableReader& t, S& s) {
            const double v = t.number(name, fallback, bounds);
            if (check) check(t, name, v);
            s.*m = unit.to_si * v;
          },
          [=](const S& s) { return fmt::format("{} = {}\n", name, real_text(s.*m / unit.to_si)); },
          {name, unit.name, fmt::format("{}", fallback), describe_bounds(bounds), help}};
}

// A real number whose default is another key's value (`from`, read before it, in the same unit).
template <class S>
Key<S> number_defaulting_to(double S::*m, std::string name, Unit unit, double S::*from,
                            std::string from_doc, io::Bounds bounds, std::string help = {}) {
  return {[=](io::TableReader& t, S& s) {
            s.*m = unit.to_si * t.number(name, s.*from / unit.to_si, bounds);
          },
          [=](const S& s) { return fmt::format("{} = {}\n", name, real_text(s.*m / unit.to_si)); },
          {name, unit.name, "= " + from_doc, describe_bounds(bounds), help}};
}

// An integer in [min, max].
template <class S, class T>
Key<S> integer(T S::*m, std::string name, std::int64_t fallback, std::int64_t min, std::int64_t max,
               std::string help = {}) {
  return {
      [=](io::TableReader& t, S& s) { s.*m = static_cast<T>(t.integer(name, fallback, min, max)); },
      [=](const S& s) { return fmt::format("{} = {}\n", name, s.*m); },
      {name, "", fmt::format("{}", fallback), describe_integer_bounds(min, max), help}};
}

// One of a few strings, each standing for a value of the member (an enum or a bool).
template <class S, class T>
Key<S> choice(T S::*m, std::string name, std::vector<std::pair<std::string, T>> options,
              std::string fallback, std::string help = {}) {
  std::vector<std::string> names;
  for (const auto& o : options) names.push_back(o.first);
  return {[=](io::TableReader& t, S& s) {
            const std::string v = t.string(name, fallback, names);
            for (const auto& o : options) {
              if (o.first == v) s.*m = o.second;
            }
          },
          [=](const S& s) {
            const auto it = std::find_if(options.begin(), options.end(),
                                         [&](const auto& o) { return o.second == s.*m; });
            return fmt::format("{} = \"{}\"\n", name, it == options.end() ? "?" : it->first);
          },
          {name, "", "`\"" + fallback + "\"`", describe_choices(names), help}};
}

// true or false.
template <class S>
Key<S> flag(bool S::*m, std::string name, bool fallback, std::string help = {}) {
  return {[=](io::TableReader& t, S& s) { s.*m = t.boolean(name, fallback); },
          [=](const S& s) { return fmt::format("{} = {}\n", name, s.*m); },
          {name, "", fmt::format("{}", fallback), "true or false", help}};
}

// An array of real numbers, each within the bounds.
template <class S>
Key<S> numbers(std::vector<double> S::*m, std::string name, Unit unit, std::vector<double> fallback,
               io::Bounds bounds, std::string help = {}) {
  const auto list = [](const std::vector<double>& v, double to_si) {
    std::string out;
    for (std::size_t k = 0; k < v.size(); ++k)
      out += fmt::format("{}{}", k ? ", " : "", real_text(v[k] / to_si));
    return "[" + out + "]";
  };
  return {[=](io::TableReader& t, S& s) {
            (s.*m).clear();
            for (double v : t.numbers(name, fallback, bounds)) (s.*m).push_back(unit.to_si * v);
          },
          [=](const S& s) { return fmt::format("{} = {}\n", name, list(s.*m, unit.to_si)); },
          {name, unit.name, list(fallback, 1.0), "each " + describe_bounds(bounds), help}};
}

// The same key with its default shown in the docs as `text` (e.g. "0 (auto)").
template <class S>
Key<S> shown_default(Key<S> k, std::string text) {
  k.doc.fallback = std::move(text);
  return k;
}

// A key read and written by another key of its section (only its docs row here).
template <class S>
Key<S> documented(std::string name, std::string fallback, std::string bounds, std::string help) {
  return {nullptr,
          nullptr,
          {std::move(name), "", std::move(fallback), std::move(bounds), std::move(help)}};
}

// A section from its part of CaseSpec (`part(spec)` gives it, const or not) and its keys.
template <class S, class Part>
CaseSection section(std::string name, Part part, std::vector<Key<S>> keys) {
  CaseSection out;
  out.name = std::move(name);
  for (const Key<S>& k : keys) out.docs.push_back(k.doc);
  out.read = [=](io::TableReader& t, dss::CaseSpec& c) {
    S& s = part(c);
    for (const Key<S>& k : keys) {
      if (k.read) k.read(t, s);
    }
  };
  out.write = [=](const dss::CaseSpec& c) {
    const S& s = part(c);
    std::string text;
    for (const Key<S>& k : keys) {
      if (k.write) text += k.write(s);
    }
    return text;
  };
  return out;
}

}  // namespace results
