// The measurement sphere of PFC3D 3.1: porosity from exact ball-sphere lens volumes (ball-ball
// overlaps inside subtracted) and the average stress tensor of the balls whose centres lie inside;
// besides PFC's, the fabric of the strong ball-ball contacts whose contact point lies inside.
#pragma once

#include <array>

#include "dem/simulation.hpp"
#include "dss/fabric.hpp"

namespace dss {

// Volume of the intersection of two spheres of radii a and b whose centres are d apart, m^3.
double sphere_intersection_volume(double a, double b, double d);

struct SphereMeasurement {
  double porosity = 0.0;
  double void_ratio() const { return porosity / (1.0 - porosity); }
  // Stress tensor, Pa, compression positive, symmetrised:
  // sigma_ij = -((1 - n) / sum V_b) sum_b sum_c (x_c - x_b)_i F_j(c -> b).
  std::array<std::array<double, 3>, 3> stress_Pa{};
  int balls_inside = 0;
  // The major principal stress's direction in x-z (principal_angle_rad, fabric.hpp).
  double sigma1_angle_rad() const {
    return principal_angle_rad(stress_Pa[0][0], stress_Pa[2][2], stress_Pa[0][2]);
  }
  // The ball-ball contacts whose contact point lies inside, their normal forces the spring parts
  // k_n overlap: the strong ones' fabric (strong_contact_fabric).
  StrongFabric strong_fabric;
};

SphereMeasurement measure_sphere(const dem::Simulation& sim, const dem::Vec3& centre_m,
                                 double radius_m);

}  // namespace dss
