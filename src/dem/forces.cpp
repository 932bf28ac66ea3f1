// The force pass: ball-ball contacts over the half neighbour list and ball-wall contacts, both
// through the one contact law (linear_contact_law.hpp); each ball then sums what its contacts
// left for it and, in the time step, moves.
//
// Shape of the pass: one OpenMP parallel region per step, or one for a run of steps
// (integrate_steps, which Simulation::run() uses) with no barrier between the passes: a thread
// starts its next pass as soon as the threads whose balls it needs are far enough, waiting on
// their flags (spin_barrier.hpp). The kernel reads each ball's state from one record per ball (BallState: two
// cache lines per partner, not five arrays); the records are copied from the particles only when
// the last pass did not leave them current (ForceScratch::state_current). The balls are cut into
// fixed blocks of 128, and each thread takes a contiguous run of blocks with its share of the
// pairs (shares that follow the threads' measured speeds, thread_balance.hpp, so that a slower or
// busier core gets fewer). A thread first evaluates its crossing pairs, those whose partner is in
// a later thread's run, and adds them to those partners' sums (see run_pass_thread). Then it finds
// the wall contacts of its run's balls (each wall's candidates in fixed chunks: the shape's
// geometry and the contact law on SIMD lanes, 2 x 8 candidates at a time) into one record per
// candidate (WallShare), and sweeps its blocks; for each block:
//  1. its near pairs (those its balls own that may touch, NearPairs), in fixed chunks of 128:
//     the contact law on SIMD lanes, 2 x 8 pairs at a time (new shear history, force, n x F,
//     both arms), then each pair added to its two balls' running sums, one SIMD multiply-add per
//     ball (the owner's sum kept in a register while its pairs last);
//  2. its balls' wall records, added to their sums, wall by wall;
//  3. each of its balls takes its leapfrog step (on lanes) from its record and writes the record
//     back for the next pass; its sum stays as its force and torque. The particle arrays are
//     written only when someone reads them (sync_particles(), ForceScratch::particles_behind).
// A ball's sum receives its partner pairs first (their owners come earlier in the sweep), then
// its own pairs in list order, then its walls in wall order; and a ball may move as soon as the
// sweep has passed it, every pair that reads it being done (an earlier thread's sweep reads a copy
// of it). Only one thread writes a ball's sum at a time, in that order, so there are no locks,
// atomics or per-thread copies of the forces.
//
// Determinism: every sum takes the same terms in the same order, fixed by the lists alone, with
// the same roundings (the partner half of a crossing pair is added as the sweep would add it), and
// a pair's arithmetic depends only on its inputs; so 1 and N threads give bitwise equal results,
// whatever the split between threads (which follows their timings, so differs from run to run).
// Every pair and wall candidate goes through the same SIMD instructions, lane by lane alike (a
// short group fills its spare lanes with copies), so a crossing pair evaluated again in a
// gathered chunk gives the same bits as in its block. A ball moves on lanes or alone depending on
// where a thread's range starts; both forms are one template (leapfrog.hpp) and round alike
// (ThreadDeterminism checks it, also for splits moved every step).
#include <immintrin.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include "dem/leapfrog.hpp"
#include "dem/linear_contact_law.hpp"
#include "dem/near_pairs.hpp"
#include "dem/simulation.hpp"
#include "dem/spin_barrier.hpp"
#include "dem/thread_balance.hpp"

// See lanes.hpp: lane packs passed by value between inline functions of this file only.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace dem {

namespace {

constexpr std::uint32_t kBallBlock = 128;  // balls per unit of work (about 500 pairs)

// A chunk of pairs: their results, as the lane kernel leaves them for take_chunk(). Fixed size,
// so that chunks start at fixed pairs (see Determinism above) and fit in the L1 cache.
constexpr std::int64_t kChunk = 128;
static_assert(kChunk % kLanes == 0);
struct alignas(64) PairChunk {
  double fx[kChunk], fy[kChunk], fz[kChunk];  // force on the owner, N (0: open)
  double mx[kChunk], my[kChunk], mz[kChunk];  // n x F, N (0: open)
  double arm_i[kChunk], arm_j[kChunk];        // each ball's radius minus half the overlap, m
};

// Copies balls [begin, end) into the state records the kernels read, and their materials;
// widens `range` to their masses.
void snapshot_balls(const Particles& p, BallState* __restrict state,
                    std::uint16_t* __restrict material, std::size_t begin, std::size_t end,
                    MassRange& range) {
  for (std::size_t i = begin; i < end; ++i) {
    material[i] = p.material[i];
    range.inv_lo = std::min(range.inv_lo, p.inv_mass_per_kg[i]);
    range.inv_hi = std::max(range.inv_hi, p.inv_mass_per_kg[i]);
    range.lo = std::min(range.lo, p.mass_kg[i]);
    range.hi = std::max(range.hi, p.mass_kg[i]);
    const Vec3& x = p.position_m[i];
    const Vec3& v = p.velocity_m_s[i];
    const Vec3& w = p.spin_rad_s[i];
    state[i] = BallState{{x.x, x.y, x.z, p.radius_m[i], v.x, v.y, v.z, p.inv_mass_per_kg[i],
                          w.x, w.y, w.z, 0.0}};
  }
}

using Quad = double __attribute__((vector_size(32)));

// The kernels' helpers below are always inlined: they are a few shuffles each, and GCC's size
// limits left load_quads() and pair_records() as calls once the wall kernel had grown (measured:
// 10 % fewer particle-steps/s overall).

// Four consecutive fields (from `field`) of the balls idx[0..7], one lane per ball: loads the
// eight records' quads and transposes them (12 shuffles).
[[gnu::always_inline]] inline void load_quads(const BallState* __restrict state,
                                              const std::uint32_t* idx, int field, Lanes out[4]) {
  Lanes c[4];
  for (int h = 0; h < 4; ++h) {
    Quad lo, hi;
    __builtin_memcpy(&lo, state[idx[2 * h]].value + field, sizeof(Quad));
    __builtin_memcpy(&hi, state[idx[2 * h + 1]].value + field, sizeof(Quad));
    c[h] = __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7);
  }
  const Lanes t0 = __builtin_shuffle(c[0], c[1], LaneMask{0, 4, 8, 12, 1, 5, 9, 13});
  const Lanes t1 = __builtin_shuffle(c[0], c[1], LaneMask{2, 6, 10, 14, 3, 7, 11, 15});
  const Lanes t2 = __builtin_shuffle(c[2], c[3], LaneMask{0, 4, 8, 12, 1, 5, 9, 13});
  const Lanes t3 = __builtin_shuffle(c[2], c[3], LaneMask{2, 6, 10, 14, 3, 7, 11, 15});
  out[0] = __builtin_shuffle(t0, t2, LaneMask{0, 1, 2, 3, 8, 9, 10, 11});
  out[1] = __builtin_shuffle(t0, t2, LaneMask{4, 5, 6, 7, 12, 13, 14, 15});
  out[2] = __builtin_shuffle(t1, t3, LaneMask{0, 1, 2, 3, 8, 9, 10, 11});
  out[3] = __builtin_shuffle(t1, t3, LaneMask{4, 5, 6, 7, 12, 13, 14, 15});
}

// Eight consecutive Vec3 (24 doubles) as three lane packs x, y, z, and back.
[[gnu::always_inline]] inline Vector3<Lanes> load_vec3s(const double* p) {
  Lanes a, b, c;
  __builtin_memcpy(&a, p, sizeof(Lanes));
  __builtin_memcpy(&b, p + 8, sizeof(Lanes));
  __builtin_memcpy(&c, p + 16, sizeof(Lanes));
  const Lanes ax = __builtin_shuffle(a, b, LaneMask{0, 3, 6, 9, 12, 15, 0, 0});
  const Lanes ay = __builtin_shuffle(a, b, LaneMask{1, 4, 7, 10, 13, 0, 0, 0});
  const Lanes az = __builtin_shuffle(a, b, LaneMask{2, 5, 8, 11, 14, 0, 0, 0});
  return {__builtin_shuffle(ax, c, LaneMask{0, 1, 2, 3, 4, 5, 10, 13}),
          __builtin_shuffle(ay, c, LaneMask{0, 1, 2, 3, 4, 8, 11, 14}),
          __builtin_shuffle(az, c, LaneMask{0, 1, 2, 3, 4, 9, 12, 15})};
}
[[gnu::always_inline]] inline void store_vec3s(double* p, const Vector3<Lanes>& v) {
  // a = x0 y0 z0 x1 y1 z1 x2 y2, b = z2 x3 y3 z3 x4 y4 z4 x5, c = y5 z5 x6 y6 z6 x7 y7 z7
  const Lanes xy_lo = __builtin_shuffle(v.x, v.y, LaneMask{0, 8, 0, 1, 9, 0, 2, 10});
  const Lanes a = __builtin_shuffle(xy_lo, v.z, LaneMask{0, 1, 8, 3, 4, 9, 6, 7});
  const Lanes xy_mid = __builtin_shuffle(v.x, v.y, LaneMask{0, 3, 11, 0, 4, 12, 0, 5});
  const Lanes b = __builtin_shuffle(xy_mid, v.z, LaneMask{10, 1, 2, 11, 4, 5, 12, 7});
  const Lanes xy_hi = __builtin_shuffle(v.x, v.y, LaneMask{13, 0, 6, 14, 0, 7, 15, 0});
  const Lanes c = __builtin_shuffle(xy_hi, v.z, LaneMask{0, 13, 2, 3, 14, 5, 6, 15});
  __builtin_memcpy(p, &a, sizeof(Lanes));
  __builtin_memcpy(p + 8, &b, sizeof(Lanes));
  __builtin_memcpy(p + 16, &c, sizeof(Lanes));
}

