// The MPI path: `mpirun -np 2 dssdem sweep` spreads two tiny cases over two ranks and gathers them
// on rank 0, and `mpirun -np 2 dssdem calibrate` evaluates a batch over both. Skipped, saying why,
// only when mpirun is not installed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../support/process_temp_dir.hpp"
#include "../unit/scratch_files.hpp"

namespace {

const std::string kBin = DSSDEM_BINARY;
const std::string kSource = DSSDEM_SOURCE_DIR;
const std::string kMpirun = DSSDEM_MPIRUN;

int shell(const std::string& command, const std::string& log) {
  return test_files::run_command(command + " > " + log + " 2>&1");
}

// OpenMPI refuses root without these; --oversubscribe lets 2 ranks share fewer cores.
// Under the sanitizers (make test-sanitize), the ranks run without LeakSanitizer: Open MPI leaves
// thousands of its own allocations at MPI_Finalize, mostly in plugins it has unloaded, which no
// suppression can name. The ranks are still checked for every memory error, and the same sweep
// and calibrate code is leak-checked in the tests that run it without mpirun. (A later option
// wins, and the variable is ignored by a build without the sanitizers.)
std::string mpirun(int ranks) {
  return "ASAN_OPTIONS=\"$ASAN_OPTIONS:detect_leaks=0\" "
         "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " +
         kMpirun + " -np " + std::to_string(ranks) + " --oversubscribe ";
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string c;
    while (std::getline(s, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

std::string tiny_case(const std::string& id, double sigma_kPa) {
  std::string text = test_files::read_text(kSource + "/tests/study/synthetic-base.toml");
  text.replace(text.find("id = \"synthetic\""), 16, "id = \"" + id + "\"");
  const std::string from = "sigma_zz_kPa = 100.0";
  text.replace(text.find(from), from.size(), "sigma_zz_kPa = " + std::to_string(sigma_kPa));
  return text;
}

class MpiPath : public testing::Test {
 protected:
  void SetUp() override {
    if (kMpirun.empty() || !std::filesystem::exists(kMpirun)) {
      GTEST_SKIP() << "mpirun not found when the build was configured: the MPI path is not tested "
                      "(tools/bootstrap installs openmpi-bin)";
    }
    ASSERT_TRUE(DSSDEM_BUILT_WITH_MPI) << "mpirun is installed but dssdem was built without MPI "
                                          "(install libopenmpi-dev and reconfigure)";
  }
};

TEST_F(MpiPath, SweepSpreadsCasesOverTwoRanksAndGathersThemOnRankZero) {
  const std::string dir = process_temp_dir() + "/mpi_sweep";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  test_files::write_text(dir + "/A.toml", tiny_case("TINY-A", 100.0));
  test_files::write_text(dir + "/B.toml", tiny_case("TINY-B", 150.0));
  const std::string args = " --scale 0.3 --gamma-max 0.2 ";
  ASSERT_EQ(shell(mpirun(2) + kBin + " sweep " + dir + "/A.toml " + dir + "/B.toml" + args +
                      "--jobs 1 --out " + dir + "/mpi",
                  dir + "/mpi.log"),
            0)
      << test_files::read_text(dir + "/mpi.log");
  const auto rows = read_csv(dir + "/mpi/sweep.csv");
  ASSERT_EQ(rows.size(), 3u) << test_files::read_text(dir + "/mpi/sweep.csv");
  const auto& h = rows[0];
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
  };
  ASSERT_LT(col("rank"), h.size());
  ASSERT_LT(col("exit_code"), h.size());
  std::set<std::string> ranks;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r][col("exit_code")], "0") << rows[r][col("case_id")];
    ranks.insert(rows[r][col("rank")]);
  }
  EXPECT_EQ(ranks, (std::set<std::string>{"0", "1"})) << "one case on each rank";

  // A case run by rank 1 gives, on rank 0, the same history as a plain local run of it.
  ASSERT_EQ(shell(kBin + " run " + dir + "/B.toml" + args + "--threads 1 --quiet --out " + dir +
                      "/local-B",
                  dir + "/local.log"),
            0)
      << test_files::read_text(dir + "/local.log");
  const std::string local = test_files::read_text(dir + "/local-B/history.csv");
  EXPECT_GT(local.size(), 500u);
  EXPECT_EQ(test_files::read_text(dir + "/mpi/TINY-B/history.csv"), local);
}

TEST_F(MpiPath, CalibrateEvaluatesABatchOverTwoRanks) {
  const std::string dir = process_temp_dir() + "/mpi_calibrate";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  test_files::write_text(dir + "/base.toml", tiny_case("TINY", 100.0));
  const std::string args = " --scale 0.3 --gamma-max 0.2 ";
  ASSERT_EQ(shell(kBin + " run " + dir + "/base.toml" + args + "--threads 1 --quiet --out " + dir +
                      "/truth",
                  dir + "/truth.log"),
            0)
      << test_files::read_text(dir + "/truth.log");
  // A lab test with no readings: only its e_c counts, here the truth run's own.
  const nlohmann::json s =
      nlohmann::json::parse(test_files::read_text(dir + "/truth/summary.json"));
  std::ostringstream lab;
  lab.precision(17);
  lab << "# test_id = TINY-LAB\n# e_c = " << s["e_c_global"].get<double>()
      << "\n# sigma_zz_c_kPa = 100\ngamma_pct,tau_xz_kPa,sigma_zz_kPa,eps_v_pct\n";
  test_files::write_text(dir + "/lab.csv", lab.str());
  test_files::write_text(
      dir + "/spec.toml",
      "[calibration]\nbase_case = \"base.toml\"\nscale = 0.3\ngamma_max_pct = 0.2\n"
      "[[lab]]\nfile = \"lab.csv\"\n"
      "[[parameter]]\nkeys = \"contact.friction\"\nmin = 0.1\nmax = 0.5\nstart = 0.3\n"
      "[optimiser]\nmax_evaluations = 2\ninitial_design_points = 2\n");
  ASSERT_EQ(
      shell(mpirun(2) + kBin + " calibrate " + dir + "/spec.toml --jobs 1 --out " + dir + "/fit",
            dir + "/fit.log"),
      0)
      << test_files::read_text(dir + "/fit.log");
  const auto rows = read_csv(dir + "/fit/evaluations.csv");
  ASSERT_EQ(rows.size(), 3u) << test_files::read_text(dir + "/fit/evaluations.csv");
  // Columns: evaluation, phase, status, misfit, contact.friction, ...
  bool found_truth = false;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r][2], "ok");
    if (rows[r][4] == "0.3") {
      found_truth = true;
      EXPECT_EQ(std::stod(rows[r][3]), 0.0) << "the start is the truth run's own case";
    } else {
      EXPECT_GT(std::stod(rows[r][3]), 0.0);
    }
  }
  EXPECT_TRUE(found_truth);
  const std::string log = test_files::read_text(dir + "/fit.log");
  EXPECT_NE(log.find("over 2 MPI ranks"), std::string::npos) << log;
}

}  // namespace
