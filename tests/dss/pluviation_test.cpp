// Pluviation ([generation] method = "pluviation"): the keys read and written back; the balls
// leave the insertion zone at the speed of their fall from the hopper and cross the specimen's
// top at sqrt(2 g h) (the engine's free fall against the analytic one); the levelled specimen lies
// in the mould with no centre above the specimen height and its top cap within a ball of that
// height, one size and graded; gravity off after pluviation unless asked for; a run checkpointed
// while raining and while settling resumes to the same bits; the ring stack after a pluviated
// specimen; one and two threads alike; the Hertzian impact's time step; the engine's shear
// histories kept when balls are appended. The refusals are in the bad-input corpus
// (tests/bad_input/case/pluviation_*, generation_method_unknown).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dem/contacts.hpp"
#include "dss/apparatus.hpp"
#include "dss/dss_run.hpp"
#include "dss/feasibility.hpp"
#include "dss/grading.hpp"
#include "dss/pluviate_stage.hpp"
#include "dss/pluviation.hpp"
#include "results/case_config.hpp"
#include "results/checkpoint.hpp"

namespace {

const std::string kCase = std::string(DSSDEM_SOURCE_DIR) + "/tests/dss/pluviation_case.toml";
const std::string kReliability = std::string(DSSDEM_SOURCE_DIR) + "/tests/reliability/";

struct Quiet : dss::RunObserver {
  std::vector<std::string> messages;
  void on_message(const std::string& m) override { messages.push_back(m); }
};

dss::CaseSpec tiny_case() {
  return results::read_case(kCase);
}

double cap_z(const dss::DssRun& run, std::size_t cap) {
  return std::get<dem::PlaneWall>(run.simulation().walls()[cap].shape).point_m.z;
}

TEST(Pluviation, KeysReadAndWriteBack) {
  const dss::CaseSpec spec = tiny_case();
  EXPECT_EQ(spec.generation.method, dss::GenerationMethod::pluviation);
  EXPECT_DOUBLE_EQ(spec.generation.drop_height_m, 0.170);
  EXPECT_DOUBLE_EQ(spec.generation.deposition_rate_kg_m2_s, 800.0);
  EXPECT_FALSE(spec.generation.gravity);
  const std::string written = results::case_to_toml(spec);
  for (const char* line : {"method = \"pluviation\"\n", "drop_height_mm = 170.0\n",
                           "deposition_rate_kg_per_m2_s = 800.0\n", "gravity = false\n"}) {
    EXPECT_NE(written.find(line), std::string::npos) << line << written;
  }
  EXPECT_EQ(results::case_to_toml(results::read_case_text(written, kCase)), written);
  // The default stays radius expansion with gravity off.
  const dss::CaseSpec paper =
      results::read_case(std::string(DSSDEM_SOURCE_DIR) + "/cases/paper/K5e5-F0.2-100-D-M.toml");
  EXPECT_EQ(paper.generation.method, dss::GenerationMethod::radius_expansion);
  EXPECT_FALSE(paper.generation.gravity);
}

TEST(Pluviation, RainOverfillsAndFallsFromTheHopper) {
  const dss::CaseSpec spec = tiny_case();
  const dss::RainPlan plan = dss::rain_plan(spec);
  const double h = spec.specimen.height_m, d = spec.specimen.ball_diameter_m;
  const double area = M_PI * 0.25 * spec.specimen.diameter_m * spec.specimen.diameter_m;
  const double ball = M_PI / 6.0 * d * d * d;
  // Enough balls to fill the height and one more diameter at random close packing.
  EXPECT_GE(static_cast<double>(plan.balls) * ball, dss::kRainFillFraction * area * (h + d));
  EXPECT_GT(plan.zone_bottom_m, plan.z_specimen_top_m);
  EXPECT_NEAR(plan.drop_speed_m_s, std::sqrt(2.0 * 9.81 * 0.170), 1e-12);
  EXPECT_NEAR(plan.drop_speed_m_s, 1.826, 5e-4) << "the paper's lab: a 17 cm drop";
  // Every batch's mass is the deposition rate over the opening and the batch interval, to a ball.
  const std::vector<double> diameters = dss::rain_diameters(spec, plan);
  const std::vector<std::int64_t> starts = dss::batch_starts(spec, plan, diameters);
  ASSERT_GE(starts.size(), 3u);
  EXPECT_EQ(starts.back(), plan.balls);
  const double interval = plan.steps_per_batch * spec.generation.dt_s;
  const double m_ball = spec.specimen.density_kg_m3() * ball;
  for (std::size_t b = 0; b + 2 < starts.size(); ++b) {
    const double mass = static_cast<double>(starts[b + 1] - starts[b]) * m_ball;
    EXPECT_NEAR(mass, spec.generation.deposition_rate_kg_m2_s * area * interval, m_ball);
  }
  // The first batch: inside the zone and the mould, clear of each other, each moving straight
  // down at sqrt(2 g (h_drop - (z - z_top))).
  const dem::Particles first = dss::rain_batch(dem::Particles{}, spec, plan, diameters, starts, 0);
  ASSERT_EQ(static_cast<std::int64_t>(first.size()), starts[1]);
  for (std::size_t i = 0; i < first.size(); ++i) {
    const dem::Vec3& x = first.position_m[i];
    const double r = first.radius_m[i];
    EXPECT_GE(x.z - r, plan.zone_bottom_m);
    EXPECT_LE(x.z + r, plan.zone_top_m);
    EXPECT_LE(std::hypot(x.x, x.y) + r, 0.5 * spec.specimen.diameter_m);
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_GE(dem::norm(first.position_m[j] - x), r + first.radius_m[j]);
    }
    const double analytic = std::sqrt(2.0 * 9.81 * (0.170 - (x.z - plan.z_specimen_top_m)));
    EXPECT_NEAR(-first.velocity_m_s[i].z, analytic, 0.01 * analytic);
    EXPECT_EQ(first.velocity_m_s[i].x, 0.0);
    EXPECT_EQ(first.velocity_m_s[i].y, 0.0);
  }
}

