#include "dem/neighbor_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dem {

namespace {

// The cells are numbered with the box's longest axis slowest and its shortest fastest, so that a
// ball's partners in the next slab of cells are as few balls further on in memory as the shape
// allows: the force pass keeps those balls' sums and records in cache until they move, and the
// balls two threads share are one slab. (In the DSS cylinder, 70 x 70 x 20 mm, a slab across
// the height holds a third of the balls of a horizontal one.)
struct Grid {
  Vec3 lo;
  double cell_m = 0.0;
  double r_max = 0.0;          // the largest ball's radius
  bool mixed = false;          // balls of several radii: cells finer than a pair's reach
  int axis[3] = {0, 1, 2};     // the box's axes, fastest first
  int nx = 1, ny = 1, nz = 1;  // cells along axis[0], axis[1], axis[2]

  int clamp(int v, int n) const { return v < 0 ? 0 : (v >= n ? n - 1 : v); }
  int cell(const Vec3& x, int k, int n) const { return cell_at(x[axis[k]], k, n); }
  // The cell along axis[k] of the coordinate v on that axis.
  int cell_at(double v, int k, int n) const {
    return clamp(static_cast<int>((v - lo[axis[k]]) / cell_m), n);
  }
  int ix(const Vec3& x) const { return cell(x, 0, nx); }
  int iy(const Vec3& x) const { return cell(x, 1, ny); }
  int iz(const Vec3& x) const { return cell(x, 2, nz); }
  std::uint32_t index(int x, int y, int z) const {
    return static_cast<std::uint32_t>((static_cast<std::int64_t>(z) * ny + y) * nx + x);
  }
};

// A grid over the balls' bounding box. Equal balls: cells one interaction range (2 r + skin)
// wide, each ball's partners in the 27 cells around its own. Mixed sizes: cells one small pair's
// range (2 r_min + skin) wide, but at most kMaxSpan of them across the largest pair's range; each
// pair is then found by its larger ball, in the cells within 2 r_b + skin of it (rebuild). With
// cells of the largest ball's range, a small ball among large ones would look at (3 (2 r_max +
// skin))^3 of space, 125 times its own range's cube at a size ratio of 5, and most of the balls
// there are small. The cell is widened when the box is so large (a ball far away) that the grid
// would dwarf the ball count.
constexpr int kMaxSpan = 4;

Grid make_grid(const Particles& p, double skin_m, Vec3& centre, double& radius) {
  Grid g;
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
          std::numeric_limits<double>::max()};
  Vec3 hi = -lo;
  double r_max = 0.0, r_min = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position_m[i];
    if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z)) {
      throw std::runtime_error("a ball position is not finite (the simulation is unstable)");
    }
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
    r_max = std::max(r_max, p.radius_m[i]);
    r_min = std::min(r_min, p.radius_m[i]);
  }
  g.lo = lo;
  centre = (lo + hi) * 0.5;
  radius = 0.5 * norm(hi - lo) + r_max + skin_m;
  const Vec3 extent = hi - lo;
  // Shortest axis first, longest last (a stable order: ties keep x before y before z).
  std::stable_sort(std::begin(g.axis), std::end(g.axis),
                   [&](int a, int b) { return extent[a] < extent[b]; });
  g.r_max = r_max;
  g.mixed = r_min < r_max;
  g.cell_m = std::max(2.0 * r_max + skin_m, 1e-12);
  if (g.mixed) {
    g.cell_m = std::max(std::max(2.0 * r_min + skin_m, g.cell_m / kMaxSpan), 1e-12);
  }
  const double max_cells = std::max<double>(8.0 * static_cast<double>(p.size()), 1000.0);
  for (;;) {
    const double e0 = extent[g.axis[0]] / g.cell_m + 1.0, e1 = extent[g.axis[1]] / g.cell_m + 1.0,
                 e2 = extent[g.axis[2]] / g.cell_m + 1.0;
    if (e0 * e1 * e2 <= max_cells) {
      g.nx = static_cast<int>(e0);
      g.ny = static_cast<int>(e1);
      g.nz = static_cast<int>(e2);
      return g;
    }
    g.cell_m *= 2.0;
  }
}

}  // namespace

