#include "dem/dense_packing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

namespace dem {

namespace {

constexpr int kBlockBalls = kDensePackingBlockBalls;  // balls of the periodic cube
constexpr double kStartSolidFraction = 0.55;          // of the random start
constexpr double kOverlapTolerance = 1.0e-3;  // of the diameter, for a relaxation to be done
constexpr double kMomentum = 0.9;             // share of the last sweep's displacement repeated
constexpr int kRelaxSweeps = 250;             // at most, per relaxation
constexpr double kFinalGrowth = 3.0e-4;       // relative radius growth that loads the contacts
constexpr int kMaxSpan = 4;  // mixed sizes: cells across the largest pair's reach, at most

// splitmix64: a small, fully specified generator, so a seed means the same packing everywhere.
struct Random {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

// The periodic cube of side L (balls of radius r), binned in cells at least a diameter wide.
struct PeriodicGrid {
  double side = 0.0;
  int cells = 1;  // per edge
  std::vector<std::uint32_t> start, ball;

  int cell_index(double c) const {
    const int k = static_cast<int>(c / side * cells);
    return k < 0 ? 0 : (k >= cells ? cells - 1 : k);
  }
  std::uint32_t cell_of(const Vec3& x) const {
    return static_cast<std::uint32_t>((cell_index(x.z) * cells + cell_index(x.y)) * cells +
                                      cell_index(x.x));
  }
  void bin(const std::vector<Vec3>& x) {
    start.assign(static_cast<std::size_t>(cells) * cells * cells + 1, 0);
    for (const Vec3& p : x) ++start[cell_of(p) + 1];
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    ball.resize(x.size());
    for (std::uint32_t i = 0; i < x.size(); ++i) ball[fill[cell_of(x[i])]++] = i;
  }
};

// The nearest image of a separation in the periodic cube of side L: each component less L
// round(c / L). The rounding only acts when |c / L| >= 1/2 (below, it is 0 and leaves c as it is,
// to the bit), so the call to round is made only then.
double nearest(double c, double L) {
  const double q = c / L;
  return q >= 0.5 || q <= -0.5 ? c - L * std::round(q) : c;
}
Vec3 minimum_image(const Vec3& d, double L) {
  return {nearest(d.x, L), nearest(d.y, L), nearest(d.z, L)};
}

double wrap(double c, double side) {
  return c - side * std::floor(c / side);
}

// Relaxes the periodic packing x (ball i of radius r f[i], cube side L) by at most kRelaxSweeps
// sweeps; true when it got to no overlap above the tolerance and no more motion; counts the
// sweeps. Equal balls have every f[i] = 1, and then the arithmetic is that of radius r alone.
bool relax_periodic(std::vector<Vec3>& x, const std::vector<double>& f, double r, double L,
                    int& sweeps) {
  const double f_max = *std::max_element(f.begin(), f.end());
  const double f_min = *std::min_element(f.begin(), f.end());
  // Mixed sizes: cells of a small pair's reach (at most kMaxSpan across the largest pair's),
  // each ball searching those within its own reach to any partner, r (f_i + f_max).
  const bool mixed = f_min < f_max;
  PeriodicGrid g;
  g.side = L;
  g.cells = std::max(1, static_cast<int>(L / (2.0 * r * f_max)));
  if (mixed) {
    g.cells =
        std::max(1, static_cast<int>(L / std::max(2.0 * r * f_min, 2.0 * r * f_max / kMaxSpan)));
  }
  const double cell = L / g.cells;
  const std::int64_t n = static_cast<std::int64_t>(x.size());
  std::vector<Vec3> next(x.size()), previous(x);
  const double tolerance = kOverlapTolerance * 2.0 * r * f_min;
  for (int s = 0; s < kRelaxSweeps; ++s, ++sweeps) {
    g.bin(x);
    double worst = 0.0, moved = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst, moved)
    for (std::int64_t ii = 0; ii < n; ++ii) {
      const std::size_t i = static_cast<std::size_t>(ii);
      const Vec3 xi = x[i];
      Vec3 push;
      const int cx = g.cell_index(xi.x), cy = g.cell_index(xi.y), cz = g.cell_index(xi.z);
      // The 27 neighbour cells (mixed sizes: the (2 s + 1)^3 within the ball's reach), each once
      // even when the cube is only a few cells wide.
      const int reach_cells = mixed ? static_cast<int>(std::ceil(r * (f[i] + f_max) / cell)) : 1;
      const int span = std::min(g.cells, 2 * reach_cells + 1);
      // The cells' indices along y and z, wrapped round the cube; along x, the run of cells
      // from x0, in at most two pieces of consecutive cells (x0 to the cube's end, then from its
      // start), the order in which the cells are met one by one.
      int wy[2 * kMaxSpan + 3], wz[2 * kMaxSpan + 3];
      for (int d = 0; d < span; ++d) {
        wy[d] = (cy + d - reach_cells + reach_cells * g.cells) % g.cells;
        wz[d] = (cz + d - reach_cells + reach_cells * g.cells) % g.cells;
      }
      const int x0 = (cx - reach_cells + reach_cells * g.cells) % g.cells;
      const int first_run = std::min(span, g.cells - x0);
      for (int dz = 0; dz < span; ++dz) {
        for (int dy = 0; dy < span; ++dy) {
          const std::size_t row = (static_cast<std::size_t>(wz[dz]) * g.cells + wy[dy]) * g.cells;
          for (int piece = 0; piece < 2; ++piece) {
            const std::size_t from = row + (piece == 0 ? x0 : 0);
            const std::size_t to = piece == 0 ? from + first_run : row + (span - first_run);
            for (std::uint32_t k = g.start[from]; k < g.start[to]; ++k) {
              const std::uint32_t j = g.ball[k];
              if (j == i) continue;
              const Vec3 d = minimum_image(x[j] - xi, L);
              const double d2 = norm2(d);
              const double reach = r * (f[i] + f[j]);
              if (d2 >= reach * reach || d2 == 0.0) continue;
              const double dist = std::sqrt(d2);
              const double overlap = reach - dist;
              worst = std::max(worst, overlap);
              push -= d * (0.5 * overlap / dist);
            }
          }
        }
      }
      const Vec3 step = push + (xi - previous[i]) * kMomentum;
      next[i] = {wrap(xi.x + step.x, L), wrap(xi.y + step.y, L), wrap(xi.z + step.z, L)};
      moved = std::max(moved, norm2(step));
    }
    // The momentum term needs the previous positions unwrapped relative to the new ones.
    for (std::size_t i = 0; i < x.size(); ++i) {
      previous[i] = next[i] + minimum_image(x[i] - next[i], L);
    }
    x.swap(next);
    if (worst < tolerance && moved < 0.01 * tolerance * tolerance) return true;
  }
  return false;
}

// A jammed periodic cube of kBlockBalls balls of radius f[i] (its side returned in `side`).
std::vector<Vec3> jammed_block(std::uint64_t seed, const std::vector<double>& f, double& side,
                               int& sweeps) {
  const double ball_volume = 4.0 / 3.0 * std::numbers::pi;
  double mean_cube = 0.0;  // of the size factors; 1 exactly for equal balls
  for (double v : f) mean_cube += v * v * v;
  mean_cube /= static_cast<double>(f.size());
  side = std::cbrt(kBlockBalls * ball_volume * mean_cube / kStartSolidFraction);
  Random rng{seed};
  std::vector<Vec3> x(kBlockBalls);
  for (Vec3& p : x) p = {rng.uniform() * side, rng.uniform() * side, rng.uniform() * side};
  double r = 1.0;
  relax_periodic(x, f, r, side, sweeps);
  // Grow by steps (as a radius factor); a step that does not relax is undone and halved.
  double step = 0.02;
  while (step > 2.0e-4) {
    std::vector<Vec3> trial = x;
    if (relax_periodic(trial, f, r * (1.0 + step), side, sweeps)) {
      x.swap(trial);
      r *= 1.0 + step;
    } else {
      step *= 0.5;
    }
  }
  // Back to radius 1, grown by kFinalGrowth (the cube shrinks instead of the balls growing).
  const double s = 1.0 / (r * (1.0 + kFinalGrowth));
  for (Vec3& p : x) p *= s;
  side *= s;
  return x;
}

// Relaxes x (ball i of radius r f[i]) inside the cylinder of radius R between the planes z = 0
// and z = H, the walls pushing balls back in, for `count` sweeps; returns the largest overlap
// left. The balls (x and f) come out reordered, in the cells' order.
double relax_in_cylinder(std::vector<Vec3>& x, std::vector<double>& f, double r, double R, double H,
                         int count) {
  const double f_max = *std::max_element(f.begin(), f.end());
  const double f_min = *std::min_element(f.begin(), f.end());
  const bool mixed = f_min < f_max;  // then finer cells, as in relax_periodic
  const double cell =
      mixed ? std::max(2.0 * r * f_min, 2.0 * r * f_max / kMaxSpan) : 2.0 * r * f_max;
  const int nxy = static_cast<int>(2.0 * R / cell) + 1, nz = static_cast<int>(H / cell) + 1;
  const auto index = [&](double c, double lo, int n) {
    const int k = static_cast<int>((c - lo) / cell);
    return k < 0 ? 0 : (k >= n ? n - 1 : k);
  };
  const auto cell_of = [&](const Vec3& p) {
    return static_cast<std::uint32_t>((index(p.z, 0.0, nz) * nxy + index(p.y, -R, nxy)) * nxy +
                                      index(p.x, -R, nxy));
  };
  const std::int64_t n = static_cast<std::int64_t>(x.size());
  std::vector<Vec3> next(x.size()), previous(x), sorted_x(x.size()), sorted_previous(x.size());
  std::vector<double> sorted_f(x.size());
  std::vector<std::uint32_t> start, ball_cell(x.size());
  double worst = 0.0;
  for (int s = 0; s < count; ++s) {
    // The balls in cell order at every sweep (a stable counting sort; the copies of the block
    // come tile by tile): a cell's balls are then consecutive, and its neighbours' close by.
    start.assign(static_cast<std::size_t>(nxy) * nxy * nz + 1, 0);
    for (std::size_t i = 0; i < x.size(); ++i) {
      ball_cell[i] = cell_of(x[i]);
      ++start[ball_cell[i] + 1];
    }
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    {
      std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
      for (std::size_t i = 0; i < x.size(); ++i) {
        const std::uint32_t k = fill[ball_cell[i]]++;
        sorted_x[k] = x[i];
        sorted_previous[k] = previous[i];
        sorted_f[k] = f[i];
      }
    }
    x.swap(sorted_x);
    previous.swap(sorted_previous);
    f.swap(sorted_f);
    worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst)
    for (std::int64_t ii = 0; ii < n; ++ii) {
      const std::size_t i = static_cast<std::size_t>(ii);
      const Vec3 xi = x[i];
      const double ri = r * f[i];
      Vec3 push;
      const int cx = index(xi.x, -R, nxy), cy = index(xi.y, -R, nxy), cz = index(xi.z, 0.0, nz);
      const int sc = mixed ? static_cast<int>(std::ceil(r * (f[i] + f_max) / cell)) : 1;
      for (int z = std::max(cz - sc, 0); z <= std::min(cz + sc, nz - 1); ++z) {
        for (int y = std::max(cy - sc, 0); y <= std::min(cy + sc, nxy - 1); ++y) {
          const std::size_t row = (static_cast<std::size_t>(z) * nxy + y) * nxy;
          for (std::uint32_t j = start[row + std::max(cx - sc, 0)];
               j < start[row + std::min(cx + sc, nxy - 1) + 1]; ++j) {
            if (j == i) continue;
            const Vec3 d = x[j] - xi;
            const double d2 = norm2(d);
            const double reach = r * (f[i] + f[j]);
            if (d2 >= reach * reach || d2 == 0.0) continue;
            const double dist = std::sqrt(d2);
            worst = std::max(worst, reach - dist);
            push -= d * (0.5 * (reach - dist) / dist);
          }
        }
      }
      if (xi.z < ri) push.z += ri - xi.z;
      if (xi.z > H - ri) push.z -= xi.z - (H - ri);
      const double rho = std::sqrt(xi.x * xi.x + xi.y * xi.y);
      if (rho > R - ri) {
        push.x -= xi.x / rho * (rho - (R - ri));
        push.y -= xi.y / rho * (rho - (R - ri));
      }
      next[i] = xi + push + (xi - previous[i]) * kMomentum;
    }
    previous.swap(x);
    x.swap(next);
  }
  return worst;
}

}  // namespace

