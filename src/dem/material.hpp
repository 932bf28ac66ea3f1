// Materials and damping: the ball properties of the contact law and the constants derived from
// them once per pair of materials, so the force loop does no mixing work.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace dem {

// Ball (or wall) property stiffness, PFC3D 3.1 convention: a contact gets the two bodies' springs
// in series, k = kA kB / (kA + kB); so two balls of stiffness K touch with K/2.
struct Material {
  double density_kg_m3 = 2670.0;
  double normal_stiffness_N_per_m = 5.0e5;
  double shear_stiffness_N_per_m = 5.0e5;
  double friction = 0.5;
};

// The two damping schemes (docs/PHYSICS.md): contact dashpots, c = 2 beta sqrt(m* k), or PFC's
// local damping F <- F - alpha |F| sign(v) per degree of freedom. Both may be set; zero is off.
struct Damping {
  double normal_ratio = 0.0;  // beta_n, critical damping ratio of the normal dashpot
  double shear_ratio = 0.0;   // beta_s
  double local_alpha = 0.0;   // PFC local damping coefficient
};

// Two details of the linear law where PFC3D 3.1 and LAMMPS's gran/hooke/history differ
// (docs/PHYSICS.md, "Law details"); PFC's by default.
enum class CoulombNormal : std::uint8_t {
  spring,  // PFC: |F_s| <= mu k_n delta, the spring part of the normal force
  total,   // LAMMPS: |F_s| <= mu |k_n delta + c_n v_n|, the dashpot included
};
enum class ShearRotation : std::uint8_t {
  keep_length,  // PFC: the stored shear force turns with the contact plane, its length kept
  project,      // LAMMPS: it is projected on the new plane, and shortens by what it loses
};
struct LawDetails {
  CoulombNormal coulomb_normal = CoulombNormal::spring;
  ShearRotation shear_rotation = ShearRotation::keep_length;
};

// Springs in series.
inline double series(double a, double b) {
  return a * b / (a + b);
}

// Constants of the linear law for one contact; the dashpot coefficients still lack sqrt(m*).
// The law details are numbers, 1 or 0, because the law is written once for SIMD lanes too.
struct PairConstants {
  double kn = 0.0, ks = 0.0, mu = 0.0;
  double dashpot_n = 0.0;      // 2 beta_n sqrt(kn): c_n = dashpot_n sqrt(m*)
  double dashpot_s = 0.0;      // 2 beta_s sqrt(ks)
  double coulomb_total = 0.0;  // 1: CoulombNormal::total
  double keep_length = 1.0;    // 1: ShearRotation::keep_length
};

inline PairConstants make_pair_constants(double kn, double ks, double mu, const Damping& d,
                                         const LawDetails& law = {}) {
  return {kn,
          ks,
          mu,
          2.0 * d.normal_ratio * std::sqrt(kn),
          2.0 * d.shear_ratio * std::sqrt(ks),
          law.coulomb_normal == CoulombNormal::total ? 1.0 : 0.0,
          law.shear_rotation == ShearRotation::keep_length ? 1.0 : 0.0};
}

// Table of PairConstants for every ordered pair of materials (ball-ball: mu = min of the two).
class MaterialTable {
 public:
  MaterialTable() = default;
  MaterialTable(std::vector<Material> materials, const Damping& damping,
                const LawDetails& law = {});

  const PairConstants& pair(std::uint16_t a, std::uint16_t b) const {
    return pairs_[a * materials_.size() + b];
  }
  const Material& material(std::uint16_t a) const { return materials_[a]; }
  std::size_t size() const { return materials_.size(); }
  const Damping& damping() const { return damping_; }
  const LawDetails& law_details() const { return law_; }
  // A wall of the given properties against a ball of material a (mu = the wall's friction).
  PairConstants wall_pair(std::uint16_t a, double wall_kn, double wall_ks, double wall_mu) const;

 private:
  std::vector<Material> materials_;
  std::vector<PairConstants> pairs_;
  Damping damping_;
  LawDetails law_;
};

}  // namespace dem