[[gnu::always_inline]] inline void store_lanes2(double* p, const Lanes2& v) {
  __builtin_memcpy(p, &v.a, sizeof(Lanes));
  __builtin_memcpy(p + kLanes, &v.b, sizeof(Lanes));
}

// Contacts handled per step of a kernel's loop (pairs or wall candidates): two packs of lanes.
constexpr int kGroup = 2 * kLanes;
static_assert(kChunk % kGroup == 0);

// Lane l (0 <= l < kGroup) of the law's constants.
[[gnu::always_inline]] inline void set_lane(LawConstants<Lanes2>& c, int l,
                                            const PairConstants& pc) {
  const int lane = l % kLanes;
  const bool low = l < kLanes;
  (low ? c.kn.a : c.kn.b)[lane] = pc.kn;
  (low ? c.ks.a : c.ks.b)[lane] = pc.ks;
  (low ? c.mu.a : c.mu.b)[lane] = pc.mu;
  (low ? c.dashpot_n.a : c.dashpot_n.b)[lane] = pc.dashpot_n;
  (low ? c.dashpot_s.a : c.dashpot_s.b)[lane] = pc.dashpot_s;
}

// The contact law on a group of kGroup contacts whose shear histories lie at `shear` (three
// doubles each): the histories are read, rotated and updated, and cleared where the contact is
// open. Only lanes [keep_lo, keep_hi) are read and written there, through a copy when that is not
// the whole group; the other lanes compute with a zero history and keep nothing.
[[gnu::always_inline]] inline LawResult<Lanes2> law_with_history(
    const LawConstants<Lanes2>& c, const Vector3<Lanes2>& n, Lanes2 overlap,
    const Vector3<Lanes2>& v_rel, Lanes2 sqrt_m_eff, double dt, LaneMask2 touching,
    double* shear, int keep_lo, int keep_hi) {
  const bool whole = keep_lo == 0 && keep_hi == kGroup;
  double spare[3 * kGroup] = {};
  const std::size_t kept_bytes = sizeof(double) * 3 * static_cast<std::size_t>(keep_hi - keep_lo);
  if (!whole) __builtin_memcpy(spare + 3 * keep_lo, shear + 3 * keep_lo, kept_bytes);
  double* io = whole ? shear : spare;
  const Vector3<Lanes> s_lo = load_vec3s(io), s_hi = load_vec3s(io + 3 * kLanes);
  Vector3<Lanes2> s{{s_lo.x, s_hi.x}, {s_lo.y, s_hi.y}, {s_lo.z, s_hi.z}};
  const LawResult<Lanes2> f =
      LinearContactLaw::evaluate_lanes(c, n, overlap, v_rel, sqrt_m_eff, dt, s);
  const Lanes2 zero{};
  s = select(touching, s, Vector3<Lanes2>{zero, zero, zero});
  store_vec3s(io, {s.x.a, s.y.a, s.z.a});
  store_vec3s(io + 3 * kLanes, {s.x.b, s.y.b, s.z.b});
  if (!whole) __builtin_memcpy(shear + 3 * keep_lo, spare + 3 * keep_lo, kept_bytes);
  return f;
}

