// SpinBarrier: a barrier for the threads of one OpenMP region that waits by spinning on a shared
// counter and never enters the kernel while the wait is short. SpinFlags: one flag per thread, for
// one thread to wait on another's part of a pass in the same way.
//
// Why not `#pragma omp barrier`: libgomp's barrier makes a futex_wake system call on every pass,
// from the last thread to arrive, whether or not a thread sleeps. On a virtual machine a system
// call can cost over a microsecond, and the last thread to arrive is the one the step is waiting
// for, so the cost lands on every step's critical path.
//
// A thread that waits long gives its core up with std::this_thread::yield() after some spins:
// a few thousand (about 0.2 ms) by default, and a handful where the caller knows there are more
// threads than cores, so that a thread sharing its core with the one it waits for lets that one
// run at once (as libgomp throttles its own spinning then).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace dem::pass {

// Waits by spinning, then by yielding the core (see above).
inline void spin_pause() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#endif
}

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
        spin_pause();
      } else {
        std::this_thread::yield();
      }
    }
  }

 private:
  // Each on its own cache line: the arrivals write one, the waiters read the other.
  alignas(64) std::atomic<std::uint32_t> arrived_{0};
  alignas(64) std::atomic<std::uint32_t> generation_{0};
  std::uint32_t spins_before_yield_ = kDefaultSpinsBeforeYield;
};

// A flag per thread that holds the number of the last pass in which that thread finished the part
// that others wait for: raise() publishes everything the thread wrote before it, and wait() returns
// once the flag has reached the pass, with those writes visible. The numbers only grow, so a flag
// is never reset. Copies start without flags: they belong to the passes being run, not to the
// state being copied (ensure() makes them again, at zero).
class SpinFlags {
 public:
  SpinFlags() = default;
  SpinFlags(const SpinFlags&) {}
  SpinFlags& operator=(const SpinFlags&) {
    flags_.reset();
    count_ = 0;
    return *this;
  }

  // At least `threads` flags (not to be called while a thread may use them).
  void ensure(std::size_t threads) {
    if (threads <= count_) return;
    flags_ = std::make_unique<Flag[]>(threads);
    count_ = threads;
  }
  void raise(std::size_t thread, std::uint64_t pass) {
    flags_[thread].value.store(pass, std::memory_order_release);
  }
  // Returns the flag's value then (at least `pass`).
  std::uint64_t wait(std::size_t thread, std::uint64_t pass,
                     std::uint32_t spins_before_yield) const {
    const std::atomic<std::uint64_t>& flag = flags_[thread].value;
    std::uint32_t spins = 0;
    for (std::uint64_t value;;) {
      if ((value = flag.load(std::memory_order_acquire)) >= pass) return value;
      if (++spins < spins_before_yield) {
        spin_pause();
      } else {
        std::this_thread::yield();
      }
    }
  }

 private:
  struct alignas(64) Flag {  // each on its own cache line
    std::atomic<std::uint64_t> value{0};
  };
  std::unique_ptr<Flag[]> flags_;
  std::size_t count_ = 0;
};

}  // namespace dem::pass
