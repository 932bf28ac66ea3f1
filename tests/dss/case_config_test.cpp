// DSS case files: defaults, the resolved case round trip, and each class of refusal with a
// message naming the file, the key and what was expected.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "case_files.hpp"
#include "io/input_error.hpp"
#include "results/case_config.hpp"

namespace {

using case_files::error_of;
using case_files::write_case;

const char* kMinimal = "id = \"T1\"\n[contact]\nshear_damping_ratio = 0.0\n";

TEST(CaseConfig, DefaultsAreThePapers) {
  const dss::CaseSpec c = results::read_case(write_case("min.toml", kMinimal));
  EXPECT_EQ(c.id, "T1");
  EXPECT_DOUBLE_EQ(c.specimen.diameter_m, 0.070);
  EXPECT_DOUBLE_EQ(c.specimen.height_m, 0.020);
  EXPECT_EQ(c.specimen.n_balls, 10000);
  EXPECT_DOUBLE_EQ(c.contact.normal_stiffness_N_per_m, 5e5);
  EXPECT_DOUBLE_EQ(c.contact.damping.normal_ratio, 0.7);
  EXPECT_DOUBLE_EQ(c.consolidation.sigma_zz_Pa, 100e3);
  EXPECT_DOUBLE_EQ(c.shear.rate_per_s, 2.5);
  EXPECT_DOUBLE_EQ(c.shear.gamma_max, 0.10);
  EXPECT_DOUBLE_EQ(c.measurement.sphere_radius_m, 0.008);
}

TEST(CaseConfig, ResolvedCaseReadsBackTheSame) {
  const dss::CaseSpec a = results::read_case(write_case("min.toml", kMinimal));
  const std::string text = results::case_to_toml(a);
  const dss::CaseSpec b = results::read_case(write_case("resolved.toml", text));
  EXPECT_EQ(results::case_to_toml(b), text);
}

TEST(CaseConfig, PaperCasesAreValid) {
  // The chosen protocol and the literal reading: the same eight IDs, 11,000 and 10,000 balls.
  for (const auto& [folder, n_balls] :
       {std::pair{"/cases/paper", 11000}, std::pair{"/cases/paper-as-stated", 10000}}) {
    int cases = 0;
    for (const auto& e :
         std::filesystem::directory_iterator(std::string(DSSDEM_SOURCE_DIR) + folder)) {
      const dss::CaseSpec c = results::read_case(e.path().string());
      EXPECT_EQ(c.id + ".toml", e.path().filename().string()) << "a paper case is named by its ID";
      EXPECT_EQ(c.specimen.n_balls, n_balls) << e.path();
      ++cases;
    }
    EXPECT_EQ(cases, 8) << folder;
  }
}

TEST(CaseConfig, Refusals) {
  struct Bad {
    std::string text, must_contain;
  };
  const Bad cases[] = {
      {"id = \"x\"\n[contact]\nshear_damping_ratio = 0.0\nstifness_N_per_m = 5e5\n",
       "did you mean \"stiffness_N_per_m\""},
      {"id = \"x\"\n[contact]\nshear_damping_ratio = 0.0\nfriction = -0.1\n", "[contact] friction"},
      {"id = \"x\"\n[contact]\nshear_damping_ratio = 0.0\nfriction = \"high\"\n",
       "expected a number"},
      {"id = \"x\"\n[contact]\nshear_damping_ratio = 0.0\nstiffness_N_per_m = nan\n",
       "stiffness_N_per_m"},
      {"id = \"x\"\n[contact]\nshear_damping_ratio = 0.0\ndamping_ratio = 1.5\n",
       "[contact] damping_ratio"},
      {"[contact]\nshear_damping_ratio = 0.0\n", "id"},
      {"id = \"x\"\n[contact]\nshear_damping_ratio = 0.0\n[specimen]\nn_balls = 20000\n",
       "n_balls"},
      {"id = \"x\"\n[contact]\nshear_damping_ratio = 0.0\n[specimen]\nball_diameter_mm = 25.0\n",
       "ball_diameter_mm"},
      {"id = \"x\"\n[contact]\nshear_damping_ratio = 0.0\n[measurement]\nsphere_radius_mm = 12.0\n",
       "sphere_radius_mm"},
      {"id = \"x\"\n[contact]\nshear_damping_ratio = 0.0\n[shear]\ndt_s = 1e-5\n", "[shear] dt_s"},
      {"id = \"x\"\n", "critical time step"},  // the shear dashpot at 0.7 is unstable at 1e-6 s
      {"id = \"x\"\n[contact\n", "TOML syntax error"},
  };
  for (const Bad& b : cases) {
    const std::string msg = error_of(b.text);
    EXPECT_NE(msg.find(b.must_contain), std::string::npos) << "for:\n" << b.text << "got: " << msg;
    EXPECT_NE(msg.find("bad.toml"), std::string::npos) << "the message names the file: " << msg;
  }
  // Line numbers where TOML gives them.
  EXPECT_NE(error_of("id = \"x\"\n[contact]\nshear_damping_ratio = 0.0\nfriction = -1\n")
                .find("bad.toml:4"),
            std::string::npos);
}

TEST(CaseConfig, CheckVerbExitCodes) {
  const std::string bin = DSSDEM_BINARY;
  const std::string good = write_case("good.toml", kMinimal);
  const std::string bad = write_case(
      "bad_dt.toml",
      "id = \"x\"\n[contact]\nshear_damping_ratio = 0.0\n[consolidation]\ndt_s = 1e-5\n");
  EXPECT_EQ(WEXITSTATUS(std::system((bin + " check " + good + " > /dev/null 2>&1").c_str())), 0);
  EXPECT_EQ(WEXITSTATUS(std::system((bin + " check " + bad + " > /dev/null 2>&1").c_str())), 2);
  EXPECT_EQ(
      WEXITSTATUS(std::system((bin + " check " + good + " --scale -1 > /dev/null 2>&1").c_str())),
      2);
}

}  // namespace

