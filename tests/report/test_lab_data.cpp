// The lab-data reader (docs/LAB-DATA.md): what it accepts, that cases/lab/ holds the paper's
// Table 1, and that each defect is reported with the file, line, column or key and what was
// expected.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/input_error.hpp"
#include "report/paper_tables.hpp"
#include "results/lab_data.hpp"
#include "scratch.hpp"

namespace {

namespace fs = std::filesystem;

std::string write_temp(const std::string& name, const std::string& text) {
  const fs::path p = test_fixture::scratch_path("lab_" + name + ".csv");
  std::ofstream(p) << text;
  return p.string();
}

const std::string kHeader = "# test_id = T-1\n# e_c = 0.6\n# sigma_zz_c_kPa = 100.7\n";

TEST(LabData, ReadsHeaderRowsAndUnmeasuredFields) {
  const std::string path =
      write_temp("good",
                 "# a free comment = with an equals sign, but no key before it\n" + kHeader +
                     "# source = made up for this test\n"
                     "tau_xz_kPa,gamma_pct,sigma_zz_kPa,eps_v_pct\n"  // any column order
                     "0,0,100.7,0\n"
                     "# a comment between rows\n"
                     "30.5, 1.0 ,,0.2\n"
                     "45,2.5,101,\n");
  const results::LabTest t = results::read_lab_test(path);
  EXPECT_EQ(t.test_id, "T-1");
  EXPECT_DOUBLE_EQ(t.e_c, 0.6);
  EXPECT_DOUBLE_EQ(t.sigma_zz_c_kPa, 100.7);
  EXPECT_EQ(t.source, "made up for this test");
  ASSERT_EQ(t.points.size(), 3u);
  EXPECT_DOUBLE_EQ(t.points[1].gamma_pct, 1.0);
  EXPECT_DOUBLE_EQ(t.points[1].tau_xz_kPa, 30.5);
  EXPECT_TRUE(std::isnan(t.points[1].sigma_zz_kPa));
  EXPECT_DOUBLE_EQ(t.points[1].eps_v_pct, 0.2);
  EXPECT_TRUE(std::isnan(t.points[2].eps_v_pct));
  // Stress ratio: the consolidation stress stands in where sigma_zz was not measured.
  EXPECT_DOUBLE_EQ(t.stress_ratio(t.points[1]), 30.5 / 100.7);
  EXPECT_DOUBLE_EQ(t.stress_ratio(t.points[2]), 45.0 / 101.0);
}

TEST(LabData, AcceptsAFileWithNoRows) {
  const results::LabTest t = results::read_lab_test(
      write_temp("empty", kHeader + "gamma_pct,tau_xz_kPa,sigma_zz_kPa,eps_v_pct\n"));
  EXPECT_EQ(t.test_id, "T-1");
  EXPECT_TRUE(t.points.empty());
}

TEST(LabData, CasesLabHoldsThePapersTable1) {
  // One file per Table 1 test, with its e_c and sigma'_zzc; the paper tabulates no curve points.
  for (const report::PaperLabTest& p : report::kPaperTable1) {
    const std::string path =
        std::string(DSSDEM_SOURCE_DIR) + "/cases/lab/" + std::string(p.id) + ".csv";
    const results::LabTest t = results::read_lab_test(path);
    EXPECT_EQ(t.test_id, p.id);
    EXPECT_DOUBLE_EQ(t.e_c, p.e_c) << path;
    EXPECT_DOUBLE_EQ(t.sigma_zz_c_kPa, p.sigma_zz_c_kPa) << path;
    EXPECT_TRUE(t.points.empty()) << path;
    EXPECT_FALSE(t.source.empty()) << path << ": a lab file says where its numbers come from";
  }
}

struct BadCase {
  const char* name;
  std::string text;
  std::vector<std::string> message_parts;
};

TEST(LabData, EachDefectNamesFileLineAndWhatWasExpected) {
  const std::string cols = "gamma_pct,tau_xz_kPa,sigma_zz_kPa,eps_v_pct\n";
  const std::vector<BadCase> cases = {
      {"no_id",
       "# e_c = 0.6\n# sigma_zz_c_kPa = 100\n" + cols,
       {"missing header line \"# test_id = ...\""}},
      {"bad_ec",
       "# test_id = X\n# e_c = abc\n# sigma_zz_c_kPa = 100\n" + cols,
       {":2: header key e_c: found \"abc\", expected a number > 0"}},
      {"negative_sigma",
       "# test_id = X\n# e_c = 0.6\n# sigma_zz_c_kPa = -5\n" + cols,
       {":3: header key sigma_zz_c_kPa", "expected a number > 0 (kPa)"}},
      {"typo_key",
       "# test_id = X\n# e_c = 0.6\n# sigma_zzc_kPa = 100\n" + cols,
       {":3: unknown header key \"sigma_zzc_kPa\" (did you mean \"sigma_zz_c_kPa\"?)"}},
      {"twice",
       kHeader + "# e_c = 0.7\n" + cols,
       {":4: header key e_c given twice (first on line 2)"}},
      {"typo_column",
       kHeader + "gama_pct,tau_xz_kPa,sigma_zz_kPa,eps_v_pct\n",
       {":4: column 1: unknown name \"gama_pct\" (did you mean \"gamma_pct\"?)"}},
      {"missing_column",
       kHeader + "gamma_pct,tau_xz_kPa,sigma_zz_kPa\n",
       {":4: missing column \"eps_v_pct\""}},
      {"double_column",
       kHeader + "gamma_pct,gamma_pct,tau_xz_kPa,sigma_zz_kPa,eps_v_pct\n",
       {":4: column 2: \"gamma_pct\" appears twice"}},
      {"bad_number",
       kHeader + cols + "0,0,100,0\n0.5,abc,100,0.1\n",
       {":6: column 2 (tau_xz_kPa): found \"abc\", expected a finite number"}},
      {"empty_gamma",
       kHeader + cols + ",10,100,0\n",
       {":5: column 1 (gamma_pct): found \"\"", "finite number"}},
      {"nan_strain",
       kHeader + cols + "1,10,100,nan\n",
       {":5: column 4 (eps_v_pct): found \"nan\"", "or an empty field (not measured)"}},
      {"short_row", kHeader + cols + "1,10,100\n", {":5: 3 fields, expected 4"}},
      {"no_columns", kHeader, {"no column header", "gamma_pct,tau_xz_kPa,sigma_zz_kPa,eps_v_pct"}},
  };
  for (const BadCase& c : cases) {
    const std::string path = write_temp(c.name, c.text);
    try {
      results::read_lab_test(path);
      ADD_FAILURE() << c.name << ": accepted";
    } catch (const io::InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path, 0), 0u) << c.name << ": the message starts with the file: " << msg;
      for (const std::string& part : c.message_parts) {
        EXPECT_NE(msg.find(part), std::string::npos)
            << c.name << ": \"" << part << "\" not in: " << msg;
      }
    }
  }
}

TEST(LabData, MissingFileIsAnInputError) {
  EXPECT_THROW(results::read_lab_test("/nonexistent/dssdem/lab.csv"), io::InputError);
}

}  // namespace
