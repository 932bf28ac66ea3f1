// The pieces of calibrate, each against numbers worked out by hand: the misfit of known curves,
// the evaluations table read back bit for bit, case edits, and the spec's error messages.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "../support/process_temp_dir.hpp"
#include "../unit/scratch_files.hpp"
#include "io/input_error.hpp"
#include "results/case_config.hpp"
#include "study/calibration_spec.hpp"
#include "study/case_variant.hpp"
#include "study/evaluation_table.hpp"
#include "study/misfit.hpp"

namespace {

const std::string kSource = DSSDEM_SOURCE_DIR;
const std::string kBin = DSSDEM_BINARY;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string scratch(const std::string& name) {
  const std::string dir = process_temp_dir() + "/study_pieces";
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

TEST(Misfit, InterpolatesTheRunAtTheLabStrainsAndWeighsEachTerm) {
  // Run: stress ratio 0.1 gamma (gamma in %), eps_v = -0.2 gamma; samples at 0, 1, 2 %.
  std::vector<report::ShearSample> run;
  for (double g : {0.0, 1.0, 2.0}) run.push_back({g, 0.0, 100.0, 0.1 * g, -0.2 * g, kNaN, kNaN});
  results::LabTest lab;
  lab.e_c = 0.60;
  lab.sigma_zz_c_kPa = 100.0;
  lab.points = {
      {0.5, 10.0, 100.0, -0.1},  // ratio 0.10 vs run 0.05 -> -0.05; eps_v equal
      {1.5, 10.0, kNaN, 0.0},    // ratio 10/100 (sigma_c) = 0.10 vs 0.15 -> +0.05; eps_v 0 vs -0.3
      {5.0, 10.0, 100.0, 0.0}};  // beyond the run: left out
  study::MisfitSpec m;           // scales 0.05, 0.5 %, 0.02; weights 1
  const study::RunMisfit r = study::run_misfit(lab, run, 0.64, m);
  EXPECT_EQ(r.stress_ratio_points, 2u);
  EXPECT_EQ(r.eps_v_points, 2u);
  EXPECT_NEAR(r.stress_ratio_rms, 0.05, 1e-12);
  EXPECT_NEAR(r.eps_v_rms_pct, std::sqrt(0.09 / 2.0), 1e-12);
  // J = (0.05/0.05)^2 + (0.2121/0.5)^2 + (0.04/0.02)^2 = 1 + 0.18 + 4
  EXPECT_NEAR(r.value, 1.0 + 0.045 / 0.25 + 4.0, 1e-9);
  m.e_c_weight = 0.0;
  m.eps_v_weight = 2.0;
  EXPECT_NEAR(study::run_misfit(lab, run, 0.64, m).value, 1.0 + 2.0 * 0.18, 1e-9);
  m.gamma_min_pct = 1.0;  // only the 1.5 % reading is left
  EXPECT_EQ(study::run_misfit(lab, run, 0.64, m).stress_ratio_points, 1u);
}

TEST(Misfit, TheModulusTermComparesTheSecantModulusAtTheFirstReading) {
  // Run: stress ratio 2 gamma up to 0.05 %, then flatter; lab: 1.8 gamma at its first reading.
  std::vector<report::ShearSample> run;
  for (double g : {0.0, 0.05, 1.0})
    run.push_back({g, 0.0, 100.0, g <= 0.05 ? 2.0 * g : 0.1, 0.0, kNaN, kNaN});
  results::LabTest lab;
  lab.e_c = 0.60;
  lab.sigma_zz_c_kPa = 100.0;
  lab.points = {
      {0.0, 0.0, 100.0, 0.0},     // zero strain: not the first reading
      {1.0, 10.0, 100.0, 0.0},    // ratio 0.1, equal to the run's
      {0.025, 4.5, 100.0, 0.0}};  // the first reading (out of order): 0.045 vs the run's 0.05
  study::MisfitSpec m;
  m.e_c_weight = 0.0;
  const study::RunMisfit r = study::run_misfit(lab, run, 0.60, m);
  EXPECT_DOUBLE_EQ(r.modulus_gamma_pct, 0.025);
  EXPECT_NEAR(r.modulus_rel_error, 0.05 / 0.045 - 1.0, 1e-12);
  // J = (RMS_R / 0.05)^2 + (E_G / 0.2)^2, RMS_R over the readings at 0, 0.025 and 1 %.
  const double rms = std::sqrt((0.005 * 0.005) / 3.0);
  EXPECT_NEAR(r.value, std::pow(rms / 0.05, 2) + std::pow((0.05 / 0.045 - 1.0) / 0.2, 2), 1e-9);
  m.modulus_weight = 0.0;
  EXPECT_NEAR(study::run_misfit(lab, run, 0.60, m).value, std::pow(rms / 0.05, 2), 1e-12);
  // A first reading beyond modulus_gamma_max_pct (0.05 % by default) stands for no initial slope.
  m.modulus_weight = 1.0;
  lab.points[2].gamma_pct = 0.2;
  lab.points[2].tau_xz_kPa = 10.0;
  const study::RunMisfit far = study::run_misfit(lab, run, 0.60, m);
  EXPECT_EQ(far.modulus_gamma_pct, 0.0);
  EXPECT_EQ(far.modulus_rel_error, 0.0);
}

TEST(Misfit, ALabTestWithoutReadingsCountsOnlyItsVoidRatio) {
  std::vector<report::ShearSample> run = {{0.0, 0.0, 100.0, 0.0, 0.0, kNaN, kNaN}};
  results::LabTest lab;
  lab.e_c = 0.6;
  const study::RunMisfit r = study::run_misfit(lab, run, 0.61, {});
  EXPECT_EQ(r.stress_ratio_points, 0u);
  EXPECT_NEAR(r.value, 0.25, 1e-12);  // (0.01 / 0.02)^2
}

TEST(EvaluationTable, ReadsBackEveryValueBitForBit) {
  const std::string path = scratch("table.csv");
  std::filesystem::remove(path);
  const study::EvaluationTable t(path, {"K_N_per_m", "F"}, {"LAB-1"});
  study::EvaluationRecord a{1,
                            "design",
                            "ok",
                            0.1 + 0.2,
                            {1.0 / 3.0, std::exp(1.0) * 1e5},
                            {1e-17, 0.1, 0.2, 0.7, -0.03125},
                            12.5,
                            "evaluations/e0001"};
  study::EvaluationRecord b{2,    "LN_BOBYQA",        "failed",
                            kNaN, {0.25, 7e5},        {kNaN, kNaN, kNaN, kNaN, kNaN},
                            3.0,  "evaluations/e0002"};
  t.append(a);
  t.append(b);
  const auto rows = t.load();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].misfit, a.misfit);
  EXPECT_EQ(rows[0].x, a.x);
  EXPECT_EQ(rows[0].lab_terms, a.lab_terms);
  EXPECT_EQ(rows[0].dir, a.dir);
  EXPECT_TRUE(std::isnan(rows[1].misfit));
  EXPECT_EQ(rows[1].status, "failed");
  EXPECT_EQ(study::point_key(rows[1].x), study::point_key(b.x));
  // Another spec's table is refused, not mixed in.
  const study::EvaluationTable other(path, {"K_N_per_m"}, {"LAB-1"});
  EXPECT_THROW(other.load(), io::InputError);
}