namespace {

// The time-step check refuses only what the measurements showed unstable (docs/PHYSICS.md,
// "Measured stability limits"): above the Z = 6 assembly bound it warns.
TEST(CaseConfig, TimeStepRefusedOnlyAboveTheMeasuredLimit) {
  // A shear dashpot of 0.35 at the paper's 1e-6 s: 1.7 x the Z = 6 bound (0.59e-6 s) but below
  // the measured limit (stable at 1.05e-6 s): accepted, with a warning for consolidation.
  const dss::CaseSpec half = results::read_case(
      write_case("shear035.toml", "id = \"x\"\n[contact]\nshear_damping_ratio = 0.35\n"));
  const std::vector<std::string> w = results::time_step_warnings(half);
  ASSERT_FALSE(w.empty());
  EXPECT_NE(w.front().find("assembly bound"), std::string::npos) << w.front();
  bool consolidation = false;
  for (const std::string& s : w) consolidation |= s.rfind("[consolidation] dt_s", 0) == 0;
  EXPECT_TRUE(consolidation);
  // 0.7 on the shear dashpot at 1e-6 s: measured unstable above 0.59-0.66e-6 s, so refused.
  const std::string full = error_of("id = \"x\"\n[contact]\nshear_damping_ratio = 0.7\n");
  EXPECT_NE(full.find("[consolidation] dt_s"), std::string::npos) << full;
  EXPECT_NE(full.find("measured limit"), std::string::npos) << full;
  // Growth at 1e-6 s with F = 0.2 and a radius multiplier of 2: the balls are apart while small,
  // and dense only at the final radius, where 1e-6 s is below the measured limit.
  const dss::CaseSpec grow = results::read_case(
      write_case("grow.toml",
                 "id = \"x\"\n[contact]\nshear_damping_ratio = 0.0\n[generation]\nfriction = 0.2\n"
                 "radius_multiplier = 2.0\ndt_s = 1.0e-6\n"));
  EXPECT_DOUBLE_EQ(grow.generation.dt_s, 1.0e-6);
  // The paper's reference case: no warning at all (its steps are below the Z = 6 bound).
  EXPECT_TRUE(
      results::time_step_warnings(results::read_case(write_case("min.toml", kMinimal))).empty());
}

}  // namespace
