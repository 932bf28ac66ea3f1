#include "results/specimen_csv.hpp"

#include <cstddef>

#include "io/ball_csv.hpp"
#include "io/ball_csv_writer.hpp"

namespace results {

void write_specimen_csv(const std::string& path, const dem::Simulation& sim) {
  const dem::Particles& p = sim.particles();
  std::vector<dss::GivenBall> balls(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    balls[p.tag[i]] = {p.id[i], p.position_m[i], p.radius_m[i]};
  }
  write_specimen_csv(path, balls);
}

void write_specimen_csv(const std::string& path, const std::vector<dss::GivenBall>& balls) {
  std::vector<io::BallRecord> records(balls.size());
  for (std::size_t i = 0; i < balls.size(); ++i) {
    records[i].id = balls[i].id;
    records[i].position_m = balls[i].position_m;
    records[i].radius_m = balls[i].radius_m;
  }
  io::write_ball_csv(path, records, false);
}

}  // namespace results
