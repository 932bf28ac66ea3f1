#include "results/case_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "dss/feasibility.hpp"
#include "dss/grading.hpp"
#include "dss/pluviation.hpp"
#include "io/gradation_csv.hpp"
#include "io/scene_config.hpp"
#include "io/toml_reader.hpp"
#include "results/case_keys.hpp"
#include "results/given_specimen.hpp"

namespace results {

namespace {
constexpr double mm = 1.0e-3, pct = 1.0e-2;
}  // namespace

namespace {
// The gradation file's rows into the spec, in SI and fractions.
void read_gradation(dss::SpecimenSpec& s, const std::string& at) {
  std::vector<io::GradationRow> rows;
  try {
    rows = io::read_gradation_csv(s.grading.file);
  } catch (const io::InputError& e) {
    throw io::InputError(fmt::format("{} (the gradation file named at {})", e.what(), at));
  }
  s.grading.points.clear();
  for (const io::GradationRow& r : rows) {
    s.grading.points.push_back({r.size_mm * mm, r.percent_passing * pct});
  }
  s.grading.points.back().passing = 1.0;  // 100 % as read, exactly 1
}

// Names "file:line: [section] key" for a physical check: the key's own line where the file has
// it, else its section's line, else the file alone (overrides, defaults).
class KeyLocator {
 public:
  KeyLocator(std::string path, const toml::table* root) : path_(std::move(path)), root_(root) {}
  std::string operator()(const std::string& section, const std::string& key) const {
    std::string out = path_;
    const toml::node* node = nullptr;
    if (root_) {
      if (const toml::table* t = root_->get_as<toml::table>(section)) {
        node = t->get(key);
        if (!node) node = t;
      }
    }
    if (node && node->source().begin.line > 0) out += fmt::format(":{}", node->source().begin.line);
    return out + ": [" + section + "] " + key;
  }

