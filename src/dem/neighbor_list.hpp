// NeighborList: a half Verlet list with a skin, built from a cell grid, with the contact history
// (the shear spring force) stored beside each pair and re-matched by stable tag on every rebuild.
// Each rebuild also re-sorts the particles in cell order, so that neighbours sit close in memory.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/particles.hpp"
#include "dem/walls.hpp"

namespace dem {

// The list's own bookkeeping (its arrays are public members), for checkpoints: with it and the
// arrays restored, the next steps rebuild at the same steps and give the same bits.
struct NeighborListCounters {
  bool built = false;
  double max_displacement_m = 0.0;
  double wall_displacement_m = 0.0;
  double radius_growth_m = 0.0;
  std::uint64_t rebuilds = 0;
};

// The balls that may touch one wall, with each one's shear history (and rolling history where
// the list keeps those: NeighborList::keeps_rolling_history; empty otherwise).
struct WallCandidates {
  std::vector<std::uint32_t> ball;
  std::vector<Vec3> shear_N;
  std::vector<Vec3> rolling_N_m;
};

class NeighborList {
 public:
  explicit NeighborList(double skin_m = 0.0) : skin_m_(skin_m) {}

  // Re-sorts `particles` spatially, rebuilds the pair and wall lists and carries the history over.
  void rebuild(Particles& particles, const std::vector<Wall>& walls);

  // True when some pair or ball-wall distance may have shrunk by more than the skin since the
  // last build (displacement trigger), or when no build was made yet; with `ahead_m`, when it
  // may have once every ball moved that much further.
  bool needs_rebuild(double ahead_m = 0.0) const {
    return !built_ ||
           2.0 * (max_displacement_m_ + ahead_m + radius_growth_m_) + wall_displacement_m_ >=
               skin_m_;
  }
  // Fed by the integrator and the wall update after each step.
  void note_max_displacement(double d_m) { max_displacement_m_ = d_m; }
  void note_wall_displacement(double d_m) { wall_displacement_m_ += d_m; }
  void note_radius_growth(double dr_m) { radius_growth_m_ += dr_m; }
  void invalidate() { built_ = false; }
  NeighborListCounters counters() const {
    return {built_, max_displacement_m_, wall_displacement_m_, radius_growth_m_, rebuilds_};
  }
  void restore_counters(const NeighborListCounters& c) {
    built_ = c.built;
    max_displacement_m_ = c.max_displacement_m;
    wall_displacement_m_ = c.wall_displacement_m;
    radius_growth_m_ = c.radius_growth_m;
    rebuilds_ = c.rebuilds;
  }

  // Whether the list keeps a rolling history (the rolling resistance's spring torque) beside each
  // shear history: only runs with rolling resistance do, so that the others hold no such bytes.
  // Turning it on gives every pair and wall candidate a zero one; off drops them.
  void set_rolling_history(bool keep);
  bool keeps_rolling_history() const { return keep_rolling_; }

  double skin_m() const { return skin_m_; }
  std::size_t rebuild_count() const { return rebuilds_; }
  // Bytes held by the lists, the history and the build scratch (their capacities), array by
  // array.
  void add_memory_items(std::vector<MemoryItem>& items) const;

  // Pair list in CSR form over owner index i: partners of i are partner[offset[i] .. offset[i+1]).
  std::vector<std::uint32_t> offset;
  std::vector<std::uint32_t> partner;
  std::vector<std::uint32_t> owner;  // per pair, the i whose range holds it (the force pass runs
                                     // over pairs, not owners, so that SIMD lanes stay busy)
  std::vector<Vec3> shear_N;         // shear spring force on the owner, per pair
  std::vector<Vec3> rolling_N_m;     // rolling spring torque on the owner, per pair (or empty)
  // The same pairs seen from the partner: pairs where j is the partner are
  // reverse_pair[reverse_offset[j] .. reverse_offset[j+1]), in increasing owner order.
  std::vector<std::uint32_t> reverse_offset;
  std::vector<std::uint32_t> reverse_pair;
  std::vector<WallCandidates> walls;
  // The wall candidates seen from the ball: ball i is candidate number wall_slot[s] for s in
  // [wall_slot_offset[i], wall_slot_offset[i+1]), numbering the candidates of wall 0 first, then
  // wall 1, and so on (wall_first_slot[w] is where wall w starts; one entry more than walls).
  std::vector<std::uint32_t> wall_slot_offset;
  std::vector<std::uint32_t> wall_slot;
  std::vector<std::uint32_t> wall_first_slot;
  std::vector<Vec3> position_at_build_m;  // per ball, in the current order
  // A sphere holding every ball until the next build (bounding box at the build, plus the skin).
  Vec3 bounds_centre_m;
  double bounds_radius_m = 0.0;

 private:
  void build_wall_slots(std::size_t n);
  void release_build_scratch();
  void remap_history(const Particles& particles, const std::vector<std::uint32_t>& old_tag,
                     const std::vector<std::uint32_t>& old_offset,
                     const std::vector<std::uint32_t>& old_partner,
                     const std::vector<Vec3>& old_shear, const std::vector<Vec3>& old_rolling,
                     const std::vector<WallCandidates>& old_walls);

  double skin_m_;
  bool keep_rolling_ = false;
  bool built_ = false;
  double max_displacement_m_ = 0.0;
  double wall_displacement_m_ = 0.0;
  double radius_growth_m_ = 0.0;
  std::size_t rebuilds_ = 0;
  // The build's scratch, empty between builds (release_build_scratch).
  std::vector<std::uint32_t> cell_of_;  // per ball
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> order_;
  std::vector<std::uint32_t> fill_;
  // Mixed sizes: the pairs each ball found, by ball (rebuild's scratch).
  std::vector<std::uint32_t> found_offset_;
  std::vector<std::uint32_t> found_;
  std::vector<std::vector<std::uint32_t>> found_by_thread_;
  // The lists of the previous build, the history's source during a build (empty between builds).
  std::vector<std::uint32_t> previous_tag_;
  std::vector<std::uint32_t> previous_offset_;
  std::vector<std::uint32_t> previous_partner_;
  std::vector<Vec3> previous_shear_;
  std::vector<Vec3> previous_rolling_;
  std::vector<WallCandidates> previous_walls_;
  std::vector<std::uint32_t> index_of_tag_;
  std::vector<Vec3> wall_shear_by_tag_;
  std::vector<Vec3> wall_rolling_by_tag_;
};

}  // namespace dem