TEST(CaseVariant, SetsKeysAndTheResultIsAValidCase) {
  const std::string base = test_files::read_text(kSource + "/tests/study/synthetic-base.toml");
  const std::string text = study::edit_case(base, "base.toml",
                                            {{"contact.friction", 0.123},
                                             {"walls.stiffness_N_per_m", 7.5e5},
                                             {"id", std::string("X-1")},
                                             {"specimen.seed", std::int64_t{7}},
                                             {"measurement.sphere_radius_mm", 2.5}});
  const std::string path = scratch("variant.toml");
  test_files::write_text(path, text);
  const dss::CaseSpec c = results::read_case(path);
  EXPECT_EQ(c.id, "X-1");
  EXPECT_EQ(c.contact.friction, 0.123);
  EXPECT_EQ(c.walls.normal_stiffness_N_per_m, 7.5e5);
  EXPECT_EQ(c.walls.shear_stiffness_N_per_m, 7.5e5) << "shear follows normal when not given";
  EXPECT_EQ(c.contact.normal_stiffness_N_per_m, 2.0e5) << "untouched keys keep their values";
  EXPECT_EQ(c.specimen.seed, 7u);
  EXPECT_EQ(c.measurement.sphere_radius_m, 2.5e-3) << "a section the base lacks is added";
}

