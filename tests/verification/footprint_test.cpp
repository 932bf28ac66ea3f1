// The engine's footprint (Simulation::memory_items, `dssdem bench`'s B/ball and step_B): an honest
// count of the arrays it holds, no rebuild scratch kept between builds, capacities near the
// sizes; and a run that reads the list between steps (which brings the near pairs' histories back
// into it) steps on to the same bits as one that does not.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "dem/simulation.hpp"
#include "verification_support.hpp"

namespace {

dem::Simulation column() {
  return verification::falling_column(5, 8, 4, 16.0e-3, dem::Damping{0.3, 0.2, 0.0});
}

std::size_t item_bytes(const std::vector<dem::MemoryItem>& items, const std::string& name) {
  for (const dem::MemoryItem& m : items) {
    if (m.name == name) return m.bytes;
  }
  ADD_FAILURE() << "no footprint item " << name;
  return 0;
}

TEST(Footprint, TotalsAreTheSumsOfTheItems) {
  dem::Simulation sim = column();
  sim.run(300);
  const std::vector<dem::MemoryItem> items = sim.memory_items();
  std::size_t total = 0, per_step = 0;
  for (const dem::MemoryItem& m : items) {
    total += m.bytes;
    if (m.per_step) per_step += m.bytes;
  }
  EXPECT_EQ(sim.memory_bytes(), total);
  EXPECT_EQ(sim.step_memory_bytes(), per_step);
  EXPECT_GT(per_step, 0u);
  EXPECT_LT(per_step, total);
}

TEST(Footprint, ScratchIsLetGoAndCapacitiesStayNearTheSizes) {
  dem::Simulation sim = column();
  sim.run(300);  // rebuilds and sorts of the near pairs on the way
  ASSERT_GT(sim.neighbors().rebuild_count(), 1u);
  const std::size_t pairs = sim.neighbors().partner.size();
  ASSERT_GT(pairs, 0u);
  sim.run(5);
  const std::vector<dem::MemoryItem> items = sim.memory_items();
  EXPECT_GT(item_bytes(items, "near pairs: shear history"), 0u);
  // At most an eighth more than the list's pairs (std::vector's growth would double them).
  EXPECT_LE(item_bytes(items, "near pairs: shear history"),
            sizeof(dem::Vec3) * (pairs + pairs / 8 + 1));
  for (const char* scratch : {"rebuild: previous shear history", "rebuild: previous partner",
                              "rebuild: cell of ball", "rebuild: order", "rebuild: index of tag"}) {
    EXPECT_EQ(item_bytes(items, scratch), 0u) << scratch;
  }
  // Reading the list brings every pair's history back.
  EXPECT_EQ(sim.neighbors().shear_N.size(), pairs);
}

TEST(Footprint, ReadingTheListBetweenStepsChangesNoBit) {
  dem::Simulation quiet = column(), read = column();
  for (int k = 0; k < 60; ++k) {
    quiet.run(5);
    read.run(5);
    ASSERT_EQ(read.neighbors().shear_N.size(), read.neighbors().partner.size());
  }
  EXPECT_EQ(verification::ball_difference(quiet, read), "");
  const dem::NeighborList &a = quiet.neighbors(), &b = read.neighbors();
  ASSERT_EQ(a.shear_N.size(), b.shear_N.size());
  for (std::size_t k = 0; k < a.shear_N.size(); ++k) {
    ASSERT_EQ(verification::vec3_difference("shear history", "pair " + std::to_string(k),
                                            a.shear_N[k], b.shear_N[k]),
              "");
  }
}

}  // namespace
