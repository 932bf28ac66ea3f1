// Force-chain output and its statistics: the CSV written from a real Simulation reads back to the
// same contacts, file names carry the strain, and the slab, orientation and rose functions give
// the numbers worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "dem/contacts.hpp"
#include "io/input_error.hpp"
#include "report/fabric.hpp"
#include "results/force_chains.hpp"
#include "scratch.hpp"
#include "sim_fixture.hpp"

namespace {

namespace fs = std::filesystem;

results::ForceChainContact branch(double dx, double dz, double fn, double cy = 0.0) {
  results::ForceChainContact c;
  c.first_m = {0.0, cy, 0.0};
  c.second_m = {dx, cy, dz};
  c.point_m = {0.5 * dx, cy, 0.5 * dz};
  c.fn_N = fn;
  return c;
}

TEST(ForceChains, FileFromASimulationReadsBackContactForContact) {
  const dem::Simulation sim = test_fixture::make_packed_block();
  std::vector<dem::BallContactView> views;
  dem::for_each_ball_contact(sim, [&](const dem::BallContactView& c) { views.push_back(c); });
  ASSERT_FALSE(views.empty());
  const std::string path = test_fixture::scratch_path("chains.csv").string();
  results::write_force_chains(sim, path);
  const std::vector<results::ForceChainContact> rows = results::read_force_chains(path);
  ASSERT_EQ(rows.size(), views.size());
  const dem::Particles& p = sim.particles();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const dem::BallContactView& v = views[k];
    EXPECT_NEAR(rows[k].first_m.x, p.position_m[v.i].x, 1e-10);  // 9 digits of ~3 mm
    EXPECT_NEAR(rows[k].second_m.z, p.position_m[v.j].z, 1e-10);
    // fn = k_n * overlap (the linear law's normal spring), written to 9 significant digits.
    const double fn = v.normal_stiffness_N_per_m * v.overlap_m;
    EXPECT_NEAR(rows[k].fn_N, fn, 1e-8 * fn);
    const double fs = dem::norm(v.force_on_i_N + v.normal * fn);
    EXPECT_NEAR(rows[k].fs_N, fs, 1e-8 * fs + 1e-15);
    // The contact point lies on the line of centres, r - overlap/2 from the first centre.
    EXPECT_NEAR(dem::norm(rows[k].point_m - rows[k].first_m), p.radius_m[v.i] - 0.5 * v.overlap_m,
                1e-10);
  }
  double fs_sum = 0.0;
  for (const results::ForceChainContact& r : rows) fs_sum += r.fs_N;
  EXPECT_GT(fs_sum, 0.0) << "the fixture's sliding contacts load their shear springs";
}

TEST(ForceChains, ASlabFileHoldsTheContactsBetweenTwoBallsInIt) {
  const dem::Simulation sim = test_fixture::make_packed_block();
  const dem::Particles& p = sim.particles();
  const io::SnapshotSlab slab = io::SnapshotSlab::of_thickness(2.0e-3);  // the middle row of 3
  std::vector<dem::BallContactView> inside;
  std::size_t all = 0;
  dem::for_each_ball_contact(sim, [&](const dem::BallContactView& c) {
    ++all;
    if (slab.holds(p.position_m[c.i]) && slab.holds(p.position_m[c.j])) inside.push_back(c);
  });
  ASSERT_GT(inside.size(), 0u);
  ASSERT_LT(inside.size(), all);
  const std::string path = test_fixture::scratch_path("chains_slab.csv").string();
  results::write_force_chains(sim, path, slab);
  const std::vector<results::ForceChainContact> rows = results::read_force_chains(path);
  ASSERT_EQ(rows.size(), inside.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_NEAR(rows[k].first_m.y, p.position_m[inside[k].i].y, 1e-10);
    EXPECT_NEAR(rows[k].second_m.x, p.position_m[inside[k].j].x, 1e-10);
    EXPECT_LE(std::abs(rows[k].first_m.y), 1.0e-3);
    EXPECT_LE(std::abs(rows[k].second_m.y), 1.0e-3);
  }
}

TEST(ForceChains, FileNameCarriesTheStrainWithTwoDecimals) {
  EXPECT_EQ(results::force_chain_file_name(0.0), "contacts_gamma_0.00pct.csv");
  EXPECT_EQ(results::force_chain_file_name(-1e-4), "contacts_gamma_0.00pct.csv");
  EXPECT_EQ(results::force_chain_file_name(4.0), "contacts_gamma_4.00pct.csv");
  EXPECT_EQ(results::force_chain_gamma_pct("contacts_gamma_4.00pct.csv").value_or(-1), 4.0);
  EXPECT_EQ(results::force_chain_gamma_pct("contacts_gamma_12.50pct.csv").value_or(-1), 12.5);
  EXPECT_FALSE(results::force_chain_gamma_pct("contacts_gamma_pct.csv"));
  EXPECT_FALSE(results::force_chain_gamma_pct("contacts_gamma_4.00pct.csv.bak"));
  EXPECT_FALSE(results::force_chain_gamma_pct("history.csv"));
}

