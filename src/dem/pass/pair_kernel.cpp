#include "dem/pass/pair_kernel.hpp"

#include <algorithm>
#include <limits>

#include "dem/linear_contact_law.hpp"
#include "dem/pass/lane_records.hpp"

// See lanes.hpp: lane packs passed by value between inline functions of this file only.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace dem::pass {

static_assert(kChunk % kGroup == 0);

namespace {

// Ball-ball contacts of near pairs [first, first + count) (count <= kChunk; NearPairs), kGroup
// pairs per step of the loop, into the chunk; their shear histories (NearPairs::shear) are
// updated in place. The last step of a short chunk repeats its last pair in the spare lanes and
// keeps only the real ones, so that every pair goes through the same (SIMD) instructions.
// (The touching pairs are not listed first to skip the rest: listing them every step would cost
// more than the lanes it saves; the near pairs are sorted out only every few hundred steps.)
// kUniform: one ball material, so the constants are the same in every lane; kUniformMass: all balls
// have the same mass, so sqrt(m*) is one number (`uniform_sqrt_m_eff`, computed as the lanes would,
// so the results do not change).
template <bool kUniform, bool kUniformMass>
[[gnu::noinline]] void pair_lanes(const BallState* __restrict state,
                                  const std::uint32_t* __restrict owner,
                                  const std::uint32_t* __restrict partner,
                                  const std::uint16_t* __restrict material, const MaterialTable& mt,
                                  double dt, double uniform_sqrt_m_eff, Vec3* __restrict shear,
                                  PairChunk* __restrict out, std::int64_t first,
                                  std::int64_t count) {
  LawConstants<Lanes2> uniform{};
  if constexpr (kUniform) {
    const PairConstants& c = mt.pair(0, 0);
    const auto b = [](double v) { return Lanes2{broadcast(v), broadcast(v)}; };
    uniform = {b(c.kn),         b(c.ks),        b(c.mu),
               b(c.dashpot_n),  b(c.dashpot_s), b(c.coulomb_total),
               b(c.keep_length)};
  }
  for (std::int64_t q = 0; q < count; q += kGroup) {
    const int valid = static_cast<int>(std::min<std::int64_t>(kGroup, count - q));
    std::uint32_t oi[kGroup], pj[kGroup];
    if (valid == kGroup) {
      __builtin_memcpy(oi, owner + first + q, sizeof(oi));
      __builtin_memcpy(pj, partner + first + q, sizeof(pj));
    } else {
      for (int l = 0; l < kGroup; ++l) {
        const std::int64_t k = first + q + std::min(l, valid - 1);
        oi[l] = owner[k];
        pj[l] = partner[k];
      }
    }
    // x y z r, then vx vy vz 1/m, then wx wy wz, of i and of j; two packs each.
    Lanes ia[4], ib[4], ja[4], jb[4];
    load_group_quads(state, oi, 0, ia, ib);
    load_group_quads(state, pj, 0, ja, jb);
    const Vector3<Lanes2> d{{ja[0] - ia[0], jb[0] - ib[0]},
                            {ja[1] - ia[1], jb[1] - ib[1]},
                            {ja[2] - ia[2], jb[2] - ib[2]}};
    const Lanes2 ri{ia[3], ib[3]}, rj{ja[3], jb[3]};
    load_group_quads(state, oi, 4, ia, ib);
    load_group_quads(state, pj, 4, ja, jb);
    const Vector3<Lanes2> dv{{ia[0] - ja[0], ib[0] - jb[0]},
                             {ia[1] - ja[1], ib[1] - jb[1]},
                             {ia[2] - ja[2], ib[2] - jb[2]}};
    [[maybe_unused]] const Lanes2 inv_m_sum{ia[3] + ja[3], ib[3] + jb[3]};
    load_group_quads(state, oi, 8, ia, ib);
    load_group_quads(state, pj, 8, ja, jb);
    const Vector3<Lanes2> wi{{ia[0], ib[0]}, {ia[1], ib[1]}, {ia[2], ib[2]}};
    const Vector3<Lanes2> wj{{ja[0], jb[0]}, {ja[1], jb[1]}, {ja[2], jb[2]}};

    const Lanes2 rsum = ri + rj;
    const Lanes2 dist2 = dot(d, d);
    const LaneMask2 touching = dist2 < rsum * rsum;  // otherwise the contact is open: history gone
    const Lanes2 dist = root(dist2);
    const Vector3<Lanes2> nrm = d * (1.0 / dist);
    const Lanes2 overlap = rsum - dist;
    const Lanes2 half_overlap = 0.5 * overlap;
    // Velocity of i's contact point relative to j's.
    const Lanes2 arm_i = ri - half_overlap, arm_j = rj - half_overlap;
    const Vector3<Lanes2> v_rel = dv + cross(wi * arm_i + wj * arm_j, nrm);
    Lanes2 sqrt_m_eff;
    if constexpr (kUniformMass) {
      sqrt_m_eff = Lanes2{broadcast(uniform_sqrt_m_eff), broadcast(uniform_sqrt_m_eff)};
    } else {
      sqrt_m_eff = root(1.0 / inv_m_sum);
    }
    LawConstants<Lanes2> c = uniform;
    if constexpr (!kUniform) {
      for (int l = 0; l < kGroup; ++l) set_lane(c, l, mt.pair(material[oi[l]], material[pj[l]]));
    }
    const LawResult<Lanes2> f = law_with_history(c, nrm, overlap, v_rel, sqrt_m_eff, dt, touching,
                                                 &shear[first + q].x, 0, valid);
    const Lanes2 zero{};
    const Vector3<Lanes2> zero3{zero, zero, zero};
    const Vector3<Lanes2> force = select(touching, f.on_first_N, zero3);
    const Vector3<Lanes2> moment = select(touching, cross(nrm, f.on_first_N), zero3);
    store_lanes2(out->fx + q, force.x);
    store_lanes2(out->fy + q, force.y);
    store_lanes2(out->fz + q, force.z);
    store_lanes2(out->mx + q, moment.x);
    store_lanes2(out->my + q, moment.y);
    store_lanes2(out->mz + q, moment.z);
    store_lanes2(out->arm_i + q, arm_i);
    store_lanes2(out->arm_j + q, arm_j);
  }
}

// The chunk's columns as pair records, record[l] for pair q0 + l (an 8 x 8 transpose).
[[gnu::always_inline]] inline void chunk_records(const PairChunk* __restrict pk, std::int64_t q0,
                                                 Lanes record[kLanes]) {
  Lanes rows[8];
  const double* fields[8] = {pk->fx, pk->fy, pk->fz, pk->mx, pk->my, pk->mz, pk->arm_i, pk->arm_j};
  for (int k = 0; k < 8; ++k) __builtin_memcpy(&rows[k], fields[k] + q0, sizeof(Lanes));
  pair_records(rows, record);
}

}  // namespace

