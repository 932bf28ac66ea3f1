// The linear contact law (PFC3D 3.1 conventions, DESIGN.md), as a value-type evaluator shared by
// ball-ball and ball-wall contacts: one formula, two callers.
#pragma once

#include <cmath>

#include "dem/material.hpp"
#include "dem/vec3.hpp"

namespace dem {

// What one evaluation returns besides the updated shear history.
struct ContactForce {
  Vec3 on_first_N;          // force on the first body (the ball i)
  double normal_spring_N;   // k_n * overlap, >= 0 (the part the Coulomb limit uses)
};

struct LinearContactLaw {
  // n: unit normal from body i toward the other body; overlap_m > 0;
  // v_rel: velocity of i's material point at the contact minus the other body's, m/s;
  // m_eff: reduced mass m* (a wall counts as infinitely heavy, so m* = m_i);
  // shear_N: the stored shear spring force on i, rotated and updated in place.
  //
  // Normal: F_n = k_n delta (total form; a contact exists only while delta > 0) plus the dashpot
  // c_n v_n, c_n = 2 beta_n sqrt(m* k_n); the dashpot is not clipped, so a damped impact gives the
  // textbook restitution exp(-pi beta / sqrt(1 - beta^2)).
  // Shear: incremental, dF_s = -k_s du_s with du_s = v_t dt; the old force is first rotated into
  // the current contact plane (projected, magnitude kept). Coulomb: |F_s| <= mu F_n (spring part);
  // while sliding the shear dashpot is inactive (PFC), otherwise it adds -c_s v_t.
  static inline ContactForce evaluate(const PairConstants& c, const Vec3& n, double overlap_m,
                                      const Vec3& v_rel, double m_eff, double dt_s,
                                      Vec3& shear_N) {
    const double vn = dot(v_rel, n);
    const Vec3 vt = v_rel - n * vn;
    const double fn_spring = c.kn * overlap_m;
    const double sqrt_m = std::sqrt(m_eff);
    const double fn = fn_spring + c.dashpot_n * sqrt_m * vn;

    // Rotate the stored force into the current plane: remove its normal part, keep its length.
    const double old2 = norm2(shear_N);
    if (old2 > 0.0) {
      shear_N -= n * dot(shear_N, n);
      const double new2 = norm2(shear_N);
      if (new2 > 0.0) shear_N *= std::sqrt(old2 / new2);
    }
    shear_N -= vt * (c.ks * dt_s);

    const double limit = c.mu * fn_spring;
    const double fs2 = norm2(shear_N);
    Vec3 fs;
    if (fs2 > limit * limit) {
      shear_N *= limit / std::sqrt(fs2);
      fs = shear_N;
    } else {
      fs = shear_N - vt * (c.dashpot_s * sqrt_m);
    }
    return {fs - n * fn, fn_spring};
  }
};

}  // namespace dem
