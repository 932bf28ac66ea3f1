// `dssdem sweep --seeds`: each case once per seed in its own folder, the statistics table from
// the runs' own summaries; a sweep interrupted (SIGTERM) goes on when run again, to the same bits
// as one left alone, without running again what had ended.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "../reliability/process.hpp"
#include "../support/process_temp_dir.hpp"
#include "study/sweep_ledger.hpp"

namespace {

using namespace reliability;

const std::string kCase = std::string(DSSDEM_SOURCE_DIR) + "/tests/reliability/tiny_case.toml";

std::vector<std::string> sweep_args(const fs::path& out) {
  return {"sweep", kCase, "--seeds", "2", "--out", out.string(), "--jobs", "2"};
}

// The cells of one column of a CSV table, by row.
std::vector<std::string> column(const std::string& csv, const std::string& name) {
  std::stringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream h(line);
  for (std::string cell; std::getline(h, cell, ',');) header.push_back(cell);
  const std::size_t at = std::find(header.begin(), header.end(), name) - header.begin();
  std::vector<std::string> out;
  while (std::getline(in, line)) {
    std::stringstream r(line);
    std::string cell;
    for (std::size_t k = 0; k <= at && std::getline(r, cell, ','); ++k) {
    }
    out.push_back(cell);
  }
  return out;
}

TEST(SweepSeeds, EachSeedItsOwnSpecimenAndTheStatisticsOfTheirSummaries) {
  const fs::path out = fs::path(process_temp_dir()) / "seeds";
  fs::remove_all(out);
  std::vector<std::string> args = sweep_args(out);
  args.insert(args.end(), {"--stop-after", "consolidate"});
  ASSERT_EQ(run(args, out.string() + ".log"), 0) << slurp(out.string() + ".log");
  const fs::path a = out / "reliability-tiny" / "seed-1", b = out / "reliability-tiny" / "seed-2";
  const nlohmann::json sa = nlohmann::json::parse(slurp(a / "summary.json"));
  const nlohmann::json sb = nlohmann::json::parse(slurp(b / "summary.json"));
  EXPECT_EQ(sa["seed"], 1);
  EXPECT_EQ(sb["seed"], 2);
  EXPECT_NE(sa["e_c"], sb["e_c"]) << "two seeds gave the same specimen";
  // Stopped after consolidation: no shear curve, and the run says how to go on.
  EXPECT_TRUE(sa["peak_stress_ratio"].is_null()) << sa.dump();
  EXPECT_NE(sa["status"].get<std::string>().find("stopped after the consolidate stage"),
            std::string::npos)
      << sa.dump();

  const std::string stats = slurp(out / "sweep-stats.csv");
  const double e1 = sa["e_c"].get<double>(), e2 = sb["e_c"].get<double>();
  EXPECT_EQ(column(stats, "seeds"), std::vector<std::string>{"2"}) << stats;
  EXPECT_DOUBLE_EQ(std::stod(column(stats, "e_c_mean").at(0)), 0.5 * (e1 + e2)) << stats;
  EXPECT_DOUBLE_EQ(std::stod(column(stats, "e_c_sd").at(0)), std::abs(e1 - e2) / std::sqrt(2.0))
      << stats;
  EXPECT_DOUBLE_EQ(std::stod(column(stats, "e_c_min").at(0)), std::min(e1, e2)) << stats;
  EXPECT_EQ(column(slurp(out / "sweep.csv"), "seed"), (std::vector<std::string>{"1", "2"}));

  // The same sweep again: both runs had ended, so nothing runs and the table is the same.
  const std::string table = slurp(out / "sweep.csv");
  const fs::path again = out.string() + ".again.log";
  ASSERT_EQ(run(args, again), 0) << slurp(again);
  EXPECT_NE(slurp(again).find("2 runs ended before and are kept, 0 to go on from their "
                              "checkpoints, 0 to start"),
            std::string::npos)
      << slurp(again);
  EXPECT_EQ(slurp(out / "sweep.csv"), table);
}

TEST(SweepSeeds, InterruptedSweepGoesOnToTheSameBits) {
  const fs::path root = fs::path(process_temp_dir());
  const fs::path alone = root / "alone", cut = root / "cut";
  fs::remove_all(alone);
  fs::remove_all(cut);
  ASSERT_EQ(run(sweep_args(alone), root / "alone.log"), 0) << slurp(root / "alone.log");

  const pid_t pid = start(sweep_args(cut), root / "cut.log");
  ASSERT_GT(pid, 0);
  // The first checkpoint of a run is the end of generation: stop the sweep in consolidation.
  const fs::path first = cut / "reliability-tiny" / "seed-1";
  const int code = signal_at_checkpoint(pid, first, 1, SIGTERM);
  if (code == -1) GTEST_SKIP() << "the sweep ended before it could be interrupted";
  EXPECT_EQ(code, 130) << slurp(root / "cut.log");
  EXPECT_NE(slurp(root / "cut.log").find("sweep: interrupted"), std::string::npos)
      << slurp(root / "cut.log");
  EXPECT_TRUE(fs::exists(cut / "sweep.csv"));

  ASSERT_EQ(run(sweep_args(cut), root / "cut-again.log"), 0) << slurp(root / "cut-again.log");
  const std::string again = slurp(root / "cut-again.log");
  EXPECT_NE(again.find("going on with the sweep"), std::string::npos) << again;
  EXPECT_NE(again.find("to go on from their checkpoints"), std::string::npos) << again;
  for (const char* seed : {"seed-1", "seed-2"}) {
    EXPECT_EQ(slurp(cut / "reliability-tiny" / seed / "history.csv"),
              slurp(alone / "reliability-tiny" / seed / "history.csv"))
        << seed << ": the resumed sweep's history differs from the uninterrupted one's";
  }
  EXPECT_EQ(column(slurp(cut / "sweep-stats.csv"), "e_c_mean"),
            column(slurp(alone / "sweep-stats.csv"), "e_c_mean"));
}

// The seed only places balls at random: a case that starts from a balls_file would run the same
// specimen for every seed, so --seeds refuses it, naming the case and the file.
TEST(SweepSeeds, RefusesSeedsOfAGivenSpecimen) {
  const fs::path dir = fs::path(process_temp_dir()) / "seeds-given";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "balls.csv") << "id,x_m,y_m,z_m,radius_m\n1,0,0,0,0.001\n2,0.003,0,0,0.001\n";
  std::string text = slurp(kCase);
  const std::string n_balls = "n_balls = 180\n";
  ASSERT_NE(text.find(n_balls), std::string::npos);
  text.replace(text.find(n_balls), n_balls.size(), "balls_file = \"balls.csv\"\n");
  std::ofstream(dir / "given.toml") << text;
  const fs::path log = dir / "sweep.log";
  EXPECT_NE(
      run({"sweep", (dir / "given.toml").string(), "--seeds", "2", "--out", (dir / "out").string()},
          log),
      0);
  const std::string message = slurp(log);
  EXPECT_NE(message.find("--seeds with a case that starts from a balls_file"), std::string::npos)
      << message;
  EXPECT_NE(message.find("given.toml"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(dir / "out" / "reliability-tiny")) << "nothing may have run";
}

}  // namespace
