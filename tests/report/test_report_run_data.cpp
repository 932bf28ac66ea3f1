// Reading a results folder for the report, and the page's small helpers: only shear rows are
// plotted, a missing summary is a note, a broken folder is an InputError naming the file, labels
// stay unique, and base64 / HTML / gnuplot quoting give the textbook answers.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "dss/sample.hpp"
#include "io/input_error.hpp"
#include "report/fabric.hpp"
#include "report/gnuplot.hpp"
#include "report/html.hpp"
#include "report/run_data.hpp"
#include "run_fixture.hpp"
#include "scratch.hpp"

namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = test_fixture::scratch_path("rundata_" + name);
  fs::remove_all(d);
  return d;
}

TEST(RunData, ReadsTheShearRowsSummaryCaseAndSnapshots) {
  const fs::path dir = fresh_dir("good");
  test_fixture::write_synthetic_run(dir.string());
  const report::RunData run = report::read_run(dir.string());
  EXPECT_EQ(run.history_rows, 3u + 5u + 400u);  // generate, consolidate, shear
  ASSERT_EQ(run.shear.size(), 400u);
  EXPECT_DOUBLE_EQ(run.shear.front().gamma_pct, 0.0);
  EXPECT_DOUBLE_EQ(run.shear.back().gamma_pct, 10.0);
  EXPECT_NEAR(run.shear.back().tau_xz_kPa, 100.0 * run.shear.back().stress_ratio, 1e-3);
  EXPECT_EQ(run.case_id, "K5e5-F0.2-100-D-M");
  ASSERT_TRUE(run.spec);
  EXPECT_DOUBLE_EQ(run.spec->contact.normal_stiffness_N_per_m, 5.0e5);
  EXPECT_DOUBLE_EQ(run.spec->contact.friction, 0.2);
  EXPECT_DOUBLE_EQ(run.summary_number("e_c").value_or(0), 0.618);
  EXPECT_FALSE(run.summary_number("version"));  // a string, not a number
  ASSERT_EQ(run.force_chains.size(), 2u);
  EXPECT_DOUBLE_EQ(run.force_chains[0].gamma_pct, 0.0);
  EXPECT_DOUBLE_EQ(run.force_chains[1].gamma_pct, 4.0);
  EXPECT_TRUE(run.notes.empty()) << run.notes.front();
}

TEST(RunData, ReadsTheColumnsARunWrites) {
  // A history as dssdem run writes it (dss/sample.hpp's schema): every value the report takes
  // comes back in its column's unit, and a constant-volume run's columns are read too.
  const fs::path dir = fresh_dir("schema");
  fs::create_directories(dir);
  dss::Sample s;
  s.stage = dss::Stage::shear;
  s.step = 7;
  s.gamma = 0.0125;
  s.tau_xz_Pa = 21.5e3;
  s.sigma_zz_Pa = 98.25e3;
  s.stress_ratio = 0.21875;
  s.eps_v = -0.0015;
  s.k_ms = 0.625;
  s.k_wall = 0.75;
  s.delta_u_Pa = 4.5e3;
  s.r_u = 0.045;
  s.cycles = 1.5;
  s.sigma1_angle_rad = std::numbers::pi / 6.0;
  s.fabric_angle_rad = -std::numbers::pi / 4.0;
  {
    std::ofstream f(dir / "history.csv");
    f << dss::history_header() << dss::history_row(s);
    s.stage = dss::Stage::consolidate;
    f << dss::history_row(s);
  }
  const report::RunData run = report::read_run(dir.string());
  EXPECT_EQ(run.history_rows, 2u);
  ASSERT_EQ(run.shear.size(), 1u);
  const report::ShearSample& r = run.shear.front();
  EXPECT_DOUBLE_EQ(r.gamma_pct, 1.25);
  EXPECT_DOUBLE_EQ(r.tau_xz_kPa, 21.5);
  EXPECT_DOUBLE_EQ(r.sigma_zz_kPa, 98.25);
  EXPECT_DOUBLE_EQ(r.stress_ratio, 0.21875);
  EXPECT_DOUBLE_EQ(r.eps_v_pct, -0.15);
  EXPECT_DOUBLE_EQ(r.k_ms, 0.625);
  EXPECT_DOUBLE_EQ(r.k_wall, 0.75);
  EXPECT_DOUBLE_EQ(r.delta_u_kPa, 4.5);
  EXPECT_DOUBLE_EQ(r.r_u, 0.045);
  EXPECT_DOUBLE_EQ(r.cycles, 1.5);
  EXPECT_TRUE(run.has_principal_angles);
  EXPECT_NEAR(r.sigma1_angle_deg, 30.0, 1e-4) << "written in degrees, 6 digits";
  EXPECT_NEAR(r.fabric_angle_deg, -45.0, 1e-4);
  EXPECT_EQ(run.shear_mode, dss::ShearMode::drained) << "no summary, no case.toml: the default";
}

