#include "io/case_config.hpp"

#include <fmt/format.h>

#include <cmath>

#include "dss/feasibility.hpp"
#include "io/scene_config.hpp"
#include "io/toml_reader.hpp"

namespace io {

namespace {
constexpr double mm = 1.0e-3, kPa = 1.0e3, pct = 1.0e-2;

void read_specimen(TableReader t, dss::SpecimenSpec& s) {
  s.diameter_m = mm * t.number("diameter_mm", 70.0, Bounds::positive());
  s.height_m = mm * t.number("height_mm", 20.0, Bounds::positive());
  s.ball_diameter_m = mm * t.number("ball_diameter_mm", 2.0, Bounds::positive());
  s.n_balls = t.integer("n_balls", 10000, 1, 50'000'000);
  s.specific_gravity = t.number("specific_gravity", 2.67, Bounds::positive());
  s.seed = static_cast<std::uint64_t>(t.integer("seed", 1, 0, INT64_MAX));
  t.finish();
}

void read_generation(TableReader t, dss::GenerationSpec& g) {
  g.radius_multiplier = t.number("radius_multiplier", 0.0, Bounds::non_negative());
  if (g.radius_multiplier != 0.0 && g.radius_multiplier < 1.0) {
    throw InputError(t.where("radius_multiplier") +
                     fmt::format(": found {}, expected 0 (automatic) or a number >= 1", g.radius_multiplier));
  }
  g.friction = t.number("friction", 0.0, Bounds::non_negative());
  g.stiffness_N_per_m = t.number("stiffness_N_per_m", 0.0, Bounds::non_negative());
  g.growth_steps = t.integer("growth_steps", 40000, 1, INT64_MAX);
  g.settle_speed_m_s = mm * t.number("settle_speed_mm_per_s", 0.1, Bounds::positive());
  g.settle_max_steps = t.integer("settle_max_steps", 100000, 0, INT64_MAX);
  g.dt_s = t.number("dt_s", 0.5e-6, Bounds::positive());
  g.sample_every_steps = t.integer("sample_every_steps", 2000, 1, INT64_MAX);
  t.finish();
}

void read_contact(TableReader t, dss::ContactSpec& c) {
  c.normal_stiffness_N_per_m = t.number("stiffness_N_per_m", 5.0e5, Bounds::positive());
  c.shear_stiffness_N_per_m =
      t.number("shear_stiffness_N_per_m", c.normal_stiffness_N_per_m, Bounds::positive());
  c.friction = t.number("friction", 0.2, Bounds::non_negative());
  c.damping = read_damping(t);
  t.finish();
}

void read_walls(TableReader t, dss::WallSpec& w) {
  w.normal_stiffness_N_per_m = t.number("stiffness_N_per_m", 5.0e5, Bounds::positive());
  w.shear_stiffness_N_per_m =
      t.number("shear_stiffness_N_per_m", w.normal_stiffness_N_per_m, Bounds::positive());
  t.finish();
}

void read_consolidation(TableReader t, dss::ConsolidationSpec& c) {
  c.sigma_zz_Pa = kPa * t.number("sigma_zz_kPa", 100.0, Bounds::positive());
  c.platen_speed_m_s = mm * t.number("platen_speed_mm_per_s", 2.0, Bounds::positive());
  c.dt_s = t.number("dt_s", 1.0e-6, Bounds::positive());
  c.wall_friction = t.number("wall_friction", 0.0, Bounds::non_negative());
  c.servo_alpha = t.number("servo_alpha", 0.5, {0.0, 1.0, true, false});
  c.servo_max_speed_m_s =
      mm * t.number("servo_max_speed_mm_per_s", c.platen_speed_m_s / mm, Bounds::positive());
  c.sigma_tolerance_Pa = kPa * t.number("sigma_tolerance_kPa", 0.5, Bounds::positive());
  c.unbalanced_ratio_tolerance = t.number("unbalanced_ratio_tolerance", 1.0e-3, Bounds::positive());
  c.equilibrium_max_steps = t.integer("equilibrium_max_steps", 200000, 1, INT64_MAX);
  c.sample_every_steps = t.integer("sample_every_steps", 2000, 1, INT64_MAX);
  t.finish();
}

void read_shear(TableReader t, dss::ShearSpec& s) {
  t.string("mode", "drained", {"drained"});
  s.mode = dss::ShearMode::drained;
  s.rate_per_s = t.number("rate_per_s", 2.5, Bounds::positive());
  s.dt_s = t.number("dt_s", 0.5e-6, Bounds::positive());
  s.gamma_max = pct * t.number("gamma_max_pct", 10.0, {0.0, 100.0, false, false});
  s.cap_friction = t.number("cap_friction", 10.0, Bounds::non_negative());
  s.lateral_friction = t.number("lateral_friction", 0.0, Bounds::non_negative());
  s.sigma_tolerance_Pa = kPa * t.number("sigma_tolerance_kPa", 0.5, Bounds::positive());
  s.servo_max_speed_m_s = mm * t.number("servo_max_speed_mm_per_s", 50.0, Bounds::positive());
  s.sample_every_gamma = pct * t.number("sample_every_gamma_pct", 0.025, {0.0, 0.05, true, false});
  t.finish();
}

}  // namespace

dss::CaseSpec read_case(const std::string& path) {
  const toml::table root = parse_toml_file(path);
  TableReader top(root, path, "");
  dss::CaseSpec spec;
  spec.id = top.required_string("id");
  if (spec.id.empty() || spec.id.find_first_of("/\\ \t") != std::string::npos) {
    throw InputError(top.where("id") + fmt::format(": found \"{}\", expected a non-empty name "
                                                    "without spaces or slashes", spec.id));
  }
  read_specimen(top.table("specimen"), spec.specimen);
  read_generation(top.table("generation"), spec.generation);
  read_contact(top.table("contact"), spec.contact);
  read_walls(top.table("walls"), spec.walls);
  read_consolidation(top.table("consolidation"), spec.consolidation);
  read_shear(top.table("shear"), spec.shear);
  {
    TableReader t = top.table("measurement");
    spec.measurement.sphere_radius_m = mm * t.number("sphere_radius_mm", 8.0, Bounds::positive());
    t.finish();
  }
  {
    TableReader t = top.table("output");
    spec.output.snapshot_gamma.clear();
    for (double g : t.numbers("snapshot_gamma_pct", {0.0, 4.0}, {0.0, 100.0})) {
      spec.output.snapshot_gamma.push_back(pct * g);
    }
    spec.output.vtk = t.boolean("vtk", true);
    t.finish();
  }
  top.finish();
  check_case_physics(spec, path);
  return spec;
}

void check_case_physics(const dss::CaseSpec& spec, const std::string& path) {
  const dss::SpecimenSpec& sp = spec.specimen;
  const double r = 0.5 * sp.ball_diameter_m;
  if (sp.ball_diameter_m >= sp.height_m || sp.ball_diameter_m >= sp.diameter_m) {
    throw InputError(fmt::format(
        "{}: [specimen] ball_diameter_mm: found {} mm, expected less than the specimen's height "
        "({} mm) and diameter ({} mm)", path, sp.ball_diameter_m / mm, sp.height_m / mm,
        sp.diameter_m / mm));
  }
  const double fill = dss::fill_fraction(sp);
  if (fill > dss::kMaxFillFraction) {
    throw InputError(fmt::format(
        "{}: [specimen] n_balls: found {}, which would fill {:.3f} of the specimen; expected at "
        "most {:.2f} (about {} balls of {} mm) since radius expansion cannot reach a denser "
        "packing", path, sp.n_balls, fill, dss::kMaxFillFraction, dss::max_balls(sp),
        sp.ball_diameter_m / mm));
  }
  const double ms = spec.measurement.sphere_radius_m;
  if (ms > 0.5 * sp.height_m - r || ms > 0.5 * sp.diameter_m - r) {
    throw InputError(fmt::format(
        "{}: [measurement] sphere_radius_mm: found {} mm, expected at most {} mm so that the "
        "sphere stays a ball radius inside the specimen (half height {} mm)", path, ms / mm,
        (std::min(0.5 * sp.height_m, 0.5 * sp.diameter_m) - r) / mm, 0.5 * sp.height_m / mm));
  }
  struct Stage {
    const char* section;
    double dt;
    double ball_radius_m;  // the lightest ball of the stage sets its fastest mode
  };
  const Stage stages[] = {
      {"generation", spec.generation.dt_s, r / dss::radius_multiplier(spec)},
      {"consolidation", spec.consolidation.dt_s, r},
      {"shear", spec.shear.dt_s, r},
  };
  for (const Stage& s : stages) {
    const dem::CriticalTimeStep crit = dss::critical_time_step(
        s.section == std::string("generation") ? dss::generation_stage_spec(spec) : spec, s.ball_radius_m);
    if (s.dt > crit.dt_s) {
      throw InputError(fmt::format(
          "{}: [{}] dt_s: found {:.4g} s, expected at most the critical time step {:.4g} s (set "
          "by the {} mode with these stiffnesses and damping ratios); use a smaller dt_s or smaller damping ratios",
          path, s.section, s.dt, crit.dt_s, crit.mode));
    }
  }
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
  std::string out = fmt::format("# Fully resolved case (every key, defaults included); scale {} applied.\n", c.scale);
  out += fmt::format("id = \"{}\"\n\n", c.id);
  out += fmt::format(
      "[specimen]\ndiameter_mm = {}\nheight_mm = {}\nball_diameter_mm = {}\nn_balls = {}\n"
      "specific_gravity = {}\nseed = {}\n\n",
      sp.diameter_m / mm, sp.height_m / mm, sp.ball_diameter_m / mm, sp.n_balls,
      sp.specific_gravity, sp.seed);
  out += fmt::format(
      "[generation]\nradius_multiplier = {}\nfriction = {}\nstiffness_N_per_m = {}\ngrowth_steps = {}\n"
      "settle_speed_mm_per_s = {}\nsettle_max_steps = {}\ndt_s = {}\nsample_every_steps = {}\n\n",
      g.radius_multiplier, g.friction, g.stiffness_N_per_m, g.growth_steps, g.settle_speed_m_s / mm, g.settle_max_steps,
      g.dt_s, g.sample_every_steps);
  out += fmt::format(
      "[contact]\nstiffness_N_per_m = {}\nshear_stiffness_N_per_m = {}\nfriction = {}\n"
      "damping = \"{}\"\n",
      ct.normal_stiffness_N_per_m, ct.shear_stiffness_N_per_m, ct.friction, damping);
  if (damping == "viscous") {
    out += fmt::format("damping_ratio = {}\nshear_damping_ratio = {}\n\n", ratio, ct.damping.shear_ratio);
  } else {
    out += fmt::format("damping_ratio = {}\n\n", ratio);
  }
  out += fmt::format("[walls]\nstiffness_N_per_m = {}\nshear_stiffness_N_per_m = {}\n\n",
                     c.walls.normal_stiffness_N_per_m, c.walls.shear_stiffness_N_per_m);
  out += fmt::format(
      "[consolidation]\nsigma_zz_kPa = {}\nplaten_speed_mm_per_s = {}\ndt_s = {}\nwall_friction = {}\n"
      "servo_alpha = {}\nservo_max_speed_mm_per_s = {}\nsigma_tolerance_kPa = {}\n"
      "unbalanced_ratio_tolerance = {}\nequilibrium_max_steps = {}\nsample_every_steps = {}\n\n",
      co.sigma_zz_Pa / kPa, co.platen_speed_m_s / mm, co.dt_s, co.wall_friction, co.servo_alpha,
      co.servo_max_speed_m_s / mm, co.sigma_tolerance_Pa / kPa, co.unbalanced_ratio_tolerance,
      co.equilibrium_max_steps, co.sample_every_steps);
  out += fmt::format(
      "[shear]\nmode = \"drained\"\nrate_per_s = {}\ndt_s = {}\ngamma_max_pct = {}\ncap_friction = {}\n"
      "lateral_friction = {}\nsigma_tolerance_kPa = {}\nservo_max_speed_mm_per_s = {}\n"
      "sample_every_gamma_pct = {}\n\n",
      sh.rate_per_s, sh.dt_s, sh.gamma_max / pct, sh.cap_friction, sh.lateral_friction,
      sh.sigma_tolerance_Pa / kPa, sh.servo_max_speed_m_s / mm, sh.sample_every_gamma / pct);
  out += fmt::format("[measurement]\nsphere_radius_mm = {}\n\n", c.measurement.sphere_radius_m / mm);
  out += fmt::format("[output]\nsnapshot_gamma_pct = [{}]\nvtk = {}\n", snapshots, c.output.vtk);
  return out;
}

}  // namespace io
