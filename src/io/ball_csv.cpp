#include "io/ball_csv.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <unordered_set>

#include "io/input_error.hpp"

namespace io {

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cell);
      cell.clear();
    } else if (c != '\r' && c != ' ' && c != '\t') {
      cell += c;
    }
  }
  out.push_back(cell);
  return out;
}
}  // namespace

std::vector<BallRecord> read_ball_csv(const std::string& path, BallColumns columns) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the ball file (does it exist?)", path));
  return read_ball_csv(in, path, columns);
}

std::vector<BallRecord> read_ball_csv(std::istream& in, const std::string& path,
                                      BallColumns columns) {
  const bool velocities = columns == BallColumns::optional_velocity;
  std::string line;
  if (!std::getline(in, line))
    throw InputError(fmt::format("{}:1: empty file, expected a header", path));
  const std::vector<std::string> header = split(line);
  static const std::vector<std::string> required = {"id", "x_m", "y_m", "z_m", "radius_m"};
  static const std::vector<std::string> optional = {"vx_m_s", "vy_m_s", "vz_m_s"};
  int column[8];
  for (int k = 0; k < 8; ++k) column[k] = -1;
  for (std::size_t c = 0; c < header.size(); ++c) {
    bool matched = false;
    for (int k = 0; k < (velocities ? 8 : 5); ++k) {
      const std::string& name = k < 5 ? required[k] : optional[k - 5];
      if (header[c] == name) {
        if (column[k] >= 0)
          throw InputError(fmt::format("{}:1: column \"{}\" appears twice", path, name));
        column[k] = static_cast<int>(c);
        matched = true;
      }
    }
    if (!matched) {
      throw InputError(fmt::format(
          "{}:1: unknown column \"{}\", expected id,x_m,y_m,z_m,radius_m{}", path, header[c],
          velocities ? "[,vx_m_s,vy_m_s,vz_m_s]" : " (no velocity columns)"));
    }
  }
  for (int k = 0; k < 5; ++k) {
    if (column[k] < 0) {
      throw InputError(
          fmt::format("{}:1: missing column \"{}\", the header must hold "
                      "id,x_m,y_m,z_m,radius_m",
                      path, required[k]));
    }
  }
  const bool has_v = column[5] >= 0 || column[6] >= 0 || column[7] >= 0;
  if (has_v && (column[5] < 0 || column[6] < 0 || column[7] < 0)) {
    throw InputError(
        fmt::format("{}:1: velocity columns must come as a set vx_m_s,vy_m_s,vz_m_s", path));
  }

  std::vector<BallRecord> balls;
  std::unordered_set<std::int64_t> seen;
  for (std::size_t line_no = 2; std::getline(in, line); ++line_no) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> cells = split(line);
    if (cells.size() != header.size()) {
      throw InputError(fmt::format("{}:{}: {} fields, expected {} as in the header", path, line_no,
                                   cells.size(), header.size()));
    }
    auto number = [&](int k) {
      const std::string& s = cells[column[k]];
      double v = 0.0;
      const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v)) {
        const std::string& name = k < 5 ? required[k] : optional[k - 5];
        throw InputError(fmt::format("{}:{}: column {}: found \"{}\", expected a finite number",
                                     path, line_no, name, s));
      }
      return v;
    };
    BallRecord b{};
    b.line = line_no;
    const std::string& id_text = cells[column[0]];
    const auto r = std::from_chars(id_text.data(), id_text.data() + id_text.size(), b.id);
    if (r.ec != std::errc() || r.ptr != id_text.data() + id_text.size()) {
      throw InputError(fmt::format("{}:{}: column id: found \"{}\", expected an integer", path,
                                   line_no, id_text));
    }
    if (!seen.insert(b.id).second) {
      throw InputError(
          fmt::format("{}:{}: duplicate id {}, expected each id once", path, line_no, b.id));
    }
    b.position_m = {number(1), number(2), number(3)};
    b.radius_m = number(4);
    if (b.radius_m <= 0.0) {
      throw InputError(fmt::format("{}:{}: column radius_m: found {}, expected a number > 0", path,
                                   line_no, b.radius_m));
    }
    if (has_v) b.velocity_m_s = {number(5), number(6), number(7)};
    balls.push_back(b);
  }
  if (balls.empty())
    throw InputError(
        fmt::format("{}: no balls, expected at least one line after the header", path));
  return balls;
}

}  // namespace io
