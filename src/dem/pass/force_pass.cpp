// The force pass on its own, in a parallel region of its own (a step, or the contact forces
// alone), and the write-out of the pass's records to the particle arrays (docs/ARCHITECTURE.md,
// "The force pass").
#include "dem/pass/force_pass.hpp"

#include <omp.h>

#include <cmath>
#include <stdexcept>

#include "dem/leapfrog.hpp"
#include "dem/pass/near_pairs.hpp"
#include "dem/pass/pass_plan.hpp"
#include "dem/pass/pass_thread.hpp"
#include "dem/pass/pass_totals.hpp"
#include "dem/pass/spin_barrier.hpp"

namespace dem::pass {

namespace {

// The whole pass in a parallel region of its own; `move` null: forces only. Returns the largest
// squared displacement since the last build (0 without move).
double force_pass(Particles& p, const MaterialTable& mt, std::vector<Wall>& walls, NeighborList& nl,
                  double dt, PassState& scratch, const LeapfrogSettings* move) {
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
    run_pass_thread(plan, p, walls, nl, scratch, me, threads, &barrier);
  }
  return finish_pass(plan, walls, nl, scratch, threads_used).since_build_m2;
}

}  // namespace

void sync_particles(Particles& p, PassState& scratch) {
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

void compute_contact_forces(const EngineState& e) {
  force_pass(e.particles, e.materials, e.walls, e.neighbors, e.dt_s, e.pass, nullptr);
  e.pass.near.put_back(e.neighbors);
  sync_particles(e.particles, e.pass);
}

double compute_forces_and_integrate(const EngineState& e) {
  const LeapfrogSettings move{e.dt_s, e.gravity_m_s2, e.materials.damping().local_alpha};
  return std::sqrt(
      force_pass(e.particles, e.materials, e.walls, e.neighbors, e.dt_s, e.pass, &move));
}

}  // namespace dem::pass