// Records, each step while raining, the speed of the first batch's balls as they cross the
// specimen's top in free fall (nothing below them yet but the bottom cap); stops the run once
// every one has crossed (later batches are inserted far above them meanwhile).
struct Stop {};
struct CrossingSpeeds : Quiet {
  double z_top = 0.0;
  std::size_t first = 0;  // the first batch's count: its balls' tags are 0..first-1
  std::vector<double> last_z;
  std::vector<double> speeds;
  void on_safe_point(const dss::DssRun& run, bool) override {
    if (run.position().phase != dss::kRainingPhase) return;
    const dem::Particles& p = run.simulation().particles();
    if (first == 0) {
      first = p.size();
      last_z.assign(first, 1.0);
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
      const std::size_t tag = p.tag[i];
      if (tag >= first) continue;
      if (last_z[tag] > z_top && p.position_m[i].z <= z_top) {
        speeds.push_back(dem::norm(p.velocity_m_s[i]));
      }
      last_z[tag] = p.position_m[i].z;
    }
    if (speeds.size() == first) throw Stop{};
  }
};

TEST(Pluviation, BallsCrossTheSpecimensTopAtTheDropSpeed) {
  const dss::CaseSpec spec = tiny_case();
  CrossingSpeeds obs;
  obs.z_top = dss::rain_plan(spec).z_specimen_top_m;
  dss::DssRun run(spec, obs);
  EXPECT_THROW(run.generate(), Stop);
  ASSERT_GT(obs.speeds.size(), 5u);
  const double analytic = std::sqrt(2.0 * 9.81 * spec.generation.drop_height_m);
  for (double v : obs.speeds) {
    EXPECT_NEAR(v, analytic, 0.01 * analytic);
    // A step's fall is 0.9 um: the speed a step past the top differs from the analytic one at the
    // top by at most g dt, 3e-6 of it.
    EXPECT_NEAR(v, analytic, 1e-5 * analytic) << "the engine's free fall, to the step";
  }
}

struct Specimen {
  std::unique_ptr<Quiet> obs = std::make_unique<Quiet>();
  std::unique_ptr<dss::DssRun> run;
};

