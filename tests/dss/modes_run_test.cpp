// The shear modes beyond the drained monotonic test, each run from its shipped case in
// cases/modes/ at small scale (--scale 0.3: about 270 balls, a 21 mm x 6 mm specimen; one at
// half size), with short strains or few cycles. What is asserted is what each mode promises
// (docs/MODES.md): constant volume holds the height and accounts the pore pressure from the
// measured stresses; a ring stack keeps the horizontal section (constant volume really is constant
// volume); a small drained cycle is near-elastic and returns to its start; the stress controller
// holds the target shear stress and a constant-volume cycle builds pore pressure.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/process_temp_dir.hpp"
#include "../unit/scratch_files.hpp"

namespace {

const std::string kBin = DSSDEM_BINARY;
const std::string kCases = std::string(DSSDEM_SOURCE_DIR) + "/cases/modes/";

int run(const std::string& args) {
  return test_files::run_command(kBin + " " + args + " > /dev/null 2>&1");
}

nlohmann::json summary(const std::string& dir) {
  return nlohmann::json::parse(test_files::read_text(dir + "/summary.json"));
}

// A shipped case with some "key = value" lines replaced (the first line that starts with the key),
// written under a name of its own per test (tests run side by side).
std::string edited_case(const std::string& name, const std::map<std::string, std::string>& edits) {
  const std::string test = testing::UnitTest::GetInstance()->current_test_info()->name();
  std::stringstream in(test_files::read_text(kCases + name + ".toml"));
  std::string out, line;
  std::map<std::string, bool> done;
  while (std::getline(in, line)) {
    for (const auto& [key, value] : edits) {
      if (!done[key] && line.rfind(key + " ", 0) == 0) {
        line = key + " = " + value;
        done[key] = true;
      }
    }
    out += line + "\n";
  }
  for (const auto& [key, value] : edits) EXPECT_TRUE(done[key]) << key << " not in " << name;
  const std::string path = process_temp_dir() + "/" + name + "-" + test + ".toml";
  std::ofstream(path) << out;
  return path;
}

// The shear-stage rows of history.csv as column name -> values.
std::map<std::string, std::vector<double>> shear_rows(const std::string& dir) {
  std::ifstream h(dir + "/history.csv");
  std::string line;
  std::getline(h, line);
  std::vector<std::string> names;
  {
    std::stringstream cells(line);
    std::string c;
    while (std::getline(cells, c, ',')) names.push_back(c);
  }
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(h, line)) {
    if (line.rfind("shear,", 0) != 0) continue;
    std::stringstream cells(line);
    std::string c;
    std::getline(cells, c, ',');
    for (std::size_t k = 1; std::getline(cells, c, ','); ++k)
      cols[names.at(k)].push_back(std::stod(c));
  }
  return cols;
}

// One thread: the tests run side by side, and a 270-ball run gains nothing from a second one.
const std::string kSmall = " --scale 0.3 --threads 1 --force --quiet --out ";

TEST(ModesRun, ConstantVolumeHoldsHeightAndAccountsPorePressure) {
  const std::string dir = process_temp_dir() + "/modes_cv";
  ASSERT_EQ(run("run " + kCases + "K5e5-F0.2-100-CV-M.toml --gamma-max 1" + kSmall + dir), 0);
  const nlohmann::json s = summary(dir);
  EXPECT_EQ(s["status"], "complete");
  EXPECT_EQ(s["shear_mode"], "constant_volume");
  // The caps do not move in z: the height is held to round-off, far inside the drained
  // servo's tolerance.
  EXPECT_LT(s["shear_height_change_max_mm"].get<double>(), 1e-9);
  const double sigma0 = s["sigma_zz_0_kPa"].get<double>();
  EXPECT_NEAR(sigma0, 100.0, 0.5) << "consolidated by the servo to 100 kPa";
  auto c = shear_rows(dir);
  ASSERT_GE(c["gamma_pct"].size(), 30u);
  for (std::size_t i = 0; i < c["gamma_pct"].size(); ++i) {
    EXPECT_EQ(c["eps_v_pct"][i], 0.0);
    // delta_u from the caps' mean stress, and from each cap's own column (printed to 6 digits).
    const double sigma = c["sigma_zz_kPa"][i];
    const double du = c["delta_u_kPa"][i];
    EXPECT_NEAR(du, sigma0 - sigma, 2e-5 * sigma0);
    EXPECT_NEAR(du, sigma0 - 0.5 * (c["sigma_top_kPa"][i] + c["sigma_bottom_kPa"][i]),
                2e-5 * sigma0);
    EXPECT_NEAR(c["r_u"][i], du / sigma0, 2e-5);
  }
  // Held at constant volume the specimen's tendency to change volume shows as a change of
  // sigma'_zz: a drained specimen changes volume by ~0.1 % by 1 %, which at a constrained
  // modulus of ~100 MPa is tens of kPa.
  EXPECT_GT(std::abs(s["r_u_final"].get<double>()), 0.02);
  EXPECT_NEAR(s["r_u_final"].get<double>(), c["r_u"].back(), 1e-5);
  // A tilted cylinder cut by fixed horizontal caps holds pi R^2 h / cos(theta): its global void
  // ratio follows (1 + e0) sqrt(1 + gamma^2) - 1 even at constant height.
  const double e0 = c["void_ratio_global"].front(), g = c["gamma_pct"].back() / 100.0;
  EXPECT_NEAR(c["void_ratio_global"].back(), (1.0 + e0) * std::sqrt(1.0 + g * g) - 1.0, 2e-6);
  EXPECT_GT(c["void_ratio_global"].back(), e0 + 5e-5);
}

