// SpinBarrier: a barrier for the threads of one OpenMP region that waits by spinning on a shared
// counter and never enters the kernel while the wait is short.
//
// Why not `#pragma omp barrier`: libgomp's barrier makes a futex_wake system call on every pass,
// from the last thread to arrive, whether or not a thread sleeps. On a virtual machine a system
// call can cost over a microsecond (measured 1.15 us on the 2-core benchmark host), and the last
// thread to arrive is the one the step is waiting for, so the cost lands on every step's critical
// path (measured: 2.8 us from the last arrival to its own departure).
//
// A thread that waits long gives its core up with std::this_thread::yield() after some spins:
// a few thousand (about 0.2 ms) by default, and a handful where the caller knows there are more
// threads than cores, so that a thread sharing its core with the one it waits for lets that one
// run at once (as libgomp throttles its own spinning then).
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace dem {

class SpinBarrier {
 public:
  static constexpr std::uint32_t kDefaultSpinsBeforeYield = 4096;

  SpinBarrier() = default;
  explicit SpinBarrier(std::uint32_t spins_before_yield)
      : spins_before_yield_(spins_before_yield) {}

  // Returns once `threads` threads (every thread of the region, each calling with the same
  // number) have called it. Everything a thread wrote before its call is visible to every thread
  // after it (the counter's read-modify-writes and the generation's store and loads order it).
  void wait(std::uint32_t threads) {
    const std::uint32_t generation = generation_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == threads) {
      arrived_.store(0, std::memory_order_relaxed);
      generation_.store(generation + 1, std::memory_order_release);
      return;
    }
    for (std::uint32_t spins = 0; generation_.load(std::memory_order_acquire) == generation;) {
      if (++spins < spins_before_yield_) {
        pause();
      } else {
        std::this_thread::yield();
      }
    }
  }

 private:
  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    _mm_pause();
#endif
  }
  // Each on its own cache line: the arrivals write one, the waiters read the other.
  alignas(64) std::atomic<std::uint32_t> arrived_{0};
  alignas(64) std::atomic<std::uint32_t> generation_{0};
  std::uint32_t spins_before_yield_ = kDefaultSpinsBeforeYield;
};

}  // namespace dem
