// The case file's keys, one table per section, in file order (see case_keys.hpp). Checks that
// span keys or sections (the balls fit, the time steps are stable) are in case_config.cpp.
#include <fmt/format.h>

#include <cstdint>
#include <filesystem>
#include <limits>

#include "dss/feasibility.hpp"
#include "dss/grading.hpp"
#include "io/scene_config.hpp"
#include "results/case_keys.hpp"

namespace results {

namespace {

using dss::CaseSpec;
using io::Bounds;

constexpr std::int64_t kNoMax = INT64_MAX;
constexpr Bounds kPositive = {0.0, 1e308, true, false}, kNonNegative = {0.0, 1e308, false, false};
constexpr Bounds kUpToOne = {0.0, 1.0, true, false};  // (0, 1]
constexpr Bounds kUnit = {0.0, 1.0, false, false};    // [0, 1]

std::vector<Key<CaseSpec>> top_keys() {
  Key<CaseSpec> id{
      [](io::TableReader& t, CaseSpec& c) {
        c.id = t.required_string("id");
        if (c.id.empty() || c.id.find_first_of("/\\ \t") != std::string::npos) {
          throw io::InputError(t.where("id") + fmt::format(": found \"{}\", expected a non-empty "
                                                           "name without spaces or slashes",
                                                           c.id));
        }
      },
      [](const CaseSpec& c) { return fmt::format("id = \"{}\"\n", c.id); },
      {"id", "", "required", "",
       "name without spaces or slashes; the paper's IDs, e.g. `K5e5-F0.2-100-D-M`"}};
  return {id};
}

// [specimen] balls_file: the name, found beside the case file; case_config.cpp reads the balls
// (given_specimen.cpp) once the whole case is read, since their checks span keys.
Key<dss::SpecimenSpec> balls_file_key() {
  return {
      [](io::TableReader& t, dss::SpecimenSpec& s) {
        if (!t.has("balls_file")) return;
        const std::string name = t.string("balls_file", "");
        if (name.empty()) {
          throw io::InputError(t.where("balls_file") +
                               ": found \"\", expected the name of a ball CSV file (or no "
                               "balls_file: the balls are placed at random)");
        }
        const std::filesystem::path p(name);
        s.balls_file =
            p.is_absolute()
                ? name
                : (std::filesystem::path(t.file()).parent_path() / p).lexically_normal().string();
      },
      [](const dss::SpecimenSpec& s) -> std::string {
        if (s.balls_file.empty()) return "";
        std::string quoted;
        for (char c : s.balls_file) {
          if (c == '"' || c == '\\') quoted += '\\';
          quoted += c;
        }
        return fmt::format("balls_file = \"{}\"\n", quoted);
      },
      {"balls_file", "", "none", "",
       "a ball CSV (`id,x_m,y_m,z_m,radius_m`, SI), relative to the case file: the run starts "
       "from its centres and radii instead of random placement; `n_balls` is its count, "
       "`--scale` is refused (see [A given specimen](#a-given-specimen-specimen-balls_file))"}};
}

// A path key of [specimen], found beside the case file.
std::string path_beside(const io::TableReader& t, const std::string& name) {
  const std::filesystem::path p(name);
  return p.is_absolute()
             ? name
             : (std::filesystem::path(t.file()).parent_path() / p).lexically_normal().string();
}

std::string quoted(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return "\"" + out + "\"";
}

// The balls' sizes, one of three forms (dss::SizeForm): ball_diameter_mm (the default, 2 mm),
// gradation_file, or d50_mm with uniformity_coefficient. case_config.cpp reads the gradation
// file's rows (io/gradation_csv) once the whole case is read.
Key<dss::SpecimenSpec> sizes_key() {
  return {
      [](io::TableReader& t, dss::SpecimenSpec& s) {
        const bool single = t.has("ball_diameter_mm"), file = t.has("gradation_file"),
                   log_normal = t.has("d50_mm") || t.has("uniformity_coefficient");
        if (single + file + log_normal > 1) {
          const std::string second = single && file    ? "gradation_file"
                                     : t.has("d50_mm") ? "d50_mm"
                                                       : "uniformity_coefficient";
          throw io::InputError(
              t.where(second) +
              fmt::format(": found {} together with {}, expected exactly one form of the balls' "
                          "sizes: ball_diameter_mm (one size), gradation_file (a grading "
                          "curve), or d50_mm with uniformity_coefficient (a log-normal grading)",
                          second, single ? "ball_diameter_mm" : "gradation_file"));
        }
        s.grading = dss::GradingSpec{};
        if (file) {
          const std::string name = t.string("gradation_file", "");
          if (name.empty()) {
            throw io::InputError(t.where("gradation_file") +
                                 ": found \"\", expected the name of a gradation CSV file "
                                 "(header size_mm,percent_passing)");
          }
          s.grading.form = dss::SizeForm::gradation_file;
          s.grading.file = path_beside(t, name);
          s.ball_diameter_m = 0.0;
        } else if (log_normal) {
          for (const char* key : {"d50_mm", "uniformity_coefficient"}) {
            if (!t.has(key)) {
              const char* other = key[0] == 'd' ? "uniformity_coefficient" : "d50_mm";
              throw io::InputError(fmt::format(
                  "{}: found {} without {}, expected both (a log-normal grading by mass: its "
                  "median size D50 and its uniformity Cu = D60 / D10)",
                  t.where(other), other, key));
            }
          }
          s.grading.form = dss::SizeForm::log_normal;
          s.grading.d50_m = kMm.to_si * t.number("d50_mm", 0.0, kPositive);
          s.grading.uniformity = t.number("uniformity_coefficient", 0.0, {1.0, 1e308, true, false});
          s.ball_diameter_m = 0.0;
        } else {
          s.ball_diameter_m = kMm.to_si * t.number("ball_diameter_mm", 2.0, kPositive);
        }
      },
      [](const dss::SpecimenSpec& s) -> std::string {
        switch (s.grading.form) {
          case dss::SizeForm::gradation_file:
            return "gradation_file = " + quoted(s.grading.file) + "\n";
          case dss::SizeForm::log_normal:
            return fmt::format("d50_mm = {}\nuniformity_coefficient = {}\n",
                               real_text(s.grading.d50_m / kMm.to_si),
                               real_text(s.grading.uniformity));
          case dss::SizeForm::single_size:
            break;
        }
        return fmt::format("ball_diameter_mm = {}\n", real_text(s.ball_diameter_m / kMm.to_si));
      },
      {"ball_diameter_mm", kMm.name, "2", "> 0",
       "one size for every ball (or a grading: the next keys); less than the height and "
       "diameter; the final diameter of a `balls_file`'s balls"}};
}

std::vector<Key<dss::SpecimenSpec>> specimen_keys() {
  using S = dss::SpecimenSpec;
  using dss::LateralBoundary;
  return {
      number(&S::diameter_m, "diameter_mm", kMm, 70.0, kPositive),
      number(&S::height_m, "height_mm", kMm, 20.0, kPositive,
             "the height the balls are generated in"),
      sizes_key(),
      documented<S>(
          "gradation_file", "none", "",
          fmt::format("instead of `ball_diameter_mm`, a grading: a CSV `size_mm,"
                      "percent_passing` (sieve size, % passing by mass, as a lab "
                      "reports it), relative to the case file, from 0 % at the "
                      "smallest size to 100 % at the largest; d_max / d_min at most "
                      "{:g}, the height at least {:g} d_max and the diameter {:g} "
                      "d_max ([MATERIALS.md](MATERIALS.md#size-distributions))",
                      dss::kMaxSizeRatio, dss::kMinHeightOverDmax, dss::kMinDiameterOverDmax)),
      Key<S>{nullptr,
             nullptr,
             {"d50_mm", kMm.name, "none", "> 0",
              "instead of `ball_diameter_mm`, with `uniformity_coefficient`: a log-normal "
              "grading by mass, D50 its median (cut at ±2σ)"}},
      documented<S>("uniformity_coefficient", "none", "> 1",
                    "Cu = D60 / D10 of the log-normal grading; σ of ln d = ln Cu / 1.4256, "
                    "d_max / d_min = Cu^2.806"),
      integer(&S::n_balls, "n_balls", 10000, 1, 50'000'000,
              fmt::format("the number of balls, with a grading too; refused if they would fill "
                          "more than {:.2f} of the specimen; with a `balls_file`, the file's "
                          "count (a different value is refused); not used by pluviation, whose "
                          "rain overfills the height (PHYSICS.md)",
                          dss::kMaxFillFraction)),
      number(&S::specific_gravity, "specific_gravity", kNoUnit, 2.67, kPositive,
             "density 1000 × this, kg/m³"),
      integer(&S::seed, "seed", 1, 0, kNoMax,
              "same seed, same specimen (no effect with a `balls_file`)"),
      choice(&S::lateral, "lateral",
             {{"cylinder", LateralBoundary::cylinder}, {"rings", LateralBoundary::rings}},
             "cylinder",
             "lateral boundary while shearing: the paper's rigid cylinder, tilting about y, or a "
             "stack of rigid horizontal rings, each translating in x with its height; both are the "
             "same smooth cylinder until shearing starts ([MODES.md](MODES.md))"),
      number(&S::ring_height_m, "ring_height_mm", kMm, 2.0, kPositive,
             "`\"rings\"`: the consolidated height is split into round(h_c / this) equal rings"),
      balls_file_key(),
  };
}

void check_radius_multiplier(const io::TableReader& t, const std::string& key, double v) {
  if (v != 0.0 && v < 1.0) {
    throw io::InputError(t.where(key) +
                         fmt::format(": found {}, expected 0 (automatic) or a number >= 1", v));
  }
}

std::vector<Key<dss::GenerationSpec>> generation_keys() {
  using S = dss::GenerationSpec;
  using dss::GenerationMethod;
  return {
      choice(&S::method, "method",
             {{"radius_expansion", GenerationMethod::radius_expansion},
              {"pluviation", GenerationMethod::pluviation}},
             "radius_expansion",
             "radius_expansion: placed small, grown, settled without gravity (the paper's); "
             "pluviation: rained in under gravity through the mould's open top, settled, levelled "
             "at `height_mm` ([MATERIALS.md](MATERIALS.md#preparing-a-specimen-by-pluviation)); "
             "not with a `balls_file`"),
      shown_default(number(&S::radius_multiplier, "radius_multiplier", kNoUnit, 0.0, kNonNegative,
                           "0 (automatic) or ≥ 1; placement at radius r / m; automatic fills "
                           "0.25 of the volume; not used with a `balls_file` or pluviation",
                           check_radius_multiplier),
                    "0 (auto)"),
      number(&S::friction, "friction", kNoUnit, 0.0, kNonNegative,
             "ball–ball friction while growing and settling (radius expansion; pluviation rains "
             "with `[contact]`'s friction and rolling friction)"),
      shown_default(number(&S::stiffness_N_per_m, "stiffness_N_per_m", kNPerM, 0.0, kNonNegative,
                           "ball stiffness (normal and shear) while growing and settling; a "
                           "fixed value keeps the specimen the same whatever `[contact]` "
                           "stiffness follows (see CALIBRATION.md); not used by pluviation"),
                    "0 (= `[contact]`'s)"),
      integer(&S::growth_steps, "growth_steps", 40000, 1, kNoMax,
              "with a `balls_file`, each ball grows from its own radius; no growth (nor settling) "
              "when every radius is already the final one; not used by pluviation"),
      number(&S::settle_speed_m_s, "settle_speed_mm_per_s", kMmPerS, 0.1, kPositive,
             "mean ball speed that ends settling"),
      integer(&S::settle_max_steps, "settle_max_steps", 100000, 0, kNoMax),
      number(&S::dt_s, "dt_s", kSeconds, 0.5e-6, kPositive,
             "refused above the measured stability limit, warned above the assembly bound for the "
             "placement radius (a `balls_file`'s smallest); PHYSICS.md"),
      integer(&S::sample_every_steps, "sample_every_steps", 2000, 1, kNoMax,
              "history rows while generating"),
      number(&S::drop_height_m, "drop_height_mm", kMm, 170.0, kPositive,
             "pluviation: the fall from the hopper to the specimen's top; the balls cross it at "
             "√(2 g h) (170 mm: 1.83 m/s); at least the insertion zone's top above the specimen "
             "([PHYSICS.md](PHYSICS.md#pluviation))"),
      number(&S::deposition_rate_kg_m2_s, "deposition_rate_kg_per_m2_s", kKgPerM2S, 100.0,
             kPositive,
             "pluviation: the rain's intensity, mass per second and area of the opening; lower "
             "is slower and closer to a lab's; refused where the falling stream would fill more "
             "than 0.2 of its volume ([MATERIALS.md](MATERIALS.md#preparing-a-specimen-by-"
             "pluviation))"),
      flag(&S::gravity, "gravity", false,
           "g = 9.81 m/s² along −z in consolidation and shear too (pluviation always rains under "
           "it; radius expansion grows without it)"),
  };
}

// A key that only one contact model takes: written only under that model (the other's reader
// refuses it, see contact_model_key()).
template <class S>
Key<S> of_model(dem::ContactModel model, Key<S> k) {
  const auto write = k.write;
  k.write = [=](const S& s) { return s.model == model ? write(s) : std::string(); };
  return k;
}

// A [walls] number that defaults to [contact]'s: NaN until results/case_config.cpp resolves it.
template <class S>
Key<S> number_or_contact(double S::*m, std::string name, Unit unit, io::Bounds bounds,
                         std::string help = {}) {
  return {[=](io::TableReader& t, S& s) {
            s.*m = t.has(name) ? unit.to_si * t.number(name, 0.0, bounds)
                               : std::numeric_limits<double>::quiet_NaN();
          },
          [=](const S& s) { return fmt::format("{} = {}\n", name, real_text(s.*m / unit.to_si)); },
          {name, unit.name, "= `[contact]`'s", describe_bounds(bounds), help}};
}

// [contact] model, read before the keys it rules on: each model refuses the other's keys.
Key<dss::ContactSpec> contact_model_key() {
  Key<dss::ContactSpec> k = choice(
      &dss::ContactSpec::model, "model", io::contact_model_names(),
      io::contact_model_names().front().first,
      "the contact law: linear springs (PFC), or Hertz's normal force with Mindlin's tangential "
      "stiffness from `youngs_modulus_Pa` and `poisson_ratio`, damped by `restitution` "
      "([PHYSICS.md](PHYSICS.md#hertz-mindlin)); each refuses the other's keys");
  const auto read = k.read;
  k.read = [=](io::TableReader& t, dss::ContactSpec& c) {
    read(t, c);
    io::refuse_keys_of_other_model(t, c.model, {"stiffness_N_per_m", "shear_stiffness_N_per_m"});
  };
  return k;
}

// Damping is three keys read together (io::read_damping, shared with scene files): the kind
// decides what the ratios mean. Under Hertz-Mindlin, damping = "viscous" takes `restitution` in
// place of the ratios (io::read_contact_damping).
Key<dss::ContactSpec> damping_key() {
  return {
      [](io::TableReader& t, dss::ContactSpec& c) {
        bool dashpots = true;
        c.damping = io::read_contact_damping(t, c.model, dashpots);
        if (c.model == dem::ContactModel::hertz_mindlin) {
          c.restitution =
              dashpots ? t.number("restitution", c.restitution, io::restitution_bounds()) : 1.0;
        }
      },
      [](const dss::ContactSpec& c) {
        if (c.damping.local_alpha > 0.0) {
          return fmt::format("damping = \"local\"\ndamping_ratio = {}\n",
                             real_text(c.damping.local_alpha));
        }
        if (c.model == dem::ContactModel::hertz_mindlin) {
          return fmt::format("damping = \"viscous\"\nrestitution = {}\n", real_text(c.restitution));
        }
        if (c.damping.normal_ratio == 0.0 && c.damping.shear_ratio == 0.0) {
          return fmt::format("damping = \"none\"\ndamping_ratio = {}\n",
                             real_text(c.damping.normal_ratio));
        }
        return fmt::format("damping = \"viscous\"\ndamping_ratio = {}\nshear_damping_ratio = {}\n",
                           real_text(c.damping.normal_ratio), real_text(c.damping.shear_ratio));
      },
      {"damping", "", "`\"viscous\"`", describe_choices({"viscous", "local", "none"}), ""}};
}

std::vector<Key<dss::ContactSpec>> contact_keys() {
  using S = dss::ContactSpec;
  using dem::ContactModel;
  return {
      contact_model_key(),
      of_model(ContactModel::linear,
               number(&S::normal_stiffness_N_per_m, "stiffness_N_per_m", kNPerM, 5.0e5, kPositive,
                      "linear: ball property K (series rule per contact)")),
      of_model(ContactModel::linear,
               number_defaulting_to(&S::shear_stiffness_N_per_m, "shear_stiffness_N_per_m", kNPerM,
                                    &S::normal_stiffness_N_per_m, "`stiffness_N_per_m`", kPositive,
                                    "linear")),
      of_model(
          ContactModel::hertz_mindlin,
          number(&S::youngs_modulus_Pa, "youngs_modulus_Pa", kPascal, 70.0e9, kPositive,
                 "hertz_mindlin: the grains' Young's modulus E ([MATERIALS.md](MATERIALS.md))")),
      of_model(ContactModel::hertz_mindlin,
               number(&S::poisson_ratio, "poisson_ratio", kNoUnit, 0.25, io::poisson_bounds(),
                      "hertz_mindlin: the grains' Poisson ratio ν")),
      number(&S::friction, "friction", kNoUnit, 0.2, kNonNegative,
             "ball–ball F (consolidation and shear)"),
      number(&S::rolling_friction, "rolling_friction", kNoUnit, 0.0, kNonNegative,
             "μ_r, either model: the rolling torque is at most μ_r R* F_n (consolidation and "
             "shear; none while growing) ([PHYSICS.md](PHYSICS.md#rolling-resistance))"),
      number(&S::rolling_damping_ratio, "rolling_damping_ratio", kNoUnit, 0.0, kUnit,
             "η_r of the rolling dashpot, C_r = 2 η_r √(I_r k_r)"),
      damping_key(),
      documented<S>("damping_ratio", "0.7", "[0, 1]", "β_n (viscous, linear only) or α (local)"),
      documented<S>("shear_damping_ratio", "= `damping_ratio`", "[0, 1]",
                    "viscous, linear only (see PHYSICS.md: 0.7 is unstable at the paper's steps)"),
      documented<S>("restitution", "0.5", "(0, 1]",
                    "hertz_mindlin with damping = \"viscous\": the coefficient of restitution e "
                    "its normal and tangential dashpots give"),
      choice(&S::coulomb_normal, "coulomb_normal_force", io::coulomb_normal_names(),
             io::coulomb_normal_names().front().first,
             "the normal force of the Coulomb limit: spring, its spring part (PFC); total, with "
             "the dashpot (LAMMPS) "
             "([PHYSICS.md](PHYSICS.md#law-details-where-pfc-and-lammps-differ))"),
      choice(&S::shear_rotation, "shear_rotation", io::shear_rotation_names(),
             io::shear_rotation_names().front().first,
             "the stored shear force as the contact plane turns: keep_length, turned with its "
             "length kept (PFC); project, projected on the new plane (LAMMPS)"),
  };
}

std::vector<Key<dss::WallSpec>> walls_keys() {
  using S = dss::WallSpec;
  using dem::ContactModel;
  return {
      shown_default(choice(&S::model, "model", io::contact_model_names(),
                           io::contact_model_names().front().first,
                           "must be `[contact]`'s: one law serves the balls and the walls"),
                    "= `[contact]`'s"),
      of_model(ContactModel::linear,
               number(&S::normal_stiffness_N_per_m, "stiffness_N_per_m", kNPerM, 5.0e5, kPositive,
                      "linear: wall property (in series with the ball's)")),
      of_model(ContactModel::linear,
               number_defaulting_to(&S::shear_stiffness_N_per_m, "shear_stiffness_N_per_m", kNPerM,
                                    &S::normal_stiffness_N_per_m, "`stiffness_N_per_m`", kPositive,
                                    "linear")),
      of_model(ContactModel::hertz_mindlin,
               number_or_contact(&S::youngs_modulus_Pa, "youngs_modulus_Pa", kPascal, kPositive,
                                 "hertz_mindlin: the walls' E, combined with the balls' in E* "
                                 "(the default makes them of the balls' material, as LAMMPS's "
                                 "walls)")),
      of_model(ContactModel::hertz_mindlin,
               number_or_contact(&S::poisson_ratio, "poisson_ratio", kNoUnit, io::poisson_bounds(),
                                 "hertz_mindlin: the walls' ν")),
      of_model(ContactModel::hertz_mindlin,
               number_or_contact(&S::restitution, "restitution", kNoUnit, io::restitution_bounds(),
                                 "hertz_mindlin: the ball–wall contacts' e")),
      number(&S::rolling_friction, "rolling_friction", kNoUnit, 0.0, kNonNegative,
             "μ_r of the ball–wall contacts (caps and lateral wall)"),
      number_or_contact(&S::rolling_damping_ratio, "rolling_damping_ratio", kNoUnit, kUnit,
                        "η_r of the ball–wall contacts"),
  };
}

std::vector<Key<dss::ConsolidationSpec>> consolidation_keys() {
  using S = dss::ConsolidationSpec;
  return {
      number(&S::sigma_zz_Pa, "sigma_zz_kPa", kKPa, 100.0, kPositive, "target vertical stress"),
      number(&S::platen_speed_m_s, "platen_speed_mm_per_s", kMmPerS, 2.0, kPositive, "each cap"),
      number(&S::dt_s, "dt_s", kSeconds, 1.0e-6, kPositive,
             "refused above the measured stability limit, warned above the assembly bound"),
      number(&S::wall_friction, "wall_friction", kNoUnit, 0.0, kNonNegative,
             "caps and lateral wall"),
      number(&S::servo_alpha, "servo_alpha", kNoUnit, 0.5, kUpToOne, "PFC servo relaxation factor"),
      number_defaulting_to(&S::servo_max_speed_m_s, "servo_max_speed_mm_per_s", kMmPerS,
                           &S::platen_speed_m_s, "`platen_speed_mm_per_s`", kPositive),
      number(&S::sigma_tolerance_Pa, "sigma_tolerance_kPa", kKPa, 0.5, kPositive,
             "both caps within it for equilibrium"),
      number(&S::unbalanced_ratio_tolerance, "unbalanced_ratio_tolerance", kNoUnit, 1.0e-3,
             kPositive),
      integer(&S::equilibrium_max_steps, "equilibrium_max_steps", 200000, 1, kNoMax,
              "the run goes on (and says so) if equilibrium is not reached"),
      integer(&S::sample_every_steps, "sample_every_steps", 2000, 1, kNoMax,
              "history rows while consolidating"),
  };
}

std::vector<Key<dss::ShearSpec>> shear_keys() {
  using S = dss::ShearSpec;
  using dss::ShearMode;
  return {
      choice(&S::mode, "mode",
             {{"drained", ShearMode::drained},
              {"constant_volume", ShearMode::constant_volume},
              {"cyclic", ShearMode::cyclic}},
             "drained",
             "drained: the servo holds σ_zz; constant_volume: caps fixed in z, monotonic to "
             "`gamma_max_pct`; cyclic: see `[cyclic]` ([MODES.md](MODES.md))"),
      number(&S::rate_per_s, "rate_per_s", kRadPerS, 2.5, kPositive,
             "rotation rate of the lateral wall; not used by cyclic shearing"),
      number(&S::dt_s, "dt_s", kSeconds, 0.5e-6, kPositive,
             "refused above the measured stability limit, warned above the assembly bound"),
      number(&S::gamma_max, "gamma_max_pct", kPct, 10.0, {0.0, 100.0, false, false},
             "final boundary shear strain; cyclic: the run stops if |γ| reaches it"),
      number(&S::cap_friction, "cap_friction", kNoUnit, 10.0, kNonNegative),
      number(&S::lateral_friction, "lateral_friction", kNoUnit, 0.0, kNonNegative),
      number(&S::sigma_tolerance_Pa, "sigma_tolerance_kPa", kKPa, 0.5, kPositive,
             "samples outside it are counted in `summary.json`"),
      number(&S::servo_max_speed_m_s, "servo_max_speed_mm_per_s", kMmPerS, 50.0, kPositive,
             "a loose specimen contracts faster than 2 mm/s while sheared"),
      number(&S::servo_integral_time_s, "servo_integral_time_ms", kMs, 0.3, kNonNegative,
             "integral time of the caps' servo while shearing (0: proportional only, as PFC), "
             "see PHYSICS.md"),
      number(&S::sample_every_gamma, "sample_every_gamma_pct", kPct, 0.025,
             {0.0, 0.05, true, false}, "one history row per this much strain"),
      choice(&S::cylinder_holds_volume, "constant_volume_caps",
             {{"fixed", false}, {"hold_volume", true}}, "fixed",
             "constant volume with the tilted cylinder: fixed, caps fixed in z (constant height, "
             "ASTM D6528), or hold_volume, caps close to h_0 cos θ, holding the cylinder's volume "
             "πR²h/cos θ; no effect with rings ([MODES.md](MODES.md))"),
  };
}

std::vector<Key<dss::CyclicSpec>> cyclic_keys() {
  using S = dss::CyclicSpec;
  using dss::LiquefactionCriterion;
  return {
      choice(&S::control, "control",
             {{"stress", dss::CyclicControl::stress}, {"strain", dss::CyclicControl::strain}},
             "stress",
             "stress: τ follows CSR σ'_zz0 w(f t), a controller on the caps' shear drives the "
             "strain; strain: γ follows γ_a w(f t)"),
      choice(&S::constant_volume, "drainage", {{"constant_volume", true}, {"drained", false}},
             "constant_volume", "constant_volume: caps fixed in z; drained: the servo holds σ_zz"),
      number(&S::csr, "csr", kNoUnit, 0.1, {0.0, 2.0, true, false},
             "cyclic stress ratio τ_cyc / σ'_zz0 (stress control)"),
      number(&S::gamma_amplitude, "gamma_amplitude_pct", kPct, 0.5, {0.0, 50.0, true, false},
             "below `gamma_max_pct`; single amplitude (strain control)"),
      choice(&S::waveform, "waveform",
             {{"sine", dss::Waveform::sine}, {"triangle", dss::Waveform::triangle}}, "sine",
             "both starting at 0 and rising"),
      number(&S::frequency_Hz, "frequency_Hz", kHz, 50.0, kPositive,
             "see MODES.md for why not the lab's 0.1–1 Hz"),
      integer(&S::cycles, "cycles", 20, 1, 1'000'000, "cycles to apply at most"),
      integer(&S::samples_per_cycle, "samples_per_cycle", 100, 8, 100'000,
              "at most the steps of a cycle; history rows per cycle"),
      number(&S::liquefaction_gamma_sa, "liquefaction_gamma_sa_pct", kPct, 3.75, kPositive,
             "single-amplitude |γ| criterion"),
      number(&S::liquefaction_r_u, "liquefaction_r_u", kNoUnit, 0.95, kUpToOne,
             "excess pore pressure ratio criterion (never met drained)"),
      choice(&S::criterion, "liquefaction_criterion",
             {{"either", LiquefactionCriterion::either},
              {"both", LiquefactionCriterion::both},
              {"gamma", LiquefactionCriterion::gamma},
              {"r_u", LiquefactionCriterion::r_u}},
             "either", "what counts as liquefied"),
      flag(&S::stop_at_liquefaction, "stop_at_liquefaction", true, "stop the run when liquefied"),
      number(&S::controller_alpha, "controller_alpha", kNoUnit, 0.5, kUpToOne,
             "share of the τ error the caps' contacts take up per step (stress control)"),
      number(&S::max_rate_per_s, "max_rate_per_s", kPerS, 10.0, kPositive,
             "largest |dγ/dt| the stress controller may command"),
  };
}

std::vector<Key<dss::MeasurementSpec>> measurement_keys() {
  return {number(&dss::MeasurementSpec::sphere_radius_m, "sphere_radius_mm", kMm, 8.0, kPositive,
                 "at most half the height (or radius) minus a ball radius")};
}

std::vector<Key<dss::OutputSpec>> output_keys() {
  using S = dss::OutputSpec;
  return {
      numbers(&S::snapshot_gamma, "snapshot_gamma_pct", kPct, {0.0, 4.0}, {0.0, 100.0},
              "strains of the force-chain and VTK snapshots (0 = end of consolidation)"),
      flag(&S::vtk, "vtk", true, "write VTK snapshots"),
      flag(&S::balls_csv, "balls_csv", false,
           "write `balls_generated.csv` and `balls_consolidated.csv`, the specimen at the end of "
           "generation and of consolidation, each a `[specimen] balls_file`"),
      number(
          &S::snapshot_slab_m, "snapshot_slab_mm", kMm, 0.0, kNonNegative,
          "0 (the whole specimen) or the thickness of the slab about the x-z mid-plane (y = 0) "
          "whose balls, and the contacts between them, the force-chain files and VTK snapshots "
          "hold: a smaller snapshot of a large specimen ([REPORT.md](REPORT.md#large-specimens))"),
  };
}

}  // namespace

std::vector<CaseSection> case_sections() {
  return {
      section(
          "", [](auto& c) -> auto& { return c; }, top_keys()),
      section(
          "specimen", [](auto& c) -> auto& { return c.specimen; }, specimen_keys()),
      section(
          "generation", [](auto& c) -> auto& { return c.generation; }, generation_keys()),
      section(
          "contact", [](auto& c) -> auto& { return c.contact; }, contact_keys()),
      section(
          "walls", [](auto& c) -> auto& { return c.walls; }, walls_keys()),
      section(
          "consolidation", [](auto& c) -> auto& { return c.consolidation; }, consolidation_keys()),
      section(
          "shear", [](auto& c) -> auto& { return c.shear; }, shear_keys()),
      section(
          "cyclic", [](auto& c) -> auto& { return c.shear.cyclic; }, cyclic_keys()),
      section(
          "measurement", [](auto& c) -> auto& { return c.measurement; }, measurement_keys()),
      section(
          "output", [](auto& c) -> auto& { return c.output; }, output_keys()),
  };
}

}  // namespace results
