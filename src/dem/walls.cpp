#include "dem/walls.hpp"

#include <algorithm>
#include <cmath>

namespace dem {

double Wall::displacement_bound(double dt_s, const Vec3& origin_m, double extent_m) const {
  if (const auto* plane = std::get_if<PlaneWall>(&shape)) {
    return std::abs(dot(plane->velocity_m_s, plane->normal)) * dt_s;
  }
  if (const auto* stack = std::get_if<RingStackWall>(&shape)) {
    // A ring moves as its mid-height: at most |d shear/dt| times its lever about the pivot, plus
    // the shear times and the one times the ends' vertical speed; the joints move no faster.
    const double lever = std::max(std::abs(stack->z_bottom_m - stack->center_m.z),
                                  std::abs(stack->z_top_m - stack->center_m.z));
    const double vz =
        std::max(std::abs(stack->z_bottom_velocity_m_s), std::abs(stack->z_top_velocity_m_s));
    return (std::abs(stack->shear_rate_per_s) * lever + (1.0 + std::abs(stack->shear)) * vz) * dt_s;
  }
  const auto& cyl = std::get<CylinderWall>(shape);
  // A rotation about the spin axis moves a point at distance d from the spin point by |w| d dt.
  const double reach = norm(origin_m - cyl.spin_point_m) + extent_m;
  return (norm(cyl.velocity_m_s) + std::abs(cyl.spin_rate_rad_s) * reach) * dt_s;
}

}  // namespace dem
