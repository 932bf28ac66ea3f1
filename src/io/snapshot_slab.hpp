// The part of a specimen that a snapshot (force-chain file, VTK files) holds: every ball, or only
// the balls whose centres lie in a slab about the apparatus's x-z mid-plane (y = 0, the plane the
// caps move in and the cylinder tilts in), so that snapshots of a million balls stay a size one
// can open. Contacts are kept when both their balls are.
#pragma once

#include <cmath>
#include <limits>

#include "dem/vec3.hpp"

namespace io {

struct SnapshotSlab {
  double half_thickness_m = std::numeric_limits<double>::infinity();  // infinite: every ball

  // The slab of `[output] snapshot_slab_mm` (0: the whole specimen).
  static SnapshotSlab of_thickness(double thickness_m) {
    return thickness_m > 0.0 ? SnapshotSlab{0.5 * thickness_m} : SnapshotSlab{};
  }
  bool whole() const { return std::isinf(half_thickness_m); }
  bool holds(const dem::Vec3& centre_m) const { return std::abs(centre_m.y) <= half_thickness_m; }
};

}  // namespace io
