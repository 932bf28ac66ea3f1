// Walls: rigid planes and circular cylinders (balls inside) as value types. Each shape answers one
// question, the contact geometry with a ball at a point; the contact law itself lives elsewhere
// and is shared with ball-ball contacts.
#pragma once

#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "dem/vec3.hpp"

namespace dem {

// Geometry of a ball against a wall. `normal` points from the ball centre toward the wall.
struct WallContact {
  double gap_m;            // surface distance minus ball radius: < 0 means overlap
  Vec3 normal;             // unit, ball -> wall
  Vec3 wall_velocity_m_s;  // velocity of the wall's material point at the contact
};

// A plane; balls live on the side `normal` points to.
struct PlaneWall {
  Vec3 point_m;
  Vec3 normal{0.0, 0.0, 1.0};  // unit
  Vec3 velocity_m_s;

  WallContact contact(const Vec3& x, double r) const {
    return {dot(x - point_m, normal) - r, -normal, velocity_m_s};
  }
  void advance(double dt_s) { point_m += velocity_m_s * dt_s; }
};

// A rigid circular cylinder with the balls inside. Its axis may rotate at a constant rate about a
// fixed axis (unit `spin_axis`) through `spin_point_m`, on top of the translation `velocity_m_s`;
// the wall velocity at a point q is then v + omega x (q - spin_point) (DESIGN.md, lateral wall).
// A finite `half_length_m` makes it a ring: balls beyond the ends along the axis do not touch it.
struct CylinderWall {
  Vec3 center_m;
  Vec3 axis{0.0, 0.0, 1.0};  // unit
  double radius_m = 0.035;
  Vec3 velocity_m_s;
  Vec3 spin_axis{0.0, 1.0, 0.0};  // unit
  Vec3 spin_point_m;
  double spin_rate_rad_s = 0.0;
  double half_length_m = std::numeric_limits<double>::infinity();

  WallContact contact(const Vec3& x, double r) const {
    const Vec3 rel = x - center_m;
    const double along = dot(rel, axis);
    const Vec3 radial = rel - axis * along;
    const double rho = norm(radial);
    if (std::abs(along) > half_length_m || rho == 0.0) {
      return {std::numeric_limits<double>::infinity(), axis, velocity_m_s};
    }
    const Vec3 n = radial * (1.0 / rho);
    const double gap = radius_m - rho - r;
    const Vec3 q = x + n * (r + 0.5 * gap);  // midway through the overlap
    const Vec3 omega = spin_axis * spin_rate_rad_s;
    return {gap, n, velocity_m_s + cross(omega, q - spin_point_m)};
  }
  void advance(double dt_s) {
    center_m += velocity_m_s * dt_s;
    spin_point_m += velocity_m_s * dt_s;
    if (spin_rate_rad_s != 0.0) {
      const double angle = spin_rate_rad_s * dt_s;
      axis = normalized(rotate_about(axis, spin_axis, angle));
      center_m = spin_point_m + rotate_about(center_m - spin_point_m, spin_axis, angle);
    }
  }
};

using WallShape = std::variant<PlaneWall, CylinderWall>;

// What the balls do to a wall, summed over its contacts at the last force evaluation.
struct WallLoad {
  Vec3 force_N;                 // force the balls exert on the wall
  double normal_force_sum_N = 0.0;  // sum of |normal force|, for a mean pressure
  double stiffness_sum_N_per_m = 0.0;  // sum of the contacts' normal stiffness (servo gain)
  int contacts = 0;
};

struct Wall {
  std::string name;
  WallShape shape;
  double normal_stiffness_N_per_m = 5.0e5;  // wall property, in series with the ball's
  double shear_stiffness_N_per_m = 5.0e5;
  double friction = 0.0;  // a ball-wall contact takes the wall's friction
  WallLoad load;

  WallContact contact(const Vec3& x, double r) const {
    return std::visit([&](const auto& s) { return s.contact(x, r); }, shape);
  }
  void advance(double dt_s) {
    std::visit([&](auto& s) { s.advance(dt_s); }, shape);
  }
  // An upper bound on how far any wall point within `extent_m` of `origin_m` moved in dt.
  double displacement_bound(double dt_s, const Vec3& origin_m, double extent_m) const;
};

}  // namespace dem