Specimen pluviate(const dss::CaseSpec& spec, dss::Stage last = dss::Stage::generate) {
  Specimen s;
  s.run = std::make_unique<dss::DssRun>(spec, *s.obs);
  s.run->run_all(last);
  return s;
}

void expect_levelled_in_mould(const dss::DssRun& run, const dss::CaseSpec& spec) {
  const dem::Particles& p = run.simulation().particles();
  const double h = spec.specimen.height_m, R = 0.5 * spec.specimen.diameter_m;
  const double d_max = dss::largest_diameter_m(spec.specimen);
  const double z_bot = cap_z(run, dss::kBottomCap), z_cap = cap_z(run, dss::kTopCap);
  ASSERT_GT(p.size(), 50u);
  double top = -1.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const dem::Vec3& x = p.position_m[i];
    const double r = p.radius_m[i];
    EXPECT_LE(x.z, 0.5 * h) << "no centre above the levelled height";
    EXPECT_GE(x.z - r, z_bot - 0.02 * r) << "on the bottom cap (a contact's overlap)";
    EXPECT_LE(std::hypot(x.x, x.y) + r, R + 0.02 * r) << "inside the mould";
    EXPECT_LE(x.z + r, z_cap + 1e-15) << "under the top cap";
    top = std::max(top, x.z + r);
  }
  EXPECT_EQ(z_cap, top) << "the top cap on the highest ball";
  const double filled = z_cap - z_bot;
  EXPECT_GE(filled, h) << "filled to the specimen height";
  EXPECT_LE(filled, h + 0.5 * d_max) << "within a ball radius of it";
  EXPECT_EQ(run.simulation().settings().gravity_m_s2.z, 0.0) << "gravity off after pluviation";
  // A poured packing of spheres in a mould this narrow (8 diameters): looser than random close
  // packing, denser than random loose packing less the walls' loosening.
  double solid = 0.0;
  for (double r : p.radius_m) solid += 4.0 / 3.0 * M_PI * r * r * r;
  const double fill = solid / (M_PI * R * R * filled);
  EXPECT_GT(fill, 0.45);
  EXPECT_LT(fill, 0.64);
}

TEST(Pluviation, LevelledSpecimenLiesInTheMould) {
  const dss::CaseSpec spec = tiny_case();
  const Specimen s = pluviate(spec);
  expect_levelled_in_mould(*s.run, spec);
  EXPECT_EQ(s.run->position().stage, dss::Stage::consolidate);
  EXPECT_LT(s.run->simulation().particles().size(),
            static_cast<std::size_t>(dss::rain_plan(spec).balls))
      << "the vacuum removed the overfill";
  // Every row finite, the empty measurement sphere of the first rows too.
  for (const dss::Sample& x : s.run->samples()) {
    EXPECT_TRUE(std::isfinite(x.void_ratio) && std::isfinite(x.void_ratio_global) &&
                std::isfinite(x.eps_v))
        << "step " << x.step;
  }
}

TEST(Pluviation, GradedSpecimenLiesInTheMould) {
  dss::CaseSpec spec = results::read_case(kReliability + "tiny_graded_case.toml");
  spec.generation.method = dss::GenerationMethod::pluviation;
  spec.generation.deposition_rate_kg_m2_s = 800.0;
  spec.generation.settle_max_steps = 15000;
  results::check_case_physics(spec, "graded pluviation");
  const Specimen s = pluviate(spec);
  expect_levelled_in_mould(*s.run, spec);
  // The kept balls hold the grading: both ends of it are there.
  const std::vector<double>& r = s.run->simulation().particles().radius_m;
  const auto [lo, hi] = std::minmax_element(r.begin(), r.end());
  const dss::GradingCurve c = dss::GradingCurve::of(spec.specimen.grading);
  EXPECT_LT(2.0 * *lo, c.d_min_m() * 1.15);
  EXPECT_GT(2.0 * *hi, c.d_max_m() * 0.85);
}