TEST(RunData, AHistoryWithoutTheDirectionColumnsStillReads) {
  // As written before sigma1_angle_deg and fabric_angle_deg were added: the rest reads as ever,
  // the directions are NaN and the run is marked as having none.
  const fs::path dir = fresh_dir("no_angles");
  test_fixture::SyntheticRun old;
  old.angle_columns = false;
  test_fixture::write_synthetic_run(dir.string(), old);
  const report::RunData run = report::read_run(dir.string());
  EXPECT_FALSE(run.has_principal_angles);
  ASSERT_EQ(run.shear.size(), 400u);
  EXPECT_NEAR(run.shear.back().gamma_pct, 10.0, 1e-9);
  EXPECT_TRUE(std::isnan(run.shear.back().sigma1_angle_deg));
  EXPECT_TRUE(std::isnan(run.shear.back().fabric_angle_deg));
}

TEST(RunData, ShearModeIsTyped) {
  const fs::path dir = fresh_dir("mode");
  test_fixture::write_synthetic_run(dir.string());
  std::ofstream(dir / "case.toml", std::ios::app) << "[shear]\nmode = \"constant_volume\"\n";
  fs::remove(dir / "summary.json");
  const report::RunData from_case = report::read_run(dir.string());
  ASSERT_TRUE(from_case.spec);
  EXPECT_EQ(from_case.shear_mode, dss::ShearMode::constant_volume);
  EXPECT_EQ(from_case.spec->consolidation.sigma_zz_Pa, 100.0e3);
  std::ofstream(dir / "summary.json") << R"({"case_id": "X", "shear_mode": "cyclic"})";
  EXPECT_EQ(report::read_run(dir.string()).shear_mode, dss::ShearMode::cyclic)
      << "summary.json's mode wins";
}

TEST(RunData, ACaseFileTheReaderRefusesIsANote) {
  const fs::path dir = fresh_dir("badcase");
  test_fixture::write_synthetic_run(dir.string());
  std::ofstream(dir / "case.toml") << "id = \"A\"\n[contact]\nfriction = -1\n";
  const report::RunData run = report::read_run(dir.string());
  EXPECT_FALSE(run.spec);
  ASSERT_FALSE(run.notes.empty());
  EXPECT_NE(run.notes.front().find("[contact] friction: found -1"), std::string::npos)
      << run.notes.front();
}

TEST(RunData, FixtureChainsRotateAsTheRoseMustShow) {
  // The synthetic strong chains tilt from 90 toward 135 degrees; the rose's principal direction
  // must follow, as the paper's Fig. 9 shows the major principal stress rotating.
  const fs::path dir = fresh_dir("rose");
  test_fixture::write_synthetic_run(dir.string());
  const report::RunData run = report::read_run(dir.string());
  const report::Rose r0 = report::strong_contact_rose(run.force_chains[0].contacts);
  const report::Rose r4 = report::strong_contact_rose(run.force_chains[1].contacts);
  EXPECT_NEAR(r0.principal_deg, 90.0, 2.0);
  EXPECT_GT(r4.principal_deg, r0.principal_deg + 15.0);
  EXPECT_NEAR(r4.principal_deg, test_fixture::synthetic_chain_direction_deg(4.0), 15.0);
}

TEST(RunData, MissingSummaryIsANoteNotAnError) {
  const fs::path dir = fresh_dir("nosummary");
  test_fixture::SyntheticRun spec;
  spec.write_summary = false;
  spec.case_id = "MY-CASE";
  test_fixture::write_synthetic_run(dir.string(), spec);
  const report::RunData run = report::read_run(dir.string());
  EXPECT_FALSE(run.summary);
  EXPECT_EQ(run.case_id, "MY-CASE");  // from case.toml's id
  ASSERT_FALSE(run.notes.empty());
  EXPECT_NE(run.notes.front().find("summary.json"), std::string::npos);
}

