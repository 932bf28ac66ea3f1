// The ball CSV of a run's specimen ([output] balls_csv, and the copy of a given specimen in the
// run's folder), in the format a [specimen] balls_file reads (results/given_specimen.hpp).
#pragma once

#include <string>
#include <vector>

#include "dem/simulation.hpp"
#include "dss/case_spec.hpp"

namespace results {

// The balls as a ball CSV a balls_file can name, in the order of their ids' creation (the
// engine's tags), each number with 17 significant digits so that it reads back the same.
void write_specimen_csv(const std::string& path, const dem::Simulation& sim);
void write_specimen_csv(const std::string& path, const std::vector<dss::GivenBall>& balls);

}  // namespace results
