// What a case can physically ask for: how full the specimen is, how many balls fit, the critical
// time step of its contacts. Used to refuse impossible cases before any work starts.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/time_step.hpp"
#include "dss/case_spec.hpp"

namespace dss {

// Radius expansion into a rigid box cannot pass random close packing of equal spheres (0.64):
// beyond it, growth can only press the balls into each other. The refusal limit for the fill
// fraction N v_ball / V_specimen at the final radius is that bound; below it, how full a given
// cylinder can be grown (its walls loosen the layers next to them) is measured, not guessed
// (docs/VALIDATION.md, the preparation study), and a growth that jams shows in the run's own
// overlap check.
inline constexpr double kMaxFillFraction = 0.64;
// Random sequential placement jams near 0.38; placing at 0.25 keeps it quick.
inline constexpr double kPlacementFillFraction = 0.25;
// A chosen placement radius that asks for more than this is refused: above it the search for
// free spots slows sharply and may not finish.
inline constexpr double kMaxPlacementFillFraction = 0.35;

double specimen_volume_m3(const SpecimenSpec& s);
// The balls' final volume over the specimen's (a grading's: n_balls times the mean ball volume by
// number; a given graded specimen's: its balls' own).
double fill_fraction(const SpecimenSpec& s);
// The most balls (of the mean volume) for a fill fraction of kMaxFillFraction.
std::int64_t max_balls(const SpecimenSpec& s);

// The placement radius divisor: the case's, or the one giving kPlacementFillFraction.
double radius_multiplier(const CaseSpec& spec);
// The smallest radius the balls start the generation from (the lightest ball, which sets the
// stage's critical time step): r / radius_multiplier (r the smallest final radius of a grading),
// or a given specimen's smallest radius.
double start_radius_m(const CaseSpec& spec);
// The smallest final radius (the lightest ball of consolidation and shear, which sets their
// critical time step): a single size's, a grading's smallest, a given graded specimen's smallest.
double final_smallest_radius_m(const SpecimenSpec& s);

// The radius the generation grows its balls to from `placement_radius_m` (the largest placed
// ball's, or a given specimen's smallest): a single size's final radius; placed graded balls grow
// by one factor, the radius multiplier, so the largest's final radius.
double growth_target_radius_m(const CaseSpec& spec, double placement_radius_m);
// The neighbour list's skin: a tenth of the diameter of a single size; with a grading, a tenth of
// its smallest diameter (docs/PERFORMANCE.md, "Polydisperse").
double neighbour_skin_m(const SpecimenSpec& s);

// The balls' material table of a stage: the case's contact law with the stage's friction and
// rolling friction (growth has neither).
dem::MaterialTable ball_materials(const CaseSpec& spec, double friction, double rolling_friction);

// Hertz-Mindlin: the overlap ratio delta / R* of two balls at which the bounds below take the
// contacts' stiffness, that of a force pi d^2 sigma_zz (the consolidation's target): about three
// times the mean contact force pi d^2 sigma / (phi Z) of a packing of solid fraction phi ~ 0.6 and
// coordination Z ~ 5 (docs/PHYSICS.md). The linear law ignores it.
double expected_overlap_ratio(const CaseSpec& spec);

// The Rayleigh time step of the case's balls (dem::rayleigh_time_step; infinite for the linear
// law), reported beside the bounds.
double rayleigh_time_step(const CaseSpec& spec, double ball_radius_m);

// The case as the generation stage sees it: [generation] stiffness_N_per_m, where given, in
// place of the contact stiffness.
CaseSpec generation_stage_spec(const CaseSpec& spec);
// The case as a pluviation's time-step bounds see it: Hertzian contacts at the overlap of a
// head-on impact of two of the smallest balls at the speed of a fall from the hopper to the
// bottom cap, when that overlap is larger than consolidation's (expected_overlap_ratio is then
// taken at a target stress that gives it); the linear law's stiffness has no overlap in it.
CaseSpec pluviation_stage_spec(const CaseSpec& spec);

// Critical time step for balls of the given radius against each other and the case's walls, in
// an assembly (dem::assembly_time_step with the design coordination): a DSS specimen is dense.
// An upper bound on the frequency, so a step above it may still run stably (docs/PHYSICS.md
// gives the limits measured on consolidated specimens).
dem::CriticalTimeStep critical_time_step(const CaseSpec& spec, double ball_radius_m);

// The bound of one contact of the stiffest kind alone (dem::critical_time_step): every
// consolidated specimen has such contacts, so a step above it is certainly unstable.
dem::CriticalTimeStep single_contact_time_step(const CaseSpec& spec, double ball_radius_m);

// The coordination at which the assembly bound meets the stability limits measured on
// consolidated specimens of the reference case (tools/dt_stability.py, docs/PHYSICS.md): at
// K = 500 kN/m with the shear dashpot at 0, 0.35 and 0.7, the largest stable step lies at an
// effective coordination of 3.1 to 3.2 and the smallest unstable one at 2.79 to 2.85; at 50 kN/m
// (denser when consolidated) at 3.5 and 3.1 to 3.2. A step above the bound at 2.75 is refused: in
// each configuration measured, a step at most that large (relative to its bound) was shown to be
// unstable. (No Z refuses every unstable step measured and no stable one: the ranges overlap.)
inline constexpr double kMeasuredCoordination = 2.75;

// Each stage's time step and its bounds: the assembly bound at the design coordination (above it
// a case is warned about) and the refusal limit (above it the stage is unstable). Consolidation
// and shear: the refusal limit is the assembly bound at kMeasuredCoordination. Generation: the
// balls are only dense at the end of growth, at the final radius, while a pair may collide at the
// placement radius at any time: the smaller of the single-contact bound at the placement radius
// and the measured assembly bound at the final radius; the warning uses the placement radius.
struct StageTimeStep {
  const char* section;  // "generation", "consolidation", "shear"
  double dt_s;
  dem::CriticalTimeStep assembly, refusal;
  dem::CriticalTimeStep single_contact;  // of the stage's lightest ball, for reference
};
std::vector<StageTimeStep> stage_time_steps(const CaseSpec& spec);

}  // namespace dss