void NeighborList::rebuild(Particles& p, const std::vector<Wall>& wall_list) {
  const std::size_t n = p.size();
  // The old lists move to the previous_* members, the history's source; with the build's scratch
  // they are let go at the end of the build (release_build_scratch), so that between builds the
  // list holds only itself.
  if (shear_N.size() != partner.size()) {
    throw std::logic_error(
        "NeighborList::rebuild: the histories are not in the list (the force pass's near pairs "
        "must put theirs back first)");
  }
  previous_tag_.assign(p.tag.begin(), p.tag.end());
  previous_offset_.swap(offset);
  previous_partner_.swap(partner);
  previous_shear_.swap(shear_N);
  previous_rolling_.swap(rolling_N_m);
  previous_walls_.swap(walls);

  offset.assign(n + 1, 0);
  walls.resize(wall_list.size());
  for (WallCandidates& w : walls) {
    w.ball.clear();
    w.shear_N.clear();
    w.rolling_N_m.clear();
  }

  if (n > 0) {
    // Counting sort of the balls by cell: cell order is the memory order from here on.
    const Grid g = make_grid(p, skin_m_, bounds_centre_m, bounds_radius_m);
    const std::size_t n_cells = static_cast<std::size_t>(g.nx) * g.ny * g.nz;
    cell_of_.resize(n);
    cell_start_.assign(n_cells + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& x = p.position_m[i];
      cell_of_[i] = g.index(g.ix(x), g.iy(x), g.iz(x));
      ++cell_start_[cell_of_[i] + 1];
    }
    for (std::size_t c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
    order_.resize(n);
    fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      order_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
    p.permute(order_);

    // Half list: partner j > i within r_i + r_j + skin; the list is the same at any thread count.
    const Vec3* x = p.position_m.data();
    const double* r = p.radius_m.data();
    const double skin = skin_m_;
    const std::int64_t balls = static_cast<std::int64_t>(n);
    std::size_t pairs = 0;
    if (!g.mixed) {
      // Equal balls: two passes over the balls, in parallel: count each ball's partners in the 27
      // cells around its own, then (after the prefix sum) write them.
      const auto for_each_partner = [&](std::uint32_t i, auto&& take) {
        const Vec3 xi = x[i];
        const double ri = r[i];
        const int cx = g.ix(xi), cy = g.iy(xi), cz = g.iz(xi);
        for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, g.nz - 1); ++z) {
          for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, g.ny - 1); ++y) {
            const std::uint32_t row = g.index(0, y, z);
            const std::uint32_t begin = cell_start_[row + std::max(cx - 1, 0)];
            const std::uint32_t end = cell_start_[row + std::min(cx + 1, g.nx - 1) + 1];
            for (std::uint32_t j = std::max(begin, i + 1); j < end; ++j) {
              const double reach = ri + r[j] + skin;
              if (norm2(x[j] - xi) < reach * reach) take(j);
            }
          }
        }
      };
#pragma omp parallel for schedule(static)
      for (std::int64_t ii = 0; ii < balls; ++ii) {
        std::uint32_t count = 0;
        for_each_partner(static_cast<std::uint32_t>(ii), [&](std::uint32_t) { ++count; });
        offset[ii + 1] = count;
      }
      for (std::size_t i = 0; i < n; ++i) offset[i + 1] += offset[i];
      pairs = offset[n];
      partner.resize(pairs);  // fresh (the previous build's went to previous_partner_): exact
      resize_with_room(owner, pairs);
