// CaseSpec: everything a DSS run needs, in SI units, as typed plain data. The TOML keys, units,
// defaults and bounds live in results/case_table.cpp (one line per key, the member it fills
// named there); the physics code never parses text. The defaults here are those of the table
// (tests/dss/case_keys_test.cpp holds them equal).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dem/material.hpp"
#include "dem/vec3.hpp"

namespace dss {

// The lateral boundary during shear: the paper's rigid cylinder that tilts about y, or a stack of
// rigid horizontal rings each translating in x with its height (NGI wire-reinforced membrane,
// ring-stack devices). Both are the same smooth cylinder until shearing starts.
enum class LateralBoundary { cylinder, rings };

// A ball of a specimen given ball by ball ([specimen] balls_file): its centre and its starting
// radius; it grows from there to the final radius (ball_diameter_m / 2), or with a grading it is
// the final radius.
struct GivenBall {
  std::int64_t id;  // the file's, written to outputs as the ball's id
  dem::Vec3 position_m;
  double radius_m;
};

// The balls' sizes: one diameter (ball_diameter_m), a lab's grading curve (gradation_file) or a
// log-normal grading by mass (d50_mm with uniformity_coefficient); dss/grading.hpp draws the balls.
enum class SizeForm : std::uint32_t { single_size, gradation_file, log_normal };

// One row of a grading curve: a sieve size and the fraction of the mass passing it (0 to 1).
struct SievePoint {
  double size_m;
  double passing;
};

struct GradingSpec {
  SizeForm form = SizeForm::single_size;
  // gradation_file: the file, as found from the working folder, and its rows in increasing size,
  // from the last row at 0 % to the first at 100 % (results/ reads and checks them; dss/ never
  // opens the file).
  std::string file;
  std::vector<SievePoint> points;
  // log_normal: D50 by mass and Cu = D60 / D10.
  double d50_m = 0.0;
  double uniformity = 0.0;
};

struct SpecimenSpec {
  double diameter_m = 0.070;
  double height_m = 0.020;
  double ball_diameter_m = 0.002;  // SizeForm::single_size
  GradingSpec grading;
  std::int64_t n_balls = 10000;
  double specific_gravity = 2.67;  // density = 1000 kg/m3 x specific gravity
  std::uint64_t seed = 1;
  LateralBoundary lateral = LateralBoundary::cylinder;
  double ring_height_m =
      0.002;  // rings: the consolidated height is split into rings about this high
  // A specimen given ball by ball: the file the balls were read from, as found from the working
  // folder ("": the balls are placed at random), and its balls, in the file's order (n_balls is
  // their count). results/ reads and checks them; dss/ never opens the file.
  std::string balls_file;
  std::vector<GivenBall> balls;
  double density_kg_m3() const { return 1000.0 * specific_gravity; }
  bool graded() const { return grading.form != SizeForm::single_size; }
};

// How the specimen is made: radius expansion (paper Fig. 4), or pluviation (the lab's: the balls
// rain in under gravity, settle, and the surface is levelled at the specimen height;
// docs/PHYSICS.md, "Pluviation").
enum class GenerationMethod : std::uint32_t { radius_expansion, pluviation };

// Radius expansion (paper Fig. 4): placed at radius r / radius_multiplier, grown to r over
// growth_steps, then cycled until the mean ball speed falls below settle_speed_m_s.
// Pluviation: the balls rain in at the speed of a fall from drop_height_m, deposition_rate_kg_m2_s
// of them per second and unit area of the opening, then settle to settle_speed_m_s.
struct GenerationSpec {
  GenerationMethod method = GenerationMethod::radius_expansion;
  double radius_multiplier = 0.0;  // 0: chosen so that the placement solid fraction is 0.25
  double friction = 0.0;           // ball-ball friction while growing and settling
  // Ball stiffness (normal and shear) while growing and settling; 0: the contact's. A fixed value
  // makes the specimen the same whatever [contact] stiffness follows (calibration compares runs
  // on one specimen).
  double stiffness_N_per_m = 0.0;
  std::int64_t growth_steps = 40000;
  double settle_speed_m_s = 1.0e-4;
  std::int64_t settle_max_steps = 100000;
  double dt_s = 0.5e-6;
  std::int64_t sample_every_steps = 2000;
  double drop_height_m = 0.170;            // pluviation: from the hopper to the specimen's top
  double deposition_rate_kg_m2_s = 100.0;  // pluviation: mass per second and m^2 of the opening
  // Gravity (g along -z) in consolidation and shear too; pluviation always rains under it.
  bool gravity = false;
};

struct ContactSpec {
  double normal_stiffness_N_per_m = 5.0e5;  // ball property K (series rule per contact)
  double shear_stiffness_N_per_m = 5.0e5;
  double friction = 0.2;
  dem::Damping damping{0.7, 0.0, 0.0};
  // Where PFC and LAMMPS differ (docs/PHYSICS.md, "Law details"); PFC's by default.
  dem::CoulombNormal coulomb_normal = dem::CoulombNormal::spring;
  dem::ShearRotation shear_rotation = dem::ShearRotation::keep_length;
  // The contact law; Hertz-Mindlin's elastic constants and restitution (1 where its damping is
  // not "viscous"); rolling resistance, either law (consolidation and shear; none while growing).
  dem::ContactModel model = dem::ContactModel::linear;
  double youngs_modulus_Pa = 70.0e9;
  double poisson_ratio = 0.25;
  double restitution = 0.5;
  double rolling_friction = 0.0;
  double rolling_damping_ratio = 0.0;
};

// The walls' own contact properties (their friction is the stage's: [consolidation] and [shear]).
// The Hertzian constants and the rolling damping default to [contact]'s (results/ resolves them
// as it reads the case), the rolling friction to 0; the model must be [contact]'s.
struct WallSpec {
  double normal_stiffness_N_per_m = 5.0e5;
  double shear_stiffness_N_per_m = 5.0e5;
  dem::ContactModel model = dem::ContactModel::linear;
  double youngs_modulus_Pa = 70.0e9;
  double poisson_ratio = 0.25;
  double restitution = 0.5;
  double rolling_friction = 0.0;
  double rolling_damping_ratio = 0.0;
};

struct ConsolidationSpec {
  double sigma_zz_Pa = 100.0e3;
  double platen_speed_m_s = 2.0e-3;  // each cap
  double dt_s = 1.0e-6;
  double wall_friction = 0.0;
  double servo_alpha = 0.5;  // PFC servo relaxation factor
  double servo_max_speed_m_s = 2.0e-3;
  double sigma_tolerance_Pa = 0.5e3;
  double unbalanced_ratio_tolerance = 1.0e-3;
  std::int64_t equilibrium_max_steps = 200000;
  std::int64_t sample_every_steps = 2000;
};

// drained: the servo holds sigma_zz; constant_volume: the caps are fixed in z (height held, the
// change of sigma'_zz is the equivalent excess pore pressure); cyclic: see CyclicSpec.
enum class ShearMode { drained, constant_volume, cyclic };

enum class CyclicControl { stress, strain };
enum class Waveform { sine, triangle };
// Which criteria make a cyclic test count as liquefied.
enum class LiquefactionCriterion { either, both, gamma, r_u };

// Cyclic shearing (ASTM D8296-like): the boundary shear stress follows CSR sigma'_zz0 w(f t)
// (stress control, a controller on the caps' shear drives the shear rate) or the shear strain
// follows gamma_a w(f t) (strain control), at constant volume or drained; w is a unit sine or
// triangle starting at 0 and rising.
struct CyclicSpec {
  CyclicControl control = CyclicControl::stress;
  bool constant_volume = true;     // drainage: constant volume (true) or drained
  double csr = 0.1;                // tau_cyc / sigma'_zz0 (stress control)
  double gamma_amplitude = 0.005;  // single amplitude, fraction (strain control)
  Waveform waveform = Waveform::sine;
  double frequency_Hz = 50.0;
  std::int64_t cycles = 20;  // cycles to apply at most
  std::int64_t samples_per_cycle = 100;
  double liquefaction_gamma_sa = 0.0375;  // single-amplitude shear strain, fraction
  double liquefaction_r_u = 0.95;
  LiquefactionCriterion criterion = LiquefactionCriterion::either;
  bool stop_at_liquefaction = true;
  double controller_alpha =
      0.5;  // fraction of the tau error the caps' contacts take up per step (as the servo)
  double max_rate_per_s = 10.0;  // |d gamma / dt| the controller may ask for
};

struct ShearSpec {
  ShearMode mode = ShearMode::drained;
  double rate_per_s = 2.5;  // rotation rate of the lateral wall, rad/s
  double dt_s = 0.5e-6;
  double gamma_max = 0.10;  // final boundary shear strain (fraction, not %)
  double cap_friction = 10.0;
  double lateral_friction = 0.0;
  double sigma_tolerance_Pa = 0.5e3;
  // A loose specimen contracts while sheared faster than a slow servo can follow: the caps' shear
  // speed gamma_dot h / 2 is ~24 mm/s, and the servo may move at up to twice that.
  double servo_max_speed_m_s = 0.050;
  // Integral time of the caps' servo while shearing (apparatus.hpp, CapServo); 0: proportional
  // only, as PFC's servo. The proportional servo's own response time is ~0.03 ms at K = 5e5.
  double servo_integral_time_s = 0.3e-3;
  double sample_every_gamma = 2.5e-4;  // history row every 0.025 % of strain
  CyclicSpec cyclic;                   // used when mode is cyclic
  // Constant volume with the tilted cylinder: false, the caps stay fixed in z (constant height,
  // ASTM D6528), though the cylinder then holds pi R^2 h / cos(theta), more as it tilts; true, the
  // caps close symmetrically to h_0 cos(theta), which holds that volume. (Rings: h is the volume.)
  bool cylinder_holds_volume = false;
};

struct MeasurementSpec {
  double sphere_radius_m = 0.008;
};

struct OutputSpec {
  std::vector<double> snapshot_gamma;  // strains (fractions) for force chains and VTK
  bool vtk = true;
  // balls_generated.csv and balls_consolidated.csv (ball CSV: id, centre, radius) at the end of
  // generation and of consolidation, each a specimen that [specimen] balls_file can start from.
  bool balls_csv = false;
  // Force-chain files and VTK snapshots hold only the balls whose centres lie within a slab this
  // thick about the x-z mid-plane (io/snapshot_slab.hpp), and the contacts between two of them;
  // 0: every ball.
  double snapshot_slab_m = 0.0;
};

struct CaseSpec {
  std::string id;
  SpecimenSpec specimen;
  GenerationSpec generation;
  ContactSpec contact;
  WallSpec walls;
  ConsolidationSpec consolidation;
  ShearSpec shear;
  MeasurementSpec measurement;
  OutputSpec output{{0.0, 0.04}, true};
  double scale = 1.0;  // --scale applied (diameter and height multiplied by it)
};

// "drained", "constant_volume" or "cyclic", as in case files.
const char* shear_mode_name(ShearMode m);
// The mode of such a name; nullopt for any other text.
std::optional<ShearMode> shear_mode_from_name(const std::string& name);

// Applies --scale S: diameter, height and measurement sphere radius times S, balls times S^3
// (scale_case refuses a given specimen, which cannot be scaled).
void apply_scale(CaseSpec& spec, double scale);

}  // namespace dss