TEST(Pluviation, GravityStaysOnWhenAsked) {
  dss::CaseSpec spec = tiny_case();
  spec.generation.gravity = true;
  const Specimen s = pluviate(spec);
  EXPECT_DOUBLE_EQ(s.run->simulation().settings().gravity_m_s2.z, -9.81);
  // Radius expansion too, from consolidation on (it grows without it).
  dss::CaseSpec grown = results::read_case(kReliability + "tiny_case.toml");
  grown.generation.gravity = true;
  const Specimen g = pluviate(grown);
  EXPECT_DOUBLE_EQ(g.run->simulation().settings().gravity_m_s2.z, -9.81);
  grown.generation.gravity = false;
  EXPECT_EQ(pluviate(grown).run->simulation().settings().gravity_m_s2.z, 0.0);
}

// Takes a checkpoint's payload at the first safe point of each (phase, steps of it) asked for.
struct Checkpointer : Quiet {
  std::vector<std::pair<int, std::int64_t>> at;
  std::vector<std::vector<char>> payloads;
  explicit Checkpointer(std::vector<std::pair<int, std::int64_t>> points)
      : at(std::move(points)), payloads(at.size()) {}
  void on_safe_point(const dss::DssRun& run, bool) override {
    if (run.position().stage != dss::Stage::generate) return;
    for (std::size_t k = 0; k < at.size(); ++k) {
      if (payloads[k].empty() && run.position().phase == at[k].first &&
          run.position().phase_steps >= at[k].second) {
        payloads[k] = results::encode_checkpoint(run.spec(), run.state(), run.simulation(), {});
      }
    }
  }
};

void expect_same_bits(const dss::DssRun& a, const dss::DssRun& b) {
  const dem::Particles &p = a.simulation().particles(), &q = b.simulation().particles();
  ASSERT_EQ(p.size(), q.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(p.tag[i], q.tag[i]);
    EXPECT_EQ(p.position_m[i].x, q.position_m[i].x);
    EXPECT_EQ(p.position_m[i].y, q.position_m[i].y);
    EXPECT_EQ(p.position_m[i].z, q.position_m[i].z);
    EXPECT_EQ(p.velocity_m_s[i].z, q.velocity_m_s[i].z);
  }
  ASSERT_EQ(a.samples().size(), b.samples().size());
  for (std::size_t k = 0; k < a.samples().size(); ++k) {
    EXPECT_EQ(a.samples()[k].step, b.samples()[k].step);
    EXPECT_EQ(a.samples()[k].sigma_zz_Pa, b.samples()[k].sigma_zz_Pa);
    EXPECT_EQ(a.samples()[k].void_ratio_global, b.samples()[k].void_ratio_global);
    EXPECT_EQ(a.samples()[k].kinetic_energy_J, b.samples()[k].kinetic_energy_J);
  }
  EXPECT_EQ(a.simulation().step_count(), b.simulation().step_count());
}

TEST(Pluviation, ResumesToTheSameBits) {
  const dss::CaseSpec spec = tiny_case();
  const dss::RainPlan plan = dss::rain_plan(spec);
  // Mid-rain, just before a batch is inserted and between two, and while settling; each resumed
  // to the end of generation, so that the levelling and the top cap follow the resumed state.
  Checkpointer obs({{dss::kRainingPhase, 2 * plan.steps_per_batch},
                    {dss::kRainingPhase, 3 * plan.steps_per_batch + 777},
                    {dss::kRainSettlingPhase, 3000}});
  dss::DssRun whole(spec, obs);
  whole.run_all(dss::Stage::generate);
  for (std::size_t k = 0; k < obs.at.size(); ++k) {
    ASSERT_FALSE(obs.payloads[k].empty()) << "phase " << obs.at[k].first;
    results::Checkpoint c = results::decode_checkpoint(obs.payloads[k]);
    Quiet quiet;
    dss::DssRun resumed(c.spec, quiet, std::move(c.run), std::move(c.sim));
    EXPECT_EQ(resumed.position().phase, obs.at[k].first);
    resumed.run_all(dss::Stage::generate);
    expect_same_bits(whole, resumed);
    EXPECT_EQ(cap_z(whole, dss::kTopCap), cap_z(resumed, dss::kTopCap));
  }
}

TEST(Pluviation, OneAndTwoThreadsGiveTheSameBits) {
  const dss::CaseSpec spec = tiny_case();
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const Specimen one = pluviate(spec);
  omp_set_num_threads(2);
  const Specimen two = pluviate(spec);
  omp_set_num_threads(before);
  expect_same_bits(*one.run, *two.run);
}

