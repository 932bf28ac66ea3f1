// End to end: `dssdem scene` on the settling-column example writes the output contract of
// docs/CASE-FILES.md (walls.csv and particles_<step>.csv at every output_every step and at the end,
// with their exact headers) and refuses an existing non-empty results folder without --force.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "io/ball_csv.hpp"
#include "io/scene_config.hpp"
#include "scratch_files.hpp"

namespace {

const std::string kScene = std::string(DSSDEM_SOURCE_DIR) + "/examples/settling-column/scene.toml";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
  return out;
}

int run_scene(const std::string& out, const std::string& extra, const std::string& log) {
  return test_files::run_command(std::string(DSSDEM_BINARY) + " scene " +
                                 test_files::quoted(kScene) + " --out " + test_files::quoted(out) +
                                 " --threads 1 " + extra + " 2> " + test_files::quoted(log));
}

TEST(SceneCommand, SettlingColumnWritesTheOutputContract) {
  const io::SceneConfig cfg = io::read_scene(kScene);
  const std::vector<io::BallRecord> balls = io::read_ball_csv(cfg.particles_file);
  ASSERT_TRUE(cfg.dt_s.has_value()) << "the example fixes its time step";
  ASSERT_GT(cfg.output_every, 0);
  ASSERT_NE(cfg.steps % cfg.output_every, 0) << "the example should also exercise the final write";
  ASSERT_FALSE(cfg.walls.empty());

  test_files::ScratchDir dir("dssdem-scene-command");
  const std::string out = dir / "out";
  ASSERT_EQ(run_scene(out, "", dir / "log1.txt"), 0) << test_files::read_text(dir / "log1.txt");

  // The sampled steps: every output_every, and the last step.
  std::vector<std::int64_t> samples;
  for (std::int64_t s = cfg.output_every; s <= cfg.steps; s += cfg.output_every)
    samples.push_back(s);
  if (samples.back() != cfg.steps) samples.push_back(cfg.steps);

  // walls.csv: the header, then one row per wall (numbered from 0 in file order) per sample.
  const std::string walls_text = test_files::read_text(out + "/walls.csv");
  const std::vector<std::string> rows = lines_of(walls_text);
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0], "step,time_s,wall,fx_N,fy_N,fz_N");
  ASSERT_EQ(rows.size(), 1 + samples.size() * cfg.walls.size());
  for (std::size_t s = 0; s < samples.size(); ++s) {
    for (std::size_t w = 0; w < cfg.walls.size(); ++w) {
      const std::vector<std::string> cells = split(rows[1 + s * cfg.walls.size() + w]);
      ASSERT_EQ(cells.size(), 6u) << rows[1 + s * cfg.walls.size() + w];
      EXPECT_EQ(std::stoll(cells[0]), samples[s]);
      EXPECT_NEAR(std::stod(cells[1]), samples[s] * *cfg.dt_s, 1e-9 * samples[s] * *cfg.dt_s);
      EXPECT_EQ(std::stoul(cells[2]), w);
    }
  }

  // particles_<step>.csv at every sample (the initial state may be written too, nothing else).
  std::set<std::string> expected, allowed = {"walls.csv", "particles_0.csv"};
  for (std::int64_t s : samples) expected.insert("particles_" + std::to_string(s) + ".csv");
  allowed.insert(expected.begin(), expected.end());
  std::set<std::string> present;
  for (const auto& e : std::filesystem::directory_iterator(out))
    present.insert(e.path().filename().string());
  for (const std::string& name : expected) EXPECT_EQ(present.count(name), 1u) << name << " missing";
  for (const std::string& name : present)
    EXPECT_EQ(allowed.count(name), 1u) << "unexpected " << name;

  std::set<std::int64_t> ids;
  for (const io::BallRecord& b : balls) ids.insert(b.id);
  for (const std::string& name : expected) {
    const std::vector<std::string> lines = lines_of(test_files::read_text(out + "/" + name));
    ASSERT_EQ(lines.size(), balls.size() + 1) << name;
    EXPECT_EQ(lines[0], "id,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s") << name;
    std::set<std::int64_t> seen;
    for (std::size_t k = 1; k < lines.size(); ++k) {
      const std::vector<std::string> cells = split(lines[k]);
      ASSERT_EQ(cells.size(), 7u) << name << ": " << lines[k];
      seen.insert(std::stoll(cells[0]));
      for (std::size_t c = 1; c < 7; ++c)
        EXPECT_TRUE(std::isfinite(std::stod(cells[c]))) << lines[k];
    }
    EXPECT_EQ(seen, ids) << name << " does not list every ball once";
  }

  // The example's claim (README.md): at the end the column is at rest on the floor (wall 0), which
  // carries the whole weight through a frictionless cylinder (at rest from about 0.32 s of 0.38 s).
  double weight = 0.0;
  for (const io::BallRecord& b : balls) {
    weight += 4.0 / 3.0 * std::numbers::pi * std::pow(b.radius_m, 3) * cfg.material.density_kg_m3 *
              std::abs(cfg.gravity_m_s2.z);
  }
  const std::vector<std::string> floor_row =
      split(rows[1 + (samples.size() - 1) * cfg.walls.size()]);
  EXPECT_NEAR(-std::stod(floor_row[5]) / weight, 1.0, 0.01)
      << "floor load " << floor_row[5] << " N vs weight " << weight << " N (tolerance 1 %)";

  // The folder now holds results: a second run without --force is refused and changes nothing.
  EXPECT_EQ(run_scene(out, "", dir / "log2.txt"), 2);
  const std::string refusal = test_files::read_text(dir / "log2.txt");
  EXPECT_NE(refusal.find(out), std::string::npos) << refusal;
  EXPECT_NE(refusal.find("--force"), std::string::npos) << refusal;
  EXPECT_EQ(test_files::read_text(out + "/walls.csv"), walls_text);
  // With --force it runs again, and, being deterministic, writes the same walls.csv.
  EXPECT_EQ(run_scene(out, "--force", dir / "log3.txt"), 0)
      << test_files::read_text(dir / "log3.txt");
  EXPECT_EQ(test_files::read_text(out + "/walls.csv"), walls_text);
}