// Ball-ball contacts of near pairs [first, first + count) (count <= kChunk; NearPairs), kGroup
// pairs per step of the loop, into the chunk; their shear histories (NearPairs::shear) are
// updated in place. The last step of a short chunk repeats its last pair in the spare lanes and
// keeps only the real ones, so that every pair goes through the same (SIMD) instructions.
// (Listing the touching pairs first every step and skipping the rest was measured slower: the
// listing cost more than the lanes it saved; the near pairs are sorted out only every few hundred
// steps.) kUniform: one ball material, so the constants are the same in every lane;
// kUniformMass: all balls have the same mass, so sqrt(m*) is one number (`uniform_sqrt_m_eff`,
// computed as the lanes would, so the results do not change).
template <bool kUniform, bool kUniformMass>
[[gnu::noinline]] void pair_lanes(const BallState* __restrict state,
                                  const std::uint32_t* __restrict owner,
                                  const std::uint32_t* __restrict partner,
                                  const std::uint16_t* __restrict material,
                                  const MaterialTable& mt, double dt, double uniform_sqrt_m_eff,
                                  Vec3* __restrict shear, PairChunk* __restrict out,
                                  std::int64_t first, std::int64_t count) {
  LawConstants<Lanes2> uniform{};
  if constexpr (kUniform) {
    const PairConstants& c = mt.pair(0, 0);
    const auto b = [](double v) { return Lanes2{broadcast(v), broadcast(v)}; };
    uniform = {b(c.kn), b(c.ks), b(c.mu), b(c.dashpot_n), b(c.dashpot_s)};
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
    load_quads(state, oi, 0, ia);
    load_quads(state, oi + kLanes, 0, ib);
    load_quads(state, pj, 0, ja);
    load_quads(state, pj + kLanes, 0, jb);
    const Vector3<Lanes2> d{{ja[0] - ia[0], jb[0] - ib[0]},
                            {ja[1] - ia[1], jb[1] - ib[1]},
                            {ja[2] - ia[2], jb[2] - ib[2]}};
    const Lanes2 ri{ia[3], ib[3]}, rj{ja[3], jb[3]};
    load_quads(state, oi, 4, ia);
    load_quads(state, oi + kLanes, 4, ib);
    load_quads(state, pj, 4, ja);
    load_quads(state, pj + kLanes, 4, jb);
    const Vector3<Lanes2> dv{{ia[0] - ja[0], ib[0] - jb[0]},
                             {ia[1] - ja[1], ib[1] - jb[1]},
                             {ia[2] - ja[2], ib[2] - jb[2]}};
    [[maybe_unused]] const Lanes2 inv_m_sum{ia[3] + ja[3], ib[3] + jb[3]};
    load_quads(state, oi, 8, ia);
    load_quads(state, oi + kLanes, 8, ib);
    load_quads(state, pj, 8, ja);
    load_quads(state, pj + kLanes, 8, jb);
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

// a + b c per lane, with one rounding where the hardware fuses multiply and add (as
// add_scaled()).
[[gnu::always_inline]] inline Lanes multiply_add(Lanes b, Lanes c, Lanes a) {
#if defined(__AVX512F__)
  return _mm512_fmadd_pd(b, c, a);  // GCC does not always fuse the per-lane form below
#elif defined(__FMA__)
  Lanes r;
  for (int l = 0; l < kLanes; ++l) r[l] = std::fma(b[l], c[l], a[l]);
  return r;
#else
  return a + b * c;
#endif
}

// rows[k][l] is field k of pair l; returns record[l] = the eight fields of pair l (an 8 x 8
// transpose, 24 shuffles).
[[gnu::always_inline]] inline void pair_records(const Lanes rows[8], Lanes record[kLanes]) {
  const LaneMask lo{0, 8, 2, 10, 4, 12, 6, 14}, hi{1, 9, 3, 11, 5, 13, 7, 15};
  Lanes t[8];
  for (int k = 0; k < 8; k += 2) {
    t[k] = __builtin_shuffle(rows[k], rows[k + 1], lo);
    t[k + 1] = __builtin_shuffle(rows[k], rows[k + 1], hi);
  }
  const LaneMask even{0, 1, 8, 9, 4, 5, 12, 13}, odd{2, 3, 10, 11, 6, 7, 14, 15};
  Lanes u[8];
  for (int k = 0; k < 8; k += 4) {
    u[k] = __builtin_shuffle(t[k], t[k + 2], even);
    u[k + 2] = __builtin_shuffle(t[k], t[k + 2], odd);
    u[k + 1] = __builtin_shuffle(t[k + 1], t[k + 3], even);
    u[k + 3] = __builtin_shuffle(t[k + 1], t[k + 3], odd);
  }
  const LaneMask first{0, 1, 2, 3, 8, 9, 10, 11}, second{4, 5, 6, 7, 12, 13, 14, 15};
  for (int k = 0; k < 4; ++k) {
    record[k] = __builtin_shuffle(u[k], u[k + 4], first);
    record[k + 4] = __builtin_shuffle(u[k], u[k + 4], second);
  }
}

// Eight balls' spins (one ball per lane) as their records' last quads (wx wy wz 0), two balls
// per pack: balls 0 and 2, 4 and 6, 1 and 3, 5 and 7 (8 shuffles, where the full transpose of
// pair_records() takes 24).
[[gnu::always_inline]] inline void spin_quads(const Vector3<Lanes>& w, Lanes out[4]) {
  const Lanes zero{};
  const LaneMask even{0, 8, 2, 10, 4, 12, 6, 14}, odd{1, 9, 3, 11, 5, 13, 7, 15};
  const Lanes xy_even = __builtin_shuffle(w.x, w.y, even);
  const Lanes xy_odd = __builtin_shuffle(w.x, w.y, odd);
  const Lanes z_even = __builtin_shuffle(w.z, zero, even);
  const Lanes z_odd = __builtin_shuffle(w.z, zero, odd);
  const LaneMask low{0, 1, 8, 9, 2, 3, 10, 11}, high{4, 5, 12, 13, 6, 7, 14, 15};
  out[0] = __builtin_shuffle(xy_even, z_even, low);
  out[1] = __builtin_shuffle(xy_even, z_even, high);
  out[2] = __builtin_shuffle(xy_odd, z_odd, low);
  out[3] = __builtin_shuffle(xy_odd, z_odd, high);
}

// A pair's record is force (3), moment (3), the owner's arm, the partner's arm. Returns the sum
// `total` (a BallSum's lanes) with the record added as the owner takes it (the force as it is, the
// torque the moment times the owner's arm, one rounding each where the hardware fuses multiply and
// add) or, with kPartner, as the partner does (the force negated, the partner's arm).
template <bool kPartner>
[[gnu::always_inline]] inline Lanes with_record(Lanes total, Lanes record) {
  constexpr std::int64_t arm = kPartner ? 7 : 6;
  const Lanes one_zero{1.0, 0.0};
  const Lanes scale = __builtin_shuffle(record, one_zero, LaneMask{8, 8, 8, arm, arm, arm, 9, 9});
  if constexpr (kPartner) {
    constexpr std::int64_t s = std::numeric_limits<std::int64_t>::min();
    record = reinterpret_cast<Lanes>(reinterpret_cast<LaneMask>(record) ^
                                     LaneMask{s, s, s, 0, 0, 0, 0, 0});
  }
  return multiply_add(record, scale, total);
}
[[gnu::always_inline]] inline Lanes load_sum(const BallSum& sum) {
  static_assert(sizeof(BallSum) == sizeof(Lanes));
  Lanes v;
  __builtin_memcpy(&v, &sum, sizeof(Lanes));
  return v;
}
[[gnu::always_inline]] inline void store_sum(BallSum& sum, Lanes v) {
  __builtin_memcpy(static_cast<void*>(&sum), &v, sizeof(Lanes));
}

// The chunk's columns as pair records, record[l] for pair q0 + l (an 8 x 8 transpose).
[[gnu::always_inline]] inline void chunk_records(const PairChunk* __restrict pk, std::int64_t q0,
                                                 Lanes record[kLanes]) {
  Lanes rows[8];
  const double* fields[8] = {pk->fx, pk->fy, pk->fz, pk->mx, pk->my, pk->mz, pk->arm_i, pk->arm_j};
  for (int k = 0; k < 8; ++k) __builtin_memcpy(&rows[k], fields[k] + q0, sizeof(Lanes));
  pair_records(rows, record);
}

// Adds the chunk's near pairs [first, first + count) to the sums of their balls (an open pair
// adds zeros), pair by pair in list order: one SIMD multiply-add per ball and pair on the pair's
// record, in place of scalar sums with a loop per owner (measured: 13 % more particle-steps/s
// overall). The owners are this thread's. A partner at or past sum_end is in a later thread's run
// (the slot of its copy, see run_pass_thread): its sum has had the pair already (take_crossing).
[[gnu::noinline]] void take_chunk(const PairChunk* __restrict pk, const std::uint32_t* __restrict owner,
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
      // each one, so that the next pair never waits for a store to reach a load (measured: a
      // load and a store per pair through memory took 14 % longer overall). A load that is not
      // needed reads `unused`.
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
[[gnu::noinline]] void take_crossing(const PairChunk* __restrict pk,
                                     const std::uint32_t* __restrict partner,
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

// The wall kernel takes a wall's candidates in chunks of kWallChunk, kGroup at a time. For a
// shape without a lane form (see LaneShape) a WallChunk first holds the chunk's geometry.
constexpr std::int64_t kWallChunk = 64;
static_assert(kWallChunk % kGroup == 0);
struct alignas(64) WallChunk {
  double gap[kWallChunk];                                 // surface gap, m (< 0: overlap)
  double nx[kWallChunk], ny[kWallChunk], nz[kWallChunk];  // unit normal, ball -> wall
  double vx[kWallChunk], vy[kWallChunk], vz[kWallChunk];  // wall velocity at the contact, m/s
};
static_assert(sizeof(WallShare) == sizeof(Lanes));

// A shape whose contact geometry is written for lanes (contact_at on Lanes2: the plane, the
// cylinder): the wall kernel finds it from the balls' records, 16 candidates at a time
// (measured: the walls' share of the pass fell from 12 % to ...). Others (the ring stack, with
// its search over rings) are found one candidate at a time first (wall_geometry).
template <class Shape>
concept LaneShape = requires(const Shape& s, const Vector3<Lanes2>& x, const Lanes2& r) {
  s.contact_at(x, r);
};

// The contact geometry of a chunk's candidates, one at a time, into the chunk: candidate c0 + q
// at entry q, for the candidates [lo, hi) (c0 <= lo < hi <= c0 + kWallChunk) and, in the other
// entries of their groups, copies of the nearest of them (see wall_lanes()).
template <class Shape>
void wall_geometry(const Shape& shape, const BallState* __restrict state,
                   const std::uint32_t* __restrict ball, WallChunk* __restrict out,
                   std::int64_t c0, std::int64_t lo, std::int64_t hi) {
  const std::int64_t end = (hi - c0 + kGroup - 1) / kGroup * kGroup;
  for (std::int64_t q = (lo - c0) / kGroup * kGroup; q < end; ++q) {
    const double* r = state[ball[std::clamp(c0 + q, lo, hi - 1)]].value;
    const WallContact c = shape.contact(Vec3{r[0], r[1], r[2]}, r[3]);
    out->gap[q] = c.gap_m;
    out->nx[q] = c.normal.x;
    out->ny[q] = c.normal.y;
    out->nz[q] = c.normal.z;
    out->vx[q] = c.wall_velocity_m_s.x;
    out->vy[q] = c.wall_velocity_m_s.y;
    out->vz[q] = c.wall_velocity_m_s.z;
  }
}

// Ball-wall contacts of a wall of shape `shape`: its candidates [lo, hi), all in the chunk that
// starts at candidate c0 (a multiple of kWallChunk; c0 <= lo < hi <= c0 + kWallChunk). The
// geometry and then the contact law, kGroup at a time, into one record per candidate
// (out[k]); a wall counts as infinitely heavy, so m* is the ball's mass. Shear histories updated
// in place. Every candidate takes the same lane whatever [lo, hi) is (its index modulo kGroup,
// as the pairs' positions are fixed, see Determinism above): the lanes of a group outside [lo, hi)
// compute copies of its nearest candidate and keep nothing.
// kUniform: one ball material; kUniformMass: all balls have the same mass, so sqrt(m*) is one
// number (`uniform_sqrt_m_eff`, as the lanes would compute it).
template <class Shape, bool kUniform, bool kUniformMass>
[[gnu::noinline]] void wall_lanes(const Shape& shape, const BallState* __restrict state,
                                  const Particles& p, const std::uint32_t* __restrict ball,
                                  const PairConstants* __restrict per_material, double dt,
                                  double uniform_sqrt_m_eff, Vec3* __restrict shear,
                                  WallChunk* __restrict w, WallShare* __restrict out,
                                  std::int64_t c0, std::int64_t lo, std::int64_t hi) {
  if constexpr (!LaneShape<Shape>) wall_geometry(shape, state, ball, w, c0, lo, hi);
  LawConstants<Lanes2> c{};
  if constexpr (kUniform) {
    const PairConstants& pc = per_material[0];
    c = {splat<Lanes2>(pc.kn), splat<Lanes2>(pc.ks), splat<Lanes2>(pc.mu),
         splat<Lanes2>(pc.dashpot_n), splat<Lanes2>(pc.dashpot_s)};
  }
  for (std::int64_t q = (lo - c0) / kGroup * kGroup; c0 + q < hi; q += kGroup) {
    // This group's candidates to keep: lanes [keep_lo, keep_hi).
    const int keep_lo = static_cast<int>(std::max<std::int64_t>(0, lo - c0 - q));
    const int keep_hi = static_cast<int>(std::min<std::int64_t>(kGroup, hi - c0 - q));
    const bool whole = keep_lo == 0 && keep_hi == kGroup;
    std::uint32_t idx[kGroup];
    if (whole) {
      __builtin_memcpy(idx, ball + c0 + q, sizeof(idx));
    } else {
      for (int l = 0; l < kGroup; ++l) idx[l] = ball[std::clamp(c0 + q + l, lo, hi - 1)];
    }
    if constexpr (!kUniform) {
      for (int l = 0; l < kGroup; ++l) set_lane(c, l, per_material[p.material[idx[l]]]);
    }
    Lanes2 sqrt_m_eff = splat<Lanes2>(uniform_sqrt_m_eff);
    if constexpr (!kUniformMass) {
      double mass[kGroup];
      for (int l = 0; l < kGroup; ++l) mass[l] = p.mass_kg[idx[l]];
      Lanes2 m;
      __builtin_memcpy(&m.a, mass, sizeof(Lanes));
      __builtin_memcpy(&m.b, mass + kLanes, sizeof(Lanes));
      sqrt_m_eff = root(m);
    }
    // x y z r, then vx vy vz 1/m, then wx wy wz, of the balls; two packs each.
    Lanes a[4], b[4];
    load_quads(state, idx, 0, a);
    load_quads(state, idx + kLanes, 0, b);
    const Vector3<Lanes2> x{{a[0], b[0]}, {a[1], b[1]}, {a[2], b[2]}};
    const Lanes2 r{a[3], b[3]};
    load_quads(state, idx, 4, a);
    load_quads(state, idx + kLanes, 4, b);
    const Vector3<Lanes2> v{{a[0], b[0]}, {a[1], b[1]}, {a[2], b[2]}};
    load_quads(state, idx, 8, a);
    load_quads(state, idx + kLanes, 8, b);
    const Vector3<Lanes2> spin{{a[0], b[0]}, {a[1], b[1]}, {a[2], b[2]}};
    Lanes2 gap;
    Vector3<Lanes2> n, wall_v;
    if constexpr (LaneShape<Shape>) {
      const WallContactAt<Lanes2> g = shape.contact_at(x, r);
      gap = g.gap_m;
      n = g.normal;
      wall_v = g.wall_velocity_m_s;
    } else {
      // wall_geometry() filled the lanes of the groups it touched.
      const auto lanes = [&](const double* f) {
        Lanes2 v;
        __builtin_memcpy(&v.a, f + q, sizeof(Lanes));
        __builtin_memcpy(&v.b, f + q + kLanes, sizeof(Lanes));
        return v;
      };
      gap = lanes(w->gap);
      n = {lanes(w->nx), lanes(w->ny), lanes(w->nz)};
      wall_v = {lanes(w->vx), lanes(w->vy), lanes(w->vz)};
    }

    const LaneMask2 touching = gap < 0.0;
    const Lanes2 overlap = 0.0 - gap;
    const Lanes2 arm = r - 0.5 * overlap;
    const Vector3<Lanes2> v_rel = v + cross(spin, n * arm) - wall_v;
    const LawResult<Lanes2> f = law_with_history(c, n, overlap, v_rel, sqrt_m_eff, dt, touching,
                                                 &shear[c0 + q].x, keep_lo, keep_hi);
    const Lanes2 zero{};
    const Vector3<Lanes2> zero3{zero, zero, zero};
    const Vector3<Lanes2> force = select(touching, f.on_first_N, zero3);
    const Vector3<Lanes2> torque = select(touching, cross(n, f.on_first_N) * arm, zero3);
    const Lanes2 fn = select(touching, zero - dot(f.on_first_N, n), zero);
    const Lanes2 on = select(touching, zero + 1.0, zero);
    // The records (WallShare's fields in order), by an 8 x 8 transpose of each pack.
    const Lanes rows[2][8] = {
        {force.x.a, force.y.a, force.z.a, torque.x.a, torque.y.a, torque.z.a, fn.a, on.a},
        {force.x.b, force.y.b, force.z.b, torque.x.b, torque.y.b, torque.z.b, fn.b, on.b}};
    for (int h = 0; h < 2; ++h) {
      const int from = std::max(keep_lo, h * kLanes), to = std::min(keep_hi, (h + 1) * kLanes);
      if (from >= to) continue;
      Lanes record[kLanes];
      pair_records(rows[h], record);
      for (int l = from; l < to; ++l) {
        __builtin_memcpy(static_cast<void*>(out + c0 + q + l), &record[l - h * kLanes],
                         sizeof(Lanes));
      }
    }
  }
}

// Adds a wall's touching candidates [first, end) (their records, wall_lanes()) to their balls'
// sums, one SIMD add each (the force and torque lanes; as f += force, t += torque would), and to
// the wall's load.
void take_wall_records(const WallShare* __restrict share, const std::uint32_t* __restrict ball,
                       const PairConstants* per_material, const std::uint16_t* material,
                       BallSum* __restrict sum, std::int64_t first,
                       std::int64_t end, WallLoad& load) {
  const Lanes force_and_torque{1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0};
  for (std::int64_t k = first; k < end; ++k) {
    const WallShare& s = share[k];
    if (s.touching == 0.0) continue;
    const std::uint32_t i = ball[k];
    Lanes record;
    __builtin_memcpy(&record, &s, sizeof(Lanes));
    store_sum(sum[i], multiply_add(record, force_and_torque, load_sum(sum[i])));
    load.force_N -= s.force_N;
    load.normal_force_sum_N += s.normal_force_N;
    load.stiffness_sum_N_per_m += per_material[material[i]].kn;
    ++load.contacts;
  }
}

// Balls [begin, end) whose sums are complete (each stays as the ball's force and torque): with
// `move`, each takes its leapfrog step from its record and writes the record back; eight balls at
// a time on SIMD lanes (the same formulas as one at a time, leapfrog.hpp), the rest one by one.
// Returns the largest squared displacements since the last build, since the near pairs were
// sorted out and in this step.
using Moved = PassDisplacement;
[[gnu::noinline]] Moved finish_balls(const Particles& p, const NeighborList& nl,
                                     const Vec3* __restrict near_position,
                                     const BallSum* __restrict sum, BallState* __restrict state,
                                     const LeapfrogSettings* move, std::uint32_t begin,
                                     std::uint32_t end) {
  if (!move) return {};
  const Lanes zero{};
  Lanes max_d2_lanes = zero, max_near_lanes = zero, max_v2_lanes = zero;
  std::uint32_t i = begin;
  for (; i + kLanes <= end; i += kLanes) {
    Lanes sums[kLanes], rows[kLanes];
    for (int l = 0; l < kLanes; ++l) sums[l] = load_sum(sum[i + l]);
    pair_records(sums, rows);  // the transpose: rows 0-2 the forces, 3-5 the torques
    const Vector3<Lanes> f{rows[0], rows[1], rows[2]}, t{rows[3], rows[4], rows[5]};
    std::uint32_t balls[kLanes];
    for (int l = 0; l < kLanes; ++l) balls[l] = i + static_cast<std::uint32_t>(l);
    Lanes xr[4], vm[4], w0[4];  // x y z r, vx vy vz 1/m, wx wy wz 0
    load_quads(state, balls, 0, xr);
    load_quads(state, balls, 4, vm);
    load_quads(state, balls, 8, w0);
    Vector3<Lanes> x{xr[0], xr[1], xr[2]}, v{vm[0], vm[1], vm[2]}, w{w0[0], w0[1], w0[2]};
    Lanes mass, inv_inertia;
    __builtin_memcpy(&mass, &p.mass_kg[i], sizeof(Lanes));
    __builtin_memcpy(&inv_inertia, &p.inv_inertia_per_kg_m2[i], sizeof(Lanes));
    const Lanes d2 = leapfrog_step(x, v, w, f, t, mass, vm[3], inv_inertia,
                                   load_vec3s(&nl.position_at_build_m[i].x), *move);
    max_d2_lanes = select(max_d2_lanes < d2, d2, max_d2_lanes);
    const Vector3<Lanes> from_near = x - load_vec3s(&near_position[i].x);
    const Lanes near_d2 = dot(from_near, from_near);
    max_near_lanes = select(max_near_lanes < near_d2, near_d2, max_near_lanes);
    const Lanes v2 = dot(v, v);
    max_v2_lanes = select(max_v2_lanes < v2, v2, max_v2_lanes);
    // The balls' records for the next pass (radius and 1/m as they were).
    Lanes record[kLanes];
    const Lanes motion[8] = {x.x, x.y, x.z, xr[3], v.x, v.y, v.z, vm[3]};
    pair_records(motion, record);
    for (int l = 0; l < kLanes; ++l) __builtin_memcpy(state[i + l].value, &record[l], sizeof(Lanes));
    Lanes spin[4];  // balls 0 and 2, 4 and 6, 1 and 3, 5 and 7: (wx wy wz 0) each
    spin_quads(w, spin);
    constexpr int kQuadBall[8] = {0, 2, 4, 6, 1, 3, 5, 7};
    for (int h = 0; h < 8; ++h) {
      __builtin_memcpy(state[i + kQuadBall[h]].value + 8,
                       reinterpret_cast<const double*>(&spin[h / 2]) + 4 * (h % 2), sizeof(Quad));
    }
  }
  Moved moved;
  double max_v2 = 0.0;
  for (int l = 0; l < kLanes; ++l) {
    moved.since_build_m2 = std::max(moved.since_build_m2, max_d2_lanes[l]);
    moved.since_near_m2 = std::max(moved.since_near_m2, max_near_lanes[l]);
    max_v2 = std::max(max_v2, max_v2_lanes[l]);
  }
  for (std::uint32_t k = i; k < end; ++k) {
    double* r = state[k].value;
    const auto vec = [](const Vec3& a) { return Vector3<double>{a.x, a.y, a.z}; };
    Vector3<double> x{r[0], r[1], r[2]}, v{r[4], r[5], r[6]}, w{r[8], r[9], r[10]};
    const double d2 = leapfrog_step(x, v, w, vec(sum[k].force_N), vec(sum[k].torque_N_m),
                                    p.mass_kg[k], r[7], p.inv_inertia_per_kg_m2[k],
                                    vec(nl.position_at_build_m[k]), *move);
    r[0] = x.x, r[1] = x.y, r[2] = x.z;
    r[4] = v.x, r[5] = v.y, r[6] = v.z;
    r[8] = w.x, r[9] = w.y, r[10] = w.z;
    moved.since_build_m2 = std::max(moved.since_build_m2, d2);
    moved.since_near_m2 =
        std::max(moved.since_near_m2, norm2(Vec3{x.x, x.y, x.z} - near_position[k]));
    max_v2 = std::max(max_v2, v.x * v.x + v.y * v.y + v.z * v.z);
  }
  // x moved by v dt in the step (v the new half-step velocity).
  moved.step_m2 = max_v2 * move->dt_s * move->dt_s;
  return moved;
}

// Block layout of the current neighbour list's wall candidates: wall_block_first[w * (blocks +
// 1) + b] is the first candidate of wall w whose ball is in block b or later (candidate lists are
// in ball order).
void make_block_layout(const NeighborList& nl, std::size_t n, ForceScratch& scratch) {
  const std::size_t blocks = (n + kBallBlock - 1) / kBallBlock;
  const std::size_t walls = nl.walls.size();
  scratch.wall_block_first.assign(walls * (blocks + 1), 0);
  for (std::size_t w = 0; w < walls; ++w) {
    const std::vector<std::uint32_t>& ball = nl.walls[w].ball;
    std::uint32_t* first = scratch.wall_block_first.data() + w * (blocks + 1);
    std::size_t k = 0;
    for (std::size_t b = 0; b <= blocks; ++b) {
      while (k < ball.size() && ball[k] < b * kBallBlock) ++k;
      first[b] = static_cast<std::uint32_t>(k);
    }
    first[blocks] = static_cast<std::uint32_t>(ball.size());
  }
  scratch.layout_build = nl.rebuild_count();
  scratch.layout_partner = nl.partner.data();
}

// How long the pass's barrier spins before it yields: the default while each thread has a core of
// its own, a handful of spins where the team has more threads than the processors it may run on
// (a waiting thread would otherwise spin through the time slice of the thread it waits for). The
// processors are counted once: omp_get_num_procs() asks the kernel for the thread's affinity on
// every call, a system call that a pass per step cannot afford.
std::uint32_t pass_barrier_spins(ForceScratch& scratch) {
  if (scratch.processors == 0) scratch.processors = omp_get_num_procs();
  return omp_get_max_threads() > scratch.processors ? 16 : SpinBarrier::kDefaultSpinsBeforeYield;
}

// Per thread, in ForceScratch::pair_pack: one pair chunk and one wall chunk.
constexpr std::size_t kScratchDoubles = (sizeof(PairChunk) + sizeof(WallChunk)) / sizeof(double);

// One pass, in three parts so that a single parallel region can hold many passes
// (integrate_steps): the set-up by one thread (make_pass_plan), then each thread's crossing pairs
// and sweep (run_pass_thread), then the totals by one thread once all are done (finish_pass).
// The plan holds what all threads read.
struct PassPlan {
  const MaterialTable* mt = nullptr;
  const LeapfrogSettings* move = nullptr;  // null: forces only
  double dt = 0.0;
  std::size_t n = 0, blocks = 0;           // n == 0: nothing to do (no balls, or no list yet)
  bool records_current = false;            // false: the sweeps first copy the balls' state
  bool uniform = false;                    // one material
  MassRange known;                         // the masses' range, when the records are current
  // Per thread, the slots for the copies of the balls its pairs reach beyond its run: as many as
  // the near pairs of any block's predecessors reach past its first ball (found by the sort).
  std::uint32_t copy_width = 0;
  std::uint64_t number = 0;                // this pass's number, for the threads' flags
  std::uint32_t spins = SpinBarrier::kDefaultSpinsBeforeYield;  // before a waiting thread yields
  std::vector<double> share;               // each thread's fraction of the pairs (empty: equal)
  std::vector<WallShape> shape;            // the walls where they are at this pass
  // In a run of passes with no barrier between them (integrate_steps): the pass before (its
  // number; 0 when there is none, or when it ended before this one began) and its shares, whose
  // sweeps may still be under way as this pass starts.
  std::uint64_t previous = 0;
  std::vector<double> previous_share;
  std::size_t parity = 0;                  // which half of the per-pass arrays is this pass's
  std::size_t slots = 0;                   // threads the per-thread arrays have room for
};

// The first block of thread `thread`'s run of `threads`: contiguous runs of blocks, each with its
// share of the pairs (the pairs are the work), equal shares unless `share` has one per thread.
std::size_t run_start(const std::vector<double>& share, const std::uint32_t* block_first,
                      std::size_t blocks, std::size_t thread, std::size_t threads) {
  if (thread == 0) return 0;
  if (thread >= threads) return blocks;
  double before = static_cast<double>(thread) / static_cast<double>(threads);
  if (share.size() == threads) {
    before = 0.0;
    for (std::size_t t = 0; t < thread; ++t) before += share[t];
  }
  const auto target = static_cast<std::uint64_t>(static_cast<double>(block_first[blocks]) * before);
  std::size_t lo = 0, hi = blocks;  // first block whose first pair is at or past the target
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (block_first[mid] < target) lo = mid + 1; else hi = mid;
  }
  // The block edge nearest the target: always the one at or past it gave the earlier thread up
  // to a block more than its share, half a block on average, and the shares, which follow the
  // threads' speeds (pairs per second), do not make up for it (measured: thread 0's sweep 3.5
  // us longer than thread 1's on average, of about 240).
  if (lo > 0 && target - block_first[lo - 1] < block_first[lo] - target) --lo;
  return lo;
}

// The records are still those the last pass left (each ball's state written as it moved),
// unless the balls were reordered or touched since.
bool records_current(std::size_t n, const NeighborList& nl, const ForceScratch& scratch) {
  return scratch.state_current && scratch.state_build == nl.rebuild_count() &&
         scratch.state_balls == n;
}

// True when the pass's set-up has no parallel work of its own (a sort of the near pairs, and the
// copy of the positions before it) and nothing in it can throw: then a pass may be made inside a
// parallel region, its set-up on one thread. `ahead_m`: also once every ball has moved that much
// further. `after_pass_in_team`: the pass follows one of the same run, which leaves the records
// current.
bool pass_ready_in_team(const Particles& p, const NeighborList& nl, const ForceScratch& scratch,
                        double ahead_m = 0.0, bool after_pass_in_team = false) {
  const std::size_t n = p.size();
  if (n == 0 || nl.offset.size() != n + 1) return false;
  return (after_pass_in_team || records_current(n, nl, scratch)) &&
         scratch.near.valid_for(nl, kBallBlock, ahead_m);
}

// Sets `plan` up for the next pass (its vectors keep their storage). With `previous`, the pass
// follows that one in the same run of passes (integrate_steps), whose sweeps may still be going
// on: it then writes nothing that they read, and the pass is pass_ready_in_team().
void make_pass_plan(Particles& p, const MaterialTable& mt, std::vector<Wall>& walls,
                    NeighborList& nl, double dt, ForceScratch& scratch,
                    const LeapfrogSettings* move, PassPlan& plan, const PassPlan* previous) {
  plan.mt = &mt;
  plan.move = move;
  plan.dt = dt;
  plan.n = plan.blocks = 0;
  plan.records_current = false;
  plan.uniform = false;
  plan.copy_width = 0;
  plan.previous = previous ? previous->number : 0;
  if (previous) {
    plan.previous_share.assign(previous->share.begin(), previous->share.end());
  } else {
    plan.previous_share.clear();
  }
  plan.share.assign(scratch.thread_share.begin(), scratch.thread_share.end());
  plan.shape.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) plan.shape[w] = walls[w].shape;
  const std::size_t n = p.size();
  if (n == 0 || nl.offset.size() != n + 1) {
    for (Wall& w : walls) w.load = WallLoad{};
    return;
  }
  const std::size_t blocks = (n + kBallBlock - 1) / kBallBlock;
  plan.n = n;
  plan.blocks = blocks;
  if (scratch.layout_build != nl.rebuild_count() || scratch.layout_partner != nl.partner.data() ||
      scratch.wall_block_first.size() != nl.walls.size() * (blocks + 1)) {
    make_block_layout(nl, n, scratch);
  }
  plan.records_current = previous != nullptr || records_current(n, nl, scratch);
  if (!plan.records_current && scratch.particles_behind) {
    throw std::logic_error("force pass: the particles lag records that are no longer current");
  }
  NearPairs& near = scratch.near;
  if (!near.valid_for(nl, kBallBlock)) {
    // The sort reads the positions from the records while they are the balls' state (the
    // particle arrays lag them; copying all of them back first cost about a tenth of the sort).
    const double margin_m = scratch.near_margin_of_skin * nl.skin_m();
    if (plan.records_current) {
      const double* record = scratch.ball_state.data()->value;
      constexpr std::size_t kStride = sizeof(BallState) / sizeof(double);
      near.sort_out(BallPositions{record, kStride, record + 3, kStride}, n, nl, kBallBlock, margin_m);
    } else {
      near.sort_out(p, nl, kBallBlock, margin_m);
    }
  }
  plan.copy_width = near.reach_past_block;
  scratch.wall_share.resize(nl.wall_slot.size());
  // Every block's entry is written by its thread in each pass (two passes' worth).
  scratch.wall_block_load.resize(2 * walls.size() * blocks);
  // Ball-wall constants depend on the wall and the ball's material only: made once per pass, or
  // once per run of passes (its materials and walls' stiffnesses stay; the pass before reads them).
  if (!previous) {
    scratch.wall_constants.resize(walls.size() * mt.size());
    for (std::size_t w = 0; w < walls.size(); ++w) {
      for (std::uint16_t m = 0; m < mt.size(); ++m) {
        scratch.wall_constants[w * mt.size() + m] =
            mt.wall_pair(m, walls[w].normal_stiffness_N_per_m, walls[w].shear_stiffness_N_per_m,
                         walls[w].friction);
      }
    }
  }
  plan.uniform = mt.size() == 1;
  // The sums hold the last pass's forces; the sweep clears each one before it first adds to it.
  if (scratch.ball_sum.size() != n) scratch.ball_sum.assign(n, BallSum{});
  // One pair chunk and one wall chunk per thread. A run of passes keeps the first one's count
  // (nothing may be reallocated under the pass before).
  const std::size_t max_threads =
      previous ? previous->slots : static_cast<std::size_t>(omp_get_max_threads());
  plan.slots = max_threads;
  scratch.pair_pack.resize(max_threads * kScratchDoubles + 8);
  scratch.state_current = false;
  // The balls' records and then each thread's copies; grown with some to spare, as the copies'
  // width changes a little with each sort of the near pairs (resizing keeps the records).
  const std::size_t slots = n + max_threads * plan.copy_width;
  if (scratch.ball_state.size() < slots) {
    scratch.ball_state.resize(slots + slots / 16);
    scratch.ball_material.resize(scratch.ball_state.size());
  }
  scratch.state_balls = n;
  if (scratch.sweep_partner.size() < near.pair.size()) {
    scratch.sweep_partner.resize(near.pair.size() + near.pair.size() / 8);
    scratch.crossing_pair.resize(scratch.sweep_partner.size());
  }
  scratch.reached_ball.resize(max_threads * plan.copy_width);
  scratch.reach_mark.resize(max_threads * (plan.copy_width + 1));
  scratch.crossing_layout.resize(max_threads);
  scratch.crossing_done.ensure(max_threads);
  scratch.progress.ensure(max_threads);
  scratch.pass_done.ensure(max_threads);
  plan.number = ++scratch.passes;
  plan.parity = plan.number % 2;
  plan.spins = pass_barrier_spins(scratch);
  // Each thread of the team writes its own entries in every pass; finish_pass reads the team's.
  scratch.thread_seconds.resize(2 * max_threads);
  scratch.thread_end_s.resize(2 * max_threads);
  scratch.thread_pairs.resize(2 * max_threads);
  scratch.thread_moved.resize(2 * max_threads);
  scratch.thread_mass_range.resize(max_threads);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  plan.known = plan.records_current ? scratch.mass_range : MassRange{kInf, -kInf, kInf, -kInf};
}

// Thread `me` of `threads` (every thread of the region calls it, with the same `barrier`): its
// crossing pairs, its run's walls and its sweep.
//
// The runs are contiguous, in ball order, so a thread's pairs (owner in its run, partner further
// on) can reach into later threads' runs but never into earlier ones: those are its crossing
// pairs, a few hundred at the boundary. Their partners' sums must receive them before anything of
// the partner's own thread (their owners come first in the sweep order), and the partners may not
// move before the pairs have read them. So each thread but the last first takes copies of the
// balls its pairs reach beyond its run (into slots after the balls' records), evaluates its
// crossing pairs on its own (a gathered chunk, the shear histories left as they are) and adds their
// partners' halves to those sums, then raises its flag. A thread sweeps once the flag of the
// thread before it is up, if that one's pairs reach its run. The earlier thread's sweep evaluates
// the crossing pairs again, for its owners' sums and the histories, from the copies (through
// sweep_partner): the same inputs, so the same bits, while the partners may already have moved.
// Where runs are shorter than the pairs' reach, the crossing pairs of two threads reach the same
// balls: the later thread then takes its turn after the earlier one (a chain of flags).
void run_pass_thread(const PassPlan& plan, Particles& p, std::vector<Wall>& walls,
                     NeighborList& nl, ForceScratch& scratch, std::size_t me, std::size_t threads,
                     SpinBarrier& barrier) {
  const std::size_t n = plan.n, blocks = plan.blocks;
  if (n == 0) return;
  const MaterialTable& mt = *plan.mt;
  const LeapfrogSettings* move = plan.move;
  const double dt = plan.dt;
  const bool uniform = plan.uniform;
  NearPairs& near = scratch.near;
  Vec3* shear = near.shear.data();  // the near pairs' histories, live from this pass on
  BallSum* sum = scratch.ball_sum.data();
  // The kernel's pairs: the near ones (NearPairs), and per block of balls where they start.
  const std::uint32_t* owner = near.owner.data();
  const std::uint32_t* partner = near.partner.data();
  const std::uint32_t* block_first = near.block_first.data();
  const std::uint32_t* reach = near.block_reach.data();
  const Vec3* near_position = near.position_m.data();
  std::uint16_t* material = scratch.ball_material.data();
  WallShare* wall_share = scratch.wall_share.data();
  BallState* state = scratch.ball_state.data();
  const auto u32 = [](std::size_t v) { return static_cast<std::uint32_t>(v); };

  Moved moved;
  const auto note = [&](const Moved& m) {
    moved.since_build_m2 = std::max(moved.since_build_m2, m.since_build_m2);
    moved.since_near_m2 = std::max(moved.since_near_m2, m.since_near_m2);
    moved.step_m2 = std::max(moved.step_m2, m.step_m2);
  };
  // The balls at time t, in the records the pair kernel reads; the sweep then moves them. Each
  // thread copies a fixed part, and all take the masses' range from every part (min and max give
  // the same result in any order).
  MassRange range = plan.known;
  if (!plan.records_current) {
    const std::size_t b0 = blocks * me / threads, b1 = blocks * (me + 1) / threads;
    snapshot_balls(p, state, material, std::min(n, b0 * kBallBlock),
                   std::min(n, b1 * kBallBlock), range);
    scratch.thread_mass_range[me] = range;
    barrier.wait(u32(threads));
    for (std::size_t t = 0; t < threads; ++t) {
      const MassRange& r = scratch.thread_mass_range[t];
      range = {std::min(range.inv_lo, r.inv_lo), std::max(range.inv_hi, r.inv_hi),
               std::min(range.lo, r.lo), std::max(range.hi, r.hi)};
    }
  }
  const bool uniform_mass = range.inv_lo == range.inv_hi;
  const double sqrt_m_eff = std::sqrt(1.0 / (range.inv_lo + range.inv_lo));
  const bool uniform_wall_mass = range.lo == range.hi;
  const double sqrt_wall_m_eff = std::sqrt(range.lo);
  const auto kernel = uniform ? (uniform_mass ? pair_lanes<true, true> : pair_lanes<true, false>)
                              : (uniform_mass ? pair_lanes<false, true> : pair_lanes<false, false>);
  const std::size_t b_begin = run_start(plan.share, block_first, blocks, me, threads);
  const std::size_t b_end = run_start(plan.share, block_first, blocks, me + 1, threads);
  double* base = scratch.pair_pack.data() + me * kScratchDoubles;
  base += (8 - reinterpret_cast<std::uintptr_t>(base) / sizeof(double) % 8) % 8;
  PairChunk* chunk = reinterpret_cast<PairChunk*>(base);
  WallChunk* wall_chunk = reinterpret_cast<WallChunk*>(base + sizeof(PairChunk) / sizeof(double));
  const std::uint32_t first_ball = u32(std::min(n, b_begin * kBallBlock));
  const std::uint32_t end_ball = u32(std::min(n, b_end * kBallBlock));
  // How far the pairs of earlier runs reach (block_reach[0] is 0), and those up to this run's end.
  const std::uint32_t reach_before = reach[b_begin], reach_after = reach[b_end];
  // This run's balls [first_ball, received_end) have had earlier threads' crossing pairs.
  const std::uint32_t received_end = std::clamp(reach_before, first_ball, end_ball);
  const double sweep_start = threads > 1 ? omp_get_wtime() : 0.0;
  double waited = 0.0;
  const auto wait_for = [&](std::size_t thread) {
    const double t0 = omp_get_wtime();
    scratch.crossing_done.wait(thread, plan.number, plan.spins);
    waited += omp_get_wtime() - t0;
  };
  const std::uint64_t progress_base = plan.number << 32;
  scratch.progress.raise(me, progress_base + b_begin);
  if (plan.previous != 0 && threads > 1) {
    // The pass before may still be under way in other threads (integrate_steps). A thread takes
    // its turn after the earlier threads' crossing pairs of this pass, so after their whole pass
    // before; and before it touches a ball that a later thread had in the pass before (in its run
    // or as the partner of a crossing pair), that thread's sweep must have passed the ball. Both
    // ways, what a thread writes in this pass is then no longer read by the pass before.
    const double t0 = omp_get_wtime();
    if (me > 0) scratch.crossing_done.wait(me - 1, plan.number, plan.spins);
    const std::size_t reached_block =
        (std::max<std::size_t>(std::min(n, b_end * kBallBlock), reach[b_end]) + kBallBlock - 1) /
        kBallBlock;
    const std::size_t needed = std::max(b_end, reached_block);
    const std::uint64_t before_base = plan.previous << 32;
    for (std::size_t u = me + 1; u < threads; ++u) {
      const std::size_t u_begin = run_start(plan.previous_share, block_first, blocks, u, threads);
      if (u_begin >= needed) break;
      const std::size_t u_end = run_start(plan.previous_share, block_first, blocks, u + 1, threads);
      scratch.progress.wait(u, before_base + std::min(needed, u_end), plan.spins);
    }
    waited += omp_get_wtime() - t0;
  }
  // The crossing pairs, and the partners as this thread's sweep reads them from block b_cross on.
  std::size_t b_cross = b_end;
  std::uint32_t* sweep_partner = scratch.sweep_partner.data();
  if (me + 1 < threads) {
    if (reach_before > end_ball) wait_for(me - 1);  // the earlier crossing pairs reach past us
    const std::uint32_t slot = u32(n + me * plan.copy_width);  // of ball end_ball's copy
    while (b_cross > b_begin && reach[b_cross] > end_ball) --b_cross;
    // Which pairs cross and which balls they reach change only with the near pairs and the run,
    // which mostly stays from pass to pass: the scan of the run's last blocks for them is kept
    // (the crossing pairs in crossing_pair from the first pair of block b_cross on, the reached
    // balls in reached_ball from the thread's first slot on; both fit there).
    CrossingLayout& layout = scratch.crossing_layout[me];
    std::uint32_t* crossing = scratch.crossing_pair.data() + block_first[b_cross];
    std::uint32_t* reached = scratch.reached_ball.data() + me * plan.copy_width;
    if (layout.sorts != near.sorts || layout.b_begin != b_begin || layout.b_end != b_end ||
        layout.slot != slot) {
      // Marks of the reached balls (one spare, written by the pairs that do not cross), the
      // pairs scanned without a branch on whether they cross (about half do).
      std::uint8_t* mark = scratch.reach_mark.data() + me * (plan.copy_width + 1);
      const std::uint32_t width = reach_after > end_ball ? reach_after - end_ball : 0;
      std::fill(mark, mark + width + 1, std::uint8_t{0});
      std::uint32_t count = 0;
      for (std::uint32_t k = block_first[b_cross]; k < block_first[b_end]; ++k) {
        const std::uint32_t j = partner[k];
        const bool crosses = j >= end_ball;
        sweep_partner[k] = crosses ? slot + (j - end_ball) : j;
        mark[crosses ? j - end_ball : width] = 1;
        crossing[count] = k;
        count += crosses;
      }
      std::uint32_t copies = 0;
      for (std::uint32_t c = 0; c < width; ++c) {
        reached[copies] = c;
        copies += mark[c];
      }
      layout = CrossingLayout{near.sorts, b_begin, b_end, slot, count, copies};
    }
    for (std::uint32_t r = 0; r < layout.copies; ++r) {
      const std::uint32_t c = reached[r];
      state[slot + c] = state[end_ball + c];
      material[slot + c] = material[end_ball + c];
    }
    for (std::uint32_t j = std::max(end_ball, reach_before); j < reach_after; ++j) {
      store_sum(sum[j], Lanes{});  // not yet reached by an earlier thread's crossing pairs
    }
    std::uint32_t gathered_owner[kChunk], gathered_slot[kChunk], gathered_partner[kChunk];
    Vec3 gathered_shear[kChunk];  // the kernel's new histories land here, unused
    for (std::uint32_t c0 = 0; c0 < layout.pairs; c0 += kChunk) {
      const std::uint32_t count = std::min<std::uint32_t>(kChunk, layout.pairs - c0);
      for (std::uint32_t c = 0; c < count; ++c) {
        const std::uint32_t k = crossing[c0 + c];
        gathered_owner[c] = owner[k];
        gathered_slot[c] = sweep_partner[k];
        gathered_partner[c] = partner[k];
        gathered_shear[c] = shear[k];
      }
      kernel(state, gathered_owner, gathered_slot, material, mt, dt, sqrt_m_eff, gathered_shear,
             chunk, 0, count);
      take_crossing(chunk, gathered_partner, sum, count);
    }
    scratch.crossing_done.raise(me, plan.number);
  } else {
    // The last thread scans nothing, and earlier threads may write its blocks' sweep_partner
    // entries: its kept scan, from a pass where it was not last, is no longer valid. The same
    // holds for the threads not in this team (where the runtime gave a team smaller than
    // omp_get_max_threads(); a smaller maximum drops their scans in make_pass_plan). (Written
    // only when there is a scan to drop: the layouts share cache lines.)
    if (scratch.crossing_layout[me].sorts != CrossingLayout{}.sorts) {
      scratch.crossing_layout[me] = CrossingLayout{};
    }
  }
  if (me == 0) {
    for (std::size_t t = threads; t < scratch.crossing_layout.size(); ++t) {
      if (scratch.crossing_layout[t].sorts != CrossingLayout{}.sorts) {
        scratch.crossing_layout[t] = CrossingLayout{};
      }
    }
  }
  // The ball-wall contacts of this run's balls, all at time t (none has moved yet), into their
  // records: a wall's candidates of the whole run in full chunks, since a block holds only a few
  // of them (measured: the walls' share of the pass fell from 7 % to ...).
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const std::uint32_t* first = scratch.wall_block_first.data() + w * (blocks + 1);
    WallCandidates& cand = nl.walls[w];
    const PairConstants* per_material = scratch.wall_constants.data() + w * mt.size();
    WallShare* w_share = wall_share + nl.wall_first_slot[w];
    const std::int64_t lo = first[b_begin], hi = first[b_end];
    for (std::int64_t c0 = lo / kWallChunk * kWallChunk; c0 < hi; c0 += kWallChunk) {
      std::visit([&](const auto& shape) {  // the plan's copy: the walls move on between passes
        using Shape = std::decay_t<decltype(shape)>;
        const auto wall_kernel = uniform ? (uniform_wall_mass ? wall_lanes<Shape, true, true>
                                                              : wall_lanes<Shape, true, false>)
                                         : (uniform_wall_mass ? wall_lanes<Shape, false, true>
                                                              : wall_lanes<Shape, false, false>);
        wall_kernel(shape, state, p, cand.ball.data(), per_material, dt, sqrt_wall_m_eff,
                    cand.shear_N.data(), wall_chunk, w_share, c0, std::max(lo, c0),
                    std::min(hi, c0 + kWallChunk));
      }, plan.shape[w]);
    }
  }
  if (received_end > first_ball) wait_for(me - 1);
  // The other sums, [received_end, end_ball), are cleared just ahead of the sweep: before block
  // b, up to the furthest ball its pairs reach and its own last ball (so the line is still in the
  // cache when the first contribution arrives, and until then the sum keeps the ball's last
  // force).
  std::uint32_t cleared = received_end;
  for (std::size_t b = b_begin; b < b_end; ++b) {
    const std::uint32_t b0 = u32(b * kBallBlock);
    const std::uint32_t b1 = u32(std::min(n, b * kBallBlock + kBallBlock));
    const std::uint32_t clear_to = std::min(end_ball, std::max(b1, reach[b + 1]));
    for (; cleared < clear_to; ++cleared) store_sum(sum[cleared], Lanes{});
    const std::uint32_t* block_partner = b >= b_cross ? sweep_partner : partner;
    for (std::int64_t k0 = block_first[b], k1 = block_first[b + 1]; k0 < k1; k0 += kChunk) {
      const std::int64_t count = std::min(kChunk, k1 - k0);
      kernel(state, owner, block_partner, material, mt, dt, sqrt_m_eff, shear, chunk, k0, count);
      take_chunk(chunk, owner, block_partner, sum, end_ball, k0, count);
    }
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const std::uint32_t* first = scratch.wall_block_first.data() + w * (blocks + 1);
      WallLoad load;
      take_wall_records(wall_share + nl.wall_first_slot[w], nl.walls[w].ball.data(),
                        scratch.wall_constants.data() + w * mt.size(), material, sum, first[b],
                        first[b + 1], load);
      scratch.wall_block_load[(plan.parity * walls.size() + w) * blocks + b] = load;
    }
    note(finish_balls(p, nl, near_position, sum, state, move, b0, b1));
    scratch.progress.raise(me, progress_base + b + 1);
  }
  const std::size_t slot_of_me = plan.parity * plan.slots + me;
  if (threads > 1) {
    const double end = omp_get_wtime();
    scratch.thread_seconds[slot_of_me] = end - sweep_start - waited;
    scratch.thread_end_s[slot_of_me] = end;
    scratch.thread_pairs[slot_of_me] = block_first[b_end] - block_first[b_begin];
  }
  scratch.thread_moved[slot_of_me] = moved;
  // Every thread's range is the whole one; the pass read its own copy (plan.known).
  if (me == 0) scratch.mass_range = range;
  scratch.pass_done.raise(me, plan.number);
}

