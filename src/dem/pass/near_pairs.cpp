#include "dem/pass/near_pairs.hpp"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <stdexcept>

namespace dem::pass {

void NearPairs::put_back(NeighborList& nl) {
  if (!live) return;
  // (Not the storage: a copied Simulation holds a copy of the same list.)
  if (build != nl.rebuild_count() || nl.shear_N.size() != is_near.size()) {
    throw std::logic_error(
        "NearPairs::put_back: the neighbour list changed while the near pairs' histories were "
        "live");
  }
  Vec3* to = nl.shear_N.data();
  const bool with_rolling = !rolling.empty();
  if (with_rolling && nl.rolling_N_m.size() != nl.shear_N.size()) {
    throw std::logic_error(
        "NearPairs::put_back: the neighbour list lost its rolling histories while the near "
        "pairs' were live");
  }
  Vec3* roll_to = nl.rolling_N_m.data();
  const std::int64_t count = static_cast<std::int64_t>(pair.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < count; ++k) {
    to[pair[k]] = shear[k];
    if (with_rolling) roll_to[pair[k]] = rolling[k];
  }
  live = false;
}

// The list keeps its histories' memory (a step does not touch it): letting it go here and taking
// it afresh at each sort's put_back cost a sixth of the step time at 10^6 balls, where the near
// pairs are sorted out every few steps.
void NearPairs::go_live(NeighborList&) {
  live = true;
}

static_assert(sizeof(Vec3) == 3 * sizeof(double),
              "BallPositions::of reads the positions as doubles");

namespace {
// +0.0 in all three (a -0.0 is not clear: the pass would write +0.0 over it).
bool all_bits_clear(const Vec3& v) {
  return (std::bit_cast<std::uint64_t>(v.x) | std::bit_cast<std::uint64_t>(v.y) |
          std::bit_cast<std::uint64_t>(v.z)) == 0;
}
}  // namespace

BallPositions BallPositions::of(const Particles& p) {
  return BallPositions{&p.position_m.data()->x, 3, p.radius_m.data(), 1};
}

void NearPairs::sort_out(const BallPositions& balls, std::size_t n, NeighborList& nl,
                         std::uint32_t block, double margin) {
  put_back(nl);
  const double* const x = balls.position;
  const double* const r = balls.radius;
  const std::size_t xs = balls.position_stride, rs = balls.radius_stride;
  const std::size_t blocks = (n + block - 1) / block;
  const std::size_t pairs = nl.partner.size();
  resize_with_room(is_near, pairs);
  block_first.assign(blocks + 1, 0);
  block_reach.assign(blocks + 1, 0);
  position_m.resize(n);
  // Per block first its count and its largest partner + 1, then (after the sums) the offsets.
  std::vector<std::uint32_t>& count = block_first;
  std::vector<std::uint32_t>& furthest = block_reach;
  const std::uint32_t* offset = nl.offset.data();
  // The rolling histories travel with the shear histories where the list keeps them.
  const bool with_rolling = nl.rolling_N_m.size() == pairs && nl.keeps_rolling_history();
  std::uint32_t total = 0;
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t first = b * block, last = std::min(n, first + block);
      std::uint32_t near = 0, reach = 0;
      for (std::uint32_t k = offset[first]; k < offset[last]; ++k) {
        const std::uint32_t i = nl.owner[k], j = nl.partner[k];
        const double* xi = x + i * xs;
        const double* xj = x + j * xs;
        const double dx = xj[0] - xi[0], dy = xj[1] - xi[1], dz = xj[2] - xi[2];
        // The gap below the margin: centres nearer than both radii and the margin (squared, as
        // both sides are positive; no square root). Which side a pair at the very margin falls
        // on changes no result: a far pair's force is zero either way.
        const double touch = r[i * rs] + r[j * rs] + margin;
        is_near[k] = dx * dx + dy * dy + dz * dz < touch * touch;
        if (is_near[k]) {
          ++near;
          reach = std::max(reach, j + 1);
        } else {
          if (!all_bits_clear(nl.shear_N[k])) {
            nl.shear_N[k] = Vec3{};  // open: the pass would clear it (most are clear already)
          }
          if (with_rolling && !all_bits_clear(nl.rolling_N_m[k])) nl.rolling_N_m[k] = Vec3{};
        }
      }
      count[b + 1] = near;
      furthest[b + 1] = reach;
    }
#pragma omp single
    {
      // count[b + 1] becomes the first near pair of block b + 1; furthest[b + 1], the reach of the
      // blocks before it.
      reach_past_block = 0;
      for (std::size_t b = 0; b < blocks; ++b) {
        count[b + 1] += count[b];
        furthest[b + 1] = std::max(furthest[b + 1], furthest[b]);
        const auto first = static_cast<std::uint32_t>(std::min(n, (b + 1) * block));
        if (furthest[b + 1] > first) {
          reach_past_block = std::max(reach_past_block, furthest[b + 1] - first);
        }
      }
      total = count[blocks];
      resize_with_room(pair, total);
      resize_with_room(owner, total);
      resize_with_room(partner, total);
      resize_with_room(shear, total);
      if (with_rolling) {
        resize_with_room(rolling, total);
      } else {
        rolling.clear();
      }
    }
#pragma omp for schedule(static)
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t first = b * block, last = std::min(n, first + block);
      std::uint32_t out = block_first[b];
      for (std::uint32_t k = offset[first]; k < offset[last]; ++k) {
        if (!is_near[k]) continue;
        pair[out] = k;
        owner[out] = nl.owner[k];
        partner[out] = nl.partner[k];
        shear[out] = nl.shear_N[k];
        if (with_rolling) rolling[out] = nl.rolling_N_m[k];
        ++out;
      }
      for (std::size_t i = first; i < last; ++i) {
        position_m[i] = Vec3{x[i * xs], x[i * xs + 1], x[i * xs + 2]};
      }
    }
  }
  margin_m = margin;
  moved_m = 0.0;
  growth_m = 0.0;
  build = nl.rebuild_count();
  list = nl.partner.data();
  block_balls = block;
  current = true;
  ++sorts;
}

// The pass reads the near pairs' copies, their histories and the positions at the sort (the
// sort's trigger) every step; their places in the list and the flags only the sorts and put_back.
void NearPairs::add_memory_items(std::vector<MemoryItem>& items) const {
  add_memory_item(items, "near pairs: owner", owner, true);
  add_memory_item(items, "near pairs: partner", partner, true);
  add_memory_item(items, "near pairs: shear history", shear, true);
  add_memory_item(items, "near pairs: rolling history", rolling, true);
  add_memory_item(items, "near pairs: block first", block_first, true);
  add_memory_item(items, "near pairs: block reach", block_reach, true);
  add_memory_item(items, "near pairs: position at sort", position_m, true);
  add_memory_item(items, "near pairs: place in list", pair, false);
  add_memory_item(items, "near pairs: is near (per list pair)", is_near, false);
}

}  // namespace dem::pass