// The particle files hold every position and velocity exactly: each number reads back as the
// double it was (here at step 0, where they are the input's own values, chosen to need 17
// significant digits). More balls than one thread's chunk of lines, on two threads, so that the
// lines made in parallel are checked for order as well.
TEST(SceneCommand, ParticleFilesReadBackExactly) {
  test_files::ScratchDir dir("dssdem-scene-exact");
  std::ostringstream balls;
  balls << std::setprecision(17) << "id,x_m,y_m,z_m,radius_m,vx_m_s,vy_m_s,vz_m_s\n";
  std::vector<std::array<double, 7>> expected;  // id, x, y, z, vx, vy, vz
  for (int k = 0; k < 3000; ++k) {
    // Balls of 1 mm on a 3 mm grid, far apart; coordinates one ulp off round numbers.
    const double x = std::nextafter(0.001 + 0.003 * (k % 20), 1.0);
    const double y = std::nextafter(0.001 + 0.003 * (k / 20 % 20), -1.0);
    const double z = 0.003 * (k / 400) + 1.0 / 3.0;
    const double vx = std::nextafter(1e-3, 0.0) * (k % 7), vy = -2.0 / 3.0, vz = 1e-17 * k;
    const int id = 5000 - k;  // ids that do not follow the input's order
    balls << id << ',' << x << ',' << y << ',' << z << ",0.001," << vx << ',' << vy << ',' << vz
          << '\n';
    expected.push_back({static_cast<double>(id), x, y, z, vx, vy, vz});
  }
  test_files::write_text(dir / "balls.csv", balls.str());
  test_files::write_text(dir / "scene.toml",
                         "[scene]\ndt_s = 1e-7\nsteps = 1\noutput_every = 1\n"
                         "[particles]\nfile = \"balls.csv\"\n");
  const int rc = test_files::run_command(
      std::string(DSSDEM_BINARY) + " scene " + test_files::quoted(dir / "scene.toml") + " --out " +
      test_files::quoted(dir / "out") + " --threads 2 2> " + test_files::quoted(dir / "log.txt"));
  ASSERT_EQ(rc, 0) << test_files::read_text(dir / "log.txt");

  const std::vector<std::string> lines =
      lines_of(test_files::read_text(dir / "out/particles_0.csv"));
  ASSERT_EQ(lines.size(), expected.size() + 1);
  EXPECT_EQ(lines[0], "id,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s");
  // In the input's order (not by id, nor in the engine's memory order).
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const std::array<double, 7>& want = expected[k];
    const std::vector<std::string> cells = split(lines[k + 1]);
    ASSERT_EQ(cells.size(), 7u) << lines[k + 1];
    for (std::size_t c = 0; c < 7; ++c) {
      ASSERT_EQ(std::stod(cells[c]), want[c])
          << "line " << k + 2 << ", column " << c + 1 << ": " << lines[k + 1];
    }
  }
}

TEST(SceneCommand, BadInputExitsWithTwo) {
  test_files::ScratchDir dir("dssdem-scene-bad");
  test_files::write_text(dir / "scene.toml",
                         "[scene]\nsteps = 1\n[particles]\nfile = \"absent.csv\"\n");
  const int rc = test_files::run_command(
      std::string(DSSDEM_BINARY) + " scene " + test_files::quoted(dir / "scene.toml") + " --out " +
      test_files::quoted(dir / "out") + " 2> " + test_files::quoted(dir / "log.txt"));
  EXPECT_EQ(rc, 2);
  EXPECT_NE(test_files::read_text(dir / "log.txt").find("absent.csv"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

}  // namespace