TEST(ModesRun, CylinderCanHoldTheVolumeInsteadOfTheHeight) {
  // constant_volume_caps = "hold_volume": the caps close to h_0 cos(theta), so that the tilted
  // cylinder's pi R^2 h / cos(theta) stays at its start.
  const std::string dir = process_temp_dir() + "/modes_cv_hold";
  const std::string file = edited_case(
      "K5e5-F0.2-100-CV-M", {{"lateral_friction", "0.0\nconstant_volume_caps = \"hold_volume\""}});
  ASSERT_EQ(run("run " + file + " --gamma-max 2" + kSmall + dir), 0);
  const nlohmann::json s = summary(dir);
  EXPECT_EQ(s["status"], "complete");
  auto c = shear_rows(dir);
  ASSERT_GE(c["gamma_pct"].size(), 60u);
  const double h0 = c["height_mm"].front();
  for (std::size_t i = 0; i < c["gamma_pct"].size(); ++i) {
    const double g = c["gamma_pct"][i] / 100.0;
    EXPECT_NEAR(c["height_mm"][i], h0 / std::sqrt(1.0 + g * g), 1e-6) << "h = h0 cos(theta)";
    EXPECT_NEAR(c["void_ratio_global"][i], c["void_ratio_global"].front(), 2e-6);
    EXPECT_NEAR(c["delta_u_kPa"][i], s["sigma_zz_0_kPa"].get<double>() - c["sigma_zz_kPa"][i],
                2e-3);
  }
  // The height change, h0 (1 - cos theta) at 2 %: 0.02 % of h0.
  EXPECT_NEAR(s["shear_height_change_max_mm"].get<double>(), h0 * (1.0 - 1.0 / std::sqrt(1.0004)),
              1e-5);
}

TEST(ModesRun, RingStackKeepsTheSectionAndTheConsolidatedSpecimen) {
  const std::string rings = process_temp_dir() + "/modes_rings";
  const std::string rings_cv = process_temp_dir() + "/modes_rings_cv";
  ASSERT_EQ(run("run " + kCases + "K5e5-F0.2-100-D-M-rings.toml --gamma-max 1" + kSmall + rings),
            0);
  const std::string cv = edited_case("K5e5-F0.2-100-D-M-rings", {{"mode", "\"constant_volume\""}});
  ASSERT_EQ(run("run " + cv + " --gamma-max 1" + kSmall + rings_cv), 0);
  const nlohmann::json s = summary(rings);
  EXPECT_EQ(s["status"], "complete");
  EXPECT_EQ(s["lateral_boundary"], "rings");
  // The consolidated height (~6 mm at this scale) split into rings about 2 mm high.
  EXPECT_EQ(s["lateral_ring_count"].get<int>(),
            static_cast<int>(std::lround(s["height_c_mm"].get<double>() / 2.0)));
  EXPECT_NEAR(s["lateral_ring_height_mm"].get<double>(), 2.0, 0.5);
  auto c = shear_rows(rings);
  ASSERT_GE(c["gamma_pct"].size(), 30u);
  EXPECT_NEAR(c["gamma_pct"].back(), 1.0, 0.01);
  for (double k : c["k_wall"]) {
    EXPECT_GT(k, 0.1) << "the rings carry the lateral stress";
    EXPECT_LT(k, 3.0);
  }
  EXPECT_LE(s["shear_servo_max_error_kPa"].get<double>(), 2.0)
      << "drained: the servo still holds sigma_zz";
  // Both runs share the specimen and consolidation (the stack goes in when shearing starts).
  const nlohmann::json t = summary(rings_cv);
  EXPECT_EQ(t["e_c"], s["e_c"]);
  EXPECT_EQ(t["e_c_global"], s["e_c_global"]);
  // Rings stay horizontal circles: at constant height the specimen's volume, hence its global
  // void ratio, does not change (unlike in the tilted cylinder).
  auto v = shear_rows(rings_cv);
  for (double e : v["void_ratio_global"]) EXPECT_NEAR(e, v["void_ratio_global"].front(), 2e-6);
  EXPECT_LT(t["shear_height_change_max_mm"].get<double>(), 1e-9);
}

