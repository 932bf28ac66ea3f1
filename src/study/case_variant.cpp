#include "study/case_variant.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <sstream>

#include "io/input_error.hpp"

namespace study {

namespace {

void set_node(toml::table& table, const std::string& key, const CaseValue& value) {
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::vector<double>>) {
          toml::array a;
          for (double x : v) a.push_back(x);
          table.insert_or_assign(key, std::move(a));
        } else {
          table.insert_or_assign(key, v);
        }
      },
      value);
}

}  // namespace

std::string edit_case(const std::string& case_text, const std::string& source_name,
                      const std::vector<CaseEdit>& edits) {
  toml::table root;
  try {
    root = toml::parse(case_text, source_name);
  } catch (const toml::parse_error& e) {
    throw io::InputError(
        fmt::format("{}:{}: {}", source_name, e.source().begin.line, e.description()));
  }
  for (const CaseEdit& e : edits) {
    const std::size_t dot = e.key.find('.');
    if (dot == std::string::npos) {
      set_node(root, e.key, e.value);
      continue;
    }
    const std::string section = e.key.substr(0, dot), key = e.key.substr(dot + 1);
    if (key.empty() || key.find('.') != std::string::npos) {
      throw io::InputError(
          fmt::format("case key \"{}\": expected \"section.key\", e.g. contact.friction", e.key));
    }
    toml::node* node = root.get(section);
    if (!node) {
      root.insert_or_assign(section, toml::table{});
      node = root.get(section);
    }
    toml::table* t = node->as_table();
    if (!t)
      throw io::InputError(
          fmt::format("case key \"{}\": {} in {} is not a table", e.key, section, source_name));
    set_node(*t, key, e.value);
  }
  std::ostringstream out;
  out << root << "\n";
  return out.str();
}

}  // namespace study