#pragma omp parallel for schedule(static)
      for (std::int64_t ii = 0; ii < balls; ++ii) {
        const std::uint32_t i = static_cast<std::uint32_t>(ii);
        std::uint32_t k = offset[i];
        for_each_partner(i, [&](std::uint32_t j) {
          owner[k] = i;
          partner[k++] = j;
        });
      }
    } else {
      // Mixed sizes: each pair is found by its larger ball (of two equal ones, the first), which
      // then searches only as far as a partner no larger than itself can be, 2 r_b + skin: the
      // many small balls search small boxes, the few large ones large ones (a search by the
      // pair's first ball would reach r_i + r_max + skin from every small ball). The box of cells
      // within that reach (with a margin of a millionth of a cell against the rounding: a cell
      // index is monotone in the coordinate), less the rows of cells (fixed y and z) whose
      // nearest point is farther. Then each pair goes to its first ball's range, partners in
      // increasing order.
      const int ax = g.axis[0], ay = g.axis[1], az = g.axis[2];
      const auto gap = [&](double v, int k, int c) {
        const double lo = g.lo[g.axis[k]] + c * g.cell_m;
        return std::max({lo - v, v - (lo + g.cell_m), 0.0});
      };
      const auto for_each_found = [&](std::uint32_t b, auto&& take) {
        const Vec3 xb = x[b];
        const double rb = r[b];
        const double far = 2.0 * rb + skin + 1e-6 * g.cell_m;
        const int x0 = g.cell_at(xb[ax] - far, 0, g.nx), x1 = g.cell_at(xb[ax] + far, 0, g.nx);
        const int y0 = g.cell_at(xb[ay] - far, 1, g.ny), y1 = g.cell_at(xb[ay] + far, 1, g.ny);
        const int z0 = g.cell_at(xb[az] - far, 2, g.nz), z1 = g.cell_at(xb[az] + far, 2, g.nz);
        for (int z = z0; z <= z1; ++z) {
          const double gz = gap(xb[az], 2, z);
          for (int y = y0; y <= y1; ++y) {
            const double gy = gap(xb[ay], 1, y);
            if (gy * gy + gz * gz > far * far) continue;
            const std::uint32_t row = g.index(0, y, z);
            const std::uint32_t begin = cell_start_[row + x0], end = cell_start_[row + x1 + 1];
            for (std::uint32_t j = begin; j < end; ++j) {
              const double rj = r[j];
              if (rj > rb || (rj == rb && j <= b)) continue;
              const double reach = rb + rj + skin;
              if (norm2(x[j] - xb) < reach * reach) take(j);
            }
          }
        }
      };
      // One pass: each thread keeps what its balls found (a static schedule gives each thread
      // one run of consecutive balls, in thread order), and the runs are joined in that order.
      found_offset_.assign(n + 1, 0);
      found_by_thread_.resize(static_cast<std::size_t>(omp_get_max_threads()));
      for (std::vector<std::uint32_t>& f : found_by_thread_) f.clear();
#pragma omp parallel
      {
        std::vector<std::uint32_t>& mine =
            found_by_thread_[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
        for (std::int64_t bb = 0; bb < balls; ++bb) {
          const std::size_t before = mine.size();
          for_each_found(static_cast<std::uint32_t>(bb),
                         [&](std::uint32_t j) { mine.push_back(j); });
          found_offset_[bb + 1] = static_cast<std::uint32_t>(mine.size() - before);
        }
      }
      for (std::size_t b = 0; b < n; ++b) found_offset_[b + 1] += found_offset_[b];
      pairs = found_offset_[n];
      found_.reserve(pairs);
      found_.clear();
      for (const std::vector<std::uint32_t>& f : found_by_thread_) {
        found_.insert(found_.end(), f.begin(), f.end());
      }
      // Each pair into its first ball's range (O(pairs), in the balls' order), then each range
      // sorted: the list does not depend on which ball found a pair.
      for (std::size_t b = 0; b < n; ++b) {
        for (std::uint32_t k = found_offset_[b]; k < found_offset_[b + 1]; ++k) {
          ++offset[std::min<std::size_t>(b, found_[k]) + 1];
        }
      }
      for (std::size_t i = 0; i < n; ++i) offset[i + 1] += offset[i];
      partner.resize(pairs);  // fresh (the previous build's went to previous_partner_): exact
      resize_with_room(owner, pairs);
      fill_.assign(offset.begin(), offset.end() - 1);
      for (std::size_t b = 0; b < n; ++b) {
        for (std::uint32_t k = found_offset_[b]; k < found_offset_[b + 1]; ++k) {
          const std::uint32_t j = found_[k], bu = static_cast<std::uint32_t>(b);
          partner[fill_[std::min(bu, j)]++] = std::max(bu, j);
        }
      }
#pragma omp parallel for schedule(static)
      for (std::int64_t ii = 0; ii < balls; ++ii) {
        const std::uint32_t i = static_cast<std::uint32_t>(ii);
        std::sort(partner.begin() + offset[i], partner.begin() + offset[i + 1]);
        for (std::uint32_t k = offset[i]; k < offset[i + 1]; ++k) owner[k] = i;
      }
    }
    shear_N.assign(pairs, Vec3{});  // fresh, as partner
    if (keep_rolling_) {
      rolling_N_m.assign(pairs, Vec3{});
    } else {
      rolling_N_m.clear();
    }

    reverse_offset.assign(n + 1, 0);
    for (std::uint32_t j : partner) ++reverse_offset[j + 1];
    for (std::size_t j = 0; j < n; ++j) reverse_offset[j + 1] += reverse_offset[j];
    resize_with_room(reverse_pair, pairs);
    fill_.assign(reverse_offset.begin(), reverse_offset.end() - 1);
    for (std::uint32_t k = 0; k < pairs; ++k) reverse_pair[fill_[partner[k]]++] = k;

    for (std::size_t w = 0; w < wall_list.size(); ++w) {
      for (std::uint32_t i = 0; i < n; ++i) {
        if (wall_list[w].contact(p.position_m[i], p.radius_m[i]).gap_m < skin_m_) {
          walls[w].ball.push_back(i);
        }
      }
      walls[w].shear_N.assign(walls[w].ball.size(), Vec3{});
      if (keep_rolling_) walls[w].rolling_N_m.assign(walls[w].ball.size(), Vec3{});
    }
    build_wall_slots(n);
    remap_history(p, previous_tag_, previous_offset_, previous_partner_, previous_shear_,
                  previous_rolling_, previous_walls_);
  }
  release_build_scratch();

  if (n == 0) {
    partner.clear();
    owner.clear();
    shear_N.clear();
    rolling_N_m.clear();
    reverse_offset.assign(1, 0);
    reverse_pair.clear();
    build_wall_slots(0);
  }
  position_at_build_m = p.position_m;
  built_ = true;
  max_displacement_m_ = wall_displacement_m_ = radius_growth_m_ = 0.0;
  ++rebuilds_;
}