DensePacking dense_cylinder_packing(std::int64_t n_balls, std::uint64_t seed,
                                    double ball_radius_m) {
  return dense_cylinder_packing(n_balls, seed, ball_radius_m, {});
}

DensePacking dense_cylinder_packing(std::int64_t n_balls, std::uint64_t seed, double ball_radius_m,
                                    const std::vector<double>& block_size_factors) {
  const bool mixed = !block_size_factors.empty();
  if (mixed && block_size_factors.size() != static_cast<std::size_t>(kBlockBalls)) {
    throw std::invalid_argument(
        "dense_cylinder_packing: expected one size factor per ball of the "
        "periodic block");
  }
  const std::vector<double> f =
      mixed ? block_size_factors : std::vector<double>(static_cast<std::size_t>(kBlockBalls), 1.0);
  DensePacking pk;
  double side = 0.0;
  const std::vector<Vec3> block = jammed_block(seed, f, side, pk.sweeps);
  const double r = 1.0;  // radius in the block's units
  // The cylinder (height 2/7 of its diameter) holding about n_balls at the block's density.
  const double density = static_cast<double>(kBlockBalls) / (side * side * side);
  const double R =
      std::cbrt(7.0 * static_cast<double>(n_balls) / density / (4.0 * std::numbers::pi));
  const double H = 4.0 / 7.0 * R;
  const int tiles_xy = static_cast<int>(std::ceil(R / side)),
            tiles_z = static_cast<int>(std::ceil(H / side));
  // Copies of the block, cut to the cylinder by the centres: the balls at the cut stick out of
  // the walls, and the relaxation below pushes them in, which packs the cut layer as densely as
  // the inside (walls tangent to the balls left the cut layer loose, and it unloaded at once).
  std::vector<Vec3> x;
  std::vector<double> fx;
  for (int tz = 0; tz < tiles_z; ++tz) {
    for (int ty = -tiles_xy; ty < tiles_xy; ++ty) {
      for (int tx = -tiles_xy; tx < tiles_xy; ++tx) {
        for (std::size_t b = 0; b < block.size(); ++b) {
          const Vec3 c = block[b] + Vec3{tx * side, ty * side, tz * side};
          if (std::hypot(c.x, c.y) < R && c.z < H) {
            x.push_back(c);
            fx.push_back(f[b]);
          }
        }
      }
    }
  }
  relax_in_cylinder(x, fx, r, R, H, kRelaxSweeps);
  const double scale = ball_radius_m / r;
  pk.radius_m = ball_radius_m;
  if (mixed) {
    pk.radii_m.resize(fx.size());
    for (std::size_t i = 0; i < fx.size(); ++i) pk.radii_m[i] = ball_radius_m * fx[i];
  }
  for (Vec3& c : x) c *= scale;
  pk.cylinder_radius_m = R * scale;
  pk.height_m = H * scale;
  pk.centre_m = std::move(x);
  return pk;
}

}  // namespace dem
