// Runs of force passes in one parallel region with no barrier between them (integrate_steps):
// docs/ARCHITECTURE.md, "The force pass".
//
// Thread 0 decides, sets each pass up and takes its totals. A thread starts pass k + 1 as soon as
// the threads it depends on are far enough (see pass_thread.cpp), so that one thread's slower
// step is taken up by the lag of the next instead of by a wait. Thread 0, once its own pass k is
// done, waits for every thread to have finished pass k - 1 (so no thread falls more than about a
// pass behind, and two plans suffice), reports that pass, calls advanced() for pass k and plans
// pass k + 1, then raises `plan_ready` with 2 (k + 1), plus 1 to stop. Whether pass k + 1 may be
// made depends on how far the balls have moved by the end of pass k, which thread 0 knows only up
// to pass k - 1: it looks a step ahead, by twice the largest step of a ball in pass k - 1, and
// checks afterwards that the trigger would have let the pass go (PassState::lookahead_misses).
// Where the look-ahead reaches a trigger, it waits for pass k instead and decides on what that
// pass left, so that the region ends only where a step must rebuild or sort. Nothing may leave
// the region by an exception: thread 0 catches, stops the loop, and the error is thrown after it.
#include <omp.h>

#include <cmath>
#include <exception>

#include "dem/leapfrog.hpp"
#include "dem/pass/force_pass.hpp"
#include "dem/pass/pass_plan.hpp"
#include "dem/pass/pass_thread.hpp"
#include "dem/pass/pass_totals.hpp"
#include "dem/pass/spin_barrier.hpp"

namespace dem::pass {

namespace {

// A run of passes under way: what it was asked for, its two plans (the pass under way and the
// next; a pass's plan is plans[k % 2]) and how far thread 0 has come.
struct PassRun {
  PassRun(const EngineState& engine, const StepHooks& run_hooks, std::int64_t steps)
      : e(engine),
        hooks(run_hooks),
        max_steps(steps),
        move{engine.dt_s, engine.gravity_m_s2, engine.materials.damping().local_alpha} {}

  const EngineState& e;
  const StepHooks& hooks;
  std::int64_t max_steps = 0;
  LeapfrogSettings move;
  PassPlan plans[2];
  std::uint32_t spins = SpinBarrier::kDefaultSpinsBeforeYield;
  std::exception_ptr failure;
  std::uint64_t last = 0;      // the last pass made (k)
  std::uint64_t reported = 0;  // passes 0 .. reported - 1 are finished and reported
  std::size_t team = 1;
  SpinFlags plan_ready;  // thread 0's: 2 (k + 1) once pass k + 1 is planned, plus 1 to stop
};

// May a pass be made, on what `finished` has reported so far?
bool may_go(const PassRun& run) {
  return run.hooks.may_step(0.0) &&
         pass_ready_in_team(run.e.particles, run.e.neighbors, run.e.pass);
}

// Waits for every thread of the team to finish pass j and reports it.
void report(PassRun& run, std::uint64_t j, std::size_t threads) {
  const PassPlan& done = run.plans[j % 2];
  for (std::size_t t = 1; t < threads; ++t) run.e.pass.pass_done.wait(t, done.number, run.spins);
  const PassDisplacement moved =
      finish_pass(done, run.e.walls, run.e.neighbors, run.e.pass, threads);
  run.reported = j + 1;  // finished or not, if the call throws
  run.hooks.finished(std::sqrt(moved.since_build_m2));
}

// Thread 0 after its own part of pass k: reports what it may, moves on (advanced()) and plans
// pass k + 1 where it may go; returns whether the run stops after pass k.
bool plan_next_pass(PassRun& run, std::uint64_t k, std::size_t threads) {
  const EngineState& e = run.e;
  bool stop = false;
  if (k > run.reported) {
    report(run, k - 1, threads);
    // Pass k went ahead on the look-ahead: would the trigger, now known, have let it?
    if (!may_go(run)) {
      ++e.pass.lookahead_misses;
      stop = true;
    }
  }
  run.hooks.advanced();
  stop = stop || static_cast<std::int64_t>(k) + 1 >= run.max_steps;
  if (!stop) {
    const double ahead_m = 2.0 * e.pass.last_step_m;
    if (!run.hooks.may_step(ahead_m) ||
        !next_pass_ready_in_team(e.particles, e.neighbors, e.pass, ahead_m)) {
      // Too near a trigger to look ahead: wait for pass k, and decide on what it left.
      report(run, k, threads);
      stop = !may_go(run);
    }
  }
  if (!stop) {
    make_pass_plan(e.particles, e.materials, e.walls, e.neighbors, e.dt_s, e.pass, &run.move,
                   run.plans[(k + 1) % 2], &run.plans[k % 2]);
  }
  return stop;
}

// Thread 0's turn after pass k, an exception kept for after the region; tells the others whether
// the run goes on. Returns whether it stops.
bool lead_after_pass(PassRun& run, std::uint64_t k, std::size_t threads) {
  bool stop = false;
  try {
    stop = plan_next_pass(run, k, threads);
  } catch (...) {
    run.failure = std::current_exception();
    stop = true;
  }
  if (stop) {
    run.last = k;
    run.team = threads;
  }
  run.plan_ready.raise(0, 2 * (k + 1) + (stop ? 1 : 0));
  return stop;
}

// Every thread of the region: its part of each pass, until thread 0 stops the run.
void run_passes_in_team(PassRun& run) {
  const EngineState& e = run.e;
  const std::size_t threads = static_cast<std::size_t>(omp_get_num_threads());
  const std::size_t me = static_cast<std::size_t>(omp_get_thread_num());
  for (std::uint64_t k = 0;; ++k) {
    run_pass_thread(run.plans[k % 2], e.particles, e.walls, e.neighbors, e.pass, me, threads,
                    nullptr);
    // A later value means thread 0 went on to pass k + 1, so did not stop here.
    const bool stop = me == 0 ? lead_after_pass(run, k, threads)
                              : run.plan_ready.wait(0, 2 * (k + 1), run.spins) == 2 * (k + 1) + 1;
    if (stop) break;
  }
}

}  // namespace

std::int64_t integrate_steps(const EngineState& e, std::int64_t max_steps, const StepHooks& hooks) {
  PassRun run(e, hooks, max_steps);
  if (max_steps <= 0 || !may_go(run)) return 0;
  make_pass_plan(e.particles, e.materials, e.walls, e.neighbors, e.dt_s, e.pass, &run.move,
                 run.plans[0], nullptr);
  run.spins = run.plans[0].spins;
  run.plan_ready.ensure(1);
#pragma omp parallel
  run_passes_in_team(run);
  // The last pass, finished by every thread now, unless it was reported already.
  if (run.reported <= run.last) {
    const PassDisplacement moved =
        finish_pass(run.plans[run.last % 2], e.walls, e.neighbors, e.pass, run.team);
    if (!run.failure) hooks.finished(std::sqrt(moved.since_build_m2));
  }
  if (run.failure) std::rethrow_exception(run.failure);
  return static_cast<std::int64_t>(run.last) + 1;
}

}  // namespace dem::pass
