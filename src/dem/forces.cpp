// The force pass: ball-ball contacts over the half neighbour list, then ball-wall contacts, both
// through the one contact law.
//
// Determinism: a ball's forces are summed in an order that does not depend on the thread count,
// so 1 and N threads give bitwise equal results. The owner i of a pair sums its own share in list
// order; the partner's share is stored per pair and gathered afterwards over the reverse list,
// again in list order. Wall loads are summed over fixed blocks of candidates, then block by block.
#include <omp.h>

#include <algorithm>

#include "dem/linear_contact_law.hpp"
#include "dem/simulation.hpp"

namespace dem {

namespace {

constexpr std::int64_t kWallBlock = 256;  // wall candidates per partial sum (fixed, not per thread)

template <class Law>
void pair_forces(Particles& p, const MaterialTable& mt, NeighborList& nl, double dt,
                 PartnerShare* share) {
  const Vec3* x = p.position_m.data();
  const Vec3* v = p.velocity_m_s.data();
  const Vec3* w = p.spin_rad_s.data();
  const double* r = p.radius_m.data();
  const double* inv_m = p.inv_mass_per_kg.data();
  const std::uint16_t* mat = p.material.data();
  const std::uint32_t* off = nl.offset.data();
  const std::uint32_t* partner = nl.partner.data();
  Vec3* shear = nl.shear_N.data();
  Vec3* force = p.force_N.data();
  Vec3* torque = p.torque_N_m.data();
  const std::int64_t n = static_cast<std::int64_t>(p.size());

#pragma omp for schedule(static, 128)
  for (std::int64_t ii = 0; ii < n; ++ii) {
    const std::uint32_t i = static_cast<std::uint32_t>(ii);
    const Vec3 xi = x[i], vi = v[i], wi = w[i];
    const double ri = r[i];
    Vec3 fi, ti;
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      const std::uint32_t j = partner[k];
      const Vec3 d = x[j] - xi;
      const double rsum = ri + r[j];
      const double dist2 = norm2(d);
      if (dist2 >= rsum * rsum) {
        shear[k] = Vec3{};  // the contact is open: its history is gone
        share[k] = PartnerShare{};
        continue;
      }
      const double dist = std::sqrt(dist2);
      const Vec3 nrm = d * (1.0 / dist);
      const double overlap = rsum - dist;
      const double arm_i = ri - 0.5 * overlap, arm_j = r[j] - 0.5 * overlap;
      // Velocity of i's contact point relative to j's.
      const Vec3 v_rel = (vi - v[j]) + cross(wi * arm_i + w[j] * arm_j, nrm);
      const double m_eff = 1.0 / (inv_m[i] + inv_m[j]);
      const ContactForce c =
          Law::evaluate(mt.pair(mat[i], mat[j]), nrm, overlap, v_rel, m_eff, dt, shear[k]);
      const Vec3 nxf = cross(nrm, c.on_first_N);
      fi += c.on_first_N;
      ti += nxf * arm_i;
      share[k] = PartnerShare{-c.on_first_N, nxf * arm_j};
    }
    force[i] = fi;
    torque[i] = ti;
  }
  // Implicit barrier: every share is written before any partner gathers.
  const std::uint32_t* roff = nl.reverse_offset.data();
  const std::uint32_t* rpair = nl.reverse_pair.data();
#pragma omp for schedule(static, 128)
  for (std::int64_t jj = 0; jj < n; ++jj) {
    const std::uint32_t j = static_cast<std::uint32_t>(jj);
    Vec3 fj = force[j], tj = torque[j];
    for (std::uint32_t k = roff[j]; k < roff[j + 1]; ++k) {
      fj += share[rpair[k]].force_N;
      tj += share[rpair[k]].torque_N_m;
    }
    force[j] = fj;
    torque[j] = tj;
  }
}

template <class Law, class Shape>
void wall_forces(const Shape& shape, const Wall& wall, WallCandidates& cand, Particles& p,
                 const MaterialTable& mt, double dt, WallLoad* block_load) {
  // The pair constants depend on the ball's material only: one per material, made once.
  thread_local std::vector<PairConstants> per_material;
  per_material.resize(mt.size());
  for (std::uint16_t m = 0; m < mt.size(); ++m) {
    per_material[m] = mt.wall_pair(m, wall.normal_stiffness_N_per_m, wall.shear_stiffness_N_per_m,
                                   wall.friction);
  }
  const std::int64_t count = static_cast<std::int64_t>(cand.ball.size());
  const std::int64_t blocks = (count + kWallBlock - 1) / kWallBlock;
#pragma omp for schedule(static)
  for (std::int64_t b = 0; b < blocks; ++b) {
    WallLoad load;
    for (std::int64_t k = b * kWallBlock; k < std::min(count, (b + 1) * kWallBlock); ++k) {
      const std::uint32_t i = cand.ball[k];
      const double ri = p.radius_m[i];
      const WallContact c = shape.contact(p.position_m[i], ri);
      if (c.gap_m >= 0.0) {
        cand.shear_N[k] = Vec3{};
        continue;
      }
      const double overlap = -c.gap_m;
      const double arm = ri - 0.5 * overlap;
      const Vec3 v_rel = p.velocity_m_s[i] + cross(p.spin_rad_s[i], c.normal * arm) -
                         c.wall_velocity_m_s;
      const PairConstants& pc = per_material[p.material[i]];
      const ContactForce f =
          Law::evaluate(pc, c.normal, overlap, v_rel, p.mass_kg[i], dt, cand.shear_N[k]);
      p.force_N[i] += f.on_first_N;
      p.torque_N_m[i] += cross(c.normal, f.on_first_N) * arm;
      load.force_N -= f.on_first_N;
      load.normal_force_sum_N += -dot(f.on_first_N, c.normal);
      load.stiffness_sum_N_per_m += pc.kn;
      ++load.contacts;
    }
    block_load[b] = load;
  }
}

}  // namespace

void compute_contact_forces(Particles& p, const MaterialTable& mt, std::vector<Wall>& walls,
                            NeighborList& nl, double dt, ForceScratch& scratch) {
  using Law = LinearContactLaw;
  scratch.partner_share.resize(nl.partner.size());
  std::vector<std::size_t> first_block(walls.size() + 1, 0);
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const std::int64_t count = static_cast<std::int64_t>(nl.walls[w].ball.size());
    first_block[w + 1] = first_block[w] + (count + kWallBlock - 1) / kWallBlock;
  }
  scratch.wall_block_load.assign(first_block.back(), WallLoad{});

#pragma omp parallel
  {
    pair_forces<Law>(p, mt, nl, dt, scratch.partner_share.data());
    // Walls one after another, each split over its candidate blocks; a ball meets a wall once.
    for (std::size_t w = 0; w < walls.size(); ++w) {
      WallLoad* blocks = scratch.wall_block_load.data() + first_block[w];
      std::visit([&](const auto& shape) {
        wall_forces<Law>(shape, walls[w], nl.walls[w], p, mt, dt, blocks);
      }, walls[w].shape);
    }
  }
  for (std::size_t w = 0; w < walls.size(); ++w) {
    WallLoad total;
    for (std::size_t b = first_block[w]; b < first_block[w + 1]; ++b) {
      const WallLoad& l = scratch.wall_block_load[b];
      total.force_N += l.force_N;
      total.normal_force_sum_N += l.normal_force_sum_N;
      total.stiffness_sum_N_per_m += l.stiffness_sum_N_per_m;
      total.contacts += l.contacts;
    }
    walls[w].load = total;
  }
}

}  // namespace dem
