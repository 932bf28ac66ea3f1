#include "results/lab_data.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <optional>

#include "io/input_error.hpp"
#include "io/toml_reader.hpp"

namespace results {

namespace {

constexpr std::array<const char*, 4> kColumns = {"gamma_pct", "tau_xz_kPa", "sigma_zz_kPa",
                                                 "eps_v_pct"};
constexpr const char* kColumnList = "gamma_pct,tau_xz_kPa,sigma_zz_kPa,eps_v_pct";

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  const std::size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(
        trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

std::optional<double> parse_number(const std::string& s) {
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

// "did you mean" for a misspelt key or column.
std::string suggestion(const std::string& found, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_d = 3;  // farther than two edits is no longer a typo
  for (const std::string& k : known) {
    const std::size_t d = io::edit_distance(found, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best.empty() ? std::string{} : fmt::format(" (did you mean \"{}\"?)", best);
}

}  // namespace

const std::vector<std::string>& lab_header_keys() {
  static const std::vector<std::string> keys = {"test_id", "e_c", "sigma_zz_c_kPa", "material",
                                                "source"};
  return keys;
}

double LabTest::stress_ratio(const LabPoint& p) const {
  const double sigma = std::isfinite(p.sigma_zz_kPa) ? p.sigma_zz_kPa : sigma_zz_c_kPa;
  return p.tau_xz_kPa / sigma;
}

LabTest read_lab_test(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw io::InputError(fmt::format("{}: cannot open the lab data file (does it exist?)", path));
  LabTest t;
  t.file = path;
  std::map<std::string, std::size_t> key_line;  // header keys seen, with their line
  std::string line;
  std::size_t line_no = 0;
  bool have_columns = false;
  std::array<int, 4> column{-1, -1, -1, -1};  // field index of each of kColumns
  std::size_t field_count = 0;

  auto header_value = [&](const std::string& key, const std::string& value) {
    const std::string where = fmt::format("{}:{}: header key {}", path, line_no, key);
    if (key == "test_id") {
      if (value.empty()) throw io::InputError(where + ": empty, expected the lab test's ID");
      t.test_id = value;
    } else if (key == "e_c" || key == "sigma_zz_c_kPa") {
      const std::optional<double> v = parse_number(value);
      if (!v || *v <= 0.0) {
        throw io::InputError(fmt::format("{}: found \"{}\", expected a number > 0{}", where, value,
                                         key == "e_c" ? " (void ratio)" : " (kPa)"));
      }
      (key == "e_c" ? t.e_c : t.sigma_zz_c_kPa) = *v;
    } else if (key == "material") {
      t.material = value;
    } else if (key == "source") {
      t.source = value;
    }
  };

  while (std::getline(in, line)) {
    ++line_no;
    const std::string text = trim(line);
    if (text.empty()) continue;
    if (text[0] == '#') {
      if (have_columns) continue;  // comments between rows are allowed and carry no keys
      // `# key = value` where key is an identifier; any other comment is free text.
      const std::string body = trim(text.substr(1));
      const std::size_t eq = body.find('=');
      if (eq == std::string::npos) continue;
      const std::string key = trim(body.substr(0, eq));
      if (!is_identifier(key)) continue;
      const std::string value = trim(body.substr(eq + 1));
      const std::vector<std::string>& known = lab_header_keys();
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        throw io::InputError(fmt::format("{}:{}: unknown header key \"{}\"{}, expected one of {}",
                                         path, line_no, key, suggestion(key, known),
                                         fmt::join(known, ", ")));
      }
      if (const auto it = key_line.find(key); it != key_line.end()) {
        throw io::InputError(fmt::format("{}:{}: header key {} given twice (first on line {})",
                                         path, line_no, key, it->second));
      }
      key_line[key] = line_no;
      header_value(key, value);
      continue;
    }
    if (!have_columns) {
      const std::vector<std::string> names = split_fields(text);
      const std::vector<std::string> known(kColumns.begin(), kColumns.end());
      for (std::size_t c = 0; c < names.size(); ++c) {
        const auto it = std::find(known.begin(), known.end(), names[c]);
        if (it == known.end()) {
          throw io::InputError(fmt::format(
              "{}:{}: column {}: unknown name \"{}\"{}, expected the "
              "columns {}",
              path, line_no, c + 1, names[c], suggestion(names[c], known), kColumnList));
        }
        const std::size_t k = static_cast<std::size_t>(it - known.begin());
        if (column[k] >= 0) {
          throw io::InputError(fmt::format("{}:{}: column {}: \"{}\" appears twice", path, line_no,
                                           c + 1, names[c]));
        }
        column[k] = static_cast<int>(c);
      }
      for (std::size_t k = 0; k < kColumns.size(); ++k) {
        if (column[k] < 0) {
          throw io::InputError(fmt::format("{}:{}: missing column \"{}\", expected the columns {}",
                                           path, line_no, kColumns[k], kColumnList));
        }
      }
      field_count = names.size();
      have_columns = true;
      continue;
    }
    const std::vector<std::string> fields = split_fields(text);
    if (fields.size() != field_count) {
      throw io::InputError(fmt::format("{}:{}: {} fields, expected {} ({})", path, line_no,
                                       fields.size(), field_count, kColumnList));
    }
    double value[4];
    for (std::size_t k = 0; k < kColumns.size(); ++k) {
      const std::string& s = fields[column[k]];
      const bool optional = k >= 2;  // sigma_zz and eps_v may be unmeasured
      if (s.empty() && optional) {
        value[k] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      const std::optional<double> v = parse_number(s);
      if (!v) {
        throw io::InputError(
            fmt::format("{}:{}: column {} ({}): found \"{}\", expected a finite "
                        "number{}",
                        path, line_no, column[k] + 1, kColumns[k], s,
                        optional ? " or an empty field (not measured)" : ""));
      }
      value[k] = *v;
    }
    t.points.push_back({value[0], value[1], value[2], value[3]});
  }

  for (const char* key : {"test_id", "e_c", "sigma_zz_c_kPa"}) {
    if (!key_line.count(key)) {
      throw io::InputError(
          fmt::format("{}: missing header line \"# {} = ...\", expected the keys "
                      "test_id, e_c and sigma_zz_c_kPa before the column header",
                      path, key));
    }
  }
  if (!have_columns) {
    throw io::InputError(
        fmt::format("{}: no column header, expected a line {} after the '#' header "
                    "(rows may follow or not)",
                    path, kColumnList));
  }
  return t;
}

}  // namespace results
