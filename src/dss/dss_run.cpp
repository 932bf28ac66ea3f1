#include "dss/dss_run.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "dem/contacts.hpp"
#include "dem/diagnostics.hpp"
#include "dss/consolidate_stage.hpp"
#include "dss/feasibility.hpp"
#include "dss/generate_stage.hpp"
#include "dss/measurement_sphere.hpp"
#include "dss/shear_stage.hpp"

namespace dss {

DssRun::DssRun(CaseSpec spec, RunObserver& observer) : spec_(std::move(spec)), observer_(observer) {
  radius_m_ = 0.5 * spec_.specimen.diameter_m;
  cap_area_m2_ = std::numbers::pi * radius_m_ * radius_m_;
  initial_height_m_ = height_ref_m_ = spec_.specimen.height_m;
}

DssRun::DssRun(CaseSpec spec, RunObserver& observer, RunState st,
               std::unique_ptr<dem::Simulation> sim)
    : spec_(std::move(spec)), observer_(observer), sim_(std::move(sim)) {
  consolidation_ = st.consolidation;
  samples_ = std::move(st.samples);
  cap_area_m2_ = st.cap_area_m2;
  radius_m_ = st.radius_m;
  initial_height_m_ = st.initial_height_m;
  height_ref_m_ = st.height_ref_m;
  solid_volume_m3_ = st.solid_volume_m3;
  wall_dashpot_ = st.wall_dashpot;
  servo_max_error_Pa_ = st.servo_max_error_Pa;
  servo_outside_ = st.servo_outside;
  pos_ = st.position;
  shear_state_ = st.shear;
}

DssRun::~DssRun() = default;

void DssRun::generate() {
  GenerateStage(*this).run();
}

void DssRun::consolidate() {
  ConsolidateStage(*this).run();
}

void DssRun::shear() {
  ShearStage(*this).run();
}

RunState DssRun::state() const {
  RunState st;
  st.position = pos_;
  st.consolidation = consolidation_;
  st.samples = samples_;
  st.cap_area_m2 = cap_area_m2_;
  st.radius_m = radius_m_;
  st.initial_height_m = initial_height_m_;
  st.height_ref_m = height_ref_m_;
  st.solid_volume_m3 = solid_volume_m3_;
  st.wall_dashpot = wall_dashpot_;
  st.servo_max_error_Pa = servo_max_error_Pa_;
  st.servo_outside = servo_outside_;
  st.shear = shear_state_;
  return st;
}

void DssRun::next_stage(Stage stage) {
  observer_.on_stage_end(*this, pos_.stage);
  const RunPosition done = pos_;
  pos_ = RunPosition{};
  pos_.stage = stage;
  pos_.placement_radius_m = done.placement_radius_m;
  pos_.finished = stage == done.stage;  // the last stage names itself: the run is over
  safe_point(true);
}

void DssRun::set_stage_materials(double ball_friction) {
  sim_->set_materials(ball_materials(spec_, ball_friction, spec_.contact.rolling_friction));
}

void DssRun::progress(Stage stage, double fraction, const std::string& detail) {
  observer_.on_progress({stage, std::clamp(fraction, 0.0, 1.0), detail, sim_->step_count()});
}

Sample DssRun::take_sample(Stage stage) const {
  const dem::Simulation& sim = *sim_;
  const BoundaryReadings b = read_boundary(sim, cap_area_m2_, radius_m_);
  const SphereMeasurement ms = measure_sphere(sim, {}, spec_.measurement.sphere_radius_m);
  Sample s;
  s.stage = stage;
  s.step = sim.step_count();
  s.time_s = sim.time_s();
  s.gamma = stage == Stage::shear ? std::tan(b.tilt_rad) : 0.0;
  s.tau_xz_Pa = b.tau_xz_Pa;
  s.sigma_zz_Pa = b.sigma_zz_Pa;
  s.stress_ratio = b.sigma_zz_Pa > 0.0 ? b.tau_xz_Pa / b.sigma_zz_Pa : 0.0;
  s.eps_v = (height_ref_m_ - b.height_m) / height_ref_m_;
  // 0 while the sphere holds no solid (a pluviation's rain has not reached it), as the other
  // ratios of nothing are.
  s.void_ratio = ms.porosity < 1.0 ? ms.void_ratio() : 0.0;
  s.sigma_xx_ms_Pa = ms.stress_Pa[0][0];
  s.sigma_yy_ms_Pa = ms.stress_Pa[1][1];
  s.sigma_zz_ms_Pa = ms.stress_Pa[2][2];
  s.tau_xz_ms_Pa = ms.stress_Pa[0][2];
  s.k_ms = s.sigma_zz_ms_Pa > 0.0 ? s.sigma_xx_ms_Pa / s.sigma_zz_ms_Pa : 0.0;
  s.sigma1_angle_rad = ms.sigma1_angle_rad();
  s.fabric_angle_rad = ms.strong_fabric.angle_rad();
  s.k_wall = b.sigma_zz_Pa > 0.0 ? b.lateral_pressure_Pa / b.sigma_zz_Pa : 0.0;
  s.coordination = dem::contact_counts(sim).coordination();
  s.unbalanced_ratio = dem::unbalanced_force_ratio(sim);
  s.sigma_top_Pa = b.sigma_top_Pa;
  s.sigma_bottom_Pa = b.sigma_bottom_Pa;
  s.lateral_pressure_Pa = b.lateral_pressure_Pa;
  s.height_m = b.height_m;
  s.void_ratio_global = b.volume_m3 / solid_volume_m3_ - 1.0;
  s.kinetic_energy_J = dem::energies(sim).kinetic_J;
  return s;
}

void DssRun::record(const Sample& s) {
  samples_.push_back(s);
  observer_.on_sample(s);
}

}  // namespace dss
