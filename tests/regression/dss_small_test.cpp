// The reference case K5e5-F0.2-100-D-M of cases/paper-as-stated/ (10,000 balls) at --scale 0.5
// (1,250 balls) sheared to 1 %, against committed reference numbers. cases/paper/'s 11,000 balls
// over-fill the half-size cylinder, where the loose layer at the wall is a larger share (the caps
// move out to bring sigma_zz down; docs/VALIDATION.md), so the small-scale check keeps 10,000. The
// dynamics are chaotic: any change of rounding (compiler, optimisation of the force loop) moves the
// numbers as much as a change of seed does, so the tolerances are set from the spread of seeds 1, 2
// and 3, measured: e_c 0.679 / 0.656 / 0.667, e_c_global 0.800 / 0.808 / 0.802, k0_wall 0.666 /
// 0.719 / 0.622, peak stress ratio to 1 % 0.144 / 0.142 / 0.151; each tolerance is about twice that
// spread. They catch a change of physics, not of rounding. The sphere's k0 and sigma_zz are not
// asserted at this size: a 4 mm sphere holds ~40 balls, and over the three seeds its k0 spans
// 0.47-0.97 and its sigma_zz 68-155 kPa while both caps sit at 100 kPa. The servo's tolerance is
// the case's own. The directions of the sphere's major principal stress and strong-contact fabric
// (degrees from vertical, positive toward -x, docs/PHYSICS.md) are as noisy, measured over seeds
// 1-5 at this size: at the end of consolidation the stress's -13.8 / 8.9 / -1.5 / 11.4 / -0.6 and
// the fabric's -19.6 / 12.1 / -1.2 / -2.7 / -12.5; at 1 % the stress's 70.5 / 23.6 / 15.2 / 29.0 /
// 16.1 (seed 1's sphere is nearly isotropic at the start, k0 0.95, and turns furthest) and the
// fabric's 64.5 / 21.7 / 25.8 / 20.8 / 4.1. The bounds say what held for every seed, loosely:
// near vertical at the start (stress within 25, fabric within 30 degrees), turned by the shear
// (stress above 5 degrees at 1 % and above its start, fabric above its start).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/process_temp_dir.hpp"
#include "../unit/scratch_files.hpp"

