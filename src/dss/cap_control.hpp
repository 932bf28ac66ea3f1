// The caps' vertical control while shearing (docs/MODES.md): drained, each cap's servo holds its
// stress at the consolidation target; at constant volume the caps stay fixed in z, or close to
// h_0 cos(theta) so that the tilted cylinder holds its volume. Each is a small policy the shear
// stage asks, step by step, for the caps' speeds; all it carries between steps is in ShearState,
// RunPosition and the run's servo record.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "dem/simulation.hpp"
#include "dss/apparatus.hpp"
#include "dss/case_spec.hpp"
#include "dss/sample.hpp"
#include "dss/shear_state.hpp"

namespace dss {

// The caps' speeds in z for one step, positive away from the specimen.
struct CapSpeeds {
  double top_m_s = 0.0;
  double bottom_m_s = 0.0;
};

// How the drained servo has done in the shear stage; it lives in the run's state.
struct ServoRecord {
  double& max_error_Pa;              // largest |sigma_zz - target| at a row
  std::int64_t& rows_outside;        // rows outside [shear] sigma_tolerance
  std::int64_t& rows_lost_in_a_row;  // consecutive rows off the target by more than half of it
};

class CapControl {
 public:
  virtual ~CapControl() = default;
  // The control, as the stage's first message names it.
  virtual std::string describe() const = 0;
  // Whether the specimen drains (the servo holds sigma_zz), as the summary line says.
  virtual bool drained() const = 0;
  // The caps' speeds for the next step, from the boundary readings b before it and the lateral
  // boundary's tilt rate over it.
  virtual CapSpeeds speeds(const dem::Simulation& sim, const BoundaryReadings& b,
                           double tilt_rate_rad_s, ShearState& st) const = 0;
  // Fills in a shear row's pore-pressure columns.
  virtual void complete_row(Sample& /*s*/, const ShearState& /*st*/) const {}
  // A row before it is recorded, and after: the control's records and its failure test.
  virtual void note_row(const Sample& /*s*/) {}
  virtual void check_row(const Sample& /*s*/) {}
  // What the control says at the stage's end (after "shear: ").
  virtual std::string end_note(const BoundaryReadings& end, const ShearState& st) const = 0;
};

// Drained: each cap servoed on its own stress, with the shear stage's integral term.
class ServoCaps : public CapControl {
 public:
  ServoCaps(const CaseSpec& spec, double cap_area_m2, double wall_dashpot_N_s_per_m,
            ServoRecord record)
      : spec_(spec),
        cap_area_m2_(cap_area_m2),
        wall_dashpot_(wall_dashpot_N_s_per_m),
        record_(record) {}
  std::string describe() const override { return "drained (servo on sigma_zz)"; }
  bool drained() const override { return true; }
  CapSpeeds speeds(const dem::Simulation& sim, const BoundaryReadings& b, double tilt_rate_rad_s,
                   ShearState& st) const override;
  void note_row(const Sample& s) override;
  // Throws SimulationFailure when the servo has lost the specimen.
  void check_row(const Sample& s) override;
  std::string end_note(const BoundaryReadings& end, const ShearState& st) const override;

 private:
  const CaseSpec& spec_;
  double cap_area_m2_;
  double wall_dashpot_;
  ServoRecord record_;
};

// Constant volume, caps fixed in z: what the caps lose of sigma'_zz0 is what pore water would
// carry (delta_u, r_u).
class FixedCaps : public CapControl {
 public:
  std::string describe() const override { return "constant volume (caps fixed in z)"; }
  bool drained() const override { return false; }
  CapSpeeds speeds(const dem::Simulation& sim, const BoundaryReadings& b, double tilt_rate_rad_s,
                   ShearState& st) const override;
  void complete_row(Sample& s, const ShearState& st) const override;
  std::string end_note(const BoundaryReadings& end, const ShearState& st) const override;
};

// Constant volume in the tilted cylinder: both caps close by half the height change that keeps
// pi R^2 h / cos(theta) at its start.
class VolumeHoldingCaps : public FixedCaps {
 public:
  explicit VolumeHoldingCaps(double dt_s) : dt_s_(dt_s) {}
  std::string describe() const override;
  CapSpeeds speeds(const dem::Simulation& sim, const BoundaryReadings& b, double tilt_rate_rad_s,
                   ShearState& st) const override;

 private:
  double dt_s_;
};

// The control of the case's shear mode and drainage.
std::unique_ptr<CapControl> make_cap_control(const CaseSpec& spec, double cap_area_m2,
                                             double wall_dashpot_N_s_per_m, ServoRecord record);

}  // namespace dss
