// Specimen placement for radius expansion (paper Fig. 4): balls at random, without overlap,
// inside the cylinder between the caps, at a reduced radius. Grid-accelerated random sequential
// addition; the same seed gives the same specimen on every machine (own uniform from raw bits).
// Or a specimen given ball by ball ([specimen] balls_file): the file's centres and radii.
#pragma once

#include "dem/particles.hpp"
#include "dss/case_spec.hpp"

namespace dss {

// Places spec.specimen.n_balls balls of radius r / radius_multiplier(spec) in the cylinder of the
// specimen's diameter, |z| <= height/2. Throws SpecError if they cannot be placed.
dem::Particles place_balls(const CaseSpec& spec);

// A given ball's radius counts as the final one within this fraction of it: a specimen written at
// the end of a run's generation holds its radii as the growth's products left them.
inline constexpr double kFinalRadiusTolerance = 1e-9;
// How far two given balls may press into each other, or a given ball into a wall, as a fraction
// of the (smaller) radius: a specimen written under load holds the overlaps of its contacts.
inline constexpr double kGivenOverlapFraction = 0.05;

// The balls of a given specimen (spec.specimen.balls) at rest, with the file's ids. Throws
// SpecError if there are none or their count is not n_balls.
dem::Particles given_balls(const CaseSpec& spec);
// Whether every given ball is at the final radius (within kFinalRadiusTolerance): its growth
// then has nothing to do.
bool given_at_final_radius(const SpecimenSpec& s);

}  // namespace dss
