#include "dem/pass/thread_balance.hpp"

#include <algorithm>

namespace dem::pass {

void rebalance_shares(std::vector<double>& share, std::span<const std::uint32_t> pairs,
                      std::span<const double> seconds) {
  const std::size_t threads = std::min(pairs.size(), seconds.size());
  if (threads == 0) return;
  if (share.size() != threads) share.assign(threads, 1.0 / static_cast<double>(threads));
  double speed_sum = 0.0;
  for (std::size_t t = 0; t < threads; ++t) {
    if (pairs[t] == 0 || !(seconds[t] > 0.0)) return;
    speed_sum += pairs[t] / seconds[t];
  }
  const double floor = 0.25 / static_cast<double>(threads);
  double total = 0.0;
  for (std::size_t t = 0; t < threads; ++t) {
    const double target = pairs[t] / seconds[t] / speed_sum;
    share[t] = std::max(floor, share[t] + std::clamp(0.25 * (target - share[t]), -0.01, 0.01));
    total += share[t];
  }
  for (double& s : share) s /= total;
}

}  // namespace dem::pass
