// A specimen given ball by ball ([specimen] balls_file, docs/CASE-FILES.md): its ball CSV (header
// id,x_m,y_m,z_m,radius_m, SI units) read and checked against the case's specimen. The writer of
// such a file from a run is specimen_csv.hpp.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dss/case_spec.hpp"

namespace results {

// Reads spec.specimen.balls_file into spec.specimen.balls and sets n_balls to their count.
// `at` names the key for messages ("case.toml:4: [specimen] balls_file"); `n_balls_at` names the
// case's own n_balls key when the case has one (its value must then be the file's count).
// Throws io::InputError naming the balls file, its line and column, what was found and what was
// expected: the file's own defects (io::read_ball_csv), a radius above the final one, a ball
// outside the cylinder or past a cap's plane, two balls pressing into each other by more than
// dss::kGivenOverlapFraction of the smaller radius.
void read_given_balls(dss::CaseSpec& spec, const std::string& at,
                      const std::optional<std::string>& n_balls_at);

}  // namespace results