// After every thread's run_pass_thread() (`threads` of them): the flags, the shares, the walls'
// loads. Returns how far the balls moved (zeros without move).
Moved finish_pass(const PassPlan& plan, std::vector<Wall>& walls, NeighborList& nl,
                  ForceScratch& scratch, std::size_t threads) {
  if (plan.n == 0) return {};
  const std::size_t at = plan.parity * plan.slots;
  Moved moved;
  for (std::size_t t = 0; t < threads; ++t) {
    const Moved& m = scratch.thread_moved[at + t];
    moved.since_build_m2 = std::max(moved.since_build_m2, m.since_build_m2);
    moved.since_near_m2 = std::max(moved.since_near_m2, m.since_near_m2);
    moved.step_m2 = std::max(moved.step_m2, m.step_m2);
  }
  // Every ball has now written its record at t + dt (or, without move, the records still hold t).
  NearPairs& near = scratch.near;
  scratch.state_current = true;
  scratch.state_build = nl.rebuild_count();
  scratch.particles_behind = true;
  near.live = true;
  if (plan.move) {
    near.moved_m = std::sqrt(moved.since_near_m2);
    scratch.last_step_m = std::sqrt(moved.step_m2);
  }
  if (threads > 1 && !scratch.shares_fixed) {
    double* seconds = scratch.thread_seconds.data() + at;
    if (plan.previous != 0) {
      // With no barrier between passes, each thread may lag the one before it, by at most about
      // a pass over the team: the shares aim at equal speeds and at lags spread evenly within
      // that (a thread further behind counts as slower in proportion), so that the step-to-step
      // spread of the sweeps' times is taken up by the lags instead of by waits.
      constexpr double kLagGain = 0.2;
      const double* end = scratch.thread_end_s.data() + at;
      double mean = 0.0;
      for (std::size_t t = 0; t < threads; ++t) mean += seconds[t];
      const double gap = mean / static_cast<double>(threads) / (2.0 * static_cast<double>(threads - 1));
      for (std::size_t t = 1; t < threads; ++t) {
        const double off = end[t] - end[0] - static_cast<double>(t) * gap;
        seconds[t] = std::max(0.5 * seconds[t], seconds[t] + kLagGain * off);
      }
    }
    rebalance_shares(scratch.thread_share, {scratch.thread_pairs.data() + at, threads},
                     {seconds, threads});
  }
  const std::size_t blocks = plan.blocks;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    WallLoad total;
    const WallLoad* block_load = scratch.wall_block_load.data() + (plan.parity * walls.size() + w) * blocks;
    for (std::size_t b = 0; b < blocks; ++b) {
      const WallLoad& l = block_load[b];
      total.force_N += l.force_N;
      total.normal_force_sum_N += l.normal_force_sum_N;
      total.stiffness_sum_N_per_m += l.stiffness_sum_N_per_m;
      total.contacts += l.contacts;
    }
    walls[w].load = total;
  }
  return moved;
}