TEST(Pluviation, HertzianImpactsShortenTheStep) {
  dss::CaseSpec spec = results::read_case(kReliability + "tiny_hertz_rolling_case.toml");
  spec.generation.method = dss::GenerationMethod::pluviation;
  const std::vector<dss::StageTimeStep> steps = dss::stage_time_steps(spec);
  ASSERT_EQ(std::string(steps[0].section), "generation");
  ASSERT_EQ(std::string(steps[1].section), "consolidation");
  // The impact at sqrt(2 g (H + h)) presses harder than pi d^2 sigma_zz: stiffer contacts.
  EXPECT_GT(dss::pluviation_stage_spec(spec).consolidation.sigma_zz_Pa,
            spec.consolidation.sigma_zz_Pa);
  EXPECT_LT(steps[0].assembly.dt_s, steps[1].assembly.dt_s);
  EXPECT_LT(steps[0].refusal.dt_s, steps[1].refusal.dt_s);
  // The linear law's stiffness has no overlap in it: consolidation's bounds.
  const dss::CaseSpec linear = tiny_case();
  const std::vector<dss::StageTimeStep> l = dss::stage_time_steps(linear);
  EXPECT_EQ(l[0].assembly.dt_s, l[1].assembly.dt_s);
  EXPECT_EQ(l[0].refusal.dt_s, l[1].refusal.dt_s);
}

TEST(Pluviation, AppendedBallsKeepTheOtherPairsShearHistory) {
  // Two balls pressed together and sheared: their contact holds a shear force. A ball appended
  // far away (as a batch is) must leave that history as it was, and the appended ball none.
  dem::Material m;
  m.density_kg_m3 = 2670.0;
  m.friction = 0.5;
  dem::Particles p;
  p.add(1, {0.0, 0.0, 0.0}, 1e-3, 2670.0, 0, {0.0, 0.0, 0.0});
  p.add(2, {1.999e-3, 0.0, 0.0}, 1e-3, 2670.0, 0, {0.0, 0.05, 0.0});
  dem::SimulationSettings settings;
  settings.dt_s = 1e-7;
  dem::Simulation sim(p, dem::MaterialTable({m}, {}), {}, settings);
  for (int k = 0; k < 20; ++k) sim.step();
  auto shear = [](const dem::Simulation& x) {
    dem::Vec3 f{};
    int n = 0;
    dem::for_each_ball_contact(x, [&](const dem::BallContactView& c) {
      f = dem::elastic_shear_force(c);
      ++n;
    });
    EXPECT_EQ(n, 1) << "one contact";
    return f;
  };
  ASSERT_GT(dem::norm(shear(sim)), 0.0);
  dem::Simulation alone = sim;  // the same without the appended ball
  sim.particles().add(3, {0.0, 0.0, 0.02}, 1e-3, 2670.0, 0);
  sim.neighbors().invalidate();
  sim.step();  // rebuilds the list for three balls
  alone.step();
  const dem::Vec3 with = shear(sim), without = shear(alone);
  EXPECT_GT(dem::norm(with), 0.0);
  EXPECT_EQ(with.x, without.x);
  EXPECT_EQ(with.y, without.y);
  EXPECT_EQ(with.z, without.z);
}

TEST(Pluviation, RingStackShearsAPluviatedSpecimen) {
  dss::CaseSpec spec = tiny_case();
  spec.specimen.lateral = dss::LateralBoundary::rings;
  spec.shear.gamma_max = 0.002;
  const Specimen s = pluviate(spec, dss::Stage::shear);
  const auto* stack =
      std::get_if<dem::RingStackWall>(&s.run->simulation().walls()[dss::kLateral].shape);
  ASSERT_NE(stack, nullptr);
  EXPECT_NEAR(stack->shear, 0.002, 2e-4);
  EXPECT_TRUE(s.run->position().finished);
  EXPECT_GT(s.run->consolidation_result().e_c, 0.3);
  EXPECT_LT(s.run->consolidation_result().e_c, 1.0);
}

}  // namespace
