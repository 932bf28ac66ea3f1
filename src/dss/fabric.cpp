#include "dss/fabric.hpp"

#include <cmath>
#include <numbers>

namespace dss {

double principal_angle_rad(double a_xx, double a_zz, double a_xz) {
  // Along n = (-sin t, cos t) in x-z: n.A.n = mean + (a_zz - a_xx)/2 cos 2t - a_xz sin 2t, largest
  // at 2t = atan2(-2 a_xz, a_zz - a_xx). atan2 gives (-pi, pi]; -pi (a_xz = +0 and a_zz < a_xx
  // make -2 a_xz a negative zero) is the same axis as +pi.
  const double t = 0.5 * std::atan2(-2.0 * a_xz, a_zz - a_xx);
  return t <= -0.5 * std::numbers::pi ? t + std::numbers::pi : t;
}

StrongFabric strong_contact_fabric(std::span<const FabricContact> contacts) {
  StrongFabric f;
  f.contacts = contacts.size();
  if (contacts.empty()) return f;
  for (const FabricContact& c : contacts) f.mean_normal_force_N += c.normal_force_N;
  f.mean_normal_force_N /= static_cast<double>(contacts.size());
  for (const FabricContact& c : contacts) {
    if (!f.is_strong(c.normal_force_N)) continue;
    ++f.strong;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) f.tensor[a][b] += c.normal[a] * c.normal[b];
  }
  if (f.strong == 0) return f;
  const double inv = 1.0 / static_cast<double>(f.strong);
  for (auto& row : f.tensor)
    for (double& v : row) v *= inv;
  return f;
}

}  // namespace dss
