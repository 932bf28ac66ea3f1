// Ball CSV files: header `id,x_m,y_m,z_m,radius_m[,vx_m_s,vy_m_s,vz_m_s]` (any column order,
// extra columns refused), one ball per line; blank lines are skipped.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "dem/vec3.hpp"

namespace io {

struct BallRecord {
  std::int64_t id;
  dem::Vec3 position_m;
  double radius_m;
  dem::Vec3 velocity_m_s;
  std::size_t line = 0;  // the file's line it was read from (0: not read from a file)
};

// The columns a file may have: the velocities too (optional, as a set), or the positions only
// (a velocity column is then an unknown column).
enum class BallColumns { optional_velocity, positions_only };

// Throws InputError naming the file, line and column for any defect (missing column, duplicate
// id, non-numeric or non-finite value, non-positive radius).
std::vector<BallRecord> read_ball_csv(const std::string& path,
                                      BallColumns columns = BallColumns::optional_velocity);
// The same from a stream (`name` stands for the file in messages).
std::vector<BallRecord> read_ball_csv(std::istream& in, const std::string& name,
                                      BallColumns columns = BallColumns::optional_velocity);

}  // namespace io
