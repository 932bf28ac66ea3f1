// Pluviation (docs/PHYSICS.md, "Pluviation"): what the rain is made of and where it falls. The
// balls are inserted in batches at random free places of an insertion zone above the mould's
// open top, each with the downward speed of a free fall from the hopper, drop_height_m above the
// specimen's top; gravity takes them down the mould (the lateral cylinder, longer than any
// specimen) onto the bottom cap. Once they rest, the balls whose centres lie above the specimen
// height are removed (the lab's vacuum) and the top cap is placed on the highest ball left.
//
// Everything here is a function of the case and the batch number: a run resumed from a
// checkpoint inserts the same balls at the same steps (no random state to keep). The engine is
// not touched here (src/dss/pluviate_stage.cpp adds and removes the balls), so the case checks
// can plan the rain without it.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/particles.hpp"
#include "dss/case_spec.hpp"

namespace dss {

inline constexpr double kGravity_m_s2 = 9.81;  // along -z
// The rained balls would fill the specimen height plus one largest diameter at this solid
// fraction (random close packing, denser than any poured packing): so the rain overfills.
inline constexpr double kRainFillFraction = 0.64;
// The deposit's top stays below the height the rained balls fill at this solid fraction (looser
// than any poured packing of spheres, random loose packing being ~0.55): the insertion zone
// starts one largest diameter above it.
inline constexpr double kLooseFillFraction = 0.5;
// The insertion zone is this many largest diameters deep.
inline constexpr double kZoneDepthOverDmax = 4.0;
// The most of the insertion zone a batch may fill (the falling stream's solid fraction): random
// sequential placement slows sharply towards its jamming near 0.38.
inline constexpr double kMaxStreamFillFraction = 0.2;

struct RainPlan {
  std::int64_t balls = 0;  // rained in all, in batches of batch_mass_kg every steps_per_batch
  std::int64_t steps_per_batch = 0;
  double batch_mass_kg = 0.0;   // the deposition rate times the opening's area and the interval
  double z_specimen_top_m = 0;  // the levelling height: the specimen's top, z = height / 2
  double zone_bottom_m = 0.0;   // the insertion zone
  double zone_top_m = 0.0;
  double lid_m = 0.0;           // the top cap while raining, above the zone
  double drop_speed_m_s = 0.0;  // sqrt(2 g drop_height): the speed at the specimen's top
  double stream_fill = 0.0;     // a batch's solid volume over the zone's
};

RainPlan rain_plan(const CaseSpec& spec);

// The downward speed of a ball in free fall from the hopper at height z: at the specimen's top it
// is sqrt(2 g drop_height), higher up the fall inside the zone is less.
double fall_speed_m_s(const CaseSpec& spec, const RainPlan& plan, double z_m);

// The rained balls' final diameters in the order they fall: one size, or the grading drawn by
// number for `plan.balls` balls and shuffled from the seed (so that every batch holds the grading).
std::vector<double> rain_diameters(const CaseSpec& spec, const RainPlan& plan);

// The first ball of each batch (one entry more than batches, the last the count): ball i falls in
// the batch its mass before it, sum of m_k for k < i, reaches in units of batch_mass_kg.
std::vector<std::int64_t> batch_starts(const CaseSpec& spec, const RainPlan& plan,
                                       const std::vector<double>& diameters_m);

// Batch `batch` of the rain (ids from 1 in the order of the rain, tags from 0), each ball at a
// random place of the zone clear of every other ball, `present` ones included, moving down at
// fall_speed_m_s. Throws SimulationFailure if the zone has no room (the deposit reached it).
dem::Particles rain_batch(const dem::Particles& present, const CaseSpec& spec, const RainPlan& plan,
                          const std::vector<double>& diameters_m,
                          const std::vector<std::int64_t>& starts, std::int64_t batch);

}  // namespace dss
