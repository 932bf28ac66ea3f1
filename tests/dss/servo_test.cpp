// The cap servo's gain, sign and limits (dss/apparatus.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "dss/apparatus.hpp"

namespace {

TEST(Servo, GainCountsSpringsAndDashpots) {
  dem::WallLoad load;
  load.contacts = 100;
  load.stiffness_sum_N_per_m = 100 * 2.5e5;
  const double area = 3.8e-3, dt = 1e-6, alpha = 0.5, c = 2.0;
  const double error = 10.0;  // Pa above the target
  // G = alpha A / (k N dt + c N): the cap's force then moves by alpha times the error in a step.
  const double v = dss::servo_speed(load, 100e3 + error, 100e3, area, dt, alpha, 1.0, c);
  const double force_change = (load.stiffness_sum_N_per_m * dt + c * load.contacts) * v;
  EXPECT_NEAR(force_change / area, alpha * error, 1e-9);
  EXPECT_GT(v, 0.0) << "a cap above its target moves away from the specimen";
  // Without dashpots it is PFC's gain.
  EXPECT_NEAR(dss::servo_speed(load, 100e3 + error, 100e3, area, dt, alpha, 1.0, 0.0),
              alpha * area * error / (load.stiffness_sum_N_per_m * dt), 1e-12);
}

TEST(Servo, CappedAndClosingWithoutContact) {
  dem::WallLoad load;
  load.contacts = 10;
  load.stiffness_sum_N_per_m = 10 * 2.5e5;
  EXPECT_DOUBLE_EQ(dss::servo_speed(load, 200e3, 100e3, 3.8e-3, 1e-6, 0.5, 2e-3, 0.0), 2e-3);
  EXPECT_DOUBLE_EQ(dss::servo_speed(load, 0.0, 100e3, 3.8e-3, 1e-6, 0.5, 2e-3, 0.0), -2e-3);
  EXPECT_DOUBLE_EQ(dss::servo_speed(dem::WallLoad{}, 0.0, 100e3, 3.8e-3, 1e-6, 0.5, 2e-3, 0.0),
                   -2e-3);
}

// A cap on a specimen whose surface recedes at a steady speed (a contracting specimen), springs
// only: d sigma / dt = -(k / A) (v + u). To hold the stress the cap must follow at v = -u; the
// proportional servo does so only with the steady error e = -u / G, the integral term removes it.
struct RecedingSpecimen {
  dem::WallLoad load;
  double area = 3.8e-3, dt = 0.5e-6, alpha = 0.5, max_speed = 0.05;
  double recede_m_s = 3.0e-3;
  double target = 100e3;

  double gain() const { return alpha * area / (load.stiffness_sum_N_per_m * dt); }

  // Runs the servo for `steps` and returns the final stress error, Pa.
  double run(double integral_time_s, int steps) const {
    dss::CapServo state;
    double sigma = target;
    for (int i = 0; i < steps; ++i) {
      const double v = dss::servo_speed(load, sigma, target, area, dt, alpha, max_speed, 0.0,
                                        integral_time_s, state);
      sigma -= load.stiffness_sum_N_per_m / area * (v + recede_m_s) * dt;
    }
    return sigma - target;
  }
};

TEST(Servo, ProportionalLagsBehindASteadilyRecedingSpecimen) {
  RecedingSpecimen s;
  s.load.contacts = 700;
  s.load.stiffness_sum_N_per_m = 700 * 2.5e5;
  // Proportional only: the analytic steady error.
  EXPECT_NEAR(s.run(0.0, 20000), -s.recede_m_s / s.gain(), 1e-6 * s.recede_m_s / s.gain());
}

TEST(Servo, IntegralTermRemovesTheSteadyError) {
  RecedingSpecimen s;
  s.load.contacts = 700;
  s.load.stiffness_sum_N_per_m = 700 * 2.5e5;
  const double lag = s.recede_m_s / s.gain();
  // After 10 integral times (1 ms each, 2000 steps) the error is e^-10 of the lag or less.
  EXPECT_LT(std::abs(s.run(1.0e-3, 20000)), 1e-4 * lag);
  EXPECT_GT(lag, 100.0) << "the case is one where the lag matters (Pa)";
}

TEST(Servo, IntegralTermDoesNotWindUpWhileCapped) {
  dem::WallLoad load;
  load.contacts = 10;
  load.stiffness_sum_N_per_m = 10 * 2.5e5;
  dss::CapServo state;
  for (int i = 0; i < 100000; ++i) {
    dss::servo_speed(load, 0.0, 100e3, 3.8e-3, 1e-6, 0.5, 2e-3, 0.0, 1e-3, state);
  }
  EXPECT_DOUBLE_EQ(state.integral_m_s, -2e-3);
}

}  // namespace
