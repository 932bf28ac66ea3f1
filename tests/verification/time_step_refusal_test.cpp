// A scene whose fixed dt_s exceeds the critical time step is bad input (docs/PHYSICS.md): `dssdem
// scene` must exit with code 2 and one message naming the file, the key ([scene] dt_s) and the
// critical step, within seconds and without writing into the results folder. Just below the bound
// it runs.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "dem/particles.hpp"
#include "dem/time_step.hpp"
#include "io/ball_csv.hpp"
#include "io/scene_config.hpp"
#include "verification_support.hpp"

namespace {

const char* kBalls =
    "id,x_m,y_m,z_m,radius_m\n"
    "1,0.0,0.0,0.0011,0.001\n"
    "2,0.0,0.0,0.0035,0.0009\n";

std::string scene_text(const std::string& dt) {
  return "[scene]\n"
         "dt_s = " +
         dt +
         "\n"
         "steps = 20\n"
         "output_every = 10\n"
         "gravity_m_s2 = [0.0, 0.0, -9.81]\n"
         "[material]\n"
         "density_kg_m3 = 2670.0\n"
         "stiffness_N_per_m = 5.0e5\n"
         "friction = 0.3\n"
         "damping = \"viscous\"\n"
         "damping_ratio = 0.7\n"
         "[particles]\n"
         "file = \"balls.csv\"\n"
         "[[walls]]\n"
         "type = \"plane\"\n"
         "point_m = [0.0, 0.0, 0.0]\n"
         "normal = [0.0, 0.0, 1.0]\n"
         "stiffness_N_per_m = 1.0e6\n";
}

// The critical step of the scene as the engine computes it from the same inputs.
double critical_step_of(const std::string& scene_path) {
  const io::SceneConfig cfg = io::read_scene(scene_path);
  dem::Particles p;
  for (const io::BallRecord& b : io::read_ball_csv(cfg.particles_file)) {
    p.add(b.id, b.position_m, b.radius_m, cfg.material.density_kg_m3, 0, b.velocity_m_s);
  }
  return dem::critical_time_step(p, dem::MaterialTable({cfg.material}, cfg.damping), cfg.walls)
      .dt_s;
}

int run_scene(const verification::ScratchDir& dir, const std::string& out, const std::string& extra,
              std::string* log) {
  const std::string log_path = dir / "stderr.txt";
  const int rc = verification::run_command(std::string(DSSDEM_BINARY) + " scene " +
                                           verification::quoted(dir / "scene.toml") + " --out " +
                                           verification::quoted(out) + " --threads 1 " + extra +
                                           " 2> " + verification::quoted(log_path));
  *log = verification::read_text(log_path);
  return rc;
}

TEST(TimeStepRefusal, AboveCriticalIsBadInputBelowRuns) {
  verification::ScratchDir dir("dssdem-dt");
  verification::write_text(dir / "balls.csv", kBalls);
  verification::write_text(dir / "scene.toml", scene_text("1.0e-9"));
  const double critical = critical_step_of(dir / "scene.toml");
  ASSERT_GT(critical, 0.0);

  char dt_text[64];
  std::snprintf(dt_text, sizeof dt_text, "%.6e", 1.5 * critical);
  verification::write_text(dir / "scene.toml", scene_text(dt_text));
  std::string log;
  const std::string fresh_out = dir / "out-fresh";
  EXPECT_EQ(run_scene(dir, fresh_out, "", &log), 2) << log;
  EXPECT_NE(log.find(dir / "scene.toml"), std::string::npos)
      << "message must name the file: " << log;
  EXPECT_NE(log.find("[scene] dt_s"), std::string::npos) << "message must name the key: " << log;
  char critical_text[64];
  std::snprintf(critical_text, sizeof critical_text, "%.4g", critical);
  EXPECT_NE(log.find(critical_text), std::string::npos)
      << "message must give the critical step " << critical_text << ": " << log;
  EXPECT_FALSE(std::filesystem::exists(fresh_out)) << "a refused scene created its results folder";

  // An existing results folder is left as it was, even with --force.
  const std::string old_out = dir / "out-old";
  std::filesystem::create_directories(old_out);
  verification::write_text(old_out + "/walls.csv", "earlier results\n");
  EXPECT_EQ(run_scene(dir, old_out, "--force", &log), 2) << log;
  EXPECT_EQ(verification::read_text(old_out + "/walls.csv"), "earlier results\n")
      << "a refused scene wrote into an existing results folder";

  // Just below the bound the same scene runs.
  std::snprintf(dt_text, sizeof dt_text, "%.6e", 0.9 * critical);
  verification::write_text(dir / "scene.toml", scene_text(dt_text));
  EXPECT_EQ(run_scene(dir, dir / "out-ok", "", &log), 0) << log;
  EXPECT_TRUE(std::filesystem::exists(dir / "out-ok/particles_20.csv"));
}

}  // namespace