// The whole pass in a parallel region of its own; `move` null: forces only. Returns the largest
// squared displacement since the last build (0 without move).
double force_pass(Particles& p, const MaterialTable& mt, std::vector<Wall>& walls,
                  NeighborList& nl, double dt, ForceScratch& scratch,
                  const LeapfrogSettings* move) {
  PassPlan plan;
  make_pass_plan(p, mt, walls, nl, dt, scratch, move, plan, nullptr);
  if (plan.n == 0) return 0.0;
  SpinBarrier barrier(pass_barrier_spins(scratch));
  std::size_t threads_used = 1;
#pragma omp parallel
  {
    const std::size_t threads = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t me = static_cast<std::size_t>(omp_get_thread_num());
    if (me == 0) threads_used = threads;
    run_pass_thread(plan, p, walls, nl, scratch, me, threads, barrier);
  }
  return finish_pass(plan, walls, nl, scratch, threads_used).since_build_m2;
}

}  // namespace

void sync_particles(Particles& p, ForceScratch& scratch) {
  if (!scratch.particles_behind) return;
  const std::size_t n = p.size();
  const BallState* state = scratch.ball_state.data();
  const BallSum* sum = scratch.ball_sum.data();
  if (scratch.state_balls != n || scratch.ball_state.size() < n || scratch.ball_sum.size() != n) {
    throw std::logic_error("sync_particles: the force pass's records do not match the particles");
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double* r = state[i].value;
    p.position_m[i] = {r[0], r[1], r[2]};
    p.velocity_m_s[i] = {r[4], r[5], r[6]};
    p.spin_rad_s[i] = {r[8], r[9], r[10]};
    p.force_N[i] = sum[i].force_N;
    p.torque_N_m[i] = sum[i].torque_N_m;
  }
  scratch.particles_behind = false;
}