namespace {
template <class T>
void release(std::vector<T>& v) {
  std::vector<T>().swap(v);
}
}  // namespace

// Between builds the scratch and the previous lists would hold about as many bytes as the lists
// themselves; a build takes fresh memory for them instead (at a rebuild every few hundred steps,
// a few per cent of the build's time).
void NeighborList::release_build_scratch() {
  release(cell_of_);
  release(cell_start_);
  release(order_);
  release(fill_);
  release(found_offset_);
  release(found_);
  release(found_by_thread_);
  release(previous_tag_);
  release(previous_offset_);
  release(previous_partner_);
  release(previous_shear_);
  release(previous_rolling_);
  release(previous_walls_);
  release(index_of_tag_);
  release(wall_shear_by_tag_);
  release(wall_rolling_by_tag_);
}

void NeighborList::build_wall_slots(std::size_t n) {
  wall_first_slot.assign(walls.size() + 1, 0);
  wall_slot_offset.assign(n + 1, 0);
  for (std::size_t w = 0; w < walls.size(); ++w) {
    wall_first_slot[w + 1] = wall_first_slot[w] + static_cast<std::uint32_t>(walls[w].ball.size());
    for (std::uint32_t i : walls[w].ball) ++wall_slot_offset[i + 1];
  }
  for (std::size_t i = 0; i < n; ++i) wall_slot_offset[i + 1] += wall_slot_offset[i];
  wall_slot.resize(wall_first_slot.back());
  std::vector<std::uint32_t> fill(wall_slot_offset.begin(), wall_slot_offset.end() - 1);
  // Walls in order, so that a ball meets its walls in wall order.
  for (std::size_t w = 0; w < walls.size(); ++w) {
    for (std::size_t k = 0; k < walls[w].ball.size(); ++k) {
      wall_slot[fill[walls[w].ball[k]]++] = wall_first_slot[w] + static_cast<std::uint32_t>(k);
    }
  }
}

