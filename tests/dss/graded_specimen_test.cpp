// A graded specimen ([specimen] gradation_file, or d50_mm with uniformity_coefficient): the three
// forms of the sizes read and written back; the balls placed at their drawn sizes / the radius
// multiplier, largest first, without overlap; grown by one factor to their drawn sizes; the time
// step of the smallest ball; a given specimen with a grading kept at its radii; and a run's
// grading files and summary (gradation.csv, grading.csv, d10_mm ... d60_mm). The grading's math
// is tests/unit/grading_test.cpp; the refusals are in the bad-input corpus
// (tests/bad_input/case/grading_*).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "../unit/scratch_files.hpp"
#include "case_files.hpp"
#include "dss/dss_run.hpp"
#include "dss/feasibility.hpp"
#include "dss/grading.hpp"
#include "dss/scale.hpp"
#include "dss/specimen.hpp"
#include "io/gradation_csv.hpp"
#include "results/case_config.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kReliability = std::string(DSSDEM_SOURCE_DIR) + "/tests/reliability/";
const std::string kCase = kReliability + "tiny_graded_case.toml";

struct Quiet : dss::RunObserver {
  std::vector<std::string> messages;
  std::vector<dss::Sample> samples;
  void on_message(const std::string& m) override { messages.push_back(m); }
  void on_sample(const dss::Sample& s) override { samples.push_back(s); }
};

TEST(GradedSpecimen, ReadsEachFormOfTheSizesAndWritesItBack) {
  const dss::CaseSpec file = results::read_case(kCase);
  ASSERT_EQ(file.specimen.grading.form, dss::SizeForm::gradation_file);
  EXPECT_EQ(file.specimen.grading.file, kReliability + "tiny_graded.csv") << "beside the case";
  ASSERT_EQ(file.specimen.grading.points.size(), 5u);
  EXPECT_DOUBLE_EQ(file.specimen.grading.points.front().size_m, 1.4e-3) << "increasing size";
  EXPECT_EQ(file.specimen.grading.points.front().passing, 0.0);
  EXPECT_EQ(file.specimen.grading.points.back().passing, 1.0);
  EXPECT_EQ(file.specimen.n_balls, 1900) << "n_balls stays the number of balls";
  const std::string written = results::case_to_toml(file);
  EXPECT_NE(written.find("gradation_file = \"" + kReliability + "tiny_graded.csv\"\n"),
            std::string::npos)
      << written;
  EXPECT_EQ(written.find("ball_diameter_mm"), std::string::npos) << written;
  EXPECT_EQ(results::case_to_toml(results::read_case_text(written, kReliability + "w.toml")),
            written);

  const std::string head = "id = \"ln\"\n[contact]\nshear_damping_ratio = 0\n[specimen]\n";
  // (Smaller balls than the default's 2 mm: shorter time steps.)
  const std::string steps =
      "[generation]\ndt_s = 1e-7\n[consolidation]\ndt_s = 2e-7\n[shear]\ndt_s = 2e-7\n";
  const dss::CaseSpec ln = results::read_case(case_files::write_case(
      "ln.toml", head + "d50_mm = 1.0\nuniformity_coefficient = 1.5\n" + steps));
  EXPECT_EQ(ln.specimen.grading.form, dss::SizeForm::log_normal);
  EXPECT_DOUBLE_EQ(ln.specimen.grading.d50_m, 1.0e-3);
  EXPECT_EQ(ln.specimen.grading.uniformity, 1.5);
  const std::string ln_written = results::case_to_toml(ln);
  EXPECT_NE(ln_written.find("d50_mm = 1.0\nuniformity_coefficient = 1.5\n"), std::string::npos);
  EXPECT_EQ(results::case_to_toml(results::read_case_text(ln_written, "ln.toml")), ln_written);
  // The fill fraction counts the grading's mean ball volume by number.
  EXPECT_NEAR(dss::fill_fraction(ln.specimen),
              10000 * dss::mean_ball_volume_m3(ln.specimen) / dss::specimen_volume_m3(ln.specimen),
              1e-15);

  // Without any of the three, one size of 2 mm, as before gradings.
  const dss::CaseSpec one = results::read_case(case_files::write_case("one.toml", head));
  EXPECT_EQ(one.specimen.grading.form, dss::SizeForm::single_size);
  EXPECT_EQ(one.specimen.ball_diameter_m, 0.002);
}

