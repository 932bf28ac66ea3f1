// Case keys of the shear modes (docs/MODES.md): defaults, the resolved case round trip, the
// shipped cases in cases/modes/, and refusals naming the file, line, key and what was expected.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "case_files.hpp"
#include "io/input_error.hpp"
#include "results/case_config.hpp"

namespace {

using case_files::error_of;
using case_files::write_case;

const std::string kMinimal = "id = \"T1\"\n[contact]\nshear_damping_ratio = 0.0\n";

TEST(CaseConfigModes, Defaults) {
  const dss::CaseSpec c = results::read_case(write_case("min.toml", kMinimal));
  EXPECT_EQ(c.shear.mode, dss::ShearMode::drained);
  EXPECT_EQ(c.specimen.lateral, dss::LateralBoundary::cylinder);
  EXPECT_FALSE(c.shear.cylinder_holds_volume);
  const dss::CyclicSpec& y = c.shear.cyclic;
  EXPECT_EQ(y.control, dss::CyclicControl::stress);
  EXPECT_TRUE(y.constant_volume);
  EXPECT_DOUBLE_EQ(y.liquefaction_gamma_sa, 0.0375);
  EXPECT_DOUBLE_EQ(y.liquefaction_r_u, 0.95);
  EXPECT_EQ(y.criterion, dss::LiquefactionCriterion::either);
  EXPECT_DOUBLE_EQ(y.controller_alpha, 0.5);
}

TEST(CaseConfigModes, EveryKeyReadsBackTheSame) {
  const std::string text =
      kMinimal +
      "[specimen]\nlateral = \"rings\"\nring_height_mm = 1.5\n"
      "[shear]\nmode = \"cyclic\"\nconstant_volume_caps = \"hold_volume\"\n"
      "[cyclic]\ncontrol = \"strain\"\ndrainage = \"drained\"\ngamma_amplitude_pct = 0.25\n"
      "waveform = \"triangle\"\nfrequency_Hz = 20\ncycles = 7\nliquefaction_criterion = \"both\"\n"
      "stop_at_liquefaction = false\n";
  const dss::CaseSpec a = results::read_case(write_case("all.toml", text));
  EXPECT_EQ(a.specimen.lateral, dss::LateralBoundary::rings);
  EXPECT_DOUBLE_EQ(a.specimen.ring_height_m, 0.0015);
  EXPECT_EQ(a.shear.mode, dss::ShearMode::cyclic);
  EXPECT_TRUE(a.shear.cylinder_holds_volume);
  EXPECT_EQ(a.shear.cyclic.control, dss::CyclicControl::strain);
  EXPECT_FALSE(a.shear.cyclic.constant_volume);
  EXPECT_DOUBLE_EQ(a.shear.cyclic.gamma_amplitude, 0.0025);
  EXPECT_EQ(a.shear.cyclic.waveform, dss::Waveform::triangle);
  EXPECT_EQ(a.shear.cyclic.cycles, 7);
  EXPECT_EQ(a.shear.cyclic.criterion, dss::LiquefactionCriterion::both);
  EXPECT_FALSE(a.shear.cyclic.stop_at_liquefaction);
  const std::string resolved = results::case_to_toml(a);
  const dss::CaseSpec b = results::read_case(write_case("resolved.toml", resolved));
  EXPECT_EQ(results::case_to_toml(b), resolved);
}

TEST(CaseConfigModes, ShippedCasesAreValidAndNamedByTheirIds) {
  int count = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(DSSDEM_SOURCE_DIR) + "/cases/modes")) {
    const dss::CaseSpec c = results::read_case(e.path().string());
    EXPECT_EQ(c.id + ".toml", e.path().filename().string());
    ++count;
  }
  EXPECT_GE(count, 5);
}

TEST(CaseConfigModes, Refusals) {
  std::string m = error_of(kMinimal + "[shear]\nmode = \"undrained\"\n");
  EXPECT_NE(m.find("bad.toml:5"), std::string::npos) << m;
  EXPECT_NE(m.find("mode"), std::string::npos) << m;
  EXPECT_NE(m.find("constant_volume"), std::string::npos) << "names what is expected: " << m;
  m = error_of(kMinimal + "[specimen]\nlateral = \"membrane\"\n");
  EXPECT_NE(m.find("lateral"), std::string::npos) << m;
  EXPECT_NE(m.find("rings"), std::string::npos) << m;
  m = error_of(kMinimal + "[cyclic]\ncsr = -0.1\n");
  EXPECT_NE(m.find("csr"), std::string::npos) << m;
  m = error_of(kMinimal + "[cyclic]\nfrequncy_Hz = 10\n");
  EXPECT_NE(m.find("frequency_Hz"), std::string::npos) << "suggests the nearest key: " << m;
  // More samples than steps in a cycle: 1 / (5000 Hz x 0.5e-6 s) = 400 steps.
  m = error_of(
      kMinimal +
      "[shear]\nmode = \"cyclic\"\n[cyclic]\nfrequency_Hz = 5000\nsamples_per_cycle = 500\n");
  EXPECT_NE(m.find("samples_per_cycle"), std::string::npos) << m;
  EXPECT_NE(m.find("400"), std::string::npos) << m;
  // A strain amplitude at or beyond the cyclic run's strain limit.
  m = error_of(kMinimal +
               "[shear]\nmode = \"cyclic\"\ngamma_max_pct = 2\n[cyclic]\ncontrol = \"strain\"\n"
               "gamma_amplitude_pct = 3\n");
  EXPECT_NE(m.find("gamma_amplitude_pct"), std::string::npos) << m;
  EXPECT_NE(m.find("gamma_max_pct"), std::string::npos) << m;
}

}  // namespace
