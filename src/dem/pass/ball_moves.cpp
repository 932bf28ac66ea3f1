#include "dem/pass/ball_moves.hpp"

#include <algorithm>

#include "dem/pass/lane_records.hpp"

// See lanes.hpp: lane packs passed by value between inline functions of this file only.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace dem::pass {

PassDisplacement finish_balls(const Particles& p, const NeighborList& nl,
                              const Vec3* __restrict near_position, const BallSum* __restrict sum,
                              BallState* __restrict state, const LeapfrogSettings* move,
                              std::uint32_t begin, std::uint32_t end) {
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
    for (int l = 0; l < kLanes; ++l)
      __builtin_memcpy(state[i + l].value, &record[l], sizeof(Lanes));
    Lanes spin[4];  // balls 0 and 2, 4 and 6, 1 and 3, 5 and 7: (wx wy wz 0) each
    spin_quads(w, spin);
    constexpr int kQuadBall[8] = {0, 2, 4, 6, 1, 3, 5, 7};
    for (int h = 0; h < 8; ++h) {
      __builtin_memcpy(state[i + kQuadBall[h]].value + 8,
                       reinterpret_cast<const double*>(&spin[h / 2]) + 4 * (h % 2), sizeof(Quad));
    }
  }
  PassDisplacement moved;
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
    const double d2 =
        leapfrog_step(x, v, w, vec(sum[k].force_N), vec(sum[k].torque_N_m), p.mass_kg[k], r[7],
                      p.inv_inertia_per_kg_m2[k], vec(nl.position_at_build_m[k]), *move);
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
}  // namespace dem::pass
