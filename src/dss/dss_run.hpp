// DssRun: the direct simple shear test of the paper, stage by stage, on the engine:
// generate (radius expansion or pluviation) -> consolidate (platens, then servo to equilibrium) ->
// shear (the lateral boundary shears, the caps follow in x; drained: the servo holds sigma_zz;
// constant volume: the caps are fixed in z; cyclic: the shear follows a waveform).
// It reports through a RunObserver; it writes no files itself.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dem/simulation.hpp"
#include "dss/apparatus.hpp"
#include "dss/case_spec.hpp"
#include "dss/run_state.hpp"
#include "dss/sample.hpp"
#include "dss/shear_state.hpp"
#include "dss/simulation_failure.hpp"

namespace dss {

struct RunProgress {
  Stage stage;
  double fraction;     // of the stage, 0..1
  std::string detail;  // what was reached, e.g. "sigma_zz 63.2 kPa" or "gamma 3.10 %"
  std::int64_t step;   // engine steps so far
};

class DssRun;
class GenerateStage;
class PluviateStage;
class ConsolidateStage;
class ShearStage;

// Receives what a run produces. Not on the hot path (called per sample, or every few hundred
// steps for progress).
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_sample(const Sample&) {}
  virtual void on_progress(const RunProgress&) {}
  virtual void on_snapshot(const dem::Simulation&, double /*gamma*/) {}
  virtual void on_message(const std::string&) {}
  // Called once a stage has ended, before the stage-end safe point (the engine holds the state
  // the stage left).
  virtual void on_stage_end(const DssRun&, Stage /*ended*/) {}
  // Called between two steps, where the run's state() is whole and a checkpoint of it resumes
  // to the same bits, and at each stage's end (stage_end). Called every step: keep it cheap. It
  // may throw to stop the run (an interrupt).
  virtual void on_safe_point(const DssRun&, bool /*stage_end*/) {}
};

class DssRun {
 public:
  DssRun(CaseSpec spec, RunObserver& observer);
  // Resumes a run from a checkpoint's state and engine; run_all() goes on from its position.
  DssRun(CaseSpec spec, RunObserver& observer, RunState state,
         std::unique_ptr<dem::Simulation> sim);
  ~DssRun();

  // Each stage runs from the position reached (its start, or where a checkpoint left it) to its
  // end, then moves the position to the next stage.
  void generate();
  void consolidate();
  void shear();
  // The stages from the position reached through `last` (a run stopped after consolidating can
  // go on from its checkpoint later).
  void run_all(Stage last = Stage::shear) {
    if (pos_.stage == Stage::generate && !pos_.finished) generate();
    if (last == Stage::generate) return;
    if (pos_.stage == Stage::consolidate && !pos_.finished) consolidate();
    if (last == Stage::consolidate) return;
    if (pos_.stage == Stage::shear && !pos_.finished) shear();
  }

  // Everything the run has changed apart from the engine (see run_state.hpp).
  RunState state() const;
  const RunPosition& position() const { return pos_; }
  bool started() const { return sim_ != nullptr; }

  const CaseSpec& spec() const { return spec_; }
  const ConsolidationResult& consolidation_result() const { return consolidation_; }
  const std::vector<Sample>& samples() const { return samples_; }
  const dem::Simulation& simulation() const { return *sim_; }
  double servo_max_error_Pa() const { return servo_max_error_Pa_; }
  std::int64_t servo_samples_outside_tolerance() const { return servo_outside_; }
  // The shear stage's references, cycle counters and records (constant volume, cyclic).
  const ShearState& shear_state() const { return shear_state_; }

 private:
  // The stages (generate_stage.cpp, consolidate_stage.cpp, shear_stage.cpp) work on the run's
  // state below through the helpers here.
  friend class GenerateStage;
  friend class PluviateStage;
  friend class ConsolidateStage;
  friend class ShearStage;

  // The readings every row holds; the shear stage adds its own columns.
  Sample take_sample(Stage stage) const;
  void record(const Sample& s);
  void progress(Stage stage, double fraction, const std::string& detail);
  void set_stage_materials(double ball_friction);
  void safe_point(bool stage_end = false) { observer_.on_safe_point(*this, stage_end); }
  void next_stage(Stage stage);

  CaseSpec spec_;
  RunObserver& observer_;
  std::unique_ptr<dem::Simulation> sim_;
  ConsolidationResult consolidation_;
  std::vector<Sample> samples_;
  double cap_area_m2_ = 0.0;
  double radius_m_ = 0.0;
  double initial_height_m_ = 0.0;
  double height_ref_m_ = 0.0;  // eps_v reference: h0 before shear, h_c during shear
  double solid_volume_m3_ = 0.0;
  double wall_dashpot_ = 0.0;  // normal dashpot of one ball-cap contact, N s/m
  double servo_max_error_Pa_ = 0.0;
  std::int64_t servo_outside_ = 0;
  RunPosition pos_;         // loop variables of the stages (run_state.hpp)
  ShearState shear_state_;  // the shear stage's step-to-step state (saved in RunState)
};

}  // namespace dss
