// A specimen that growth over-fills: 215 balls of 2 mm in the 16 mm x 8 mm cylinder of the
// reliability tests' tiny case (fill 0.56 at the final radius, but the loose layer at the wall
// is a large share at this size) are pressed into the walls beyond 100 kPa by growth alone; the
// servo opens the caps to bring the stress down, and the run says so. 180 balls (the tiny case
// itself) are compressed by the caps and get no such warning.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "../unit/scratch_files.hpp"
#include "dss/dss_run.hpp"
#include "results/case_config.hpp"

namespace {

const std::string kTiny = std::string(DSSDEM_SOURCE_DIR) + "/tests/reliability/tiny_case.toml";

struct Messages : dss::RunObserver {
  std::vector<std::string> seen;
  void on_message(const std::string& m) override { seen.push_back(m); }
  bool said(const std::string& part) const {
    for (const std::string& m : seen) {
      if (m.find(part) != std::string::npos) return true;
    }
    return false;
  }
};

// The tiny case with `n` balls, consolidated.
Messages consolidate(int n, double& height_m) {
  std::string text = test_files::read_text(kTiny);
  const std::string line = "n_balls = 180\n";
  text.replace(text.find(line), line.size(), "n_balls = " + std::to_string(n) + "\n");
  const dss::CaseSpec spec = results::read_case_text(text, "tiny.toml");
  Messages m;
  dss::DssRun run(spec, m);
  run.run_all(dss::Stage::consolidate);
  height_m = run.consolidation_result().height_m;
  return m;
}

TEST(Overfill, CapsThatOpenAboveTheGrownHeightAreReported) {
  double height_m = 0.0;
  const Messages over = consolidate(215, height_m);
  EXPECT_GT(height_m, 0.008) << "the caps opened";
  EXPECT_TRUE(over.said("the specimen is over-filled")) << over.seen.back();
  const Messages normal = consolidate(180, height_m);
  EXPECT_LT(height_m, 0.008) << "the caps compressed the specimen";
  EXPECT_FALSE(normal.said("over-filled"));
}

}  // namespace