TEST(GradedSpecimen, TheShippedGradedCasesAreValid) {
  // cases/soils/, cases/large/ and examples/graded-sand/: each reads, is graded, fills 0.58 to
  // 0.64 of its specimen, and its specimen holds the grading (the checks read_case makes).
  std::vector<std::string> files = {std::string(DSSDEM_SOURCE_DIR) +
                                    "/examples/graded-sand/case.toml"};
  for (const char* folder : {"/cases/soils", "/cases/large"}) {
    for (const auto& e : fs::directory_iterator(std::string(DSSDEM_SOURCE_DIR) + folder)) {
      if (e.path().extension() == ".toml") files.push_back(e.path().string());
    }
  }
  ASSERT_GE(files.size(), 5u);
  for (const std::string& f : files) {
    const dss::CaseSpec spec = results::read_case(f);
    EXPECT_TRUE(spec.specimen.graded()) << f;
    EXPECT_GT(dss::fill_fraction(spec.specimen), 0.58) << f;
    EXPECT_LE(dss::fill_fraction(spec.specimen), dss::kMaxFillFraction) << f;
    EXPECT_TRUE(results::time_step_warnings(spec).empty()) << f;
    // Every bound a finite step (a warning compares the step with them, so an infinite or NaN
    // bound would let any step through).
    for (const dss::StageTimeStep& t : dss::stage_time_steps(spec)) {
      EXPECT_TRUE(std::isfinite(t.assembly.dt_s) && t.assembly.dt_s > 0.0) << f << " " << t.section;
      EXPECT_TRUE(std::isfinite(t.refusal.dt_s) && t.refusal.dt_s > 0.0) << f << " " << t.section;
    }
  }
}

TEST(GradedSpecimen, HertzBoundsTakeTheOverlapOfASingleSize) {
  // A force pi d^2 sigma on R* = d / 4 overlaps Hertzian balls by the same fraction of R* at every
  // size d, so a graded specimen's ratio is a single size's (it was NaN when taken from the
  // single size's ball_diameter_mm, 0 in a graded case).
  dss::CaseSpec graded = results::read_case(kCase);
  graded.contact.model = dem::ContactModel::hertz_mindlin;
  ASSERT_TRUE(graded.specimen.graded());
  dss::CaseSpec one = graded;
  one.specimen.grading = {};
  one.specimen.ball_diameter_m = 0.002;
  ASSERT_FALSE(one.specimen.graded());
  const double ratio = dss::expected_overlap_ratio(graded);
  ASSERT_TRUE(std::isfinite(ratio) && ratio > 0.0);
  EXPECT_NEAR(ratio, dss::expected_overlap_ratio(one), 1e-12 * ratio);
}

TEST(GradedSpecimen, PlacedAtTheirDrawnSizesLargestFirstWithoutOverlap) {
  const dss::CaseSpec spec = results::read_case(kCase);
  const std::vector<double> drawn = dss::draw_diameters(spec.specimen);
  const dem::Particles p = dss::place_balls(spec);
  ASSERT_EQ(p.size(), drawn.size());
  const double m = dss::radius_multiplier(spec);
  const double R = 0.5 * spec.specimen.diameter_m, Z = 0.5 * spec.specimen.height_m;
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(p.radius_m[i], 0.5 * drawn[i] / m) << "ball " << i;
    const dem::Vec3& x = p.position_m[i];
    EXPECT_LE(std::hypot(x.x, x.y) + p.radius_m[i], R * (1 + 1e-12));
    EXPECT_LE(std::abs(x.z) + p.radius_m[i], Z * (1 + 1e-12));
    for (std::size_t j = 0; j < i; ++j) {
      ASSERT_GE(dem::norm(p.position_m[j] - x), p.radius_m[i] + p.radius_m[j])
          << "balls " << j << " and " << i << " overlap";
    }
  }
}

