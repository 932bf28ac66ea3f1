#include "dss/measurement_sphere.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "dem/contacts.hpp"

namespace dss {

double sphere_intersection_volume(double a, double b, double d) {
  const double pi = std::numbers::pi;
  if (d >= a + b) return 0.0;
  const double small = std::min(a, b);
  if (d <= std::abs(a - b)) return 4.0 / 3.0 * pi * small * small * small;
  // Sum of the two caps' volumes (standard lens formula).
  const double t = a + b - d;
  return pi * t * t *
         (d * d + 2.0 * d * b - 3.0 * b * b + 2.0 * d * a + 6.0 * b * a - 3.0 * a * a) / (12.0 * d);
}

SphereMeasurement measure_sphere(const dem::Simulation& sim, const dem::Vec3& c, double R) {
  const dem::Particles& p = sim.particles();
  SphereMeasurement m;
  std::vector<char> inside(p.size(), 0);
  double solid = 0.0, ball_volume = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius_m[i];
    const double d = dem::norm(p.position_m[i] - c);
    solid += sphere_intersection_volume(R, r, d);
    if (d < R) {
      inside[i] = 1;
      ball_volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
      ++m.balls_inside;
    }
  }
  // The balls' mutual overlaps would be counted twice: subtract each lens whose contact point
  // lies inside (lenses are tiny against a ball, so this is exact to their straddling part).
  double sum[3][3] = {};
  std::vector<FabricContact> contacts_inside;
  dem::for_each_ball_contact(sim, [&](const dem::BallContactView& k) {
    if (dem::norm(k.point_m - c) < R) {
      solid -= sphere_intersection_volume(p.radius_m[k.i], p.radius_m[k.j],
                                          p.radius_m[k.i] + p.radius_m[k.j] - k.overlap_m);
      contacts_inside.push_back({k.normal, k.normal_force_N});
    }
    // Ball i receives force_on_i at k.point; ball j receives the opposite.
    if (inside[k.i]) {
      const dem::Vec3 arm = k.point_m - p.position_m[k.i];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) sum[a][b] += arm[a] * k.force_on_i_N[b];
    }
    if (inside[k.j]) {
      const dem::Vec3 arm = k.point_m - p.position_m[k.j];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) sum[a][b] -= arm[a] * k.force_on_i_N[b];
    }
  });
  dem::for_each_wall_contact(sim, [&](const dem::WallContactView& k) {
    if (!inside[k.ball]) return;
    const dem::Vec3 arm = k.point_m - p.position_m[k.ball];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) sum[a][b] += arm[a] * k.force_on_ball_N[b];
  });
  const double volume = 4.0 / 3.0 * std::numbers::pi * R * R * R;
  m.porosity = 1.0 - solid / volume;
  if (ball_volume > 0.0) {
    const double factor = -(1.0 - m.porosity) / ball_volume;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) m.stress_Pa[a][b] = 0.5 * factor * (sum[a][b] + sum[b][a]);
  }
  m.strong_fabric = strong_contact_fabric(contacts_inside);
  return m;
}

}  // namespace dss
