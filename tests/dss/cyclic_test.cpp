// The cyclic stage's pieces (dss/cyclic.hpp, dss/cycle_table.hpp): waveforms, the stress
// controller's gain and limits, the liquefaction criteria and the loop reduction.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "dss/cycle_table.hpp"
#include "dss/cyclic.hpp"

namespace {

TEST(Cyclic, WaveformsStartAtZeroRisingWithUnitAmplitude) {
  for (dss::Waveform w : {dss::Waveform::sine, dss::Waveform::triangle}) {
    EXPECT_NEAR(dss::waveform(w, 0.0), 0.0, 1e-12);
    EXPECT_NEAR(dss::waveform(w, 0.25), 1.0, 1e-12);
    EXPECT_NEAR(dss::waveform(w, 0.5), 0.0, 1e-12);
    EXPECT_NEAR(dss::waveform(w, 0.75), -1.0, 1e-12);
    EXPECT_NEAR(dss::waveform(w, 1.0), 0.0, 1e-12);
    EXPECT_NEAR(dss::waveform(w, 3.25), 1.0, 1e-9) << "periodic";
    EXPECT_GT(dss::waveform(w, 0.1), 0.0);
  }
  // The triangle is linear between its peaks: a constant strain rate 4 f gamma_a.
  EXPECT_NEAR(dss::waveform(dss::Waveform::triangle, 0.125), 0.5, 1e-12);
  EXPECT_NEAR(dss::waveform(dss::Waveform::triangle, 0.625), -0.5, 1e-12);
  EXPECT_NEAR(dss::waveform(dss::Waveform::sine, 0.125), std::sqrt(0.5), 1e-12);
}

TEST(Cyclic, TargetsScaleWithCsrAndAmplitude) {
  dss::CyclicSpec c;
  c.csr = 0.2;
  c.gamma_amplitude = 0.01;
  c.frequency_Hz = 10.0;
  EXPECT_NEAR(dss::stress_target(c, 100e3, 0.025), 20e3, 1e-6) << "a quarter period at 10 Hz";
  EXPECT_NEAR(dss::strain_target(c, 0.075), -0.01, 1e-12);
}

TEST(Cyclic, StressControllerTakesAlphaOfTheErrorThroughTheCapContacts) {
  const double area = 3.8e-3, h = 0.02, dt = 0.5e-6, ks_sum = 100 * 2.5e5, alpha = 0.05;
  const double tau = 10e3, target = 12e3;
  const double rate =
      dss::stress_control_rate(tau, target, area, h, dt, ks_sum, 100, 0.0, alpha, 1e3);
  // Both caps move by (h/2) rate dt against contacts of stiffness ks_sum: the mean cap stress
  // changes by ks_sum (h/2) rate dt / A, which is alpha times the error.
  EXPECT_NEAR(ks_sum * 0.5 * h * rate * dt / area, alpha * (target - tau), 1e-6);
  EXPECT_GT(rate, 0.0) << "below the target the strain increases";
  EXPECT_LT(dss::stress_control_rate(target, tau, area, h, dt, ks_sum, 100, 0.0, alpha, 1e3), 0.0);
  // Dashpots add to the immediate response and lower the rate.
  EXPECT_LT(dss::stress_control_rate(tau, target, area, h, dt, ks_sum, 100, 0.5, alpha, 1e3), rate);
  // Capped, and no contact gives no command.
  EXPECT_DOUBLE_EQ(dss::stress_control_rate(0.0, 1e6, area, h, dt, ks_sum, 100, 0.0, alpha, 10.0),
                   10.0);
  EXPECT_DOUBLE_EQ(dss::stress_control_rate(0.0, 1e3, area, h, dt, 0.0, 0, 0.0, alpha, 10.0), 0.0);
}

TEST(Cyclic, LiquefactionCriteriaAreRecordedWhenFirstMet) {
  dss::CyclicSpec c;  // 3.75 %, r_u 0.95, either
  dss::ShearState s;
  dss::note_cyclic_sample(c, 0.01, 0.5, 1.2, s);
  EXPECT_FALSE(s.liquefied);
  dss::note_cyclic_sample(c, -0.02, 0.96, 3.7, s);
  EXPECT_TRUE(s.r_u_criterion_met);
  EXPECT_DOUBLE_EQ(s.cycles_at_r_u_criterion, 3.7);
  EXPECT_TRUE(s.liquefied);
  EXPECT_DOUBLE_EQ(s.cycles_at_liquefaction, 3.7);
  dss::note_cyclic_sample(c, -0.04, 0.99, 4.2, s);
  EXPECT_TRUE(s.gamma_criterion_met);
  EXPECT_DOUBLE_EQ(s.cycles_at_gamma_criterion, 4.2);
  EXPECT_DOUBLE_EQ(s.cycles_at_liquefaction, 3.7) << "the first time counts";
  EXPECT_DOUBLE_EQ(s.gamma_sa_max, 0.04);
  EXPECT_DOUBLE_EQ(s.r_u_max, 0.99);

  c.criterion = dss::LiquefactionCriterion::both;
  dss::ShearState b;
  dss::note_cyclic_sample(c, 0.01, 0.97, 2.0, b);
  EXPECT_FALSE(b.liquefied) << "both criteria are asked for";
  dss::note_cyclic_sample(c, 0.038, 0.5, 2.5, b);
  EXPECT_TRUE(b.liquefied);
  EXPECT_DOUBLE_EQ(b.cycles_at_liquefaction, 2.5);

  c.criterion = dss::LiquefactionCriterion::gamma;
  dss::ShearState g;
  dss::note_cyclic_sample(c, 0.01, 1.0, 2.0, g);
  EXPECT_FALSE(g.liquefied);
  EXPECT_TRUE(g.r_u_criterion_met) << "recorded even when it does not decide";
}

// Samples of an elliptic loop tau = G gamma_a sin(phi) + tau_d cos(phi), gamma = gamma_a sin(phi):
// the loop's area is pi gamma_a tau_d and the damping ratio tau_d / (2 G gamma_a).
std::vector<dss::Sample> ellipse(int cycles, int per_cycle, double G, double gamma_a,
                                 double tau_d) {
  std::vector<dss::Sample> out;
  for (int k = 0; k <= cycles * per_cycle; ++k) {
    const double phi = 2.0 * std::numbers::pi * k / per_cycle;
    dss::Sample s;
    s.stage = dss::Stage::shear;
    s.cycles = static_cast<double>(k) / per_cycle;
    s.gamma = gamma_a * std::sin(phi);
    s.tau_xz_Pa = G * gamma_a * std::sin(phi) + tau_d * std::cos(phi);
    out.push_back(s);
  }
  return out;
}

TEST(CycleTable, EllipticLoopGivesItsModulusAndDamping) {
  const double G = 50e6, gamma_a = 1e-3, tau_d = 5e3;
  const std::vector<dss::CycleRecord> t = dss::cycle_table(ellipse(3, 200, G, gamma_a, tau_d), 200);
  ASSERT_EQ(t.size(), 3u);
  for (const dss::CycleRecord& c : t) {
    EXPECT_TRUE(c.complete);
    EXPECT_NEAR(c.gamma_max, gamma_a, 1e-12);
    EXPECT_NEAR(c.gamma_min, -gamma_a, 1e-12);
    EXPECT_NEAR(c.secant_modulus_Pa, G, 1e-6 * G);
    EXPECT_NEAR(c.damping_ratio, tau_d / (2.0 * G * gamma_a), 2e-3 * tau_d / (2.0 * G * gamma_a));
  }
  EXPECT_EQ(t[0].cycle, 1);
  EXPECT_EQ(t[2].cycle, 3);
  // An elastic line has no loop.
  const std::vector<dss::CycleRecord> e = dss::cycle_table(ellipse(1, 100, G, gamma_a, 0.0), 100);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NEAR(e[0].damping_ratio, 0.0, 1e-9);
}

TEST(CycleTable, ACutLastCycleIsMarkedIncomplete) {
  std::vector<dss::Sample> s = ellipse(2, 100, 50e6, 1e-3, 1e3);
  s.resize(150);
  const std::vector<dss::CycleRecord> t = dss::cycle_table(s, 100);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_TRUE(t[0].complete);
  EXPECT_FALSE(t[1].complete);
}

}  // namespace