TEST(ModesRun, SmallDrainedCyclesAreNearElastic) {
  const std::string dir = process_temp_dir() + "/modes_dc";
  const std::string file = edited_case("K5e5-F0.2-100-D-C", {{"cycles", "2"}});
  ASSERT_EQ(run("run " + file + kSmall + dir), 0);
  const nlohmann::json s = summary(dir);
  EXPECT_EQ(s["status"], "complete");
  EXPECT_EQ(s["cyclic_drainage"], "drained");
  EXPECT_FALSE(s["liquefied"].get<bool>());
  EXPECT_NEAR(s["cycles_run"].get<double>(), 2.0, 1e-6);
  const double tau_cyc = s["tau_cyc_kPa"].get<double>();  // CSR 0.05 x ~100 kPa
  const nlohmann::json& table = s["cycle_table"];
  ASSERT_EQ(table.size(), 2u);
  for (const nlohmann::json& cycle : table) {
    EXPECT_TRUE(cycle["complete"].get<bool>());
    // The controller holds the target: the loop's stress peaks are +-tau_cyc.
    EXPECT_NEAR(cycle["tau_max_kPa"].get<double>(), tau_cyc, 0.1 * tau_cyc);
    EXPECT_NEAR(cycle["tau_min_kPa"].get<double>(), -tau_cyc, 0.1 * tau_cyc);
    const double gamma_a =
        0.5 * (cycle["gamma_max_pct"].get<double>() - cycle["gamma_min_pct"].get<double>());
    EXPECT_GT(gamma_a, 0.0);
    EXPECT_LT(gamma_a, 0.1) << "a small amplitude: well below 0.1 % of strain";
    // Near-elastic: a thin loop, and back to its start after each cycle (the strain left over is a
    // small part of the amplitude, little volume change).
    EXPECT_LT(cycle["damping_ratio"].get<double>(), 0.1);
    EXPECT_LT(std::abs(cycle["gamma_end_pct"].get<double>()), 0.25 * gamma_a);
    EXPECT_LT(std::abs(cycle["eps_v_end_pct"].get<double>()), 0.05);
  }
  // The second loop repeats the first: same secant modulus within 10 %.
  const double g1 = table[0]["secant_modulus_MPa"].get<double>(),
               g2 = table[1]["secant_modulus_MPa"].get<double>();
  EXPECT_NEAR(g2, g1, 0.1 * g1);
  // (The table is kept in a variable: a range-for over a member of a temporary would read it
  // after its end, which AddressSanitizer caught.)
  const auto rows = shear_rows(dir);
  ASSERT_TRUE(rows.count("r_u"));
  ASSERT_FALSE(rows.at("r_u").empty());
  for (double r : rows.at("r_u")) EXPECT_EQ(r, 0.0) << "drained: no excess pore pressure";
}

