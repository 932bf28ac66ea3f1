#include "io/ball_csv_writer.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "io/output_dir.hpp"

namespace io {

void write_ball_csv(const std::string& path, const std::vector<BallRecord>& balls,
                    bool with_velocity) {
  std::unique_ptr<std::FILE, FileCloser> f(open_for_writing(path));
  fmt::print(f.get(), "id,x_m,y_m,z_m,radius_m{}\n", with_velocity ? ",vx_m_s,vy_m_s,vz_m_s" : "");
  for (const BallRecord& b : balls) {
    const dem::Vec3& x = b.position_m;
    fmt::print(f.get(), "{},{:.17g},{:.17g},{:.17g},{:.17g}", b.id, x.x, x.y, x.z, b.radius_m);
    if (with_velocity) {
      const dem::Vec3& v = b.velocity_m_s;
      fmt::print(f.get(), ",{:.17g},{:.17g},{:.17g}", v.x, v.y, v.z);
    }
    std::fputc('\n', f.get());
  }
  check_written(f.get(), path);
}

}  // namespace io
