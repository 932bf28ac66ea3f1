// Specimen placement for radius expansion (paper Fig. 4): balls at random, without overlap,
// inside the cylinder between the caps, at a reduced radius. Grid-accelerated random sequential
// addition; the same seed gives the same specimen on every machine (own uniform from raw bits).
#pragma once

#include "dem/particles.hpp"
#include "dss/case_spec.hpp"

namespace dss {

// Places spec.specimen.n_balls balls of radius r / radius_multiplier(spec) in the cylinder of the
// specimen's diameter, |z| <= height/2. Throws SpecError if they cannot be placed.
dem::Particles place_balls(const CaseSpec& spec);

}  // namespace dss
