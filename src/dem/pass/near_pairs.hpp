// NearPairs: the pairs of the neighbour list that may touch soon. The list holds every pair within
// the skin, and in a dense packing about a third of them are open (a gap of up to the skin); an
// open pair's force is zero, and adding zero to a ball's sum changes no bit of it. So the force
// pass runs only over the pairs whose gap was below a margin (an eighth of the skin) when they were
// last sorted out, and sorts them out again once the balls have moved, or grown, by enough for a
// far pair to close the margin: until then every far pair is open, its force zero and its history
// zero, exactly as if it had been evaluated. The results are therefore the same bits as a pass
// over every pair (NearPairs tests check it), at any margin.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/neighbor_list.hpp"
#include "dem/particles.hpp"

namespace dem::pass {

// Where the sort reads each ball's position and radius: ball i's position at position[i *
// position_stride .. + 2], its radius at radius[i * radius_stride]. The particle arrays, or the
// force pass's records while they are the current state (the particle arrays then lag).
struct BallPositions {
  const double* position = nullptr;
  std::size_t position_stride = 3;
  const double* radius = nullptr;
  std::size_t radius_stride = 1;

  static BallPositions of(const Particles& p);
};

struct NearPairs {
  // The near pairs in list order: their index in the neighbour list, and their owner and partner
  // (copies, so that the kernel reads them as contiguous runs).
  std::vector<std::uint32_t> pair, owner, partner;
  // Their shear histories, in the same order: while `live`, these are the current ones and the
  // list's own entries for near pairs are stale (the kernel reads and writes this contiguous copy
  // instead of the list's scattered entries, which cost the kernel much of its time);
  // put_back() returns them to the list.
  std::vector<Vec3> shear;
  // With rolling resistance (the list holds rolling histories), their spring torques likewise;
  // empty without.
  std::vector<Vec3> rolling;
  bool live = false;
  // Per block of balls (the force pass's blocks, blocks + 1 entries): the first near pair of the
  // block's owners, and one past the largest partner of any near pair whose owner is in an
  // earlier block (balls below it may still be read by earlier blocks).
  std::vector<std::uint32_t> block_first, block_reach;
  // The most that any block's predecessors reach past its first ball (block_reach[b] minus the
  // block's first ball, at most): how many balls of a later run one run's pairs can read.
  std::uint32_t reach_past_block = 0;
  std::vector<std::uint8_t> is_near;  // per pair of the list: 1 for a near pair
  std::vector<Vec3> position_m;       // per ball: where it was when the pairs were sorted out
  double margin_m = 0.0;              // a pair is near when its gap is below this
  // Since the sort: the largest distance any ball moved (the force pass's leapfrog step updates
  // it) and the summed change of any radius (Simulation::scale_radii).
  double moved_m = 0.0;
  double growth_m = 0.0;
  // The list the pairs were taken from (its rebuild count and storage) and the block size.
  std::size_t build = static_cast<std::size_t>(-1);
  const std::uint32_t* list = nullptr;
  std::uint32_t block_balls = 0;
  // False after the balls or the list were handed out for writing (they may have moved anywhere).
  bool current = false;
  std::uint64_t sorts = 0;  // how many times the pairs were sorted out

  // True while every pair left out is certainly still open: the same list, and no two balls can
  // have closed a gap of margin_m (each moved at most moved_m, and `ahead_m` more, and grew at
  // most growth_m).
  bool valid_for(const NeighborList& nl, std::uint32_t block, double ahead_m = 0.0) const {
    return current && build == nl.rebuild_count() && list == nl.partner.data() &&
           block_balls == block && 2.0 * (moved_m + ahead_m + growth_m) < margin_m;
  }

  // Sorts the pairs of `nl` out at the balls' present positions (in parallel over blocks of
  // `block` balls): near when the gap is below `margin`. Far pairs are open, so their shear
  // history is cleared, as the force pass would clear it. Puts the live histories back first.
  // The balls are read from `balls` (n of them).
  void sort_out(const BallPositions& balls, std::size_t n, NeighborList& nl, std::uint32_t block,
                double margin);
  void sort_out(const Particles& p, NeighborList& nl, std::uint32_t block, double margin) {
    sort_out(BallPositions::of(p), p.size(), nl, block, margin);
  }

  // Makes these histories the current ones (after a pass has moved them on): the list's entries
  // of near pairs are stale from then on (those of far pairs are zero) until put_back().
  void go_live(NeighborList& nl);
  // Writes the live histories back into the list they came from (before it is rebuilt, read or
  // changed); nothing to do when they are not live. A list rebuilt while they were live would
  // lose them: that is a programming error and throws std::logic_error.
  void put_back(NeighborList& nl);

  // Bytes held by the arrays (their capacities), array by array.
  void add_memory_items(std::vector<MemoryItem>& items) const;
};

}  // namespace dem::pass
