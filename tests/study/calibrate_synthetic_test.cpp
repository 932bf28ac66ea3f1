// The honest check of `dssdem calibrate`: synthetic "lab" tests made by dssdem itself with known
// K and F, then calibrations from elsewhere in the box that must find them again.
//
// Two synthetic tests (100 and 200 kPa) come from the small base case synthetic-base.toml at
// --scale 0.35 (429 balls) sheared to 4 %, with K = 200 kN/m and F = 0.3 (its generation at a
// fixed stiffness, so every run starts from the same specimen), read every 0.025 % of strain.
// Then:
//  - F alone, K known: LN_NELDERMEAD, 10 evaluations, from F = 0.45 (range 0.1 - 0.6);
//  - K and F together: a design batch of 6 points, then LN_BOBYQA, 20 evaluations in all, from
//    K = 400 kN/m, F = 0.45 (K on a log scale, 80 - 500 kN/m; above ~540 kN/m the 1e-6 s
//    consolidation step would exceed the critical one).
// Both at the same seed as the synthetic tests, so the misfit is 0 at the truth (to the rounding
// of history.csv, ~1e-10). Tolerances, set before the first run: K within 10 %, F within 0.02.
// The joint fit meets them only with the misfit's small-strain modulus term (docs/CALIBRATION.md,
// "Why a modulus term"): without it, it stopped in the K-F valley at K +10 to +19 %.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>

#include "../support/process_temp_dir.hpp"
#include "../unit/scratch_files.hpp"

namespace {

const std::string kBin = DSSDEM_BINARY;
const std::string kSource = DSSDEM_SOURCE_DIR;
constexpr double kTrueK_N_per_m = 2.0e5;
constexpr double kTrueF = 0.3;

int run(const std::string& args, const std::string& log) {
  return test_files::run_command(kBin + " " + args + " > " + log + " 2>&1");
}

// The base case at one consolidation stress.
std::string case_at(double sigma_kPa, const std::string& id) {
  std::string text = test_files::read_text(kSource + "/tests/study/synthetic-base.toml");
  const std::string from = "sigma_zz_kPa = 100.0";
  text.replace(text.find(from), from.size(), "sigma_zz_kPa = " + std::to_string(sigma_kPa));
  text.replace(text.find("id = \"synthetic\""), 16, "id = \"" + id + "\"");
  return text;
}

TEST(CalibrateSynthetic, RecoversFrictionAloneAndStiffnessWithFriction) {
  const std::string dir = process_temp_dir() + "/calibrate_synthetic";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // The synthetic lab tests, both at once through a local sweep.
  test_files::write_text(dir + "/syn-100.toml", case_at(100.0, "SYN-100"));
  test_files::write_text(dir + "/syn-200.toml", case_at(200.0, "SYN-200"));
  ASSERT_EQ(run("sweep " + dir + "/syn-100.toml " + dir +
                    "/syn-200.toml --scale 0.35 --gamma-max 4 --out " + dir + "/truth",
                dir + "/truth.log"),
            0)
      << test_files::read_text(dir + "/truth.log");
  // Their shear stages as lab files: a reading every 0.025 % of strain, e_c the whole specimen's.
  for (const std::string id : {"SYN-100", "SYN-200"}) {
    ASSERT_EQ(run("lab-from-run " + dir + "/truth/" + id + " --every-pct 0.025 --out " + dir + "/" +
                      id + ".csv",
                  dir + "/lab.log"),
              0)
        << test_files::read_text(dir + "/lab.log");
  }

  // F alone with K known, then K and F together.
  const std::string common = "[calibration]\nbase_case = \"" + kSource +
                             "/tests/study/synthetic-base.toml\"\n"
                             "scale = 0.35\ngamma_max_pct = 4.0\nseeds = [1]\n\n"
                             "[[lab]]\nfile = \"SYN-100.csv\"\n[[lab]]\nfile = \"SYN-200.csv\"\n\n";
  const std::string friction =
      "[[parameter]]\nname = \"F\"\nkeys = [\"contact.friction\"]\nmin = 0.1\nmax = 0.6\nstart = "
      "0.45\n\n";
  const std::string stiffness =
      "[[parameter]]\nname = \"K_N_per_m\"\nkeys = [\"contact.stiffness_N_per_m\"]\n"
      "min = 8.0e4\nmax = 5.0e5\nstart = 4.0e5\nscale = \"log\"\n\n";
  test_files::write_text(dir + "/fit-F.toml",
                         common + friction +
                             "[optimiser]\nalgorithm = \"LN_NELDERMEAD\"\nmax_evaluations = "
                             "10\ninitial_step = 0.25\nx_tolerance = 0.005\n");
  test_files::write_text(dir + "/fit-KF.toml",
                         common + stiffness + friction +
                             "[optimiser]\nalgorithm = \"LN_BOBYQA\"\nmax_evaluations = "
                             "20\ninitial_design_points = 6\nx_tolerance = 0.005\n");
  for (const auto& [name, budget] : {std::pair<std::string, int>{"fit-F", 10}, {"fit-KF", 20}}) {
    const std::string out = dir + "/" + name;
    ASSERT_EQ(run("calibrate " + dir + "/" + name + ".toml --jobs 2 --out " + out, out + ".log"), 0)
        << test_files::read_text(out + ".log");
    const nlohmann::json c =
        nlohmann::json::parse(test_files::read_text(out + "/calibration.json"));
    const double F = c["best_parameters"]["F"].get<double>();
    EXPECT_NEAR(F, kTrueF, 0.02) << name << ": F found " << F << "; log:\n"
                                 << test_files::read_text(out + ".log");
    if (name == "fit-KF") {
      const double K = c["best_parameters"]["K_N_per_m"].get<double>();
      EXPECT_NEAR(K / kTrueK_N_per_m, 1.0, 0.10) << "K found " << K << " N/m; log:\n"
                                                 << test_files::read_text(out + ".log");
    }
    EXPECT_LE(c["evaluations_in_table"].get<int>(), budget);
    EXPECT_TRUE(std::filesystem::exists(out + "/best.toml"));
    EXPECT_TRUE(std::filesystem::exists(out + "/report/report.html"));
    EXPECT_TRUE(std::filesystem::exists(out + "/report/calibration_progress.png"));
    // best.toml is a valid case.
    EXPECT_EQ(run("check " + out + "/best.toml", out + "-check.log"), 0)
        << test_files::read_text(out + "-check.log");
  }

  // A rerun resumes from the table: the optimiser replays the same points and runs nothing.
  const std::string out = dir + "/fit-F";
  const nlohmann::json c = nlohmann::json::parse(test_files::read_text(out + "/calibration.json"));
  const std::string table = test_files::read_text(out + "/evaluations.csv");
  ASSERT_EQ(run("calibrate " + dir + "/fit-F.toml --jobs 2 --out " + out, dir + "/resume.log"), 0)
      << test_files::read_text(dir + "/resume.log");
  const nlohmann::json r = nlohmann::json::parse(test_files::read_text(out + "/calibration.json"));
  EXPECT_EQ(r["evaluations_run_this_time"].get<int>(), 0);
  EXPECT_EQ(r["evaluations_asked_this_time"], c["evaluations_asked_this_time"]);
  EXPECT_EQ(r["best_parameters"], c["best_parameters"]);
  EXPECT_EQ(test_files::read_text(out + "/evaluations.csv"), table);
}

}  // namespace