TEST(ForceChains, ReaderNamesTheLineAndColumnOfADefect) {
  const std::string path = test_fixture::scratch_path("chains_bad.csv").string();
  std::ofstream(path) << "x1,y1\n";
  EXPECT_THROW(results::read_force_chains(path), io::InputError);
  std::ofstream(path) << results::kForceChainHeader
                      << "\n0,0,0,1,0,0,0.5,0,0,3,0\n0,0,0,1,0,0,0.5,0,0,x,0\n";
  try {
    results::read_force_chains(path);
    FAIL() << "expected an error";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":3: column 10"), std::string::npos) << e.what();
  }
}

TEST(Fabric, OrientationIsFoldedToAHalfCircleFromX) {
  EXPECT_NEAR(report::xz_orientation_deg(branch(1, 1, 1)), 45.0, 1e-12);
  EXPECT_NEAR(report::xz_orientation_deg(branch(-1, -1, 1)), 45.0,
              1e-12);  // same line, other sense
  EXPECT_NEAR(report::xz_orientation_deg(branch(0, 1, 1)), 90.0, 1e-12);
  EXPECT_NEAR(report::xz_orientation_deg(branch(0, -1, 1)), 90.0, 1e-12);
  EXPECT_NEAR(report::xz_orientation_deg(branch(-1, 1, 1)), 135.0, 1e-12);
  EXPECT_NEAR(report::xz_orientation_deg(branch(-1, 0, 1)), 0.0, 1e-12);
}

TEST(Fabric, RoseOfVerticalStrongChainsPointsUpAndIsFullyAnisotropic) {
  std::vector<results::ForceChainContact> c;
  for (int k = 0; k < 10; ++k) c.push_back(branch(0.0, 2e-3, 10.0));  // strong, vertical
  for (int k = 0; k < 10; ++k) c.push_back(branch(2e-3, 0.0, 1.0));   // weak, horizontal
  const report::Rose rose = report::strong_contact_rose(c, 10.0);
  ASSERT_EQ(rose.percent.size(), 18u);
  EXPECT_DOUBLE_EQ(rose.mean_fn_N, 5.5);
  EXPECT_EQ(rose.strong_count, 10u);
  EXPECT_DOUBLE_EQ(rose.percent[9], 100.0);  // the bin [90, 100)
  EXPECT_NEAR(rose.principal_deg, 90.0, 1e-9);
  EXPECT_NEAR(rose.anisotropy, 1.0, 1e-12);
}

TEST(Fabric, PrincipalDirectionOfTwoEqualFamiliesLiesBetweenThem) {
  // Strong chains at 95 and 145 degrees in equal numbers: the fabric's major axis bisects them.
  std::vector<results::ForceChainContact> c;
  for (double deg : {95.0, 145.0}) {
    const double a = deg * M_PI / 180.0;
    for (int k = 0; k < 6; ++k) c.push_back(branch(1e-3 * std::cos(a), 1e-3 * std::sin(a), 5.0));
  }
  for (int k = 0; k < 12; ++k) c.push_back(branch(1e-3, 0.0, 0.5));
  const report::Rose rose = report::strong_contact_rose(c, 30.0);
  EXPECT_EQ(rose.strong_count, 12u);
  EXPECT_NEAR(rose.principal_deg, 120.0, 1e-9);
  // Two unit directions 50 degrees apart: the eigenvalues of their sum of m m^T are 1 +- cos 50,
  // so the anisotropy is cos 50.
  EXPECT_NEAR(rose.anisotropy, std::cos(50.0 * M_PI / 180.0), 1e-12);
  EXPECT_DOUBLE_EQ(rose.percent[3], 50.0);  // [90, 120)
  EXPECT_DOUBLE_EQ(rose.percent[4], 50.0);  // [120, 150)
  EXPECT_THROW(report::strong_contact_rose(c, 7.0), std::invalid_argument);
}

TEST(Fabric, SlabKeepsContactsNearTheMidPlane) {
  const std::vector<results::ForceChainContact> c = {
      branch(2e-3, 0, 1, 0.0), branch(2e-3, 0, 1, 0.9e-3), branch(2e-3, 0, 1, -1.1e-3),
      branch(2e-3, 0, 1, -0.5e-3)};
  EXPECT_NEAR(report::mean_branch_length_m(c), 2e-3, 1e-15);
  EXPECT_NEAR(report::mean_contact_y_m(c), -0.175e-3, 1e-15);
  const std::vector<std::size_t> in = report::slab_contacts(c, 0.0, 1e-3);
  EXPECT_EQ(in, (std::vector<std::size_t>{0, 1, 3}));
}

}  // namespace
