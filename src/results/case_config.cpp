#include "results/case_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "dss/feasibility.hpp"
#include "io/scene_config.hpp"
#include "io/toml_reader.hpp"

namespace results {

namespace {
constexpr double mm = 1.0e-3, kPa = 1.0e3, pct = 1.0e-2, msec = 1.0e-3;

void read_specimen(io::TableReader t, dss::SpecimenSpec& s) {
  s.diameter_m = mm * t.number("diameter_mm", 70.0, io::Bounds::positive());
  s.height_m = mm * t.number("height_mm", 20.0, io::Bounds::positive());
  s.ball_diameter_m = mm * t.number("ball_diameter_mm", 2.0, io::Bounds::positive());
  s.n_balls = t.integer("n_balls", 10000, 1, 50'000'000);
  s.specific_gravity = t.number("specific_gravity", 2.67, io::Bounds::positive());
  s.seed = static_cast<std::uint64_t>(t.integer("seed", 1, 0, INT64_MAX));
  s.lateral = t.string("lateral", "cylinder", {"cylinder", "rings"}) == "rings"
                  ? dss::LateralBoundary::rings
                  : dss::LateralBoundary::cylinder;
  s.ring_height_m = mm * t.number("ring_height_mm", 2.0, io::Bounds::positive());
  t.finish();
}

void read_generation(io::TableReader t, dss::GenerationSpec& g) {
  g.radius_multiplier = t.number("radius_multiplier", 0.0, io::Bounds::non_negative());
  if (g.radius_multiplier != 0.0 && g.radius_multiplier < 1.0) {
    throw io::InputError(
        t.where("radius_multiplier") +
        fmt::format(": found {}, expected 0 (automatic) or a number >= 1", g.radius_multiplier));
  }
  g.friction = t.number("friction", 0.0, io::Bounds::non_negative());
  g.stiffness_N_per_m = t.number("stiffness_N_per_m", 0.0, io::Bounds::non_negative());
  g.growth_steps = t.integer("growth_steps", 40000, 1, INT64_MAX);
  g.settle_speed_m_s = mm * t.number("settle_speed_mm_per_s", 0.1, io::Bounds::positive());
  g.settle_max_steps = t.integer("settle_max_steps", 100000, 0, INT64_MAX);
  g.dt_s = t.number("dt_s", 0.5e-6, io::Bounds::positive());
  g.sample_every_steps = t.integer("sample_every_steps", 2000, 1, INT64_MAX);
  t.finish();
}

void read_contact(io::TableReader t, dss::ContactSpec& c) {
  c.normal_stiffness_N_per_m = t.number("stiffness_N_per_m", 5.0e5, io::Bounds::positive());
  c.shear_stiffness_N_per_m =
      t.number("shear_stiffness_N_per_m", c.normal_stiffness_N_per_m, io::Bounds::positive());
  c.friction = t.number("friction", 0.2, io::Bounds::non_negative());
  c.damping = io::read_damping(t);
  t.finish();
}

void read_walls(io::TableReader t, dss::WallSpec& w) {
  w.normal_stiffness_N_per_m = t.number("stiffness_N_per_m", 5.0e5, io::Bounds::positive());
  w.shear_stiffness_N_per_m =
      t.number("shear_stiffness_N_per_m", w.normal_stiffness_N_per_m, io::Bounds::positive());
  t.finish();
}

void read_consolidation(io::TableReader t, dss::ConsolidationSpec& c) {
  c.sigma_zz_Pa = kPa * t.number("sigma_zz_kPa", 100.0, io::Bounds::positive());
  c.platen_speed_m_s = mm * t.number("platen_speed_mm_per_s", 2.0, io::Bounds::positive());
  c.dt_s = t.number("dt_s", 1.0e-6, io::Bounds::positive());
  c.wall_friction = t.number("wall_friction", 0.0, io::Bounds::non_negative());
  c.servo_alpha = t.number("servo_alpha", 0.5, {0.0, 1.0, true, false});
  c.servo_max_speed_m_s =
      mm * t.number("servo_max_speed_mm_per_s", c.platen_speed_m_s / mm, io::Bounds::positive());
  c.sigma_tolerance_Pa = kPa * t.number("sigma_tolerance_kPa", 0.5, io::Bounds::positive());
  c.unbalanced_ratio_tolerance =
      t.number("unbalanced_ratio_tolerance", 1.0e-3, io::Bounds::positive());
  c.equilibrium_max_steps = t.integer("equilibrium_max_steps", 200000, 1, INT64_MAX);
  c.sample_every_steps = t.integer("sample_every_steps", 2000, 1, INT64_MAX);
  t.finish();
}

void read_shear(io::TableReader t, dss::ShearSpec& s) {
  const std::string mode = t.string("mode", "drained", {"drained", "constant_volume", "cyclic"});
  s.mode = mode == "cyclic"            ? dss::ShearMode::cyclic
           : mode == "constant_volume" ? dss::ShearMode::constant_volume
                                       : dss::ShearMode::drained;
  s.rate_per_s = t.number("rate_per_s", 2.5, io::Bounds::positive());
  s.dt_s = t.number("dt_s", 0.5e-6, io::Bounds::positive());
  s.gamma_max = pct * t.number("gamma_max_pct", 10.0, {0.0, 100.0, false, false});
  s.cap_friction = t.number("cap_friction", 10.0, io::Bounds::non_negative());
  s.lateral_friction = t.number("lateral_friction", 0.0, io::Bounds::non_negative());
  s.sigma_tolerance_Pa = kPa * t.number("sigma_tolerance_kPa", 0.5, io::Bounds::positive());
  s.servo_max_speed_m_s = mm * t.number("servo_max_speed_mm_per_s", 50.0, io::Bounds::positive());
  s.servo_integral_time_s =
      msec * t.number("servo_integral_time_ms", 0.3, io::Bounds::non_negative());
  s.sample_every_gamma = pct * t.number("sample_every_gamma_pct", 0.025, {0.0, 0.05, true, false});
  s.cylinder_holds_volume =
      t.string("constant_volume_caps", "fixed", {"fixed", "hold_volume"}) == "hold_volume";
  t.finish();
}

void read_cyclic(io::TableReader t, dss::CyclicSpec& c) {
  c.control = t.string("control", "stress", {"stress", "strain"}) == "strain"
                  ? dss::CyclicControl::strain
                  : dss::CyclicControl::stress;
  c.constant_volume =
      t.string("drainage", "constant_volume", {"constant_volume", "drained"}) == "constant_volume";
  c.csr = t.number("csr", 0.1, {0.0, 2.0, true, false});
  c.gamma_amplitude = pct * t.number("gamma_amplitude_pct", 0.5, {0.0, 50.0, true, false});
  c.waveform = t.string("waveform", "sine", {"sine", "triangle"}) == "triangle"
                   ? dss::Waveform::triangle
                   : dss::Waveform::sine;
  c.frequency_Hz = t.number("frequency_Hz", 50.0, io::Bounds::positive());
  c.cycles = t.integer("cycles", 20, 1, 1'000'000);
  c.samples_per_cycle = t.integer("samples_per_cycle", 100, 8, 100'000);
  c.liquefaction_gamma_sa =
      pct * t.number("liquefaction_gamma_sa_pct", 3.75, io::Bounds::positive());
  c.liquefaction_r_u = t.number("liquefaction_r_u", 0.95, {0.0, 1.0, true, false});
  const std::string criterion =
      t.string("liquefaction_criterion", "either", {"either", "both", "gamma", "r_u"});
  c.criterion = criterion == "both"    ? dss::LiquefactionCriterion::both
                : criterion == "gamma" ? dss::LiquefactionCriterion::gamma
                : criterion == "r_u"   ? dss::LiquefactionCriterion::r_u
                                       : dss::LiquefactionCriterion::either;
  c.stop_at_liquefaction = t.boolean("stop_at_liquefaction", true);
  c.controller_alpha = t.number("controller_alpha", 0.5, {0.0, 1.0, true, false});
  c.max_rate_per_s = t.number("max_rate_per_s", 10.0, io::Bounds::positive());
  t.finish();
}

}  // namespace

namespace {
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

void check_physics(const dss::CaseSpec& spec, const KeyLocator& at) {
  const dss::SpecimenSpec& sp = spec.specimen;
  const double r = 0.5 * sp.ball_diameter_m;
  if (sp.ball_diameter_m >= sp.height_m || sp.ball_diameter_m >= sp.diameter_m) {
    throw io::InputError(fmt::format(
        "{}: found {} mm, expected less than the specimen's height ({} mm) and diameter ({} mm)",
        at("specimen", "ball_diameter_mm"), sp.ball_diameter_m / mm, sp.height_m / mm,
        sp.diameter_m / mm));
  }
  const double fill = dss::fill_fraction(sp);
  if (fill > dss::kMaxFillFraction) {
    throw io::InputError(fmt::format(
        "{}: found {}, which would fill {:.3f} of the specimen; expected at most {:.2f} (about {} "
        "balls of {} mm) since radius expansion cannot reach a denser packing",
        at("specimen", "n_balls"), sp.n_balls, fill, dss::kMaxFillFraction, dss::max_balls(sp),
        sp.ball_diameter_m / mm));
  }
  // Random sequential placement at the reduced radius jams near a fill of 0.38: a chosen
  // multiplier that asks for more cannot place the balls (the run would fail after a long search).
  const double m = dss::radius_multiplier(spec);
  const double placement_fill = fill / (m * m * m);
  if (placement_fill > dss::kMaxPlacementFillFraction) {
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
        "{}: found {} mm, expected at most {} mm so that the sphere stays a ball radius inside "
        "the specimen (half height {} mm)",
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
  struct Stage {
    const char* section;
    double dt;
    double ball_radius_m;  // the lightest ball of the stage sets its fastest mode
  };
  const Stage stages[] = {
      {"generation", spec.generation.dt_s, r / m},
      {"consolidation", spec.consolidation.dt_s, r},
      {"shear", spec.shear.dt_s, r},
  };
  for (const Stage& s : stages) {
    const dem::CriticalTimeStep crit = dss::critical_time_step(
        s.section == std::string("generation") ? dss::generation_stage_spec(spec) : spec,
        s.ball_radius_m);
    if (s.dt > crit.dt_s) {
      throw io::InputError(fmt::format(
          "{}: found {:.4g} s, expected at most the critical time step {:.4g} s (set by the {} "
          "mode with these stiffnesses and damping ratios); use a smaller dt_s or smaller damping "
          "ratios",
          at(s.section, "dt_s"), s.dt, crit.dt_s, crit.mode));
    }
  }
}
}  // namespace

namespace {
dss::CaseSpec read_case_table(const toml::table& root, const std::string& path);
}  // namespace

dss::CaseSpec read_case(const std::string& path) {
  return read_case_table(io::parse_toml_file(path), path);
}

dss::CaseSpec read_case_text(const std::string& text, const std::string& name) {
  return read_case_table(io::parse_toml_text(text, name), name);
}

namespace {
dss::CaseSpec read_case_table(const toml::table& root, const std::string& path) {
  io::TableReader top(root, path, "");
  dss::CaseSpec spec;
  spec.id = top.required_string("id");
  if (spec.id.empty() || spec.id.find_first_of("/\\ \t") != std::string::npos) {
    throw io::InputError(top.where("id") + fmt::format(": found \"{}\", expected a non-empty name "
                                                       "without spaces or slashes",
                                                       spec.id));
  }
  read_specimen(top.table("specimen"), spec.specimen);
  read_generation(top.table("generation"), spec.generation);
  read_contact(top.table("contact"), spec.contact);
  read_walls(top.table("walls"), spec.walls);
  read_consolidation(top.table("consolidation"), spec.consolidation);
  read_shear(top.table("shear"), spec.shear);
  read_cyclic(top.table("cyclic"), spec.shear.cyclic);
  {
    io::TableReader t = top.table("measurement");
    spec.measurement.sphere_radius_m =
        mm * t.number("sphere_radius_mm", 8.0, io::Bounds::positive());
    t.finish();
  }
  {
    io::TableReader t = top.table("output");
    spec.output.snapshot_gamma.clear();
    for (double g : t.numbers("snapshot_gamma_pct", {0.0, 4.0}, {0.0, 100.0})) {
      spec.output.snapshot_gamma.push_back(pct * g);
    }
    spec.output.vtk = t.boolean("vtk", true);
    t.finish();
  }
  top.finish();
  check_physics(spec, KeyLocator(path, &root));
  return spec;
}
}  // namespace

void check_case_physics(const dss::CaseSpec& spec, const std::string& path) {
  check_physics(spec, KeyLocator(path, nullptr));
}

std::string case_to_toml(const dss::CaseSpec& c) {
  const auto& sp = c.specimen;
  const auto& g = c.generation;
  const auto& ct = c.contact;
  const auto& co = c.consolidation;
  const auto& sh = c.shear;
  std::string damping = "viscous";
  double ratio = ct.damping.normal_ratio;
  if (ct.damping.local_alpha > 0.0) {
    damping = "local";
    ratio = ct.damping.local_alpha;
  } else if (ct.damping.normal_ratio == 0.0 && ct.damping.shear_ratio == 0.0) {
    damping = "none";
  }
  std::string snapshots;
  for (std::size_t k = 0; k < c.output.snapshot_gamma.size(); ++k) {
    snapshots += fmt::format("{}{}", k ? ", " : "", c.output.snapshot_gamma[k] / pct);
  }
  std::string out = fmt::format(
      "# Fully resolved case (every key, defaults included); scale {} applied.\n", c.scale);
  out += fmt::format("id = \"{}\"\n\n", c.id);
  out += fmt::format(
      "[specimen]\ndiameter_mm = {}\nheight_mm = {}\nball_diameter_mm = {}\nn_balls = {}\n"
      "specific_gravity = {}\nseed = {}\nlateral = \"{}\"\nring_height_mm = {}\n\n",
      sp.diameter_m / mm, sp.height_m / mm, sp.ball_diameter_m / mm, sp.n_balls,
      sp.specific_gravity, sp.seed,
      sp.lateral == dss::LateralBoundary::rings ? "rings" : "cylinder", sp.ring_height_m / mm);
  out += fmt::format(
      "[generation]\nradius_multiplier = {}\nfriction = {}\nstiffness_N_per_m = {}\ngrowth_steps = "
      "{}\n"
      "settle_speed_mm_per_s = {}\nsettle_max_steps = {}\ndt_s = {}\nsample_every_steps = {}\n\n",
      g.radius_multiplier, g.friction, g.stiffness_N_per_m, g.growth_steps, g.settle_speed_m_s / mm,
      g.settle_max_steps, g.dt_s, g.sample_every_steps);
  out += fmt::format(
      "[contact]\nstiffness_N_per_m = {}\nshear_stiffness_N_per_m = {}\nfriction = {}\n"
      "damping = \"{}\"\n",
      ct.normal_stiffness_N_per_m, ct.shear_stiffness_N_per_m, ct.friction, damping);
  if (damping == "viscous") {
    out += fmt::format("damping_ratio = {}\nshear_damping_ratio = {}\n\n", ratio,
                       ct.damping.shear_ratio);
  } else {
    out += fmt::format("damping_ratio = {}\n\n", ratio);
  }
  out += fmt::format("[walls]\nstiffness_N_per_m = {}\nshear_stiffness_N_per_m = {}\n\n",
                     c.walls.normal_stiffness_N_per_m, c.walls.shear_stiffness_N_per_m);
  out += fmt::format(
      "[consolidation]\nsigma_zz_kPa = {}\nplaten_speed_mm_per_s = {}\ndt_s = {}\nwall_friction = "
      "{}\n"
      "servo_alpha = {}\nservo_max_speed_mm_per_s = {}\nsigma_tolerance_kPa = {}\n"
      "unbalanced_ratio_tolerance = {}\nequilibrium_max_steps = {}\nsample_every_steps = {}\n\n",
      co.sigma_zz_Pa / kPa, co.platen_speed_m_s / mm, co.dt_s, co.wall_friction, co.servo_alpha,
      co.servo_max_speed_m_s / mm, co.sigma_tolerance_Pa / kPa, co.unbalanced_ratio_tolerance,
      co.equilibrium_max_steps, co.sample_every_steps);
  out += fmt::format(
      "[shear]\nmode = \"{}\"\nrate_per_s = {}\ndt_s = {}\ngamma_max_pct = {}\ncap_friction = {}\n"
      "lateral_friction = {}\nsigma_tolerance_kPa = {}\nservo_max_speed_mm_per_s = {}\n"
      "servo_integral_time_ms = {}\nsample_every_gamma_pct = {}\nconstant_volume_caps = \"{}\"\n\n",
      dss::shear_mode_name(sh.mode), sh.rate_per_s, sh.dt_s, sh.gamma_max / pct, sh.cap_friction,
      sh.lateral_friction, sh.sigma_tolerance_Pa / kPa, sh.servo_max_speed_m_s / mm,
      sh.servo_integral_time_s / msec, sh.sample_every_gamma / pct,
      sh.cylinder_holds_volume ? "hold_volume" : "fixed");
  const dss::CyclicSpec& cy = sh.cyclic;
  const char* criteria[] = {"either", "both", "gamma", "r_u"};
  out += fmt::format(
      "[cyclic]\ncontrol = \"{}\"\ndrainage = \"{}\"\ncsr = {}\ngamma_amplitude_pct = {}\n"
      "waveform = \"{}\"\nfrequency_Hz = {}\ncycles = {}\nsamples_per_cycle = {}\n"
      "liquefaction_gamma_sa_pct = {}\nliquefaction_r_u = {}\nliquefaction_criterion = \"{}\"\n"
      "stop_at_liquefaction = {}\ncontroller_alpha = {}\nmax_rate_per_s = {}\n\n",
      cy.control == dss::CyclicControl::strain ? "strain" : "stress",
      cy.constant_volume ? "constant_volume" : "drained", cy.csr, cy.gamma_amplitude / pct,
      cy.waveform == dss::Waveform::triangle ? "triangle" : "sine", cy.frequency_Hz, cy.cycles,
      cy.samples_per_cycle, cy.liquefaction_gamma_sa / pct, cy.liquefaction_r_u,
      criteria[static_cast<int>(cy.criterion)], cy.stop_at_liquefaction, cy.controller_alpha,
      cy.max_rate_per_s);
  out +=
      fmt::format("[measurement]\nsphere_radius_mm = {}\n\n", c.measurement.sphere_radius_m / mm);
  out += fmt::format("[output]\nsnapshot_gamma_pct = [{}]\nvtk = {}\n", snapshots, c.output.vtk);
  return out;
}

}  // namespace results
