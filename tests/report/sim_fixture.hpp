// A small engine scene for the output tests: a block of slightly overlapping balls between two
// caps inside a cylinder, stepped a few times so that ball-ball and ball-wall contacts exist and
// carry normal and shear forces.
#pragma once

#include "dem/simulation.hpp"

namespace test_fixture {

// nx * ny * nz balls of radius 1 mm on a grid of 1.98 mm (0.02 mm overlaps), ids 1000 + creation
// index, with small deterministic velocities so that shear springs load; `steps` steps taken.
dem::Simulation make_packed_block(int nx = 4, int ny = 3, int nz = 3, int steps = 20);

}  // namespace test_fixture
