#include "results/force_chains.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include <charconv>
#include <fstream>

#include "dem/contacts.hpp"
#include "io/input_error.hpp"
#include "io/output_dir.hpp"

namespace results {

void write_force_chains(const dem::Simulation& sim, const std::string& path,
                        const io::SnapshotSlab& slab) {
  const dem::Particles& p = sim.particles();
  std::unique_ptr<std::FILE, io::FileCloser> f(io::open_for_writing(path));
  fmt::print(f.get(), "{}\n", kForceChainHeader);
  dem::for_each_ball_contact(sim, [&](const dem::BallContactView& c) {
    const dem::Vec3 &a = p.position_m[c.i], &b = p.position_m[c.j], &x = c.point_m;
    if (!slab.holds(a) || !slab.holds(b)) return;
    const double fn = c.normal_force_N;
    const double fs = dem::norm(dem::elastic_shear_force(c));
    // 9 significant digits resolve a nanometre at specimen scale, far below any overlap.
    fmt::print(f.get(),
               "{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n",
               a.x, a.y, a.z, b.x, b.y, b.z, x.x, x.y, x.z, fn, fs);
  });
  if (std::ferror(f.get()) || std::fclose(f.release()) != 0) {
    throw std::runtime_error(path + ": write failed (disk full?)");
  }
}

std::string force_chain_file_name(double gamma_pct) {
  // Values that round to zero are written as 0.00, never -0.00.
  const double g = std::abs(gamma_pct) < 0.005 ? 0.0 : gamma_pct;
  return fmt::format("contacts_gamma_{:.2f}pct.csv", g);
}

std::optional<double> force_chain_gamma_pct(const std::string& file_name) {
  const std::string prefix = "contacts_gamma_", suffix = "pct.csv";
  if (file_name.size() <= prefix.size() + suffix.size() || file_name.rfind(prefix, 0) != 0 ||
      file_name.compare(file_name.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return std::nullopt;
  }
  const char* begin = file_name.data() + prefix.size();
  const char* end = file_name.data() + file_name.size() - suffix.size();
  double g = 0.0;
  const auto r = std::from_chars(begin, end, g);
  if (r.ec != std::errc() || r.ptr != end || !std::isfinite(g)) return std::nullopt;
  return g;
}

std::vector<ForceChainContact> read_force_chains(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw io::InputError(fmt::format("{}: cannot open the force-chain file", path));
  std::string line;
  if (!std::getline(in, line)) {
    throw io::InputError(
        fmt::format("{}:1: empty file, expected the header {}", path, kForceChainHeader));
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != kForceChainHeader) {
    throw io::InputError(
        fmt::format("{}:1: found the header \"{}\", expected {}", path, line, kForceChainHeader));
  }
  std::vector<ForceChainContact> out;
  double v[11];
  for (std::size_t line_no = 2; std::getline(in, line); ++line_no) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const char* p = line.data();
    const char* end = line.data() + line.size();
    while (end > p && (end[-1] == '\r' || end[-1] == ' ')) --end;
    for (int k = 0; k < 11; ++k) {
      const auto r = std::from_chars(p, end, v[k]);
      const bool last = k == 10;
      if (r.ec != std::errc() || !std::isfinite(v[k]) ||
          (last ? r.ptr != end : (r.ptr == end || *r.ptr != ','))) {
        throw io::InputError(fmt::format(
            "{}:{}: column {}: expected a finite number and {} ({} "
            "fields: {})",
            path, line_no, k + 1, last ? "the end of the line" : "a comma", 11, kForceChainHeader));
      }
      p = r.ptr + (last ? 0 : 1);
    }
    out.push_back({{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, {v[6], v[7], v[8]}, v[9], v[10]});
  }
  return out;
}

}  // namespace results
