#include "report/fabric.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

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
  for (const results::ForceChainContact& c : contacts) rose.mean_fn_N += c.fn_N;
  rose.mean_fn_N /= static_cast<double>(contacts.size());

  double fxx = 0.0, fxz = 0.0, fzz = 0.0;
  for (const results::ForceChainContact& c : contacts) {
    if (c.fn_N <= rose.mean_fn_N) continue;
    const double dx = c.second_m.x - c.first_m.x, dz = c.second_m.z - c.first_m.z;
    const double len = std::hypot(dx, dz);
    if (len == 0.0) continue;  // a branch along y has no x-z orientation
    ++rose.strong_count;
    const std::size_t bin =
        std::min(bins - 1, static_cast<std::size_t>(xz_orientation_deg(c) / bin_deg));
    rose.percent[bin] += 1.0;
    const double mx = dx / len, mz = dz / len;
    fxx += mx * mx;
    fxz += mx * mz;
    fzz += mz * mz;
  }
  if (rose.strong_count == 0) return rose;
  for (double& p : rose.percent) p *= 100.0 / static_cast<double>(rose.strong_count);
  // Major eigenvector of the symmetric 2x2 tensor [[fxx, fxz], [fxz, fzz]]: angle
  // 0.5 atan2(2 fxz, fxx - fzz) from x (the tensor's trace is the strong count, so no need to
  // normalise first).
  double deg = 0.5 * std::atan2(2.0 * fxz, fxx - fzz) * 180.0 / std::numbers::pi;
  if (deg < 0.0) deg += 180.0;
  rose.principal_deg = deg >= 180.0 ? deg - 180.0 : deg;
  const double half_diff = std::hypot(0.5 * (fxx - fzz), fxz), mean = 0.5 * (fxx + fzz);
  rose.anisotropy = mean > 0.0 ? half_diff / mean : 0.0;
  return rose;
}

}  // namespace report