PairKernel pair_kernel(bool uniform, bool uniform_mass) {
  return uniform ? (uniform_mass ? pair_lanes<true, true> : pair_lanes<true, false>)
                 : (uniform_mass ? pair_lanes<false, true> : pair_lanes<false, false>);
}

// Adds the chunk's near pairs [first, first + count) to the sums of their balls (an open pair
// adds zeros), pair by pair in list order: one SIMD multiply-add per ball and pair on the pair's
// record, in place of scalar sums with a loop per owner. The owners are this thread's. A partner
// at or past sum_end is in a later thread's run (the slot of its copy, see pass_thread.cpp): its
// sum has had the pair already (take_crossing).
void take_chunk(const PairChunk* __restrict pk, const std::uint32_t* __restrict owner,
                const std::uint32_t* __restrict partner, BallSum* __restrict sum,
                std::uint32_t sum_end, std::int64_t first, std::int64_t count) {
  BallSum unused;
  std::uint32_t run_owner = std::numeric_limits<std::uint32_t>::max();
  Lanes run_total{};
  for (std::int64_t q0 = 0; q0 < count; q0 += kLanes) {
    Lanes record[kLanes];
    chunk_records(pk, q0, record);
    const int valid = static_cast<int>(std::min<std::int64_t>(kLanes, count - q0));
#pragma GCC unroll 8
    for (int l = 0; l < kLanes; ++l) {
      if (l >= valid) break;
      const std::int64_t k = first + q0 + l;
      const std::uint32_t i = owner[k], j = partner[k];
      if (j < sum_end) store_sum(sum[j], with_record<true>(load_sum(sum[j]), record[l]));
      // The owner's running sum stays in a register while its pairs last and is stored after
      // each one, so that the next pair never waits for a store to reach a load. A load that is
      // not needed reads `unused`.
      const bool same = i == run_owner;
      const Lanes loaded = load_sum(same ? unused : sum[i]);
      const LaneMask keep_run = LaneMask{} - static_cast<std::int64_t>(same);
      run_total = with_record<false>(keep_run ? run_total : loaded, record[l]);
      store_sum(sum[i], run_total);
      run_owner = i;
    }
  }
}

// The partners' halves of `count` crossing pairs (a thread's pairs whose partner is in a later
// thread's run), gathered in list order into a chunk: added to the partners' sums in that order,
// each as take_chunk() adds it, so that a sum receives the same terms in the same order as when
// one thread sweeps all pairs.
void take_crossing(const PairChunk* __restrict pk, const std::uint32_t* __restrict partner,
                   BallSum* __restrict sum, std::int64_t count) {
  for (std::int64_t q0 = 0; q0 < count; q0 += kLanes) {
    Lanes record[kLanes];
    chunk_records(pk, q0, record);
    const int valid = static_cast<int>(std::min<std::int64_t>(kLanes, count - q0));
    for (int l = 0; l < valid; ++l) {
      const std::uint32_t j = partner[q0 + l];
      store_sum(sum[j], with_record<true>(load_sum(sum[j]), record[l]));
    }
  }
}

}  // namespace dem::pass