void expect_input_error(const std::string& dir, const std::string& part) {
  try {
    report::read_run(dir);
    ADD_FAILURE() << dir << ": accepted";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(RunData, BrokenFoldersAreInputErrorsNamingTheFile) {
  const fs::path dir = fresh_dir("broken");
  expect_input_error(dir.string(), "not a folder");
  fs::create_directories(dir);
  expect_input_error(dir.string(), (dir / "history.csv").string() + ": cannot open");
  std::ofstream(dir / "history.csv") << "stage,step,gamma_pct\nshear,1,0\n";
  expect_input_error(dir.string(), "history.csv:1: missing column \"tau_xz_kPa\"");
  std::ofstream(dir / "history.csv") << "stage,step,time_s,gamma_pct,tau_xz_kPa,sigma_zz_kPa,"
                                        "stress_ratio,eps_v_pct,void_ratio,k_ms,k_wall\n"
                                     << "shear,1,0,0.1,5,100,0.05,0.01,0.6,0.7,0.7\n"
                                     << "shear,2,0,0.2,six,100,0.05,0.01,0.6,0.7,0.7\n";
  expect_input_error(dir.string(), "history.csv:3: column tau_xz_kPa: found \"six\"");
  std::ofstream(dir / "history.csv") << "stage,step,time_s,gamma_pct,tau_xz_kPa,sigma_zz_kPa,"
                                        "stress_ratio,eps_v_pct,void_ratio,k_ms,k_wall\n"
                                     << "shear,1,0,0.1,5,100,0.05,0.01,0.6,0.7\n";
  expect_input_error(dir.string(), "history.csv:2: 10 fields, expected 11");
  std::ofstream(dir / "history.csv") << "stage,step,time_s,gamma_pct,tau_xz_kPa,sigma_zz_kPa,"
                                        "stress_ratio,eps_v_pct,void_ratio,k_ms,k_wall\n";
  std::ofstream(dir / "summary.json") << "{\"case_id\": ";
  expect_input_error(dir.string(), "summary.json: not valid JSON");
}

TEST(RunData, LabelsStayUniqueWhenACaseAppearsTwice) {
  std::vector<report::RunData> runs(3);
  runs[0].case_id = runs[1].case_id = "A";
  runs[2].case_id = "B";
  runs[0].dir = "x/a1";
  runs[1].dir = "x/a2";
  report::assign_labels(runs);
  EXPECT_NE(runs[0].label, runs[1].label);
  EXPECT_NE(runs[0].label.find("x/a1"), std::string::npos);
  EXPECT_EQ(runs[2].label, "B");
}

TEST(RunData, ASeedGroupIsReadInSeedOrder) {
  // As dssdem sweep --seeds leaves it: seed-<S>/ run folders and seed-<S>.out logs beside them.
  const fs::path dir = fresh_dir("seeds");
  for (int seed : {10, 2, 1})
    test_fixture::write_synthetic_run((dir / ("seed-" + std::to_string(seed))).string());
  fs::create_directories(dir / "seed-3");  // not run yet: left out, with a note
  fs::create_directories(dir / "seed-x");  // not a seed's name: ignored
  std::ofstream(dir / "seed-4.out") << "a log, not a run folder\n";
  EXPECT_TRUE(report::is_seed_group(dir.string()));
  EXPECT_FALSE(report::is_seed_group((dir / "seed-1").string())) << "a run, not a group";
  const report::SeedGroup g = report::read_seed_group(dir.string());
  EXPECT_EQ(g.seeds, (std::vector<long long>{1, 2, 10})) << "by number, not by name";
  ASSERT_EQ(g.runs.size(), 3u);
  EXPECT_EQ(fs::path(g.runs[2].dir).filename(), "seed-10");
  EXPECT_EQ(g.runs[0].shear.size(), 400u);
  EXPECT_EQ(g.label, "K5e5-F0.2-100-D-M");
  ASSERT_EQ(g.notes.size(), 1u);
  EXPECT_NE(g.notes.front().find("seed-3"), std::string::npos) << g.notes.front();

  // Runs that do not say their case are labelled by the group's folder, not by "seed-1".
  const fs::path bare = fresh_dir("bare_seeds");
  test_fixture::write_synthetic_run((bare / "seed-1").string());
  fs::remove(bare / "seed-1/case.toml");
  fs::remove(bare / "seed-1/summary.json");
  EXPECT_EQ(report::read_seed_group(bare.string()).label, bare.filename().string());

  fs::create_directories(dir / "empty/seed-1");
  EXPECT_FALSE(report::is_seed_group((dir / "empty").string())) << "no seed folder holds a run";
  EXPECT_FALSE(report::is_seed_group((dir / "missing").string()));
}

TEST(PageHelpers, Base64MatchesRfc4648TestVectors) {
  EXPECT_EQ(report::base64_encode(""), "");
  EXPECT_EQ(report::base64_encode("f"), "Zg==");
  EXPECT_EQ(report::base64_encode("fo"), "Zm8=");
  EXPECT_EQ(report::base64_encode("foo"), "Zm9v");
  EXPECT_EQ(report::base64_encode("foob"), "Zm9vYg==");
  EXPECT_EQ(report::base64_encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(report::base64_encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(report::base64_encode(std::string("\xff\xfe\x00", 3)), "//4A");
}

TEST(PageHelpers, EscapingForHtmlAndGnuplot) {
  EXPECT_EQ(report::html_escape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  EXPECT_EQ(report::gnuplot_quote("K5e5_F0.2 it's"), "'K5e5_F0.2 it''s'");
  EXPECT_EQ(report::gnuplot_quote("two\nlines"), "'twolines'");
}

}  // namespace
