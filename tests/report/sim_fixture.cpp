#include "sim_fixture.hpp"

#include <cmath>

namespace test_fixture {

dem::Simulation make_packed_block(int nx, int ny, int nz, int steps) {
  const double r = 1.0e-3, spacing = 1.98e-3, density = 2670.0;
  dem::Particles p;
  int n = 0;
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const dem::Vec3 x{(i - 0.5 * (nx - 1)) * spacing, (j - 0.5 * (ny - 1)) * spacing,
                          (k - 0.5 * (nz - 1)) * spacing};
        // A velocity field with a shear part (vx grows with z) so that contacts slide a little.
        const dem::Vec3 v{0.01 * x.z / spacing + 0.002 * std::sin(n), 0.003 * std::cos(3.0 * n),
                          0.002 * std::sin(5.0 * n)};
        p.add(1000 + n, x, r, density, 0, v);
        ++n;
      }
    }
  }
  const double half_h = 0.5 * (nz - 1) * spacing + r;
  std::vector<dem::Wall> walls(3);
  walls[0].name = "bottom";
  walls[0].shape = dem::PlaneWall{{0.0, 0.0, -half_h + 0.01e-3}, {0.0, 0.0, 1.0}, {}};
  walls[1].name = "top";
  walls[1].shape = dem::PlaneWall{{0.0, 0.0, half_h - 0.01e-3}, {0.0, 0.0, -1.0}, {}};
  walls[2].name = "lateral";
  dem::CylinderWall cyl;
  // The corner columns touch the cylinder by 0.01 mm.
  cyl.radius_m = std::hypot(0.5 * (nx - 1) * spacing, 0.5 * (ny - 1) * spacing) + r - 0.01e-3;
  walls[2].shape = cyl;
  dem::SimulationSettings s;
  s.dt_s = 1.0e-7;  // well below sqrt(m / k) ~ 7e-6 s for these balls
  dem::Simulation sim(std::move(p), dem::MaterialTable({dem::Material{}}, dem::Damping{}),
                      std::move(walls), s);
  sim.run(steps);
  return sim;
}

}  // namespace test_fixture
