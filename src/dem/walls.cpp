#include "dem/walls.hpp"

#include <cmath>

namespace dem {

double Wall::displacement_bound(double dt_s, const Vec3& origin_m, double extent_m) const {
  if (const auto* plane = std::get_if<PlaneWall>(&shape)) {
    return std::abs(dot(plane->velocity_m_s, plane->normal)) * dt_s;
  }
  const auto& cyl = std::get<CylinderWall>(shape);
  // A rotation about the spin axis moves a point at distance d from the spin point by |w| d dt.
  const double reach = norm(origin_m - cyl.spin_point_m) + extent_m;
  return (norm(cyl.velocity_m_s) + std::abs(cyl.spin_rate_rad_s) * reach) * dt_s;
}

}  // namespace dem