TEST(GradedSpecimen, GrowsEveryBallByOneFactorToItsDrawnSize) {
  const dss::CaseSpec spec = results::read_case(kCase);
  const std::vector<double> drawn = dss::draw_diameters(spec.specimen);
  Quiet seen;
  dss::DssRun run(spec, seen);
  run.run_all(dss::Stage::generate);
  ASSERT_EQ(run.position().stage, dss::Stage::consolidate);
  const dem::Particles& p = run.simulation().particles();
  ASSERT_EQ(p.size(), drawn.size());
  double solid = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    // Ids are given in the placement's order, the draw's largest first.
    const double d = drawn[static_cast<std::size_t>(p.id[i] - 1)];
    EXPECT_NEAR(2.0 * p.radius_m[i] / d, 1.0, 1e-12) << "ball " << p.id[i];
    solid += 4.0 / 3.0 * M_PI * std::pow(p.radius_m[i], 3);
  }
  // The whole specimen's void ratio counts each ball's own volume.
  ASSERT_FALSE(seen.samples.empty());
  const dss::Sample& s = seen.samples.back();
  const double volume =
      M_PI * 0.25 * spec.specimen.diameter_m * spec.specimen.diameter_m * s.height_m;
  EXPECT_NEAR(s.void_ratio_global, volume / solid - 1.0, 1e-9);
  bool said = false;
  for (const std::string& m : seen.messages) {
    said = said || m.find("placed at their final radii / ") != std::string::npos;
  }
  EXPECT_TRUE(said) << seen.messages.front();
}

TEST(GradedSpecimen, TheSmallestBallSetsTheTimeStep) {
  const dss::CaseSpec graded = results::read_case(kCase);
  dss::CaseSpec one = graded;  // the same case with every ball of the grading's smallest size
  one.specimen.grading = {};
  one.specimen.ball_diameter_m = 1.4e-3;
  const auto a = dss::stage_time_steps(graded), b = dss::stage_time_steps(one);
  ASSERT_EQ(a.size(), b.size());
  // Consolidation and shear (generation's depends on the placement radius, whose multiplier
  // follows the fill fraction).
  for (std::size_t k = 1; k < a.size(); ++k) {
    EXPECT_DOUBLE_EQ(a[k].refusal.dt_s, b[k].refusal.dt_s) << a[k].section;
    EXPECT_DOUBLE_EQ(a[k].single_contact.dt_s, b[k].single_contact.dt_s) << a[k].section;
  }
  EXPECT_DOUBLE_EQ(dss::neighbour_skin_m(graded.specimen), 0.14e-3) << "a tenth of d_min";
}

TEST(GradedSpecimen, ScaleKeepsTheGradingAndFitsTheSphereToTheLargestBall) {
  dss::CaseSpec spec = results::read_case(kCase);
  spec.measurement.sphere_radius_m = 7.5e-3;
  const dss::ScaleNotes notes = dss::scale_case(spec, 0.8);
  EXPECT_EQ(spec.specimen.n_balls, std::llround(1900 * 0.512)) << "balls times S^3";
  EXPECT_EQ(spec.specimen.grading.points.size(), 5u) << "the sizes unchanged";
  EXPECT_DOUBLE_EQ(spec.specimen.grading.points.back().size_m, 2.9e-3);
  // The sphere (6 mm scaled) stays half the largest ball (2.9 mm) inside the 14.4 mm height.
  ASSERT_TRUE(notes.sphere_reduced_from_m.has_value());
  EXPECT_NEAR(spec.measurement.sphere_radius_m, 0.5 * 14.4e-3 - 0.5 * 2.9e-3, 1e-12);
  // Scaled further, the largest grain no longer fits six times into the height: refused.
  dss::CaseSpec small = results::read_case(kCase);
  dss::scale_case(small, 0.5);
  EXPECT_THROW(results::check_case_physics(small, "scaled"), io::InputError);
}

