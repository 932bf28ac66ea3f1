// Reading a results folder for the report, and the page's small helpers: only shear rows are
// plotted, a missing summary is a note, a broken folder is an InputError naming the file, labels
// stay unique, and base64 / HTML / gnuplot quoting give the textbook answers.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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
  EXPECT_DOUBLE_EQ(run.stiffness_N_per_m.value_or(0), 5.0e5);
  EXPECT_DOUBLE_EQ(run.friction.value_or(0), 0.2);
  EXPECT_DOUBLE_EQ(run.summary_number("e_c").value_or(0), 0.618);
  EXPECT_FALSE(run.summary_number("version"));  // a string, not a number
  ASSERT_EQ(run.force_chains.size(), 2u);
  EXPECT_DOUBLE_EQ(run.force_chains[0].gamma_pct, 0.0);
  EXPECT_DOUBLE_EQ(run.force_chains[1].gamma_pct, 4.0);
  EXPECT_TRUE(run.notes.empty()) << run.notes.front();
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
