// A specimen given ball by ball ([specimen] balls_file): the file read beside the case, n_balls
// taken from it, --scale refused; balls smaller than the final radius grown each from its own
// radius to the final one; balls at the final radius taken to consolidation as they are; and the
// round trip through a run's balls_generated.csv ([output] balls_csv). The bad files are in the
// bad-input corpus (tests/bad_input/case/balls_*).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../unit/scratch_files.hpp"
#include "dem/simulation.hpp"
#include "dss/dss_run.hpp"
#include "dss/scale.hpp"
#include "dss/spec_error.hpp"
#include "dss/specimen.hpp"
#include "results/case_config.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kReliability = std::string(DSSDEM_SOURCE_DIR) + "/tests/reliability/";

// Keeps the run's messages and rows.
struct Collector : dss::RunObserver {
  std::vector<std::string> messages;
  std::vector<dss::Sample> samples;
  void on_message(const std::string& m) override { messages.push_back(m); }
  void on_sample(const dss::Sample& s) override { samples.push_back(s); }
  bool said(const std::string& part) const {
    for (const std::string& m : messages) {
      if (m.find(part) != std::string::npos) return true;
    }
    return false;
  }
};

// tiny_case.toml with its n_balls line replaced by `specimen` and `output` appended to [output].
std::string tiny_case_text(const std::string& specimen, const std::string& output = "") {
  std::stringstream in(test_files::read_text(kReliability + "tiny_case.toml"));
  std::string out, line;
  while (std::getline(in, line)) {
    if (line.rfind("n_balls =", 0) == 0) line = specimen;
    out += line + "\n";
  }
  return out + output;
}

// The balls of a run's engine by id.
std::map<std::int64_t, std::pair<dem::Vec3, double>> balls_by_id(const dem::Simulation& sim) {
  const dem::Particles& p = sim.particles();
  std::map<std::int64_t, std::pair<dem::Vec3, double>> out;
  for (std::size_t i = 0; i < p.size(); ++i) out[p.id[i]] = {p.position_m[i], p.radius_m[i]};
  return out;
}

TEST(GivenSpecimen, ReadsTheFileBesideTheCase) {
  test_files::ScratchDir dir("given-read");
  fs::create_directories(dir / "sub");
  test_files::write_text(dir / "sub/balls.csv",
                         "id,x_m,y_m,z_m,radius_m\n"
                         "7,0.001,-0.002,0.0005,0.0009\n"
                         "\n"
                         "3,-0.01,0.004,-0.006,0.001\n"
                         "12,0.02,0.01,0.008,0.00075\n");
  test_files::write_text(dir / "case.toml",
                         "id = \"given\"\n[specimen]\nballs_file = \"sub/balls.csv\"\n"
                         "[contact]\nshear_damping_ratio = 0\n");
  const dss::CaseSpec spec = results::read_case(dir / "case.toml");
  EXPECT_EQ(spec.specimen.balls_file, dir / "sub/balls.csv");
  EXPECT_EQ(spec.specimen.n_balls, 3) << "n_balls is the file's count";
  ASSERT_EQ(spec.specimen.balls.size(), 3u);
  EXPECT_EQ(spec.specimen.balls[0].id, 7);
  EXPECT_EQ(spec.specimen.balls[1].id, 3);
  EXPECT_EQ(spec.specimen.balls[2].position_m.z, 0.008);
  EXPECT_EQ(spec.specimen.balls[2].radius_m, 0.00075);
  EXPECT_FALSE(dss::given_at_final_radius(spec.specimen));

  // The same count given in the case is accepted; the resolved case names the file and reads
  // back to the same balls.
  test_files::write_text(dir / "case3.toml",
                         "id = \"given\"\n[specimen]\nn_balls = 3\nballs_file = \"sub/balls.csv\"\n"
                         "[contact]\nshear_damping_ratio = 0\n");
  EXPECT_EQ(results::read_case(dir / "case3.toml").specimen.n_balls, 3);
  const std::string written = results::case_to_toml(spec);
  EXPECT_NE(written.find("balls_file = \"" + dir / "sub/balls.csv" + "\"\n"), std::string::npos)
      << written;
  const dss::CaseSpec back = results::read_case_text(written, dir / "written.toml");
  ASSERT_EQ(back.specimen.balls.size(), 3u);
  EXPECT_EQ(back.specimen.balls[1].position_m.x, -0.01);
  EXPECT_EQ(results::case_to_toml(back), written);
}

TEST(GivenSpecimen, ScaleIsRefusedUnlessOne) {
  const dss::CaseSpec given = results::read_case(kReliability + "tiny_given_case.toml");
  dss::CaseSpec one = given;
  EXPECT_NO_THROW(dss::scale_case(one, 1.0));
  EXPECT_EQ(one.specimen.n_balls, 180);
  EXPECT_EQ(one.specimen.diameter_m, given.specimen.diameter_m);
  dss::CaseSpec half = given;
  try {
    dss::scale_case(half, 0.5);
    FAIL() << "--scale 0.5 of a given specimen was not refused";
  } catch (const dss::SpecError& e) {
    EXPECT_EQ(e.key(), "balls_file");
    const std::string what = e.what();
    EXPECT_NE(what.find("--scale 0.5"), std::string::npos) << what;
    EXPECT_NE(what.find("cannot be scaled"), std::string::npos) << what;
    EXPECT_NE(what.find("tiny_given_balls.csv"), std::string::npos) << what;
  }
}