void NeighborList::remap_history(const Particles& p, const std::vector<std::uint32_t>& old_tag,
                                 const std::vector<std::uint32_t>& old_offset,
                                 const std::vector<std::uint32_t>& old_partner,
                                 const std::vector<Vec3>& old_shear,
                                 const std::vector<Vec3>& old_rolling,
                                 const std::vector<WallCandidates>& old_walls) {
  const std::size_t n = p.size();
  // old_tag is the balls' tags as they were ordered at the last build. Balls appended since
  // (Particles::add, tags from the old count on) have no history; balls removed (a shorter list,
  // renumbered): history starts afresh.
  const std::size_t n_old = old_offset.empty() ? n : old_offset.size() - 1;
  if (old_tag.size() != n || n_old > n) return;
  std::vector<std::uint32_t>& old_index_of_tag = index_of_tag_;
  old_index_of_tag.resize(n);
  for (std::uint32_t k = 0; k < n; ++k) old_index_of_tag[old_tag[k]] = k;

  // The rolling histories carry over where both lists keep them.
  const bool rolling = keep_rolling_ && old_rolling.size() == old_shear.size();
  if (!old_offset.empty()) {
    // Finds the pair (owner tag a, partner tag b) in the old list: its index, or -1 if absent.
    auto find = [&](std::uint32_t a, std::uint32_t b) -> std::int64_t {
      const std::uint32_t o = old_index_of_tag[a];
      if (o >= n_old) return -1;  // appended since the last build
      for (std::uint32_t k = old_offset[o]; k < old_offset[o + 1]; ++k) {
        if (old_tag[old_partner[k]] == b) return k;
      }
      return -1;
    };
    const std::int64_t balls = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static)
    for (std::int64_t ii = 0; ii < balls; ++ii) {
      const std::uint32_t i = static_cast<std::uint32_t>(ii);
      for (std::uint32_t k = offset[i]; k < offset[i + 1]; ++k) {
        const std::uint32_t ti = p.tag[i], tj = p.tag[partner[k]];
        if (const std::int64_t o = find(ti, tj); o >= 0) {
          shear_N[k] = old_shear[o];
          if (rolling) rolling_N_m[k] = old_rolling[o];
        } else if (const std::int64_t r = find(tj, ti); r >= 0) {
          // The pair changed owner: the force and torque on the new owner are opposite.
          shear_N[k] = -old_shear[r];
          if (rolling) rolling_N_m[k] = -old_rolling[r];
        }
      }
    }
  }

  std::vector<Vec3>& by_tag = wall_shear_by_tag_;
  std::vector<Vec3>& rolling_by_tag = wall_rolling_by_tag_;
  for (std::size_t w = 0; w < old_walls.size() && w < walls.size(); ++w) {
    const WallCandidates& old = old_walls[w];
    const bool wall_rolling = keep_rolling_ && old.rolling_N_m.size() == old.ball.size();
    by_tag.assign(n, Vec3{});
    if (wall_rolling) rolling_by_tag.assign(n, Vec3{});
    for (std::size_t k = 0; k < old.ball.size(); ++k) {
      by_tag[old_tag[old.ball[k]]] = old.shear_N[k];
      if (wall_rolling) rolling_by_tag[old_tag[old.ball[k]]] = old.rolling_N_m[k];
    }
    for (std::size_t k = 0; k < walls[w].ball.size(); ++k) {
      walls[w].shear_N[k] = by_tag[p.tag[walls[w].ball[k]]];
      if (wall_rolling) walls[w].rolling_N_m[k] = rolling_by_tag[p.tag[walls[w].ball[k]]];
    }
  }
}

