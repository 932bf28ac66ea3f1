// The cap servo's gain, sign and limits (dss/apparatus.hpp).
#include <gtest/gtest.h>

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
  EXPECT_DOUBLE_EQ(dss::servo_speed(dem::WallLoad{}, 0.0, 100e3, 3.8e-3, 1e-6, 0.5, 2e-3, 0.0), -2e-3);
}

}  // namespace