TEST(GivenSpecimen, GrowthLawTakesEachBallLinearlyFromItsOwnRadius) {
  // The engine's part: the fraction 1 / (steps left) of each ball's way to the target, step
  // after step, is the linear growth from each ball's own radius, ending exactly on the target.
  dem::Particles p;
  p.add(1, {0.0, 0.0, 0.0}, 0.5e-3, 2670.0, 0);
  p.add(2, {0.01, 0.0, 0.0}, 0.8e-3, 2670.0, 0);
  p.add(3, {0.02, 0.0, 0.0}, 1.0e-3, 2670.0, 0);
  dem::Material m;
  m.density_kg_m3 = 2670.0;
  dem::Simulation sim(p, dem::MaterialTable({m}, {}), {}, {});
  const double target = 1.0e-3, r0[3] = {0.5e-3, 0.8e-3, 1.0e-3};
  const int n = 7;
  for (int s = 1; s <= n; ++s) {
    sim.grow_radii_towards(target, 1.0 / static_cast<double>(n - s + 1));
    const dem::Particles& q = std::as_const(sim).particles();
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double k = r0[q.id[i] - 1];
      EXPECT_NEAR(q.radius_m[i], k + (target - k) * s / n, 1e-17) << "ball " << q.id[i];
      EXPECT_NEAR(q.mass_kg[i], dem::sphere_mass(q.radius_m[i], 2670.0), 1e-15);
    }
  }
  for (double r : std::as_const(sim).particles().radius_m) EXPECT_EQ(r, target);
}

TEST(GivenSpecimen, GrowsTheFilesRadiiToTheFinalRadius) {
  // tiny_given_balls.csv: radii 0.70 to 0.90 mm, grown to 1 mm over 20,000 steps.
  const dss::CaseSpec spec = results::read_case(kReliability + "tiny_given_case.toml");
  ASSERT_EQ(spec.specimen.n_balls, 180);
  EXPECT_DOUBLE_EQ(spec.specimen.balls.front().radius_m, 0.72e-3);
  Collector seen;
  dss::DssRun run(spec, seen);
  run.run_all(dss::Stage::generate);
  EXPECT_TRUE(seen.said("generate: 180 balls from ")) << seen.messages.front();
  EXPECT_TRUE(seen.said("radius 0.7000 to 0.9000 mm; final radius 1.0000 mm"))
      << seen.messages.front();
  EXPECT_TRUE(seen.said("grown in 20000 steps from the file's radii"));
  EXPECT_GT(run.simulation().step_count(), 20000);
  const auto balls = balls_by_id(run.simulation());
  ASSERT_EQ(balls.size(), 180u);
  for (const dss::GivenBall& b : spec.specimen.balls) {
    ASSERT_EQ(balls.count(b.id), 1u) << "the file's id " << b.id;
    EXPECT_EQ(balls.at(b.id).second, 1.0e-3) << "ball " << b.id << " not at the final radius";
  }
}

TEST(GivenSpecimen, AtTheFinalRadiiGoesToConsolidationAsItIs) {
  // The file's centres with every radius at 1 mm, some within the tolerance of it.
  test_files::ScratchDir dir("given-final");
  std::stringstream in(test_files::read_text(kReliability + "tiny_given_balls.csv"));
  std::string line, text;
  std::getline(in, line);
  text = line + "\n";
  for (int k = 0; std::getline(in, line); ++k) {
    text += line.substr(0, line.rfind(',')) + (k % 3 ? ",0.001\n" : ",0.0010000000000001\n");
  }
  test_files::write_text(dir / "balls.csv", text);
  test_files::write_text(dir / "case.toml",
                         tiny_case_text("balls_file = \"" + dir / "balls.csv" + "\""));
  const dss::CaseSpec spec = results::read_case(dir / "case.toml");
  ASSERT_TRUE(dss::given_at_final_radius(spec.specimen));
  Collector seen;
  dss::DssRun run(spec, seen);
  run.run_all(dss::Stage::generate);
  EXPECT_TRUE(seen.said("growth skipped")) << seen.messages.front();
  EXPECT_EQ(run.simulation().step_count(), 0) << "no growth and no settling";
  EXPECT_EQ(run.position().stage, dss::Stage::consolidate);
  ASSERT_EQ(seen.samples.size(), 1u) << "one generate row, at the placement";
  const auto balls = balls_by_id(run.simulation());
  for (const dss::GivenBall& b : spec.specimen.balls) {
    EXPECT_EQ(balls.at(b.id).first.x, b.position_m.x);
    EXPECT_EQ(balls.at(b.id).first.y, b.position_m.y);
    EXPECT_EQ(balls.at(b.id).first.z, b.position_m.z);
    EXPECT_EQ(balls.at(b.id).second, b.radius_m);
  }
}