 private:
  std::string path_;
  const toml::table* root_;
};

// A grading the specimen can hold: a size range of at most kMaxSizeRatio, and its largest grain
// small against the height and the diameter (grading.hpp).
void check_grading(const dss::SpecimenSpec& sp, const KeyLocator& at) {
  const dss::GradingCurve c = dss::GradingCurve::of(sp.grading);
  const bool file = sp.grading.form == dss::SizeForm::gradation_file;
  const std::string where = file ? at("specimen", "gradation_file") + " (" + sp.grading.file + ")"
                                 : at("specimen", "uniformity_coefficient");
  const std::string what =
      file ? fmt::format("sizes {} to {} mm", c.d_min_m() / mm, c.d_max_m() / mm)
           : fmt::format("Cu {}: sizes {:.4g} to {:.4g} mm (D50 · exp(±2σ), σ = ln Cu / 1.4256)",
                         sp.grading.uniformity, c.d_min_m() / mm, c.d_max_m() / mm);
  const double ratio = c.d_max_m() / c.d_min_m();
  if (ratio > dss::kMaxSizeRatio * (1.0 + 1e-12)) {  // 3 / 0.3 is 10 as a lab means it
    throw io::InputError(fmt::format(
        "{}: found {}, a size ratio d_max / d_min of {:.3g}; expected at most {:g} (the smallest "
        "ball sets the time step and the neighbour search is built for ratios up to about 5; "
        "cut the curve's finer end{})",
        where, what, ratio, dss::kMaxSizeRatio,
        file ? "" : ", or give a gradation_file, or a smaller uniformity_coefficient"));
  }
  const double d_max = c.d_max_m();
  if (d_max * dss::kMinHeightOverDmax > sp.height_m ||
      d_max * dss::kMinDiameterOverDmax > sp.diameter_m) {
    throw io::InputError(fmt::format(
        "{}: found {}, a largest grain of {:.4g} mm; expected at most {:.4g} mm, so that the "
        "specimen's height ({} mm) holds {:g} of them and its diameter ({} mm) {:g} (ASTM D3080's "
        "thickness of 6 d_max, ASTM D6528's d_max of 1/10 of the diameter); scale the specimen "
        "up (--scale) or the grading down",
        where, what, d_max / mm,
        std::min(sp.height_m / dss::kMinHeightOverDmax, sp.diameter_m / dss::kMinDiameterOverDmax) /
            mm,
        sp.height_m / mm, dss::kMinHeightOverDmax, sp.diameter_m / mm, dss::kMinDiameterOverDmax));
  }
}

// Pluviation rains balls of the case's sizes: not a given specimen; and the hopper above the
// insertion zone.
void check_pluviation(const dss::CaseSpec& spec, const KeyLocator& at) {
  if (!spec.specimen.balls_file.empty()) {
    throw io::InputError(fmt::format(
        "{}: found \"pluviation\" with [specimen] balls_file = \"{}\", expected "
        "\"radius_expansion\" (or no method) with a given specimen: its balls are given, not "
        "rained; or no balls_file",
        at("generation", "method"), spec.specimen.balls_file));
  }
  const dss::RainPlan plan = dss::rain_plan(spec);
  if (plan.stream_fill > dss::kMaxStreamFillFraction) {
    throw io::InputError(fmt::format(
        "{}: found {} kg/(m^2 s), which fills {:.3f} of the insertion zone at each batch (the "
        "falling stream's solid fraction, rate / (density x speed)); expected at most {:.4g} "
        "kg/(m^2 s) (a fraction of {:.2f}) so that each batch can be placed at random without "
        "overlap",
        at("generation", "deposition_rate_kg_per_m2_s"), spec.generation.deposition_rate_kg_m2_s,
        plan.stream_fill,
        spec.generation.deposition_rate_kg_m2_s * dss::kMaxStreamFillFraction / plan.stream_fill,
        dss::kMaxStreamFillFraction));
  }
  const double zone_top = plan.zone_top_m - plan.z_specimen_top_m;
  if (spec.generation.drop_height_m < zone_top) {
    throw io::InputError(fmt::format(
        "{}: found {} mm, expected at least {:.4g} mm, the top of the insertion zone above the "
        "specimen's top (the balls start their fall inside the zone; docs/PHYSICS.md, "
        "\"Pluviation\")",
        at("generation", "drop_height_mm"), spec.generation.drop_height_m / mm, zone_top / mm));
  }
}

void check_physics(const dss::CaseSpec& spec, const KeyLocator& at, bool check_time_steps) {
  const dss::SpecimenSpec& sp = spec.specimen;
  if (spec.contact.model == dem::ContactModel::hertz_mindlin &&
      spec.generation.stiffness_N_per_m > 0.0) {
    throw io::InputError(fmt::format(
        "{}: found {} N/m, expected 0 (or no key) with [contact] model = \"hertz_mindlin\" (the "
        "balls grow with the Hertzian contacts of their youngs_modulus_Pa)",
        at("generation", "stiffness_N_per_m"), spec.generation.stiffness_N_per_m));
  }
  if (sp.graded()) {
    check_grading(sp, at);
  } else if (sp.ball_diameter_m >= sp.height_m || sp.ball_diameter_m >= sp.diameter_m) {
    throw io::InputError(fmt::format(
        "{}: found {} mm, expected less than the specimen's height ({} mm) and diameter ({} mm)",
        at("specimen", "ball_diameter_mm"), sp.ball_diameter_m / mm, sp.height_m / mm,
        sp.diameter_m / mm));
  }
  const double r = 0.5 * dss::largest_diameter_m(sp);
  const double fill = dss::fill_fraction(sp);
  const bool pluviation = spec.generation.method == dss::GenerationMethod::pluviation;
  if (pluviation) check_pluviation(spec, at);
  if (fill > dss::kMaxFillFraction && !pluviation) {
    throw io::InputError(fmt::format(
        "{}: found {}, which would fill {:.3f} of the specimen; expected at most {:.2f} (about {} "
        "balls {}) since radius expansion cannot reach a denser packing",
        at("specimen", "n_balls"), sp.n_balls, fill, dss::kMaxFillFraction, dss::max_balls(sp),
        sp.graded() ? fmt::format("of this grading, {:.4g} mm³ each on average",
                                  dss::mean_ball_volume_m3(sp) / (mm * mm * mm))
                    : fmt::format("of {} mm", sp.ball_diameter_m / mm)));
  }
  // Random sequential placement at the reduced radius jams near a fill of 0.38: a chosen
  // multiplier that asks for more cannot place the balls (the run would fail after a long search).
  // A given specimen is not placed.
  const double m = dss::radius_multiplier(spec);
  const double placement_fill = fill / (m * m * m);
  if (sp.balls.empty() && !pluviation && placement_fill > dss::kMaxPlacementFillFraction) {
    throw io::InputError(fmt::format(
        "{}: found {}, with which the balls would be placed at a fill fraction of {:.3f}; expected "
        "at least {:.3f} (or 0, automatic) so that they can be placed at random without overlap "
        "(at most {:.2f})",
        at("generation", "radius_multiplier"), spec.generation.radius_multiplier, placement_fill,
        std::cbrt(fill / dss::kMaxPlacementFillFraction), dss::kMaxPlacementFillFraction));
  }
  const double ms = spec.measurement.sphere_radius_m;
  if (ms > 0.5 * sp.height_m - r || ms > 0.5 * sp.diameter_m - r) {
    throw io::InputError(fmt::format(
        "{}: found {} mm, expected at most {} mm so that the sphere stays a ball radius (the "
        "largest ball's) inside the specimen (half height {} mm)",
        at("measurement", "sphere_radius_mm"), ms / mm,
        (std::min(0.5 * sp.height_m, 0.5 * sp.diameter_m) - r) / mm, 0.5 * sp.height_m / mm));
  }
  if (spec.shear.mode == dss::ShearMode::cyclic) {
    const dss::CyclicSpec& c = spec.shear.cyclic;
    const double steps_per_cycle = 1.0 / (c.frequency_Hz * spec.shear.dt_s);
    if (steps_per_cycle < static_cast<double>(c.samples_per_cycle)) {
      throw io::InputError(fmt::format(
          "{}: found {}, expected at most the {:.0f} steps of a cycle (1 / (frequency_Hz {} x "
          "[shear] dt_s {:.4g})); use fewer samples or a lower frequency",
          at("cyclic", "samples_per_cycle"), c.samples_per_cycle, std::floor(steps_per_cycle),
          c.frequency_Hz, spec.shear.dt_s));
    }
    if (c.control == dss::CyclicControl::strain && c.gamma_amplitude >= spec.shear.gamma_max) {
      throw io::InputError(fmt::format(
          "{}: found {}, expected less than [shear] gamma_max_pct {} (a cyclic run stops when "
          "|gamma| reaches gamma_max_pct)",
          at("cyclic", "gamma_amplitude_pct"), c.gamma_amplitude / pct,
          spec.shear.gamma_max / pct));
    }
  }
  // Only a step shown to be unstable is refused (the stage's refusal limit, from the limits
  // measured on consolidated specimens); above the assembly bound, an upper bound on the
  // frequency, a case is warned about (time_step_warnings), and the run's own instability check
  // stops it if it does go unstable.
  for (const dss::StageTimeStep& s : dss::stage_time_steps(spec)) {
    if (check_time_steps && s.dt_s > s.refusal.dt_s) {
      throw io::InputError(fmt::format(
          "{}: found {:.4g} s, expected at most the critical time step {:.4g} s ({}, with these "
          "stiffnesses and damping ratios; docs/PHYSICS.md); use a smaller dt_s or smaller "
          "damping ratios",
          at(s.section, "dt_s"), s.dt_s, s.refusal.dt_s, s.refusal.mode));
    }
  }
}
}  // namespace

namespace {
dss::CaseSpec read_case_table(const toml::table& root, const std::string& path,
                              bool check_time_steps = true);

// [walls] against [contact]: the model must be the same (one law serves balls and walls), the
// keys of the other model are refused, and the Hertzian constants and rolling damping left out
// take [contact]'s (a restitution only where [contact] has dashpots).
void resolve_walls(dss::CaseSpec& spec, const toml::table& root, const std::string& path) {
  static const toml::table kEmpty;
  const toml::table* table = root.get_as<toml::table>("walls");
  const io::TableReader t(table ? *table : kEmpty, path, "walls");
  dss::WallSpec& w = spec.walls;
  const dss::ContactSpec& c = spec.contact;
  if (!t.has("model")) {
    w.model = c.model;
  } else if (w.model != c.model) {
    throw io::InputError(t.where("model") +
                         fmt::format(": found \"{}\", expected \"{}\" as [contact] model (one "
                                     "contact law serves the balls and the walls)",
                                     io::contact_model_name(w.model),
                                     io::contact_model_name(c.model)));
  }
  io::refuse_keys_of_other_model(t, c.model, {"stiffness_N_per_m", "shear_stiffness_N_per_m"});
  const toml::table* contact = root.get_as<toml::table>("contact");
  const toml::value<std::string>* kind =
      contact ? contact->get_as<std::string>("damping") : nullptr;
  const bool dashpots = !kind || kind->get() == "viscous";
  if (c.model == dem::ContactModel::hertz_mindlin && !dashpots) {
    // No dashpots: a restitution of 1 (as a resolved case writes it) or none.
    if (!(w.restitution == 1.0)) {
      io::refuse_key(t, "restitution",
                     "(or 1) with [contact] damping other than \"viscous\" (restitution sets the "
                     "dashpots)");
    }
    w.restitution = 1.0;
  }
  const auto or_contact = [](double& v, double contact_value) {
    if (std::isnan(v)) v = contact_value;
  };
  or_contact(w.youngs_modulus_Pa, c.youngs_modulus_Pa);
  or_contact(w.poisson_ratio, c.poisson_ratio);
  or_contact(w.restitution, c.restitution);
  or_contact(w.rolling_damping_ratio, c.rolling_damping_ratio);
}
}  // namespace

dss::CaseSpec read_case(const std::string& path, bool check_time_steps) {
  return read_case_table(io::parse_toml_file(path), path, check_time_steps);
}

dss::CaseSpec read_case_text(const std::string& text, const std::string& name) {
  return read_case_table(io::parse_toml_text(text, name), name);
}

namespace {
dss::CaseSpec read_case_table(const toml::table& root, const std::string& path,
                              bool check_time_steps) {
  io::TableReader top(root, path, "");
  dss::CaseSpec spec;
  for (const CaseSection& section : case_sections()) {
    if (section.name.empty()) {
      section.read(top, spec);
      continue;
    }
    io::TableReader t = top.table(section.name);
    section.read(t, spec);
    t.finish();
  }
  top.finish();
  resolve_walls(spec, root, path);
  const KeyLocator at(path, &root);
  if (spec.specimen.grading.form == dss::SizeForm::gradation_file) {
    read_gradation(spec.specimen, at("specimen", "gradation_file"));
  }
  if (!spec.specimen.balls_file.empty()) {
    const toml::table* specimen = root.get_as<toml::table>("specimen");
    const bool has_n = specimen && specimen->contains("n_balls");
    read_given_balls(spec, at("specimen", "balls_file"),
                     has_n ? std::optional<std::string>(at("specimen", "n_balls")) : std::nullopt);
  }
  check_physics(spec, at, check_time_steps);
  return spec;
}
}  // namespace

void check_case_physics(const dss::CaseSpec& spec, const std::string& path, bool check_time_steps) {
  check_physics(spec, KeyLocator(path, nullptr), check_time_steps);
}

std::vector<std::string> time_step_warnings(const dss::CaseSpec& spec) {
  std::vector<std::string> out;
  for (const dss::StageTimeStep& s : dss::stage_time_steps(spec)) {
    if (s.dt_s <= s.assembly.dt_s) continue;
    out.push_back(fmt::format(
        "[{}] dt_s {:.4g} s is above the assembly bound {:.4g} s ({} mode, {} contacts a ball): "
        "that bound is an upper bound on the frequency, so the run may well be stable "
        "(docs/PHYSICS.md has the limits measured on consolidated specimens); if it is not, its "
        "own check stops it with exit code 3",
        s.section, s.dt_s, s.assembly.dt_s, s.assembly.mode, dem::kDesignCoordination));
  }
  return out;
}

std::string case_to_toml(const dss::CaseSpec& c) {
  std::string out = fmt::format(
      "# Fully resolved case (every key, defaults included); scale {} applied.\n", c.scale);
  const std::vector<CaseSection> sections = case_sections();
  for (std::size_t k = 0; k < sections.size(); ++k) {
    if (k) out += "\n";
    if (!sections[k].name.empty()) out += "[" + sections[k].name + "]\n";
    out += sections[k].write(c);
  }
  return out;
}

}  // namespace results
