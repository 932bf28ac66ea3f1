// Faults during a run: a run that cannot go on stops with exit code 3 and a message naming the
// cause and a likely fix, keeping its history so far and its last checkpoint; results that
// cannot be written give a clear error (exit 2 before the run starts, 3 during it), never a crash.
#include <gtest/gtest.h>

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "process.hpp"

namespace {

using namespace reliability;

const std::string kCase = std::string(DSSDEM_SOURCE_DIR) + "/tests/reliability/tiny_case.toml";

fs::path work() {
  return fs::path(testing::TempDir()) / "reliability_faults" /
         testing::UnitTest::GetInstance()->current_test_info()->name();
}

// The tiny case with one line replaced.
std::string variant(std::initializer_list<std::pair<std::string, std::string>> edits) {
  std::string text = slurp(kCase);
  for (const auto& [line, replacement] : edits) {
    const auto p = text.find(line);
    EXPECT_NE(p, std::string::npos) << line;
    if (p != std::string::npos) text.replace(p, line.size(), replacement);
  }
  const fs::path path = work() / "case.toml";
  std::ofstream(path) << text;
  return path.string();
}

int history_rows(const fs::path& dir, const std::string& stage) {
  std::stringstream in(slurp(dir / "history.csv"));
  int rows = 0;
  for (std::string line; std::getline(in, line);) rows += line.rfind(stage + ",", 0) == 0;
  return rows;
}

class Faults : public testing::Test {
 protected:
  void SetUp() override {
    fs::remove_all(work());
    fs::create_directories(work());
  }
};

TEST_F(Faults, ServoThatCannotHoldItsTargetStopsTheRun) {
  // Caps nearly fixed (0.001 mm/s) while the specimen is sheared fast and far: its volume
  // changes and sigma_zz leaves the band of +-50 % of the target for good. How far and which way
  // is chaotic in this 180-ball specimen: to 10 % strain it fell to 16 kPa, or stayed within
  // 36 kPa of the target after the balls' memory order changed (F = 0.5; at F = 0.2 it rose to
  // 165 kPa, or stayed within 41 kPa, after a change in the last bits of the contact law). To
  // 20 % it left the band with both orders (at 8 % and at 14 % strain).
  const std::string c =
      variant({{"gamma_max_pct = 0.5",
                "gamma_max_pct = 20.0\nservo_max_speed_mm_per_s = 0.001\nrate_per_s = 25.0"},
               {"friction = 0.2", "friction = 0.5"}});
  const fs::path dir = work() / "out", log = work() / "log";
  ASSERT_EQ(run({"run", c, "--out", dir.string(), "--threads", "1", "--quiet"}, log), 3)
      << slurp(log);
  const std::string out = slurp(log);
  EXPECT_NE(out.find("the servo could not hold sigma_zz"), std::string::npos) << out;
  EXPECT_NE(out.find("try a lower [shear] rate_per_s"), std::string::npos) << out;
  const nlohmann::json s = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(s["status"].get<std::string>().rfind("failed: shear stage", 0), 0u) << s.dump();
  EXPECT_GT(history_rows(dir, "shear"), 40) << "the history up to the failure is kept";
  EXPECT_GE(newest_checkpoint_step(dir), 1) << "the end-of-consolidation checkpoint is kept";
}

TEST_F(Faults, ContactsTooSoftForTheTargetStopTheRun) {
  const std::string c = variant({{"sigma_zz_kPa = 100.0", "sigma_zz_kPa = 100000.0"}});
  const fs::path dir = work() / "out", log = work() / "log";
  ASSERT_EQ(run({"run", c, "--out", dir.string(), "--threads", "1", "--quiet"}, log), 3)
      << slurp(log);
  const std::string out = slurp(log);
  EXPECT_NE(out.find("consolidate stage"), std::string::npos) << out;
  // Two checks can stop this run, and which comes first is chaotic: a contact overlapping by
  // half a radius (a health check at a history row), or the caps closing to two ball diameters
  // (every step). Both say the contacts are too soft; the next test pins the second.
  EXPECT_NE(out.find("too soft"), std::string::npos) << out;
  EXPECT_GT(history_rows(dir, "consolidate"), 10);
  EXPECT_GE(newest_checkpoint_step(dir), 1);
  // Resuming a failed run repeats the failure, to the same step: the runs are deterministic.
  ASSERT_EQ(run({"resume", dir.string(), "--threads", "1", "--quiet"}, log), 3);
  const std::string again = slurp(log).substr(out.size());
  const auto step_of = [](const std::string& text) {
    const auto p = text.find("failed: consolidate stage, step ");
    return p == std::string::npos ? std::string() : text.substr(p, text.find(':', p) - p);
  };
  EXPECT_FALSE(step_of(out).empty());
  EXPECT_EQ(step_of(out), step_of(again));
}

TEST_F(Faults, CapsThatCloseWithoutReachingTheTargetSayWhatToChange) {
  // As above, with history rows (and so health checks) only every 30,000 steps: the caps reach two
  // ball diameters at step 56,500, before the first row at which a contact has overlapped by
  // half a radius (about step 53,000 on).
  const std::string c =
      variant({{"sigma_zz_kPa = 100.0", "sigma_zz_kPa = 100000.0"},
               {"sample_every_steps = 500\n\n[shear]", "sample_every_steps = 30000\n\n[shear]"}});
  const fs::path dir = work() / "out", log = work() / "log";
  ASSERT_EQ(run({"run", c, "--out", dir.string(), "--threads", "1", "--quiet"}, log), 3)
      << slurp(log);
  const std::string out = slurp(log);
  EXPECT_NE(out.find("without reaching 100000 kPa"), std::string::npos) << out;
  EXPECT_NE(out.find("try a higher [contact] stiffness_N_per_m"), std::string::npos) << out;
}

TEST_F(Faults, BallsThatCannotBePlacedAreBadInput) {
  // Placed at their full radius, 134 balls fill 0.349 of the specimen, within the case check's
  // limit, but the centres' room inside the walls jams the random placement first: the run
  // refuses the case as bad input, with the key to change, before any step.
  const std::string c =
      variant({{"n_balls = 180", "n_balls = 134"},
               {"growth_steps = 6000", "growth_steps = 6000\nradius_multiplier = 1.0"}});
  const fs::path dir = work() / "out", log = work() / "log";
  ASSERT_EQ(run({"run", c, "--out", dir.string(), "--threads", "1", "--quiet"}, log), 2)
      << slurp(log);
  const std::string out = slurp(log);
  EXPECT_NE(out.find("dssdem: error: [specimen] n_balls: could place only "), std::string::npos)
      << out;
  EXPECT_NE(out.find("expected fewer balls or a larger [generation] radius_multiplier"),
            std::string::npos)
      << out;
}

TEST_F(Faults, ResultsFolderThatCannotBeMadeIsBadInput) {
  const fs::path file = work() / "a_file";
  std::ofstream(file) << "not a folder\n";
  const fs::path log = work() / "log";
  EXPECT_EQ(run({"run", kCase, "--out", (file / "out").string(), "--threads", "1", "--quiet"}, log),
            2);
  const std::string out = slurp(log);
  EXPECT_NE(out.find("cannot create the results folder"), std::string::npos) << out;
  EXPECT_NE(out.find("choose another --out"), std::string::npos) << out;
}

TEST_F(Faults, FullDiskIsAClearError) {
  // history.csv leads to /dev/full, where every write fails with ENOSPC, as on a full disk.
  const fs::path dir = work() / "out", log = work() / "log";
  fs::create_directories(dir);
  fs::create_symlink("/dev/full", dir / "history.csv");
  EXPECT_EQ(run({"run", kCase, "--out", dir.string(), "--force", "--threads", "1", "--quiet"}, log),
            3);
  const std::string out = slurp(log);
  EXPECT_NE(out.find("cannot write the results"), std::string::npos) << out;
  EXPECT_NE(out.find("history.csv: write failed: No space left on device"), std::string::npos)
      << out;
}

TEST_F(Faults, CheckWritesNothing) {
  const fs::path cwd = work() / "cwd";
  fs::create_directories(cwd);
  const std::string cmd = "cd '" + cwd.string() + "' && '" + DSSDEM_BINARY + "' check '" + kCase +
                          "' > '" + (work() / "log").string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << slurp(work() / "log");
  EXPECT_TRUE(fs::is_empty(cwd));
  EXPECT_NE(slurp(work() / "log").find("is valid"), std::string::npos);
}

TEST_F(Faults, ExistingResultsAreNotOverwrittenWithoutForce) {
  const fs::path dir = work() / "out", log = work() / "log";
  fs::create_directories(dir);
  std::ofstream(dir / "history.csv") << "precious\n";
  EXPECT_EQ(run({"run", kCase, "--out", dir.string(), "--threads", "1", "--quiet"}, log), 2);
  EXPECT_EQ(slurp(dir / "history.csv"), "precious\n");
  EXPECT_NE(slurp(log).find("pass --force"), std::string::npos) << slurp(log);
}

}  // namespace
