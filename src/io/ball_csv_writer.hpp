// Writes ball CSV files in the format io::read_ball_csv reads (ball_csv.hpp): header
// `id,x_m,y_m,z_m,radius_m[,vx_m_s,vy_m_s,vz_m_s]`, one ball per line, every number with 17
// significant digits so that reading the file back gives the same doubles.
#pragma once

#include <string>
#include <vector>

#include "io/ball_csv.hpp"

namespace io {

// Throws OutputError (output_dir.hpp) naming the file when it cannot be written.
void write_ball_csv(const std::string& path, const std::vector<BallRecord>& balls,
                    bool with_velocity);

}  // namespace io
