// What the stages of a DssRun share: the unit of the messages, how often they report progress,
// and the planes of the caps.
#pragma once

#include <cstddef>
#include <variant>

#include "dem/simulation.hpp"

namespace dss {

inline constexpr double kPa = 1.0e3;
inline constexpr int kProgressEvery = 256;  // steps between progress callbacks

// The plane of a cap (kTopCap or kBottomCap, apparatus.hpp).
inline dem::PlaneWall& cap_plane(dem::Simulation& sim, std::size_t cap) {
  return std::get<dem::PlaneWall>(sim.walls()[cap].shape);
}

}  // namespace dss
