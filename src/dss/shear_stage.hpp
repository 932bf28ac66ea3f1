// The shear stage (docs/PHYSICS.md, docs/MODES.md): the lateral boundary shears the specimen and
// the caps follow it in x (x_cap = tan(theta) z_cap). How the strain moves and when the stage ends
// is the mode's ShearDrive (monotonic, cyclic strain or stress control); what the caps do in z is
// its CapControl (the drained servo, fixed caps, caps holding the cylinder's volume). Phases of
// RunPosition: 0 not started, 1 shearing.
#pragma once

#include <memory>
#include <vector>

#include "dss/apparatus.hpp"
#include "dss/cap_control.hpp"
#include "dss/sample.hpp"
#include "dss/shear_drive.hpp"

namespace dss {

class DssRun;

class ShearStage {
 public:
  // Puts in the ring stack (at the stage's start), sets the stage's materials, wall friction and
  // time step (on a resumed stage too) and chooses the mode's drive and cap control.
  explicit ShearStage(DssRun& run);
  ~ShearStage();
  // From the position reached to the stage's end, which ends the run.
  void run();

 private:
  void start();  // phase 0: the references of the stage, its first row
  void announce() const;
  void step(const BoundaryReadings& b);
  // Sets the caps' and the lateral boundary's motion over the next step, to the strain gamma_next.
  void move_boundary(double gamma_next, double tilt_rate_rad_s, const CapSpeeds& v);
  void after_step(const BoundaryReadings& b, double gamma);
  Sample take_row() const;
  void record_row(double gamma);
  void finish();

  DssRun& run_;
  std::unique_ptr<ShearDrive> drive_;
  std::unique_ptr<CapControl> caps_;
  std::vector<double> snapshots_;  // strains of the snapshots, ascending
};

}  // namespace dss
