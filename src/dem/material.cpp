#include "dem/material.hpp"

#include <algorithm>

namespace dem {

MaterialTable::MaterialTable(std::vector<Material> materials, const Damping& damping,
                             const LawDetails& law)
    : materials_(std::move(materials)), damping_(damping), law_(law) {
  const std::size_t n = materials_.size();
  pairs_.resize(n * n);
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) {
      const Material& A = materials_[a];
      const Material& B = materials_[b];
      pairs_[a * n + b] =
          make_pair_constants(series(A.normal_stiffness_N_per_m, B.normal_stiffness_N_per_m),
                              series(A.shear_stiffness_N_per_m, B.shear_stiffness_N_per_m),
                              std::min(A.friction, B.friction), damping_, law_);
    }
  }
}

PairConstants MaterialTable::wall_pair(std::uint16_t a, double wall_kn, double wall_ks,
                                       double wall_mu) const {
  const Material& A = materials_[a];
  return make_pair_constants(series(A.normal_stiffness_N_per_m, wall_kn),
                             series(A.shear_stiffness_N_per_m, wall_ks), wall_mu, damping_, law_);
}

}  // namespace dem
