// How the force pass shares its pairs among threads: each thread's fraction follows its measured
// speed, so that a thread on a slower or busier core (another program on it, a shared virtual
// machine, a power-saving core) is given fewer pairs and the threads reach the pass's barrier
// together. The results do not depend on the split (docs/ARCHITECTURE.md), only the time does.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace dem::pass {

// Moves each thread's share toward its part of the threads' summed speed (pairs[t] / seconds[t],
// thread t's pairs and the wall-clock seconds of its sweep in one pass): a quarter of the way,
// and by at most 0.01, so that one slow pass (an interrupt, a preemption) hardly moves the split
// while a lasting difference between cores is followed within tens of passes. No share falls
// below a quarter of an equal one, so that every thread keeps work to be measured by; the shares
// sum to 1. `share` starts as equal shares if its size is not the thread count. Unchanged when a
// thread had no pairs or no measured time.
void rebalance_shares(std::vector<double>& share, std::span<const std::uint32_t> pairs,
                      std::span<const double> seconds);

}  // namespace dem::pass
