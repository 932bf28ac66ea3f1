// The checkpoint file: every field round-trips (re-encoding a decoded checkpoint gives the same
// bytes, and the restored engine steps on to the same bits as the original); a damaged,
// truncated or foreign file is refused with its reason; only the newest two are kept.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "dem/simulation.hpp"
#include "io/binary_io.hpp"
#include "io/input_error.hpp"
#include "results/checkpoint.hpp"

namespace {

namespace fs = std::filesystem;

// A column of balls settling on a plane inside a cylinder, stepped until contacts have shear
// history and the neighbour list has been rebuilt.
std::unique_ptr<dem::Simulation> settled_column() {
  dem::Particles p;
  for (int k = 0; k < 40; ++k) {
    p.add(100 + k, {0.0005 * (k % 3), 0.0004 * (k % 2), 0.0021 * k}, 0.001, 2670.0, 0,
          {0.01 * (k % 5), 0.0, 0.0});
  }
  dem::Material m;
  m.friction = 0.3;
  // LAMMPS's law details, so that the round trip shows they are kept (the defaults are PFC's).
  dem::MaterialTable mt({m}, dem::Damping{0.3, 0.1, 0.0},
                        {dem::CoulombNormal::total, dem::ShearRotation::project});
  dem::Wall floor;
  floor.name = "floor";
  floor.shape = dem::PlaneWall{{0.0, 0.0, -0.0011}, {0.0, 0.0, 1.0}, {}};
  floor.friction = 0.5;
  dem::Wall tube;
  tube.name = "tube";
  dem::CylinderWall c;
  c.radius_m = 0.003;
  c.spin_rate_rad_s = 0.5;
  tube.shape = c;
  dem::SimulationSettings s;
  s.dt_s = 2e-7;
  s.gravity_m_s2 = {0.0, 0.0, -9.81};
  auto sim = std::make_unique<dem::Simulation>(std::move(p), std::move(mt),
                                               std::vector<dem::Wall>{floor, tube}, s);
  sim->run(20000);
  return sim;
}

dss::RunState some_run_state() {
  dss::RunState st;
  st.position.stage = dss::Stage::consolidate;
  st.position.phase = 2;
  st.position.phase_steps = 1234;
  st.position.unbalanced_ratio = 0.0123;
  st.consolidation.e_c = 0.61;
  st.consolidation.sigma1_angle_rad = 0.05;
  st.consolidation.fabric_angle_rad = -0.07;
  st.height_ref_m = 0.0193;
  st.servo_outside = 7;
  for (int k = 0; k < 3; ++k) {
    dss::Sample x;
    x.stage = dss::Stage::generate;
    x.step = 100 * k;
    x.sigma_zz_Pa = 1e3 * k;
    x.kinetic_energy_J = 1e-9 * k;
    x.sigma1_angle_rad = 0.1 * k;
    x.fabric_angle_rad = -0.2 * k;
    st.samples.push_back(x);
  }
  return st;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(testing::TempDir()) / "checkpoint_format" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(CheckpointFormat, RoundTripsEveryField) {
  auto sim = settled_column();
  ASSERT_GT(sim->neighbors().rebuild_count(), 1u);
  dss::CaseSpec spec;
  spec.id = "round-trip";
  spec.shear.gamma_max = 0.0345;
  spec.output.snapshot_gamma = {0.0, 0.01, 0.04};
  spec.scale = 0.5;
  spec.contact.coulomb_normal = dem::CoulombNormal::total;
  const dss::RunState run = some_run_state();
  results::ResultsState results{12345, 2, 67.5, 3};
  const std::vector<char> bytes = results::encode_checkpoint(spec, run, *sim, results);

  const fs::path dir = fresh_dir("round_trip");
  results::write_checkpoint(dir.string(), sim->step_count(), bytes);
  std::string path;
  std::vector<std::string> skipped;
  results::Checkpoint back = results::read_newest_checkpoint(dir.string(), path, skipped);
  EXPECT_TRUE(skipped.empty());
  EXPECT_EQ(fs::path(path).filename(), "step-000000020000.ckpt");
  EXPECT_EQ(back.spec.id, "round-trip");
  EXPECT_EQ(back.spec.scale, 0.5);
  EXPECT_EQ(back.run.samples.size(), 3u);
  EXPECT_EQ(back.run.samples[2].sigma1_angle_rad, 0.2);
  EXPECT_EQ(back.run.samples[2].fabric_angle_rad, -0.4);
  EXPECT_EQ(back.run.consolidation.fabric_angle_rad, -0.07);
  EXPECT_EQ(back.run.position.phase_steps, 1234);
  EXPECT_EQ(back.results.history_bytes, 12345u);
  EXPECT_EQ(back.results.sessions, 3u);
  EXPECT_EQ(back.spec.contact.coulomb_normal, dem::CoulombNormal::total);
  EXPECT_EQ(back.spec.contact.shear_rotation, dem::ShearRotation::keep_length);
  EXPECT_EQ(back.sim->materials().law_details().coulomb_normal, dem::CoulombNormal::total);
  EXPECT_EQ(back.sim->materials().law_details().shear_rotation, dem::ShearRotation::project);
  // Every field: what was decoded encodes to the very same bytes.
  EXPECT_EQ(results::encode_checkpoint(back.spec, back.run, *back.sim, back.results), bytes);

  // The restored engine goes on exactly as the original.
  sim->run(5000);
  back.sim->run(5000);
  const dem::Particles &a = sim->particles(), &b = back.sim->particles();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.position_m.data(), b.position_m.data(), a.size() * sizeof(dem::Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.spin_rad_s.data(), b.spin_rad_s.data(), a.size() * sizeof(dem::Vec3)), 0);
  EXPECT_EQ(sim->neighbors().rebuild_count(), back.sim->neighbors().rebuild_count());
  EXPECT_EQ(sim->walls()[0].load.force_N.z, back.sim->walls()[0].load.force_N.z);
}

// The reason read_checkpoint_payload gives for a file, "" if it reads.
std::string refusal(const fs::path& file) {
  try {
    results::read_checkpoint_payload(file.string());
  } catch (const io::CorruptData& e) {
    return e.what();
  }
  return "";
}

TEST(CheckpointFormat, RefusesDamagedTruncatedAndForeignFiles) {
  auto sim = settled_column();
  const std::vector<char> bytes =
      results::encode_checkpoint(dss::CaseSpec{}, some_run_state(), *sim, {});
  const fs::path dir = fresh_dir("refusals");
  const fs::path good = results::write_checkpoint(dir.string(), 10, bytes);
  EXPECT_EQ(refusal(good), "");
  const std::string original = [&] {
    std::ifstream in(good, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  auto write = [&](const std::string& name, const std::string& content) {
    const fs::path p = dir / name;
    std::ofstream(p, std::ios::binary) << content;
    return p;
  };
  std::string flipped = original;
  flipped[flipped.size() - 100] ^= 0x01;
  EXPECT_EQ(refusal(write("flipped", flipped)), "checksum mismatch (damaged)");
  EXPECT_NE(refusal(write("cut", original.substr(0, original.size() - 1))).find("truncated"),
            std::string::npos);
  EXPECT_EQ(refusal(write("short", original.substr(0, 10))), "shorter than its header");
  EXPECT_EQ(refusal(write("foreign", std::string(64, 'x'))), "not a dssdem checkpoint");
  std::string other_version = original;
  other_version[8] = static_cast<char>(results::kCheckpointFormat + 1);
  EXPECT_NE(refusal(write("version", other_version)).find("this dssdem reads format"),
            std::string::npos);
  // A payload that passes its checksum but is cut short still fails to decode, not crash.
  std::vector<char> half(bytes.begin(), bytes.begin() + bytes.size() / 2);
  EXPECT_THROW(results::decode_checkpoint(half), io::CorruptData);
}

TEST(CheckpointFormat, KeepsTheNewestTwoAndFallsBack) {
  auto sim = settled_column();
  const std::vector<char> bytes =
      results::encode_checkpoint(dss::CaseSpec{}, some_run_state(), *sim, {});
  const fs::path dir = fresh_dir("keep");
  for (int step : {5, 30, 20, 40}) results::write_checkpoint(dir.string(), step, bytes);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir / "checkpoint"))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"step-000000000030.ckpt", "step-000000000040.ckpt"}));
  // The newest damaged: the one before is taken, and the damaged one is named.
  std::ofstream(dir / "checkpoint" / "step-000000000040.ckpt", std::ios::binary) << "garbage";
  std::string path;
  std::vector<std::string> skipped;
  results::read_newest_checkpoint(dir.string(), path, skipped);
  EXPECT_EQ(fs::path(path).filename(), "step-000000000030.ckpt");
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_NE(skipped[0].find("step-000000000040.ckpt: shorter than its header"), std::string::npos);
  // None valid: bad input, naming the folder.
  std::ofstream(dir / "checkpoint" / "step-000000000030.ckpt", std::ios::binary) << "garbage";
  skipped.clear();
  EXPECT_THROW(results::read_newest_checkpoint(dir.string(), path, skipped), io::InputError);
}

}  // namespace