int run(const std::string& args, std::string& output) {
  const std::string log = scratch("cli.log");
  const int status = std::system((kBin + " " + args + " > " + log + " 2>&1").c_str());
  output = test_files::read_text(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string spec_with(const std::string& parameter, const std::string& extra = "") {
  return "[calibration]\nbase_case = \"" + kSource +
         "/tests/study/synthetic-base.toml\"\nscale = 0.35\n"
         "[[lab]]\nfile = \"" +
         kSource +
         "/cases/lab/GLS-2mm-100-D-M.csv\"\n"
         "[[parameter]]\n" +
         parameter + extra;
}

TEST(CalibrateSpec, BadInputIsRefusedWithFileLineAndKey) {
  std::string out;
  const std::string spec = scratch("bad.toml");
  test_files::write_text(spec, spec_with("keys = \"contact.friction\"\nmin = 0.5\nmax = 0.2\n"));
  EXPECT_EQ(run("calibrate " + spec + " --out " + scratch("bad-out"), out), 2);
  EXPECT_NE(
      out.find("bad.toml:9: [parameter[0]] max: found 0.2, expected a number above min = 0.5"),
      std::string::npos)
      << out;

  test_files::write_text(spec, spec_with("keys = \"contact.frictoin\"\nmin = 0.1\nmax = 0.3\n"));
  EXPECT_EQ(run("calibrate " + spec + " --out " + scratch("bad-out"), out), 2);
  EXPECT_NE(out.find("frictoin"), std::string::npos) << out;
  EXPECT_NE(out.find("is refused"), std::string::npos) << out;

  test_files::write_text(spec,
                         spec_with("keys = \"consolidation.sigma_zz_kPa\"\nmin = 50\nmax = 100\n"));
  EXPECT_EQ(run("calibrate " + spec + " --out " + scratch("bad-out"), out), 2);
  EXPECT_NE(out.find("calibrate sets itself"), std::string::npos) << out;

  // A stiffness bound at which the case's time step is above the critical one.
  test_files::write_text(
      spec, spec_with("keys = [\"contact.stiffness_N_per_m\", \"walls.stiffness_N_per_m\"]\nmin = "
                      "1e5\nmax = 1e8\nscale = \"log\"\n"));
  EXPECT_EQ(run("calibrate " + spec + " --out " + scratch("bad-out"), out), 2);
  EXPECT_NE(out.find("with contact.stiffness_N_per_m = "), std::string::npos) << out;
  EXPECT_NE(out.find("critical time step"), std::string::npos) << out;

  test_files::write_text(spec, spec_with("keys = \"contact.friction\"\nmin = 0.1\nmax = 0.3\n",
                                         "[optimiser]\nalgorithm = \"LN_PRAXIS\"\n"));
  EXPECT_EQ(run("calibrate " + spec + " --out " + scratch("bad-out"), out), 2);
  EXPECT_NE(out.find("LN_BOBYQA"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(scratch("bad-out"))) << "nothing is written for bad input";
}

TEST(CalibrateSpec, AGivenSpecimenIsNamedFromAnywhereAndNotScaled) {
  // The runs' cases are written into the calibration's folder: a base case's balls_file (relative
  // to the base case) is named there by its absolute path.
  const std::string base = kSource + "/tests/reliability/tiny_given_case.toml";
  const std::string text = "[calibration]\nbase_case = \"" + base + "\"\n[[lab]]\nfile = \"" +
                           kSource +
                           "/cases/lab/GLS-2mm-100-D-M.csv\"\n[[parameter]]\n"
                           "keys = \"contact.friction\"\nmin = 0.1\nmax = 0.3\n";
  const std::string spec_file = scratch("given.toml");
  test_files::write_text(spec_file, text);
  const study::CalibrationSpec spec = study::read_calibration_spec(spec_file);
  const std::string balls =
      std::filesystem::path(kSource + "/tests/reliability/tiny_given_balls.csv")
          .lexically_normal()
          .string();
  EXPECT_NE(spec.base_case_text.find("balls_file = '" + balls + "'"), std::string::npos)
      << spec.base_case_text;
  const dss::CaseSpec elsewhere =
      results::read_case_text(spec.base_case_text, scratch("elsewhere/case.toml"));
  EXPECT_EQ(elsewhere.specimen.n_balls, 180);

  test_files::write_text(spec_file,
                         "[calibration]\nscale = 0.5\n" + text.substr(text.find('\n') + 1));
  try {
    study::read_calibration_spec(spec_file);
    FAIL() << "a scale of a given specimen was not refused";
  } catch (const io::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("given.toml:2: [calibration] scale: found 0.5"), std::string::npos) << what;
    EXPECT_NE(what.find("cannot be scaled"), std::string::npos) << what;
  }
}

// The whole verb on the reliability tests' 180-ball case, small enough to run under the
// sanitizers (where CalibrateSynthetic, 30 runs of 429 balls, is left out): a lab file from a run,
// a design batch, the optimiser, the outputs, and a rerun that runs nothing.
TEST(CalibrateRun, DesignThenOptimiserThenAResumeThatRunsNothing) {
  const std::string dir = scratch("smoke");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string base = kSource + "/tests/reliability/tiny_case.toml";
  std::string out;
  ASSERT_EQ(run("run " + base + " --threads 1 --quiet --out " + dir + "/truth", out), 0) << out;
  ASSERT_EQ(run("lab-from-run " + dir + "/truth --every-pct 0.025 --out " + dir + "/lab.csv", out),
            0)
      << out;
  test_files::write_text(dir + "/spec.toml",
                         "[calibration]\nbase_case = \"" + base +
                             "\"\n[[lab]]\nfile = \"lab.csv\"\n"
                             "[[parameter]]\nname = \"F\"\nkeys = \"contact.friction\"\nmin = "
                             "0.1\nmax = 0.4\nstart = 0.3\n"
                             "[optimiser]\nalgorithm = \"LN_NELDERMEAD\"\nmax_evaluations = "
                             "4\ninitial_design_points = 2\n");
  ASSERT_EQ(run("calibrate " + dir + "/spec.toml --jobs 2 --out " + dir + "/fit", out), 0) << out;
  const std::string table = test_files::read_text(dir + "/fit/evaluations.csv");
  std::size_t rows = 0, ok = 0;
  std::istringstream lines(table);
  for (std::string line; std::getline(lines, line);) {
    ++rows;
    ok += line.find(",ok,") != std::string::npos;
  }
  // The optimiser may ask again for a point of the design: that one is answered from the table.
  EXPECT_GE(rows, 4u) << "a header and at least 3 evaluations:\n" << table;
  EXPECT_EQ(ok, rows - 1) << table;
  EXPECT_NE(table.find(",design,ok,"), std::string::npos) << table;
  EXPECT_NE(table.find(",LN_NELDERMEAD,ok,"), std::string::npos) << table;
  EXPECT_NE(table.find("_modulus_rel_error,"), std::string::npos) << table;
  for (const char* file : {"/fit/best.toml", "/fit/calibration.json", "/fit/report/report.html"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + file)) << file;
  }
  ASSERT_EQ(run("calibrate " + dir + "/spec.toml --jobs 2 --out " + dir + "/fit", out), 0) << out;
  EXPECT_EQ(test_files::read_text(dir + "/fit/evaluations.csv"), table) << "a rerun adds nothing";
}

}  // namespace
