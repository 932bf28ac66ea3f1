#include "report/fabric.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "dss/fabric.hpp"

namespace report {

double mean_branch_length_m(const std::vector<results::ForceChainContact>& contacts) {
  if (contacts.empty()) return 0.0;
  double sum = 0.0;
  for (const results::ForceChainContact& c : contacts) sum += dem::norm(c.second_m - c.first_m);
  return sum / static_cast<double>(contacts.size());
}

double mean_contact_y_m(const std::vector<results::ForceChainContact>& contacts) {
  if (contacts.empty()) return 0.0;
  double sum = 0.0;
  for (const results::ForceChainContact& c : contacts) sum += c.point_m.y;
  return sum / static_cast<double>(contacts.size());
}

std::vector<std::size_t> slab_contacts(const std::vector<results::ForceChainContact>& contacts,
                                       double y_mid_m, double half_thickness_m) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    if (std::abs(contacts[k].point_m.y - y_mid_m) < half_thickness_m) out.push_back(k);
  }
  return out;
}

double xz_orientation_deg(const results::ForceChainContact& c) {
  const double dx = c.second_m.x - c.first_m.x, dz = c.second_m.z - c.first_m.z;
  double deg = std::atan2(dz, dx) * 180.0 / std::numbers::pi;  // (-180, 180]
  if (deg < 0.0) deg += 180.0;
  if (deg >= 180.0) deg -= 180.0;
  return deg;
}

Rose strong_contact_rose(const std::vector<results::ForceChainContact>& contacts, double bin_deg) {
  const double bins_real = 180.0 / bin_deg;
  const auto bins = static_cast<std::size_t>(std::lround(bins_real));
  if (bin_deg <= 0.0 || std::abs(bins_real - static_cast<double>(bins)) > 1e-9) {
    throw std::invalid_argument("strong_contact_rose: bin_deg must divide 180");
  }
  Rose rose;
  rose.bin_deg = bin_deg;
  rose.percent.assign(bins, 0.0);
  if (contacts.empty()) return rose;
  // The strong contacts and their fabric tensor F = <m m^T> as the DSS run's measurement sphere
  // takes them (dss/fabric.hpp), here with m the unit branch vector projected on x-z; a branch
  // along y has no x-z orientation (m = 0: not binned, nothing added to F).
  std::vector<dss::FabricContact> projected;
  projected.reserve(contacts.size());
  for (const results::ForceChainContact& c : contacts) {
    const double dx = c.second_m.x - c.first_m.x, dz = c.second_m.z - c.first_m.z;
    const double len = std::hypot(dx, dz);
    projected.push_back({len == 0.0 ? dem::Vec3{} : dem::Vec3{dx / len, 0.0, dz / len}, c.fn_N});
  }
  const dss::StrongFabric fabric = dss::strong_contact_fabric(projected);
  rose.mean_fn_N = fabric.mean_normal_force_N;
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    if (!fabric.is_strong(contacts[k].fn_N) || dem::norm2(projected[k].normal) == 0.0) continue;
    ++rose.strong_count;
    const std::size_t bin =
        std::min(bins - 1, static_cast<std::size_t>(xz_orientation_deg(contacts[k]) / bin_deg));
    rose.percent[bin] += 1.0;
  }
  if (rose.strong_count == 0) return rose;
  for (double& p : rose.percent) p *= 100.0 / static_cast<double>(rose.strong_count);
  // The major direction from +z toward -x, turned to this figure's angle from +x toward +z and
  // folded to [0, 180).
  const double deg = fabric.angle_rad() * 180.0 / std::numbers::pi + 90.0;
  rose.principal_deg = deg >= 180.0 ? deg - 180.0 : deg;
  const double fxx = fabric.tensor[0][0], fzz = fabric.tensor[2][2], fxz = fabric.tensor[0][2];
  const double half_diff = std::hypot(0.5 * (fxx - fzz), fxz), mean = 0.5 * (fxx + fzz);
  rose.anisotropy = mean > 0.0 ? half_diff / mean : 0.0;
  return rose;
}

}  // namespace report