void NeighborList::set_rolling_history(bool keep) {
  keep_rolling_ = keep;
  if (keep) {
    if (rolling_N_m.size() != shear_N.size()) rolling_N_m.assign(shear_N.size(), Vec3{});
    for (WallCandidates& w : walls) {
      if (w.rolling_N_m.size() != w.ball.size()) w.rolling_N_m.assign(w.ball.size(), Vec3{});
    }
  } else {
    std::vector<Vec3>().swap(rolling_N_m);
    std::vector<Vec3>().swap(previous_rolling_);
    std::vector<Vec3>().swap(wall_rolling_by_tag_);
    for (WallCandidates& w : walls) std::vector<Vec3>().swap(w.rolling_N_m);
    for (WallCandidates& w : previous_walls_) std::vector<Vec3>().swap(w.rolling_N_m);
  }
}

// A step reads the wall candidates (the wall kernel) and the positions at the build (the
// displacement trigger); the pair lists serve the sorts of the near pairs, which copy what the
// pass needs, and the rest the rebuilds and the outputs.
void NeighborList::add_memory_items(std::vector<MemoryItem>& items) const {
  add_memory_item(items, "list: offsets", offset, false);
  add_memory_item(items, "list: partner", partner, false);
  add_memory_item(items, "list: owner", owner, false);
  add_memory_item(items, "list: shear history", shear_N, false);
  add_memory_item(items, "list: rolling history", rolling_N_m, false);
  add_memory_item(items, "list: reverse offsets", reverse_offset, false);
  add_memory_item(items, "list: reverse pairs", reverse_pair, false);
  add_memory_item(items, "list: wall slot offsets", wall_slot_offset, false);
  add_memory_item(items, "list: wall slots", wall_slot, false);
  add_memory_item(items, "list: wall first slots", wall_first_slot, true);
  add_memory_item(items, "list: position at build", position_at_build_m, true);
  const auto add_walls = [&](const std::vector<WallCandidates>& ws, const std::string& what,
                             bool per_step) {
    MemoryItem ball{what + ": ball", ws.capacity() * sizeof(WallCandidates), per_step};
    MemoryItem shear{what + ": shear history", 0, per_step};
    MemoryItem rolling{what + ": rolling history", 0, per_step};
    for (const WallCandidates& w : ws) {
      ball.bytes += w.ball.capacity() * sizeof(std::uint32_t);
      shear.bytes += w.shear_N.capacity() * sizeof(Vec3);
      rolling.bytes += w.rolling_N_m.capacity() * sizeof(Vec3);
    }
    items.push_back(ball);
    items.push_back(shear);
    items.push_back(rolling);
  };
  add_walls(walls, "wall candidates", true);
  // The build's scratch and the previous build's lists (the history's source at a rebuild).
  add_memory_item(items, "rebuild: cell of ball", cell_of_, false);
  add_memory_item(items, "rebuild: cell starts", cell_start_, false);
  add_memory_item(items, "rebuild: order", order_, false);
  add_memory_item(items, "rebuild: fill", fill_, false);
  add_memory_item(items, "rebuild: found offsets", found_offset_, false);
  add_memory_item(items, "rebuild: found", found_, false);
  MemoryItem by_thread{"rebuild: found by thread",
                       found_by_thread_.capacity() * sizeof(std::vector<std::uint32_t>), false};
  for (const auto& f : found_by_thread_) by_thread.bytes += f.capacity() * sizeof(std::uint32_t);
  items.push_back(by_thread);
  add_memory_item(items, "rebuild: previous tag", previous_tag_, false);
  add_memory_item(items, "rebuild: previous offsets", previous_offset_, false);
  add_memory_item(items, "rebuild: previous partner", previous_partner_, false);
  add_memory_item(items, "rebuild: previous shear history", previous_shear_, false);
  add_memory_item(items, "rebuild: previous rolling history", previous_rolling_, false);
  add_walls(previous_walls_, "rebuild: previous wall candidates", false);
  add_memory_item(items, "rebuild: index of tag", index_of_tag_, false);
  add_memory_item(items, "rebuild: wall shear by tag", wall_shear_by_tag_, false);
  add_memory_item(items, "rebuild: wall rolling by tag", wall_rolling_by_tag_, false);
}

}  // namespace dem