TEST(GradedSpecimen, AGivenSpecimenWithAGradingKeepsItsRadii) {
  test_files::ScratchDir dir("graded-given");
  fs::copy_file(kReliability + "tiny_graded.csv", dir / "g.csv");
  test_files::write_text(dir / "balls.csv",
                         "id,x_m,y_m,z_m,radius_m\n"
                         "1,0.0,0.0,0.0,0.00145\n"
                         "2,0.006,0.0,0.0,0.0007\n"
                         "3,-0.006,0.0,0.004,0.001\n");
  const std::string head =
      "id = \"given-graded\"\n[contact]\nshear_damping_ratio = 0\n[measurement]\n"
      "sphere_radius_mm = 5.0\n[specimen]\ndiameter_mm = 30.0\nheight_mm = 18.0\n"
      "gradation_file = \"g.csv\"\n";
  test_files::write_text(dir / "case.toml", head + "balls_file = \"balls.csv\"\n");
  const dss::CaseSpec spec = results::read_case(dir / "case.toml");
  EXPECT_TRUE(dss::given_at_final_radius(spec.specimen)) << "with a grading, the radii are final";
  EXPECT_DOUBLE_EQ(dss::final_smallest_radius_m(spec.specimen), 0.0007);
  Quiet seen;
  dss::DssRun run(spec, seen);
  run.run_all(dss::Stage::generate);
  EXPECT_EQ(run.simulation().step_count(), 0) << "no growth, no settling";
  const dem::Particles& p = run.simulation().particles();
  std::map<std::int64_t, double> r;
  for (std::size_t i = 0; i < p.size(); ++i) r[p.id[i]] = p.radius_m[i];
  EXPECT_EQ(r.at(1), 0.00145);
  EXPECT_EQ(r.at(2), 0.0007);

  // A radius outside the grading's sizes (0.7 to 1.45 mm) is refused, naming the file's line.
  test_files::write_text(dir / "big.csv", "id,x_m,y_m,z_m,radius_m\n1,0,0,0,0.0015\n");
  test_files::write_text(dir / "big.toml", head + "balls_file = \"big.csv\"\n");
  try {
    results::read_case(dir / "big.toml");
    FAIL() << "a radius above the grading's largest was not refused";
  } catch (const io::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("big.csv:2: column radius_m: found 0.0015"), std::string::npos) << what;
    EXPECT_NE(what.find("the final ones"), std::string::npos) << what;
  }
}

TEST(GradedSpecimen, ARunWritesItsGradingFilesAndSieveSizes) {
  test_files::ScratchDir dir("graded-run");
  const std::string bin = test_files::quoted(DSSDEM_BINARY);
  ASSERT_EQ(test_files::run_command(bin + " run " + test_files::quoted(kCase) + " --out " +
                                    test_files::quoted(dir / "out") +
                                    " --threads 2 --quiet --stop-after consolidate > " +
                                    test_files::quoted(dir / "log") + " 2>&1"),
            0)
      << test_files::read_text(dir / "log");
  // The case's gradation file, byte for byte, named by the folder's case.toml.
  EXPECT_EQ(test_files::read_text(dir / "out/gradation.csv"),
            test_files::read_text(kReliability + "tiny_graded.csv"));
  const dss::CaseSpec here = results::read_case(dir / "out/case.toml");
  EXPECT_EQ(here.specimen.grading.file, dir / "out/gradation.csv");
  const dss::CaseSpec spec = results::read_case(kCase);
  EXPECT_EQ(results::case_to_toml(here).substr(results::case_to_toml(here).find("n_balls")),
            results::case_to_toml(spec).substr(results::case_to_toml(spec).find("n_balls")));

  // The specimen's sieve analysis reads as a gradation file and follows the curve; its D10..D60
  // are the curve's within the draw's bound (grading.hpp: 4 d_max^3 / (n E[d^3]), 0.0075 here).
  const dss::GradingCurve curve = dss::GradingCurve::of(spec.specimen.grading);
  const double bound = dss::sieve_error_bound(curve, spec.specimen.n_balls);
  EXPECT_LT(bound, 0.008);
  const std::vector<io::GradationRow> rows = io::read_gradation_csv(dir / "out/grading.csv");
  ASSERT_GE(rows.size(), 30u);
  for (const io::GradationRow& g : rows) {
    EXPECT_NEAR(g.percent_passing / 100.0, curve.passing(g.size_mm * 1e-3), bound) << g.size_mm;
  }
  const nlohmann::json s = nlohmann::json::parse(test_files::read_text(dir / "out/summary.json"));
  for (const auto& [key, x] : {std::pair{"d10_mm", 0.1}, std::pair{"d30_mm", 0.3},
                               std::pair{"d50_mm", 0.5}, std::pair{"d60_mm", 0.6}}) {
    ASSERT_TRUE(s[key].is_number()) << key;
    EXPECT_NEAR(curve.passing(s[key].get<double>() * 1e-3), x, bound) << key;
  }
}

}  // namespace
