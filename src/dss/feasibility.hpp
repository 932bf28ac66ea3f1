// What a case can physically ask for: how full the specimen is, how many balls fit, the critical
// time step of its contacts. Used to refuse impossible cases before any work starts.
#pragma once

#include <cstdint>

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
double fill_fraction(const SpecimenSpec& s);
std::int64_t max_balls(const SpecimenSpec& s);

// The placement radius divisor: the case's, or the one giving kPlacementFillFraction.
double radius_multiplier(const CaseSpec& spec);
// The smallest radius the balls start the generation from (the lightest ball, which sets the
// stage's critical time step): r / radius_multiplier, or a given specimen's smallest radius.
double start_radius_m(const CaseSpec& spec);

dem::MaterialTable ball_materials(const CaseSpec& spec, double friction);

// The case as the generation stage sees it: [generation] stiffness_N_per_m, where given, in
// place of the contact stiffness.
CaseSpec generation_stage_spec(const CaseSpec& spec);

// Critical time step for balls of the given radius against each other and the case's walls, in
// an assembly (dem::assembly_time_step with the design coordination): a DSS specimen is dense.
dem::CriticalTimeStep critical_time_step(const CaseSpec& spec, double ball_radius_m);

}  // namespace dss
