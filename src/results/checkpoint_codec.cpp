// The checkpoint payload, field by field. Each struct is written member by member, in
// declaration order; a static_assert on each struct's size fails when a member is added, as a
// reminder to add it here (and to bump kCheckpointFormat). Only structs without padding (all
// doubles: Vec3, the wall shapes, Material, Damping, SimulationSettings) are written whole, so
// that no indeterminate byte reaches the file.
#include <fmt/format.h>

#include <variant>

#include "io/binary_io.hpp"
#include "results/checkpoint.hpp"

namespace results {

namespace {

// Section markers: a reader that loses its place fails at the next one, not much later.
constexpr std::uint32_t kSpecMark = 0x53504543, kSimMark = 0x53494D55, kRunMark = 0x52554E53,
                        kResultsMark = 0x52455355, kEndMark = 0x454E4421;

void mark(io::ByteWriter& w, std::uint32_t m) {
  w.value(m);
}
void expect_mark(io::ByteReader& r, std::uint32_t m, const char* what) {
  if (r.value<std::uint32_t>() != m)
    throw io::CorruptData(fmt::format("the {} section is damaged", what));
}

// --- the case -------------------------------------------------------------------------------
static_assert(sizeof(dss::SpecimenSpec) == 120 + sizeof(dss::GradingSpec) &&
                  sizeof(dss::GradingSpec) == 80 && sizeof(dss::SievePoint) == 16 &&
                  sizeof(dss::GivenBall) == 40 && sizeof(dss::GenerationSpec) == 96 &&
                  sizeof(dss::ContactSpec) == 96 && sizeof(dss::WallSpec) == 64 &&
                  sizeof(dss::ConsolidationSpec) == 80 && sizeof(dss::ShearSpec) == 184 &&
                  sizeof(dss::CyclicSpec) == 96 && sizeof(dss::MeasurementSpec) == 8,
              "a case field was added: encode it in encode_spec / decode_spec");

template <class Stream, class Spec>
void spec_fields(Stream& s, Spec& c) {
  // One list for both directions: Stream is io::ByteWriter (Spec const) or io::ByteReader.
  auto& sp = c.specimen;
  s.value(sp.diameter_m), s.value(sp.height_m), s.value(sp.ball_diameter_m), s.value(sp.n_balls);
  s.value(sp.specific_gravity), s.value(sp.seed), s.value(sp.lateral), s.value(sp.ring_height_m);
  s.values(sp.balls);  // sp.balls_file: a string, in encode_checkpoint / decode_checkpoint
  // sp.grading.file: a string, likewise
  s.value(sp.grading.form), s.values(sp.grading.points), s.value(sp.grading.d50_m),
      s.value(sp.grading.uniformity);
  auto& g = c.generation;
  s.value(g.radius_multiplier), s.value(g.friction), s.value(g.stiffness_N_per_m),
      s.value(g.growth_steps);
  s.value(g.settle_speed_m_s), s.value(g.settle_max_steps), s.value(g.dt_s),
      s.value(g.sample_every_steps);
  s.value(g.method), s.value(g.drop_height_m), s.value(g.deposition_rate_kg_m2_s),
      s.value(g.gravity);
  auto& ct = c.contact;
  s.value(ct.normal_stiffness_N_per_m), s.value(ct.shear_stiffness_N_per_m), s.value(ct.friction);
  s.value(ct.damping.normal_ratio), s.value(ct.damping.shear_ratio),
      s.value(ct.damping.local_alpha);
  s.value(ct.coulomb_normal), s.value(ct.shear_rotation);
  s.value(ct.model), s.value(ct.youngs_modulus_Pa), s.value(ct.poisson_ratio),
      s.value(ct.restitution);
  s.value(ct.rolling_friction), s.value(ct.rolling_damping_ratio);
  auto& wl = c.walls;
  s.value(wl.normal_stiffness_N_per_m), s.value(wl.shear_stiffness_N_per_m);
  s.value(wl.model), s.value(wl.youngs_modulus_Pa), s.value(wl.poisson_ratio),
      s.value(wl.restitution);
  s.value(wl.rolling_friction), s.value(wl.rolling_damping_ratio);
  auto& co = c.consolidation;
  s.value(co.sigma_zz_Pa), s.value(co.platen_speed_m_s), s.value(co.dt_s),
      s.value(co.wall_friction);
  s.value(co.servo_alpha), s.value(co.servo_max_speed_m_s), s.value(co.sigma_tolerance_Pa);
  s.value(co.unbalanced_ratio_tolerance), s.value(co.equilibrium_max_steps),
      s.value(co.sample_every_steps);
  auto& sh = c.shear;
  s.value(sh.mode), s.value(sh.rate_per_s), s.value(sh.dt_s), s.value(sh.gamma_max);
  s.value(sh.cap_friction), s.value(sh.lateral_friction), s.value(sh.sigma_tolerance_Pa);
  s.value(sh.servo_max_speed_m_s), s.value(sh.servo_integral_time_s),
      s.value(sh.sample_every_gamma);
  auto& cy = sh.cyclic;
  s.value(cy.control), s.value(cy.constant_volume), s.value(cy.csr), s.value(cy.gamma_amplitude);
  s.value(cy.waveform), s.value(cy.frequency_Hz), s.value(cy.cycles), s.value(cy.samples_per_cycle);
  s.value(cy.liquefaction_gamma_sa), s.value(cy.liquefaction_r_u), s.value(cy.criterion);
  s.value(cy.stop_at_liquefaction), s.value(cy.controller_alpha), s.value(cy.max_rate_per_s);
  s.value(sh.cylinder_holds_volume);
  s.value(c.measurement.sphere_radius_m);
  s.values(c.output.snapshot_gamma);
  s.value(c.output.vtk), s.value(c.output.balls_csv), s.value(c.output.snapshot_slab_m);
  s.value(c.scale);
}

// --- the engine -----------------------------------------------------------------------------
static_assert(sizeof(dem::Material) == 72 && sizeof(dem::Damping) == 24 &&
                  sizeof(dem::LawDetails) == 3 && sizeof(dem::PlaneWall) == 72 &&
                  sizeof(dem::CylinderWall) == 144 && sizeof(dem::RingStackWall) == 88 &&
                  std::variant_size_v<dem::WallShape> == 3 &&
                  sizeof(dem::SimulationSettings) == 40 && sizeof(dem::NeighborListCounters) == 40,
              "an engine field was added: encode it in the checkpoint codec");

// Field by field: the int count leaves padding.
template <class Stream, class W>
void ring_fields(Stream& s, W& x) {
  s.value(x.center_m), s.value(x.radius_m), s.value(x.z_bottom_m), s.value(x.z_top_m);
  s.value(x.count), s.value(x.shear), s.value(x.shear_rate_per_s);
  s.value(x.z_bottom_velocity_m_s), s.value(x.z_top_velocity_m_s);
}

void encode_sim(io::ByteWriter& w, const dem::Simulation& sim) {
  const dem::Particles& p = sim.particles();
  w.values(p.id), w.values(p.tag), w.values(p.position_m), w.values(p.velocity_m_s);
  w.values(p.spin_rad_s), w.values(p.force_N), w.values(p.torque_N_m), w.values(p.radius_m);
  w.values(p.mass_kg), w.values(p.inv_mass_per_kg), w.values(p.inv_inertia_per_kg_m2);
  w.values(p.material);

  const dem::MaterialTable& mt = sim.materials();
  std::vector<dem::Material> materials;
  for (std::size_t m = 0; m < mt.size(); ++m)
    materials.push_back(mt.material(static_cast<std::uint16_t>(m)));
  w.values(materials);
  w.value(mt.damping());
  w.value(mt.law_details().coulomb_normal), w.value(mt.law_details().shear_rotation);
  w.value(mt.law_details().model);

  w.value<std::uint64_t>(sim.walls().size());
  for (const dem::Wall& wall : sim.walls()) {
    w.text(wall.name);
    w.value<std::uint32_t>(static_cast<std::uint32_t>(wall.shape.index()));
    if (const auto* plane = std::get_if<dem::PlaneWall>(&wall.shape)) w.value(*plane);
    if (const auto* cyl = std::get_if<dem::CylinderWall>(&wall.shape)) w.value(*cyl);
    if (const auto* rings = std::get_if<dem::RingStackWall>(&wall.shape)) ring_fields(w, *rings);
    w.value(wall.normal_stiffness_N_per_m), w.value(wall.shear_stiffness_N_per_m),
        w.value(wall.friction);
    w.value(wall.load.force_N), w.value(wall.load.normal_force_sum_N);
    w.value(wall.load.stiffness_sum_N_per_m), w.value(wall.load.contacts);
    w.value(wall.youngs_modulus_Pa), w.value(wall.poisson_ratio), w.value(wall.restitution);
    w.value(wall.rolling_friction), w.value(wall.rolling_damping_ratio);
  }
  w.value(sim.settings());
  w.value(sim.time_s()), w.value(sim.step_count());

  const dem::NeighborList& nl = sim.neighbors();
  w.value(nl.skin_m());
  // Field by field: the struct has padding after `built`, whose bytes are indeterminate.
  const dem::NeighborListCounters counters = nl.counters();
  w.value(counters.built), w.value(counters.max_displacement_m),
      w.value(counters.wall_displacement_m);
  w.value(counters.radius_growth_m), w.value(counters.rebuilds);
  w.values(nl.offset), w.values(nl.partner), w.values(nl.owner), w.values(nl.shear_N);
  // The rolling histories, where the list keeps them (empty arrays otherwise).
  w.value<std::uint8_t>(nl.keeps_rolling_history() ? 1 : 0), w.values(nl.rolling_N_m);
  w.values(nl.reverse_offset), w.values(nl.reverse_pair);
  w.value<std::uint64_t>(nl.walls.size());
  for (const dem::WallCandidates& c : nl.walls) {
    w.values(c.ball), w.values(c.shear_N), w.values(c.rolling_N_m);
  }
  w.values(nl.wall_slot_offset), w.values(nl.wall_slot), w.values(nl.wall_first_slot);
  w.values(nl.position_at_build_m);
  w.value(nl.bounds_centre_m), w.value(nl.bounds_radius_m);
}

std::unique_ptr<dem::Simulation> decode_sim(io::ByteReader& r) {
  dem::Particles p;
  r.values(p.id), r.values(p.tag), r.values(p.position_m), r.values(p.velocity_m_s);
  r.values(p.spin_rad_s), r.values(p.force_N), r.values(p.torque_N_m), r.values(p.radius_m);
  r.values(p.mass_kg), r.values(p.inv_mass_per_kg), r.values(p.inv_inertia_per_kg_m2);
  r.values(p.material);
  const std::size_t n = p.id.size();
  for (std::size_t size :
       {p.tag.size(), p.position_m.size(), p.velocity_m_s.size(), p.spin_rad_s.size(),
        p.force_N.size(), p.torque_N_m.size(), p.radius_m.size(), p.mass_kg.size(),
        p.inv_mass_per_kg.size(), p.inv_inertia_per_kg_m2.size(), p.material.size()}) {
    if (size != n) throw io::CorruptData("the ball arrays differ in length");
  }
  std::vector<dem::Material> materials;
  r.values(materials);
  if (materials.empty()) throw io::CorruptData("no material");
  for (std::uint16_t m : p.material) {
    if (m >= materials.size()) throw io::CorruptData("a ball names a material that is not there");
  }
  const auto damping = r.value<dem::Damping>();
  dem::LawDetails law;
  r.value(law.coulomb_normal), r.value(law.shear_rotation);
  r.value(law.model);
  if (static_cast<int>(law.coulomb_normal) > 1 || static_cast<int>(law.shear_rotation) > 1 ||
      static_cast<int>(law.model) > 1)
    throw io::CorruptData("the contact law's details are damaged");

  const std::uint64_t n_walls = r.value<std::uint64_t>();
  if (n_walls > 1000) throw io::CorruptData("too many walls");
  std::vector<dem::Wall> walls(n_walls);
  for (dem::Wall& wall : walls) {
    wall.name = r.text();
    const auto kind = r.value<std::uint32_t>();
    if (kind == 0) {
      wall.shape = r.value<dem::PlaneWall>();
    } else if (kind == 1) {
      wall.shape = r.value<dem::CylinderWall>();
    } else if (kind == 2) {
      dem::RingStackWall rings;
      ring_fields(r, rings);
      if (rings.count < 1 || rings.count > 100000 || !(rings.z_top_m > rings.z_bottom_m)) {
        throw io::CorruptData("a ring stack without rings");
      }
      wall.shape = rings;
    } else {
      throw io::CorruptData("a wall of unknown shape");
    }
    r.value(wall.normal_stiffness_N_per_m), r.value(wall.shear_stiffness_N_per_m),
        r.value(wall.friction);
    r.value(wall.load.force_N), r.value(wall.load.normal_force_sum_N);
    r.value(wall.load.stiffness_sum_N_per_m), r.value(wall.load.contacts);
    r.value(wall.youngs_modulus_Pa), r.value(wall.poisson_ratio), r.value(wall.restitution);
    r.value(wall.rolling_friction), r.value(wall.rolling_damping_ratio);
  }
  const auto settings = r.value<dem::SimulationSettings>();
  const auto time_s = r.value<double>();
  const auto step = r.value<std::int64_t>();
  const auto skin_m = r.value<double>();
  dem::NeighborListCounters counters;
  r.value(counters.built), r.value(counters.max_displacement_m),
      r.value(counters.wall_displacement_m);
  r.value(counters.radius_growth_m), r.value(counters.rebuilds);
  if (!(skin_m > 0.0) || skin_m != settings.skin_m)
    throw io::CorruptData("the neighbour skin is damaged");

  auto sim = std::make_unique<dem::Simulation>(
      std::move(p), dem::MaterialTable(std::move(materials), damping, law), std::move(walls),
      settings);
  dem::NeighborList& nl = sim->neighbors();
  r.values(nl.offset), r.values(nl.partner), r.values(nl.owner), r.values(nl.shear_N);
  const auto keeps_rolling = r.value<std::uint8_t>();
  if (keeps_rolling > 1) throw io::CorruptData("the rolling histories' flag is damaged");
  const bool rolling = keeps_rolling == 1;
  nl.set_rolling_history(rolling);
  r.values(nl.rolling_N_m);
  if (nl.rolling_N_m.size() != (rolling ? nl.shear_N.size() : 0))
    throw io::CorruptData("the rolling histories do not fit the pairs");
  r.values(nl.reverse_offset), r.values(nl.reverse_pair);
  const std::uint64_t n_candidates = r.value<std::uint64_t>();
  if (n_candidates > 1000) throw io::CorruptData("too many wall candidate lists");
  nl.walls.resize(n_candidates);
  for (dem::WallCandidates& c : nl.walls) {
    r.values(c.ball), r.values(c.shear_N), r.values(c.rolling_N_m);
    if (c.ball.size() != c.shear_N.size() || c.rolling_N_m.size() != (rolling ? c.ball.size() : 0))
      throw io::CorruptData("a wall's candidate arrays differ in length");
    for (std::uint32_t b : c.ball)
      if (b >= n) throw io::CorruptData("a wall candidate is not a ball");
  }
  r.values(nl.wall_slot_offset), r.values(nl.wall_slot), r.values(nl.wall_first_slot);
  r.values(nl.position_at_build_m);
  r.value(nl.bounds_centre_m), r.value(nl.bounds_radius_m);
  nl.restore_counters(counters);
  // The force pass trusts these indices: check that they name balls and pairs.
  if (counters.built) {
    if (nl.offset.size() != n + 1 || nl.offset.back() != nl.partner.size() ||
        nl.owner.size() != nl.partner.size() || nl.shear_N.size() != nl.partner.size() ||
        nl.reverse_offset.size() != n + 1 || nl.reverse_pair.size() != nl.partner.size() ||
        nl.position_at_build_m.size() != n || nl.walls.size() != sim->walls().size()) {
      throw io::CorruptData("the neighbour list's arrays do not fit the balls");
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (nl.offset[i] > nl.offset[i + 1])
        throw io::CorruptData("the neighbour list's offsets are damaged");
    }
    for (std::uint32_t j : nl.partner)
      if (j >= n) throw io::CorruptData("a neighbour pair names no ball");
    for (std::uint32_t i : nl.owner)
      if (i >= n) throw io::CorruptData("a neighbour pair names no ball");
    for (std::uint32_t k : nl.reverse_pair)
      if (k >= nl.partner.size()) throw io::CorruptData("a reverse pair is damaged");
  }
  std::vector<char> seen(n, 0);
  for (std::uint32_t t : sim->particles().tag) {
    if (t >= n || seen[t]) throw io::CorruptData("the ball tags are not 0..N-1");
    seen[t] = 1;
  }
  sim->set_clock(time_s, step);
  return sim;
}

// --- the run --------------------------------------------------------------------------------
static_assert(sizeof(dss::Sample) == 232 && sizeof(dss::RunPosition) == 72 &&
                  sizeof(dss::ShearState) == 176 && sizeof(dss::CapServo) == 8 &&
                  sizeof(dss::ConsolidationResult) == 88 && sizeof(dss::RunState) == 424,
              "a run state field was added: encode it in run_fields / sample_fields");

template <class Stream, class S>
void sample_fields(Stream& s, S& x) {
  s.value(x.stage), s.value(x.step), s.value(x.time_s), s.value(x.gamma), s.value(x.tau_xz_Pa);
  s.value(x.sigma_zz_Pa), s.value(x.stress_ratio), s.value(x.eps_v), s.value(x.void_ratio);
  s.value(x.k_ms), s.value(x.k_wall), s.value(x.coordination), s.value(x.unbalanced_ratio);
  s.value(x.tau_xz_ms_Pa), s.value(x.sigma_xx_ms_Pa), s.value(x.sigma_yy_ms_Pa);
  s.value(x.sigma_zz_ms_Pa), s.value(x.sigma_top_Pa), s.value(x.sigma_bottom_Pa);
  s.value(x.lateral_pressure_Pa), s.value(x.height_m), s.value(x.void_ratio_global);
  s.value(x.kinetic_energy_J), s.value(x.delta_u_Pa), s.value(x.r_u), s.value(x.cycles);
  s.value(x.tau_target_Pa), s.value(x.sigma1_angle_rad), s.value(x.fabric_angle_rad);
}

template <class Stream, class R>
void run_fields(Stream& s, R& st) {
  auto& p = st.position;
  s.value(p.stage), s.value(p.phase), s.value(p.phase_steps), s.value(p.finished);
  s.value(p.placement_radius_m), s.value(p.radius_now_m), s.value(p.mean_speed_m_s);
  s.value(p.unbalanced_ratio), s.value(p.equilibrium), s.value(p.servo_lost_samples);
  auto& c = st.consolidation;
  s.value(c.e_c), s.value(c.e_c_global), s.value(c.sigma_zz_c_Pa), s.value(c.sigma_zz_caps_Pa);
  s.value(c.k0), s.value(c.k0_wall), s.value(c.height_m), s.value(c.unbalanced_ratio);
  s.value(c.equilibrium_reached), s.value(c.sigma1_angle_rad), s.value(c.fabric_angle_rad);
  s.value(st.cap_area_m2), s.value(st.radius_m), s.value(st.initial_height_m),
      s.value(st.height_ref_m);
  s.value(st.solid_volume_m3), s.value(st.wall_dashpot), s.value(st.servo_max_error_Pa);
  s.value(st.servo_outside);
  auto& h = st.shear;
  s.value(h.sigma_zz_0_Pa), s.value(h.height_0_m), s.value(h.steps), s.value(h.elapsed_s);
  s.value(h.next_sample_gamma), s.value(h.next_snapshot), s.value(h.cycles),
      s.value(h.tau_target_Pa);
  s.value(h.gamma_rate_per_s), s.value(h.gamma_sa_max), s.value(h.r_u_max);
  s.value(h.gamma_criterion_met), s.value(h.cycles_at_gamma_criterion),
      s.value(h.r_u_criterion_met);
  s.value(h.cycles_at_r_u_criterion), s.value(h.liquefied), s.value(h.cycles_at_liquefaction);
  s.value(h.tau_error_max_Pa), s.value(h.height_change_max_m);
  s.value(h.servo_top.integral_m_s), s.value(h.servo_bottom.integral_m_s);
  s.value(h.stopped_at_gamma_limit);
}

}  // namespace

std::vector<char> encode_checkpoint(const dss::CaseSpec& spec, const dss::RunState& run,
                                    const dem::Simulation& sim, const ResultsState& results) {
  io::ByteWriter w;
  mark(w, kSpecMark);
  w.text(spec.id);
  w.text(spec.specimen.balls_file);
  w.text(spec.specimen.grading.file);
  spec_fields(w, spec);
  mark(w, kSimMark);
  encode_sim(w, sim);
  mark(w, kRunMark);
  run_fields(w, run);
  w.value<std::uint64_t>(run.samples.size());
  for (const dss::Sample& x : run.samples) sample_fields(w, x);
  mark(w, kResultsMark);
  w.value(results.history_bytes), w.value(results.vtk_series_entries);
  w.value(results.wall_seconds), w.value(results.sessions);
  mark(w, kEndMark);
  return w.bytes();
}

Checkpoint decode_checkpoint(const std::vector<char>& payload) {
  io::ByteReader r(payload.data(), payload.size());
  Checkpoint c;
  expect_mark(r, kSpecMark, "case");
  c.spec.id = r.text();
  c.spec.specimen.balls_file = r.text();
  c.spec.specimen.grading.file = r.text();
  spec_fields(r, c.spec);
  expect_mark(r, kSimMark, "engine");
  c.sim = decode_sim(r);
  expect_mark(r, kRunMark, "run");
  run_fields(r, c.run);
  const std::uint64_t n_samples = r.value<std::uint64_t>();
  if (n_samples > payload.size()) throw io::CorruptData("the sample count is damaged");
  c.run.samples.resize(n_samples);
  for (dss::Sample& x : c.run.samples) sample_fields(r, x);
  expect_mark(r, kResultsMark, "results");
  r.value(c.results.history_bytes), r.value(c.results.vtk_series_entries);
  r.value(c.results.wall_seconds), r.value(c.results.sessions);
  expect_mark(r, kEndMark, "final");
  if (!r.at_end()) throw io::CorruptData("data after the end mark");
  return c;
}

}  // namespace results