TEST(ModesRun, ConstantVolumeStressCyclesBuildPorePressure) {
  const std::string dir = process_temp_dir() + "/modes_cvc";
  // Half size (1,250 balls, 5 balls high): at --scale 0.3 the specimen is 3 balls high and
  // barely builds pore pressure (r_u 0.008 after 3 cycles); at half size seed 1 measured r_u
  // 0.089 and 0.122 at the end of cycles 1 and 2 (and liquefied at cycle 10.1 in the full case).
  const std::string file = edited_case("K5e5-F0.2-100-CV-C", {{"cycles", "2"}});
  ASSERT_EQ(run("run " + file + " --scale 0.5 --threads 1 --force --quiet --out " + dir), 0);
  const nlohmann::json s = summary(dir);
  EXPECT_EQ(s["status"], "complete");
  EXPECT_EQ(s["cyclic_control"], "stress");
  EXPECT_EQ(s["cyclic_drainage"], "constant_volume");
  const double tau_cyc = s["tau_cyc_kPa"].get<double>();
  EXPECT_NEAR(tau_cyc, 0.10 * s["sigma_zz_0_kPa"].get<double>(), 1e-9);
  EXPECT_LT(s["shear_height_change_max_mm"].get<double>(), 1e-9);
  const nlohmann::json& table = s["cycle_table"];
  ASSERT_GE(table.size(), 1u);
  EXPECT_NEAR(table[0]["tau_max_kPa"].get<double>(), tau_cyc, 0.1 * tau_cyc)
      << "the controller reaches the target";
  // Pore pressure builds up cycle by cycle.
  ASSERT_EQ(table.size(), 2u);
  EXPECT_GT(table[1]["r_u_max"].get<double>(), table[0]["r_u_max"].get<double>());
  EXPECT_GT(s["r_u_max"].get<double>(), 0.05);
  // Liquefaction, where reached, is the first sampled row that meets a criterion.
  auto c = shear_rows(dir);
  double first = -1.0;
  for (std::size_t i = 0; i < c["cycles"].size() && first < 0.0; ++i) {
    if (std::abs(c["gamma_pct"][i]) >= 3.75 || c["r_u"][i] >= 0.95) first = c["cycles"][i];
  }
  if (s["liquefied"].get<bool>()) {
    EXPECT_NEAR(s["cycles_to_liquefaction"].get<double>(), first, 1e-4);
  } else {
    EXPECT_LT(first, 0.0);
    EXPECT_TRUE(s["cycles_to_liquefaction"].is_null());
    EXPECT_NEAR(s["cycles_run"].get<double>(), 2.0, 1e-6);
  }
}

TEST(ModesRun, StrainControlFollowsTheWaveform) {
  const std::string dir = process_temp_dir() + "/modes_cvs";
  const std::string file = edited_case("K5e5-F0.2-100-CV-C-G0.5", {{"cycles", "2"}});
  ASSERT_EQ(run("run " + file + kSmall + dir), 0);
  const nlohmann::json s = summary(dir);
  EXPECT_EQ(s["status"], "complete");
  auto c = shear_rows(dir);
  ASSERT_GE(c["cycles"].size(), 200u);
  for (std::size_t i = 0; i < c["cycles"].size(); ++i) {
    // Triangle of amplitude 0.5 %: 2 % per cycle up from 0 to the first quarter.
    const double u = c["cycles"][i] - std::floor(c["cycles"][i]);
    const double w = u < 0.25 ? 4 * u : (u < 0.75 ? 2 - 4 * u : 4 * u - 4);
    EXPECT_NEAR(c["gamma_pct"][i], 0.5 * w, 1e-3) << "row " << i;
  }
  EXPECT_NEAR(s["gamma_sa_max_pct"].get<double>(), 0.5, 1e-3);
  EXPECT_LT(s["shear_height_change_max_mm"].get<double>(), 1e-9);
  // Each loop is a loop: the shear stress reverses with the strain.
  for (const nlohmann::json& cycle : s["cycle_table"]) {
    EXPECT_GT(cycle["tau_max_kPa"].get<double>(), 0.0);
    EXPECT_LT(cycle["tau_min_kPa"].get<double>(), 0.0);
    EXPECT_GT(cycle["damping_ratio"].get<double>(), 0.0);
  }
  // The figures of a cyclic run (drawn at the end of `run` when gnuplot is there).
  if (std::filesystem::exists(dir + "/figures/shear_stress.png")) {
    for (const char* f : {"hysteresis", "r_u_cycles", "strain_cycles", "stress_path"}) {
      EXPECT_TRUE(std::filesystem::exists(dir + "/figures/" + std::string(f) + ".png")) << f;
    }
  }
}

TEST(ModesRun, CyclicControlIsTheSameAtOneAndTwoThreads) {
  // The controller reads the caps' loads, which the engine sums in an order independent of the
  // thread count: the stress-controlled constant-volume cycle, rings included, is bitwise the same.
  const std::string file =
      edited_case("K5e5-F0.2-100-CV-C", {{"cycles", "1"}, {"seed", "1\nlateral = \"rings\""}});
  const std::string a = process_temp_dir() + "/modes_cvc_t1",
                    b = process_temp_dir() + "/modes_cvc_t2";
  const std::string args = "run " + file + " --scale 0.3 --force --quiet ";
  ASSERT_EQ(run(args + "--threads 1 --out " + a), 0);
  ASSERT_EQ(run(args + "--threads 2 --out " + b), 0);
  EXPECT_EQ(summary(a)["lateral_boundary"], "rings");
  const std::string ha = test_files::read_text(a + "/history.csv"),
                    hb = test_files::read_text(b + "/history.csv");
  EXPECT_GT(ha.size(), 10000u);
  EXPECT_EQ(ha, hb);
}

}  // namespace