namespace {

const std::string kBin = DSSDEM_BINARY;
const std::string kCase =
    std::string(DSSDEM_SOURCE_DIR) + "/cases/paper-as-stated/K5e5-F0.2-100-D-M.toml";

int run(const std::string& args) {
  return test_files::run_command(kBin + " " + args + " > /dev/null 2>&1");
}

nlohmann::json summary(const std::string& dir) {
  return nlohmann::json::parse(test_files::read_text(dir + "/summary.json"));
}

TEST(RegressionDss, HalfScaleReferenceCase) {
  const std::string dir = process_temp_dir() + "/regression_half";
  ASSERT_EQ(
      run("run " + kCase + " --scale 0.5 --gamma-max 1 --threads 2 --force --quiet --out " + dir),
      0);
  const nlohmann::json s = summary(dir);
  EXPECT_EQ(s["status"], "complete");
  EXPECT_EQ(s["n_balls"], 1250);
  EXPECT_TRUE(s["consolidation_equilibrium_reached"].get<bool>());
  // The servo holds both caps within the case's 0.5 kPa at the end of consolidation.
  EXPECT_NEAR(s["sigma_zz_c_caps_kPa"].get<double>(), 100.0, 0.5);
  EXPECT_NEAR(s["e_c"].get<double>(), 0.679, 0.045) << "measurement-sphere void ratio";
  EXPECT_NEAR(s["e_c_global"].get<double>(), 0.800, 0.016);
  EXPECT_NEAR(s["k0_wall"].get<double>(), 0.666, 0.1);
  EXPECT_NEAR(s["peak_stress_ratio"].get<double>(), 0.144, 0.02) << "largest tau/sigma up to 1 %";
  EXPECT_TRUE(s["stress_ratio_at_5pct"].is_null()) << "the run stops at 1 %";
  EXPECT_TRUE(s["sigma1_angle_at_5pct_deg"].is_null()) << "the run stops at 1 %";
  EXPECT_TRUE(s["fabric_angle_at_5pct_deg"].is_null()) << "the run stops at 1 %";
  const double sigma1_c = s["sigma1_angle_c_deg"].get<double>(),
               fabric_c = s["fabric_angle_c_deg"].get<double>();
  EXPECT_LT(std::abs(sigma1_c), 25.0) << "major principal stress near vertical after consolidation";
  EXPECT_LT(std::abs(fabric_c), 30.0) << "strong contacts near vertical after consolidation";

  // The history keeps to the output contract.
  std::ifstream h(dir + "/history.csv");
  std::string header;
  std::getline(h, header);
  const std::string contract =
      "stage,step,time_s,gamma_pct,tau_xz_kPa,sigma_zz_kPa,stress_ratio,eps_v_pct,void_ratio,k_ms,"
      "k_wall,coordination,unbalanced_ratio";
  EXPECT_EQ(header.substr(0, contract.size()), contract);
  // The directions come last, after every older column.
  const std::string angles = ",sigma1_angle_deg,fabric_angle_deg";
  ASSERT_GE(header.size(), angles.size());
  EXPECT_EQ(header.substr(header.size() - angles.size()), angles);
  std::string line, last_stage;
  double last_gamma = -1.0, last_sigma1 = 0.0, last_fabric = 0.0, first_sigma1 = 0.0;
  int shear_rows = 0;
  while (std::getline(h, line)) {
    const std::string stage = line.substr(0, line.find(','));
    ASSERT_TRUE(stage == "generate" || stage == "consolidate" || stage == "shear") << line;
    if (stage == "shear") {
      std::stringstream cells(line);
      std::string cell;
      std::vector<double> v;
      std::getline(cells, cell, ',');
      while (std::getline(cells, cell, ',')) v.push_back(std::stod(cell));
      for (double x : v) ASSERT_TRUE(std::isfinite(x)) << line;
      const double gamma = v[2];
      if (last_gamma >= 0.0) {
        EXPECT_LE(gamma - last_gamma, 0.05 + 1e-6) << "a row at least every 0.05 % of strain";
      }
      if (shear_rows == 0) first_sigma1 = v[v.size() - 2];
      last_gamma = gamma;
      last_sigma1 = v[v.size() - 2];
      last_fabric = v.back();
      ++shear_rows;
    }
  }
  EXPECT_GE(shear_rows, 20);
  EXPECT_NEAR(last_gamma, 1.0, 0.01);
  // The first shear row is the consolidated specimen; by 1 % the shear has turned both directions
  // toward -x.
  EXPECT_NEAR(first_sigma1, sigma1_c, 1e-4);
  EXPECT_GT(last_sigma1, 5.0);
  EXPECT_GT(last_sigma1, sigma1_c);
  EXPECT_GT(last_fabric, fabric_c);
}

TEST(RegressionDss, SameResultsAtOneAndTwoThreads) {
  // The engine sums forces in an order independent of the thread count, so the whole test,
  // servo included, gives the same history to the last digit.
  const std::string a = process_temp_dir() + "/regression_t1",
                    b = process_temp_dir() + "/regression_t2";
  const std::string args = "run " + kCase + " --scale 0.35 --gamma-max 0.2 --force --quiet ";
  ASSERT_EQ(run(args + "--threads 1 --out " + a), 0);
  ASSERT_EQ(run(args + "--threads 2 --out " + b), 0);
  const std::string ha = test_files::read_text(a + "/history.csv"),
                    hb = test_files::read_text(b + "/history.csv");
  EXPECT_GT(ha.size(), 1000u);
  EXPECT_EQ(ha, hb);
  EXPECT_EQ(summary(a)["threads"], 1);
  EXPECT_EQ(summary(b)["threads"], 2);
}

}  // namespace