void compute_contact_forces(Particles& p, const MaterialTable& mt, std::vector<Wall>& walls,
                            NeighborList& nl, double dt, ForceScratch& scratch) {
  force_pass(p, mt, walls, nl, dt, scratch, nullptr);
  scratch.near.put_back(nl);
  sync_particles(p, scratch);
}

double compute_forces_and_integrate(Particles& p, const MaterialTable& mt, std::vector<Wall>& walls,
                                    NeighborList& nl, const Vec3& gravity_m_s2, double dt,
                                    ForceScratch& scratch) {
  const LeapfrogSettings move{dt, gravity_m_s2, mt.damping().local_alpha};
  return std::sqrt(force_pass(p, mt, walls, nl, dt, scratch, &move));
}

std::int64_t integrate_steps(Particles& p, const MaterialTable& mt, std::vector<Wall>& walls,
                             NeighborList& nl, const Vec3& gravity_m_s2, double dt,
                             ForceScratch& scratch, std::int64_t max_steps,
                             const std::function<bool(double)>& may_step,
                             const std::function<void()>& advanced,
                             const std::function<void(double)>& finished) {
  const LeapfrogSettings move{dt, gravity_m_s2, mt.damping().local_alpha};
  PassPlan plans[2];  // the pass under way and the next; a pass's plan is plans[k % 2]
  // May a pass be made, on what `finished` has reported so far?
  const auto may_go = [&] { return may_step(0.0) && pass_ready_in_team(p, nl, scratch); };
  if (max_steps <= 0 || !may_go()) return 0;
  make_pass_plan(p, mt, walls, nl, dt, scratch, &move, plans[0], nullptr);
  const std::uint32_t spins = plans[0].spins;
  std::exception_ptr failure;
  std::uint64_t last = 0;      // the last pass made (k)
  std::uint64_t reported = 0;  // passes 0 .. reported - 1 are finished and reported
  std::size_t team = 1;
  SpinBarrier barrier(spins);
  // Thread 0 decides, sets each pass up and takes its totals. There is no barrier between passes:
  // a thread starts pass k + 1 as soon as the threads it depends on are far enough (see
  // run_pass_thread), so that one thread's slower step is taken up by the lag of the next instead
  // of by a wait. Thread 0, once its own pass k is done, waits for every thread to have finished
  // pass k - 1 (so no thread falls more than about a pass behind, and two plans suffice), reports
  // that pass, calls advanced() for pass k and plans pass k + 1, then raises `plan_ready` with
  // 2 (k + 1), plus 1 to stop. Whether pass k + 1 may be made depends on how far the balls have
  // moved by the end of pass k, which thread 0 knows only up to pass k - 1: it looks a step
  // ahead, by twice the largest step of a ball in pass k - 1, and checks afterwards that the
  // trigger would have let the pass go (ForceScratch::lookahead_misses). Where the look-ahead
  // reaches a trigger, it waits for pass k instead and decides on what that pass left, so that
  // the region ends only where a step must rebuild or sort. Nothing may leave the
  // region by an exception: thread 0 catches, stops the loop, and the error is thrown after it.
  SpinFlags plan_ready;
  plan_ready.ensure(1);
#pragma omp parallel
  {
    const std::size_t threads = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t me = static_cast<std::size_t>(omp_get_thread_num());
    for (std::uint64_t k = 0;; ++k) {
      const PassPlan& plan = plans[k % 2];
      run_pass_thread(plan, p, walls, nl, scratch, me, threads, barrier);
      bool stop = false;
      if (me == 0) {
        try {
          // Waits for every thread to finish pass j and reports it.
          const auto report = [&](std::uint64_t j) {
            const PassPlan& done = plans[j % 2];
            for (std::size_t t = 1; t < threads; ++t) scratch.pass_done.wait(t, done.number, spins);
            const Moved moved = finish_pass(done, walls, nl, scratch, threads);
            reported = j + 1;  // finished or not, if the call throws
            finished(std::sqrt(moved.since_build_m2));
          };
          if (k > reported) {
            report(k - 1);
            // Pass k went ahead on the look-ahead: would the trigger, now known, have let it?
            if (!may_go()) {
              ++scratch.lookahead_misses;
              stop = true;
            }
          }
          advanced();
          stop = stop || static_cast<std::int64_t>(k) + 1 >= max_steps;
          if (!stop) {
            const double ahead_m = 2.0 * scratch.last_step_m;
            if (!may_step(ahead_m) || !pass_ready_in_team(p, nl, scratch, ahead_m, true)) {
              // Too near a trigger to look ahead: wait for pass k, and decide on what it left.
              report(k);
              stop = !may_go();
            }
          }
          if (!stop) {
            make_pass_plan(p, mt, walls, nl, dt, scratch, &move, plans[(k + 1) % 2], &plan);
          }
        } catch (...) {
          failure = std::current_exception();
          stop = true;
        }
        if (stop) {
          last = k;
          team = threads;
        }
        plan_ready.raise(0, 2 * (k + 1) + (stop ? 1 : 0));
      } else {
        // A later value means thread 0 went on to pass k + 1, so did not stop here.
        stop = plan_ready.wait(0, 2 * (k + 1), spins) == 2 * (k + 1) + 1;
      }
      if (stop) break;
    }
  }
  // The last pass, finished by every thread now, unless it was reported already.
  if (reported <= last) {
    const Moved moved = finish_pass(plans[last % 2], walls, nl, scratch, team);
    if (!failure) finished(std::sqrt(moved.since_build_m2));
  }
  if (failure) std::rethrow_exception(failure);
  return static_cast<std::int64_t>(last) + 1;
}

}  // namespace dem
