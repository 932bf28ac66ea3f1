// How the shear strain moves in each shear mode (docs/MODES.md): monotonic at the case's rate to
// gamma_max (drained or constant volume alike), or cyclic under strain or stress control. Each
// mode is a small policy the shear stage asks, step by step, for the lateral boundary's tilt
// rate, whether a history row is due and whether the stage is over; all it carries from step to
// step is in ShearState, so a resumed stage goes on to the same bits.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dem/simulation.hpp"
#include "dss/apparatus.hpp"
#include "dss/case_spec.hpp"
#include "dss/sample.hpp"
#include "dss/shear_state.hpp"

namespace dss {

struct ShearProgress {
  double fraction = 0.0;  // of the stage
  std::string detail;
};

class ShearDrive {
 public:
  virtual ~ShearDrive() = default;
  // The mode, as the stage's first message names it.
  virtual std::string describe() const = 0;
  // The strains (fractions, ascending) at which the engine's state is handed out as a snapshot.
  virtual std::vector<double> snapshot_strains() const { return {}; }
  // Before a step, from the boundary readings b: true when the stage is over.
  virtual bool done(const BoundaryReadings& b, ShearState& st) const = 0;
  // The lateral boundary's tilt rate for the next step, rad/s (notes its command in st).
  virtual double tilt_rate(const dem::Simulation& sim, const BoundaryReadings& b,
                           ShearState& st) const = 0;
  // After a step that took the boundary to gamma: moves the mode's clock on; true when a
  // history row is due.
  virtual bool row_due(double gamma, ShearState& st) const = 0;
  // A row taken at gamma, before it is recorded: the mode's running records.
  virtual void note_row(const Sample& /*s*/, double /*gamma*/, ShearState& /*st*/) const {}
  // How far the stage is, at gamma after a step from the readings b (last_r_u: the last row's).
  virtual ShearProgress progress(double gamma, const BoundaryReadings& b, double last_r_u,
                                 const ShearState& st) const = 0;
  // The stage's summary line at its end.
  virtual std::string end_message(const BoundaryReadings& end, const ShearState& st) const = 0;
};

// Monotonic shearing at [shear] rate_per_s to gamma_max, a row every sample_every_gamma.
class MonotonicShear : public ShearDrive {
 public:
  explicit MonotonicShear(const CaseSpec& spec) : spec_(spec) {}
  std::string describe() const override;
  std::vector<double> snapshot_strains() const override;
  bool done(const BoundaryReadings& b, ShearState& st) const override;
  double tilt_rate(const dem::Simulation& sim, const BoundaryReadings& b,
                   ShearState& st) const override;
  bool row_due(double gamma, ShearState& st) const override;
  ShearProgress progress(double gamma, const BoundaryReadings& b, double last_r_u,
                         const ShearState& st) const override;
  std::string end_message(const BoundaryReadings& end, const ShearState& st) const override;

 private:
  const CaseSpec& spec_;
};

// Cyclic shearing: up to [cyclic] cycles, a row samples_per_cycle times a cycle, the
// liquefaction criteria noted at each row; it ends at the last cycle, at liquefaction (if the
// case says so) or where |gamma| reaches gamma_max. The control makes the next strain.
class CyclicShear : public ShearDrive {
 public:
  explicit CyclicShear(const CaseSpec& spec);
  std::string describe() const override;
  bool done(const BoundaryReadings& b, ShearState& st) const override;
  double tilt_rate(const dem::Simulation& sim, const BoundaryReadings& b,
                   ShearState& st) const override;
  bool row_due(double gamma, ShearState& st) const override;
  void note_row(const Sample& s, double gamma, ShearState& st) const override;
  ShearProgress progress(double gamma, const BoundaryReadings& b, double last_r_u,
                         const ShearState& st) const override;
  std::string end_message(const BoundaryReadings& end, const ShearState& st) const override;

 protected:
  // The boundary strain the control asks for after the next step.
  virtual double next_strain(const dem::Simulation& sim, const BoundaryReadings& b,
                             ShearState& st) const = 0;
  // The control, as the stage's first message names it, e.g. "strain-controlled (gamma_a % 0.1)".
  virtual std::string control() const = 0;
  // What the control adds to the summary line ("; controller: ...").
  virtual std::string control_note(const ShearState& /*st*/) const { return {}; }
  const CaseSpec& spec_;
  const CyclicSpec& cyclic_;

 private:
  std::int64_t steps_per_row_;
};

// Strain control: gamma(t) follows the waveform, imposed exactly.
class CyclicStrainControl : public CyclicShear {
 public:
  using CyclicShear::CyclicShear;

 protected:
  double next_strain(const dem::Simulation& sim, const BoundaryReadings& b,
                     ShearState& st) const override;
  std::string control() const override;
};

// Stress control: the shear rate that takes the caps' mean shear stress toward the waveform's
// target (cyclic.hpp, stress_control_rate), from the caps' contacts' shear springs and dashpots.
class CyclicStressControl : public CyclicShear {
 public:
  // Reads a ball-cap contact's shear constants off the engine's current materials.
  CyclicStressControl(const CaseSpec& spec, const dem::Simulation& sim, double cap_area_m2);
  void note_row(const Sample& s, double gamma, ShearState& st) const override;

 protected:
  double next_strain(const dem::Simulation& sim, const BoundaryReadings& b,
                     ShearState& st) const override;
  std::string control() const override;
  std::string control_note(const ShearState& st) const override;

 private:
  double cap_area_m2_;
  double wall_shear_to_normal_;  // a ball-cap contact's k_s / k_n
  double wall_shear_dashpot_;    // shear dashpot of one ball-cap contact, N s/m
};

// The drive of the case's shear mode; the engine's materials must be the shear stage's.
std::unique_ptr<ShearDrive> make_shear_drive(const CaseSpec& spec, const dem::Simulation& sim,
                                             double cap_area_m2);

}  // namespace dss
