// The pieces of `dssdem sweep --seeds`: the seed list, the statistics over seeds, and the ledger
// that lets a sweep go on where it stopped.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../support/process_temp_dir.hpp"
#include "io/input_error.hpp"
#include "study/seed_list.hpp"
#include "study/seed_statistics.hpp"
#include "study/sweep_ledger.hpp"
#include "study/sweep_table.hpp"

namespace {

using study::parse_seeds;

TEST(SeedList, CountRangeAndList) {
  EXPECT_EQ(parse_seeds("3"), (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(parse_seeds("4-6"), (std::vector<std::int64_t>{4, 5, 6}));
  EXPECT_EQ(parse_seeds("7-7"), (std::vector<std::int64_t>{7}));
  EXPECT_EQ(parse_seeds("9,0,2"), (std::vector<std::int64_t>{9, 0, 2}));
}

TEST(SeedList, BadTextIsRefusedWithWhatWasExpected) {
  for (const char* bad : {"", "0", "x", "3x", "1,,2", "1,2,1", "6-4", "-3", "2.5", "1-"}) {
    try {
      parse_seeds(bad);
      ADD_FAILURE() << "accepted \"" << bad << "\"";
    } catch (const io::InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("--seeds: found \"" + std::string(bad) + "\""), std::string::npos) << m;
      EXPECT_NE(m.find("expected a count N"), std::string::npos) << m;
    }
  }
}

nlohmann::json run(const std::string& id, int seed, int exit_code, double e_c) {
  return {{"case_id", id}, {"seed", seed},   {"exit_code", exit_code},
          {"e_c", e_c},    {"version", "x"}, {"consolidation_equilibrium_reached", true}};
}

TEST(SeedStatistics, MeanSampleSdAndRangeOverTheCompletedRunsOfEachCase) {
  const std::vector<nlohmann::json> rows = {run("A", 1, 0, 1.0), run("B", 1, 0, 5.0),
                                            run("A", 2, 0, 2.0), run("A", 3, 3, 100.0),
                                            run("A", 4, 0, 3.0), run("A", 5, 0, 4.0)};
  const std::vector<std::string> cols = study::sweep_columns(rows);
  const std::vector<study::CaseStats> s = study::seed_statistics(rows, cols);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].case_id, "A");
  EXPECT_EQ(s[0].runs, 5);
  EXPECT_EQ(s[0].completed, 4);  // the failed run (exit 3) is not a sample
  const auto e_c = std::find_if(s[0].columns.begin(), s[0].columns.end(),
                                [](const study::ColumnStats& c) { return c.column == "e_c"; });
  ASSERT_NE(e_c, s[0].columns.end());
  EXPECT_EQ(e_c->n, 4);
  EXPECT_DOUBLE_EQ(e_c->mean, 2.5);
  EXPECT_DOUBLE_EQ(e_c->sd, std::sqrt(5.0 / 3.0));  // sum of squares 5 over n - 1 = 3
  EXPECT_DOUBLE_EQ(e_c->min, 1.0);
  EXPECT_DOUBLE_EQ(e_c->max, 4.0);
  for (const study::ColumnStats& c : s[0].columns) {
    EXPECT_NE(c.column, "seed");
    EXPECT_NE(c.column, "exit_code");
  }

  const std::string csv = study::seed_statistics_csv(s);
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header, "case_id,seeds,completed,e_c_mean,e_c_sd,e_c_min,e_c_max") << csv;
  // B has one run: no standard deviation.
  EXPECT_NE(csv.find("\nB,1,1,5.0,,5.0,5.0\n"), std::string::npos) << csv;
}

class Ledger : public testing::Test {
 protected:
  std::string dir = process_temp_dir() + "/ledger";
  void SetUp() override {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  study::RunRequest request(const std::string& name, const std::string& text) const {
    study::RunRequest r;
    r.out_dir = dir + "/" + name;
    r.case_text = text;
    r.run_args = {"--seed", "1"};
    return r;
  }
};

TEST_F(Ledger, RemembersStartedAndEndedRunsAcrossReads) {
  {
    study::SweepLedger l(dir);
    EXPECT_FALSE(l.found());
    l.mark_started(request("a", "A"));
    l.mark_started(request("b", "B"));
    l.mark_started(request("c", "C"));
    l.mark_ended(request("a", "A"), {0, 0, 12.5});
    l.mark_ended(request("b", "B"), {130, 0, 3.0});  // interrupted: not an end
    l.mark_ended(request("c", "C"), {3, 1, 4.0});    // the simulation failed: an end
  }
  const study::SweepLedger l(dir);
  EXPECT_TRUE(l.found());
  ASSERT_TRUE(l.ended(request("a", "A")));
  EXPECT_EQ(l.ended(request("a", "A"))->exit_code, 0);
  EXPECT_DOUBLE_EQ(l.ended(request("a", "A"))->wall_seconds, 12.5);
  EXPECT_FALSE(l.started(request("a", "A")));
  EXPECT_FALSE(l.ended(request("b", "B")));
  EXPECT_TRUE(l.started(request("b", "B")));
  ASSERT_TRUE(l.ended(request("c", "C")));
  EXPECT_EQ(l.ended(request("c", "C"))->exit_code, 3);
  EXPECT_EQ(l.ended(request("c", "C"))->rank, 1);
  // A changed case, or changed options, is another run.
  EXPECT_FALSE(l.ended(request("a", "A2")));
  EXPECT_FALSE(l.started(request("a", "A2")));
  study::RunRequest other = request("a", "A");
  other.run_args = {"--seed", "2"};
  EXPECT_FALSE(l.ended(other));
  EXPECT_FALSE(l.started(request("never", "N")));
}

TEST_F(Ledger, AFileThatIsNoLedgerIsRefused) {
  std::ofstream(dir + "/" + study::SweepLedger::kFileName) << "{\"runs\": 3}";
  try {
    study::SweepLedger l(dir);
    FAIL() << "read a file that is no ledger";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a sweep ledger"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
  }
}

}  // namespace
