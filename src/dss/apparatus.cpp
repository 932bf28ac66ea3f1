#include "dss/apparatus.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dss {

std::vector<dem::Wall> make_apparatus(const CaseSpec& spec) {
  const double h = spec.specimen.height_m;
  auto wall = [&](const char* name, dem::WallShape shape) {
    dem::Wall w;
    w.name = name;
    w.shape = shape;
    w.normal_stiffness_N_per_m = spec.walls.normal_stiffness_N_per_m;
    w.shear_stiffness_N_per_m = spec.walls.shear_stiffness_N_per_m;
    w.friction = 0.0;
    return w;
  };
  dem::PlaneWall bottom;
  bottom.point_m = {0.0, 0.0, -0.5 * h};
  bottom.normal = {0.0, 0.0, 1.0};
  dem::PlaneWall top;
  top.point_m = {0.0, 0.0, 0.5 * h};
  top.normal = {0.0, 0.0, -1.0};
  dem::CylinderWall lateral;
  lateral.radius_m = 0.5 * spec.specimen.diameter_m;
  lateral.axis = {0.0, 0.0, 1.0};
  lateral.spin_axis = {0.0, 1.0, 0.0};
  return {wall("bottom cap", bottom), wall("top cap", top), wall("lateral", lateral)};
}

BoundaryReadings read_boundary(const dem::Simulation& sim, double area, double radius) {
  const auto& walls = sim.walls();
  const auto& bottom = std::get<dem::PlaneWall>(walls[kBottomCap].shape);
  const auto& top = std::get<dem::PlaneWall>(walls[kTopCap].shape);
  const auto& lateral = std::get<dem::CylinderWall>(walls[kLateral].shape);
  BoundaryReadings b;
  b.height_m = top.point_m.z - bottom.point_m.z;
  // Loads are the forces the balls exert on each wall: up on the top cap, down on the bottom.
  b.sigma_top_Pa = walls[kTopCap].load.force_N.z / area;
  b.sigma_bottom_Pa = -walls[kBottomCap].load.force_N.z / area;
  b.sigma_zz_Pa = 0.5 * (b.sigma_top_Pa + b.sigma_bottom_Pa);
  // The top cap drags the balls in +x, so they push it in -x; the bottom the other way.
  b.tau_xz_Pa = 0.5 * (-walls[kTopCap].load.force_N.x + walls[kBottomCap].load.force_N.x) / area;
  b.tilt_rad = std::atan2(lateral.axis.x, lateral.axis.z);
  // The lateral surface between the caps: 2 pi R times its length along the tilted axis.
  const double lateral_area = 2.0 * std::numbers::pi * radius * b.height_m / std::cos(b.tilt_rad);
  b.lateral_pressure_Pa = walls[kLateral].load.normal_force_sum_N / lateral_area;
  return b;
}

void set_wall_friction(dem::Simulation& sim, double cap_friction, double lateral_friction) {
  sim.walls()[kBottomCap].friction = cap_friction;
  sim.walls()[kTopCap].friction = cap_friction;
  sim.walls()[kLateral].friction = lateral_friction;
}

namespace {

double servo_gain(const dem::WallLoad& load, double area, double dt, double alpha, double dashpot) {
  return alpha * area / (load.stiffness_sum_N_per_m * dt + dashpot * load.contacts);
}

bool touching(const dem::WallLoad& load) {
  return load.contacts > 0 && load.stiffness_sum_N_per_m > 0.0;
}

}  // namespace

double servo_speed(const dem::WallLoad& load, double sigma, double target, double area, double dt,
                   double alpha, double max_speed, double dashpot) {
  if (!touching(load)) return -max_speed;
  return std::clamp(servo_gain(load, area, dt, alpha, dashpot) * (sigma - target), -max_speed,
                    max_speed);
}

double servo_speed(const dem::WallLoad& load, double sigma, double target, double area, double dt,
                   double alpha, double max_speed, double dashpot, double integral_time_s,
                   CapServo& state) {
  if (!touching(load)) return -max_speed;
  const double proportional = servo_gain(load, area, dt, alpha, dashpot) * (sigma - target);
  if (integral_time_s > 0.0) {
    state.integral_m_s = std::clamp(state.integral_m_s + proportional * dt / integral_time_s,
                                    -max_speed, max_speed);
  }
  return std::clamp(proportional + state.integral_m_s, -max_speed, max_speed);
}

}  // namespace dss
