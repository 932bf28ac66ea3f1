// Writes one VTK snapshot of the packed-block scene and, beside it, expected.json: what the C++
// side knows of the same state (every ball, every contact, the walls), so that check_vtk.py can
// read the .vtp files with VTK's own reader and compare.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "dem/contacts.hpp"
#include "io/vtk_writer.hpp"
#include "sim_fixture.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    fmt::print(stderr, "usage: vtk_fixture_writer DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  std::filesystem::create_directories(dir);
  const dem::Simulation sim = test_fixture::make_packed_block(5, 4, 3, 30);
  io::write_vtk_snapshot(sim, dir, "snap", {{"gamma_pct", 4.0}});
  io::PvdSeries series(dir + "/series.pvd");
  series.add_snapshot(sim.time_s(), "snap");
  series.write();

  const dem::Particles& p = sim.particles();
  nlohmann::json expected;
  expected["time_s"] = sim.time_s();
  expected["step"] = sim.step_count();
  expected["gamma_pct"] = 4.0;
  nlohmann::json balls = nlohmann::json::array();
  std::vector<int> coordination(p.size(), 0), wall_contacts(p.size(), 0);
  nlohmann::json contacts = nlohmann::json::array();
  dem::for_each_ball_contact(sim, [&](const dem::BallContactView& c) {
    ++coordination[c.i];
    ++coordination[c.j];
    const double fn = c.normal_stiffness_N_per_m * c.overlap_m;
    const dem::Vec3 fs = c.force_on_i_N + c.normal * fn;
    contacts.push_back(
        {{"id1", p.id[c.i]}, {"id2", p.id[c.j]}, {"fn", fn}, {"fs", {fs.x, fs.y, fs.z}}});
  });
  dem::for_each_wall_contact(sim, [&](const dem::WallContactView& c) { ++wall_contacts[c.ball]; });
  for (std::size_t i = 0; i < p.size(); ++i) {
    const dem::Vec3 &x = p.position_m[i], &v = p.velocity_m_s[i], &f = p.force_N[i];
    balls.push_back({{"id", p.id[i]},
                     {"x", {x.x, x.y, x.z}},
                     {"r", p.radius_m[i]},
                     {"v", {v.x, v.y, v.z}},
                     {"f", {f.x, f.y, f.z}},
                     {"coordination", coordination[i]},
                     {"wall_contacts", wall_contacts[i]}});
  }
  expected["balls"] = balls;
  expected["contacts"] = contacts;
  nlohmann::json walls = nlohmann::json::array();
  for (const dem::Wall& w : sim.walls()) {
    nlohmann::json j = {{"name", w.name},
                        {"force", {w.load.force_N.x, w.load.force_N.y, w.load.force_N.z}}};
    if (const auto* pl = std::get_if<dem::PlaneWall>(&w.shape)) {
      j["type"] = "plane";
      j["point"] = {pl->point_m.x, pl->point_m.y, pl->point_m.z};
      j["normal"] = {pl->normal.x, pl->normal.y, pl->normal.z};
    } else {
      const auto& cy = std::get<dem::CylinderWall>(w.shape);
      j["type"] = "cylinder";
      j["center"] = {cy.center_m.x, cy.center_m.y, cy.center_m.z};
      j["axis"] = {cy.axis.x, cy.axis.y, cy.axis.z};
      j["radius"] = cy.radius_m;
    }
    walls.push_back(j);
  }
  expected["walls"] = walls;
  std::ofstream(dir + "/expected.json") << expected.dump(1) << "\n";
  return 0;
}
