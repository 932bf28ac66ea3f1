// The direction of a tensor's major principal axis in the x-z plane (the plane of shear), and the
// fabric tensor of the strong contacts (Radjai's strong network: the contacts whose normal force
// exceeds the mean of the set). Pure functions of their arguments; the measurement sphere
// (measurement_sphere.hpp) applies them to its stress and contacts, the report's rose
// (report/fabric.hpp) to a force-chain snapshot. Sign convention: docs/PHYSICS.md.
#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "dem/vec3.hpp"

namespace dss {

// The angle of the major principal direction (largest eigenvalue) of the symmetric x-z tensor
// [[a_xx, a_xz], [a_xz, a_zz]], from the +z axis, positive toward -x, radians in (-pi/2, pi/2]:
// 0.5 atan2(-2 a_xz, a_zz - a_xx). Positive toward -x because that is where simple shear with
// the top moving +x turns the major compression (and the strong contacts) from the vertical.
// An isotropic tensor (all three equal to zero, or a_xx = a_zz and a_xz = 0) gives 0.
double principal_angle_rad(double a_xx, double a_zz, double a_xz);

// One contact for the fabric: its unit normal (either sense) and normal force.
struct FabricContact {
  dem::Vec3 normal;
  double normal_force_N = 0.0;
};

struct StrongFabric {
  std::size_t contacts = 0;  // in the set
  std::size_t strong = 0;    // normal force above the mean
  double mean_normal_force_N = 0.0;
  // Whether a contact of the set is a strong one: its normal force exceeds the mean (strictly: a
  // set of equal forces has none).
  bool is_strong(double normal_force_N) const { return normal_force_N > mean_normal_force_N; }
  // F_ij = sum n_i n_j / strong over the strong contacts (trace 1 for unit normals); all zero
  // when there is none.
  std::array<std::array<double, 3>, 3> tensor{};
  // principal_angle_rad of the tensor's x-z part (0 when there is no strong contact).
  double angle_rad() const { return principal_angle_rad(tensor[0][0], tensor[2][2], tensor[0][2]); }
};

// The fabric tensor of the set's strong contacts (StrongFabric::is_strong). A zero normal counts
// as a strong contact that adds nothing to the tensor.
StrongFabric strong_contact_fabric(std::span<const FabricContact> contacts);

}  // namespace dss