TEST(GivenSpecimen, RoundTripThroughARunsGeneratedBalls) {
  // Run A writes balls_generated.csv at the end of its generation; run B starts from it. The
  // radii are final, so B goes straight to consolidation from A's positions (but at rest, with
  // no contact history and in another order of the balls, so not to the same bits).
  test_files::ScratchDir dir("given-round-trip");
  const std::string bin = test_files::quoted(DSSDEM_BINARY);
  test_files::write_text(dir / "a.toml", tiny_case_text("n_balls = 180", "balls_csv = true\n"));
  ASSERT_EQ(test_files::run_command(bin + " run " + test_files::quoted(dir / "a.toml") + " --out " +
                                    test_files::quoted(dir / "A") +
                                    " --threads 1 --quiet --stop-after consolidate > " +
                                    test_files::quoted(dir / "a.log") + " 2>&1"),
            0)
      << test_files::read_text(dir / "a.log");
  const std::string generated = dir / "A/balls_generated.csv";
  ASSERT_TRUE(fs::exists(generated));
  EXPECT_TRUE(fs::exists(dir / "A/balls_consolidated.csv"));
  EXPECT_NE(test_files::read_text(dir / "A/log.txt").find("written to balls_generated.csv"),
            std::string::npos);

  test_files::write_text(dir / "b.toml", tiny_case_text("balls_file = \"A/balls_generated.csv\""));
  ASSERT_EQ(test_files::run_command(bin + " run " + test_files::quoted(dir / "b.toml") + " --out " +
                                    test_files::quoted(dir / "B") +
                                    " --threads 1 --quiet --stop-after consolidate > " +
                                    test_files::quoted(dir / "b.log") + " 2>&1"),
            0)
      << test_files::read_text(dir / "b.log");
  // B's folder holds the balls it started from, and its case.toml names that copy.
  EXPECT_EQ(test_files::read_text(dir / "B/balls_given.csv"), test_files::read_text(generated));
  const dss::CaseSpec b_case = results::read_case(dir / "B/case.toml");
  EXPECT_EQ(b_case.specimen.balls_file, dir / "B/balls_given.csv");
  EXPECT_EQ(b_case.specimen.n_balls, 180);
  EXPECT_NE(test_files::read_text(dir / "B/log.txt").find("growth skipped"), std::string::npos);

  // B's consolidation starts from the file's positions, exactly.
  const dss::CaseSpec spec = results::read_case(dir / "b.toml");
  Collector seen;
  dss::DssRun b(spec, seen);
  b.run_all(dss::Stage::generate);
  ASSERT_EQ(b.position().stage, dss::Stage::consolidate);
  const auto balls = balls_by_id(b.simulation());
  ASSERT_EQ(balls.size(), 180u);
  for (const dss::GivenBall& g : spec.specimen.balls) {
    EXPECT_EQ(balls.at(g.id).first.x, g.position_m.x);
    EXPECT_EQ(balls.at(g.id).first.z, g.position_m.z);
  }
  // Its one generate row measures the sphere's void ratio of A's last generate row (history.csv
  // holds 6 digits); its coordination and kinetic energy are 0 (no pass yet, at rest).
  ASSERT_EQ(seen.samples.size(), 1u);
  std::stringstream history(test_files::read_text(dir / "A/history.csv"));
  std::string row, last_generate;
  while (std::getline(history, row)) {
    if (row.rfind("generate,", 0) == 0) last_generate = row;
  }
  std::vector<std::string> cells;
  std::stringstream fields(last_generate);
  for (std::string c; std::getline(fields, c, ',');) cells.push_back(c);
  ASSERT_GT(cells.size(), 8u) << last_generate;
  EXPECT_NEAR(seen.samples[0].void_ratio, std::stod(cells[8]), 5e-6 * std::stod(cells[8]));
  EXPECT_EQ(seen.samples[0].kinetic_energy_J, 0.0);
  const nlohmann::json sa = nlohmann::json::parse(test_files::read_text(dir / "A/summary.json"));
  const nlohmann::json sb = nlohmann::json::parse(test_files::read_text(dir / "B/summary.json"));
  // The consolidated specimen is A's within what the lost velocities and contact history make of
  // it: the dynamics are chaotic, so B is another trajectory from the same positions. Measured:
  // B's whole-specimen void ratio and height differ from A's by 1e-4 and 0.0003 mm in the native
  // build, by 0.0032 and 0.012 mm in the sanitizers' (other rounding), while six seeds of this
  // case (other placements) spread with sd 0.016 and 0.060 mm. The tolerances, half those sds,
  // tell the same specimen from another one; the 2.5 mm sphere (a few dozen balls) to 0.05.
  EXPECT_NEAR(sb["e_c_global"].get<double>(), sa["e_c_global"].get<double>(), 0.008);
  EXPECT_NEAR(sb["e_c"].get<double>(), sa["e_c"].get<double>(), 0.05);
  EXPECT_NEAR(sb["height_c_mm"].get<double>(), sa["height_c_mm"].get<double>(), 0.03);
}

}  // namespace
