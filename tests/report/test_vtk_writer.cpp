// The VTK snapshot writer, checked from the C++ side: the XML header's counts, the appended-data
// layout (a UInt64 byte count before each array, offsets that point at them), the ids in tag
// order, and the .pvd series. check_vtk.py reads the same files with VTK's own reader.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "dem/contacts.hpp"
#include "io/vtk_writer.hpp"
#include "scratch.hpp"
#include "sim_fixture.hpp"

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = test_fixture::scratch_path("vtk_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

long long int_attribute(const std::string& xml, const std::string& name) {
  const std::regex re(name + "=\"(\\d+)\"");
  std::smatch m;
  if (!std::regex_search(xml, m, re)) return -1;
  return std::stoll(m[1]);
}

// The bytes of the appended block at `offset`, after checking its UInt64 length prefix.
std::string appended_block(const std::string& file, long long offset) {
  const std::size_t start = file.find("<AppendedData encoding=\"raw\">");
  const std::size_t underscore = file.find('_', start);
  std::uint64_t n = 0;
  std::memcpy(&n, file.data() + underscore + 1 + offset, sizeof n);
  return file.substr(underscore + 1 + offset + sizeof n, n);
}

long long array_offset(const std::string& xml, const std::string& array_name) {
  const std::regex re("Name=\"" + array_name + "\"[^>]*offset=\"(\\d+)\"");
  std::smatch m;
  if (!std::regex_search(xml, m, re)) return -1;
  return std::stoll(m[1]);
}

TEST(VtkWriter, BallsFileHoldsEveryBallInTagOrderWithConsistentAppendedLayout) {
  const dem::Simulation sim = test_fixture::make_packed_block();
  const fs::path dir = fresh_dir("balls");
  io::write_vtk_snapshot(sim, dir.string(), "s", {{"gamma_pct", 1.5}});
  const std::string file = slurp(dir / "s_balls.vtp");
  const std::size_t n = sim.particles().size();
  EXPECT_NE(file.find("header_type=\"UInt64\""), std::string::npos);
  EXPECT_EQ(int_attribute(file, "NumberOfPoints"), static_cast<long long>(n));
  EXPECT_EQ(int_attribute(file, "NumberOfVerts"), static_cast<long long>(n));

  // Ids in tag order: the fixture gave tag k the id 1000 + k, whatever the spatial sort did.
  const std::string ids = appended_block(file, array_offset(file, "id"));
  ASSERT_EQ(ids.size(), n * sizeof(std::int64_t));
  for (std::size_t k = 0; k < n; ++k) {
    std::int64_t id = 0;
    std::memcpy(&id, ids.data() + k * sizeof id, sizeof id);
    EXPECT_EQ(id, static_cast<std::int64_t>(1000 + k)) << "point " << k;
  }
  // The radius array: one double per ball, all 1 mm in the fixture.
  const std::string radius = appended_block(file, array_offset(file, "radius_m"));
  ASSERT_EQ(radius.size(), n * sizeof(double));
  double r0 = 0.0;
  std::memcpy(&r0, radius.data(), sizeof r0);
  EXPECT_DOUBLE_EQ(r0, 1.0e-3);

  // Appended bytes: field data (TIME, step, gamma_pct), 6 point arrays, the points, and four
  // cell blocks of connectivity + offsets (verts hold n each, the rest none), each behind an
  // 8-byte count; nothing else may sit between '_' and the closing tag.
  const std::size_t expected = 3 * (8 + 8) + (8 + 8 * n) + (8 + 8 * n) + 2 * (8 + 24 * n) +
                               2 * (8 + 4 * n) + (8 + 24 * n) + 2 * (8 + 8 * n) + 6 * 8;
  const std::size_t start = file.find('_', file.find("<AppendedData")) + 1;
  const std::size_t end = file.rfind("\n  </AppendedData>");
  EXPECT_EQ(end - start, expected);
}

TEST(VtkWriter, ContactsFileHasOneLinePerTouchingPairAndWallsTheirSurfaces) {
  const dem::Simulation sim = test_fixture::make_packed_block();
  std::size_t contacts = 0;
  dem::for_each_ball_contact(sim, [&](const dem::BallContactView&) { ++contacts; });
  ASSERT_GT(contacts, 0u) << "the fixture must have contacts for this test to mean anything";
  const fs::path dir = fresh_dir("contacts");
  io::write_vtk_snapshot(sim, dir.string(), "s");
  const std::string c = slurp(dir / "s_contacts.vtp");
  EXPECT_EQ(int_attribute(c, "NumberOfLines"), static_cast<long long>(contacts));
  EXPECT_EQ(int_attribute(c, "NumberOfPoints"), static_cast<long long>(sim.particles().size()));
  const std::string fn = appended_block(c, array_offset(c, "normal_force_N"));
  ASSERT_EQ(fn.size(), contacts * sizeof(double));
  double first = 0.0;
  std::memcpy(&first, fn.data(), sizeof first);
  EXPECT_GT(first, 0.0) << "a touching pair carries a compressive normal force";

  // Two caps as one quad each, the cylinder as 72 facets of 2 triangles.
  const std::string w = slurp(dir / "s_walls.vtp");
  EXPECT_EQ(int_attribute(w, "NumberOfPolys"), 2 + 144);
  EXPECT_EQ(int_attribute(w, "NumberOfPoints"), 2 * 4 + 144);
}

TEST(VtkWriter, ASlabHoldsItsBallsInTagOrderAndTheContactsBetweenThem) {
  // The fixture's balls sit in three rows at y = -1.98, 0, 1.98 mm: a 2 mm slab holds the middle.
  const dem::Simulation sim = test_fixture::make_packed_block();
  const dem::Particles& p = sim.particles();
  const io::SnapshotSlab slab = io::SnapshotSlab::of_thickness(2.0e-3);
  std::vector<std::int64_t> ids_in_slab;  // by tag
  std::vector<std::int32_t> coordination_by_tag(p.size(), 0);
  for (std::uint32_t tag = 0; tag < p.size(); ++tag) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.tag[i] == tag && slab.holds(p.position_m[i])) ids_in_slab.push_back(p.id[i]);
    }
  }
  std::size_t lines = 0;
  dem::for_each_ball_contact(sim, [&](const dem::BallContactView& c) {
    ++coordination_by_tag[p.tag[c.i]];
    ++coordination_by_tag[p.tag[c.j]];
    if (slab.holds(p.position_m[c.i]) && slab.holds(p.position_m[c.j])) ++lines;
  });
  ASSERT_EQ(ids_in_slab.size(), 12u) << "4 x 3 balls in the middle row";
  ASSERT_GT(lines, 0u);

  const fs::path dir = fresh_dir("slab");
  io::write_vtk_snapshot(sim, dir.string(), "s", {}, slab);
  const std::string balls = slurp(dir / "s_balls.vtp");
  EXPECT_EQ(int_attribute(balls, "NumberOfPoints"), 12);
  EXPECT_EQ(int_attribute(balls, "NumberOfVerts"), 12);
  const std::string ids = appended_block(balls, array_offset(balls, "id"));
  const std::string coordination = appended_block(balls, array_offset(balls, "coordination"));
  ASSERT_EQ(ids.size(), 12 * sizeof(std::int64_t));
  for (std::size_t k = 0; k < 12; ++k) {
    std::int64_t id = 0;
    std::int32_t z = 0;
    std::memcpy(&id, ids.data() + k * sizeof id, sizeof id);
    std::memcpy(&z, coordination.data() + k * sizeof z, sizeof z);
    EXPECT_EQ(id, ids_in_slab[k]) << "point " << k;
    // Counted over every contact, also those with balls outside the slab.
    EXPECT_EQ(z, coordination_by_tag[static_cast<std::size_t>(id - 1000)]) << "point " << k;
  }
  const std::string c = slurp(dir / "s_contacts.vtp");
  EXPECT_EQ(int_attribute(c, "NumberOfPoints"), 12);
  EXPECT_EQ(int_attribute(c, "NumberOfLines"), static_cast<long long>(lines));
  // The Lines block's connectivity (the first "connectivity" is the empty Verts block's).
  const std::size_t lines_xml = c.find("<Lines>");
  ASSERT_NE(lines_xml, std::string::npos);
  const std::string conn = appended_block(c, array_offset(c.substr(lines_xml), "connectivity"));
  ASSERT_EQ(conn.size(), 2 * lines * sizeof(std::int64_t));
  for (std::size_t k = 0; k < 2 * lines; ++k) {
    std::int64_t point = -1;
    std::memcpy(&point, conn.data() + k * sizeof point, sizeof point);
    EXPECT_TRUE(point >= 0 && point < 12) << "line end " << k << " is point " << point;
  }
  // Thickness 0: the whole specimen.
  EXPECT_TRUE(io::SnapshotSlab::of_thickness(0.0).whole());
}

TEST(VtkWriter, PvdSeriesListsEveryPartAndIsRewrittenWhole) {
  const fs::path dir = fresh_dir("pvd");
  io::PvdSeries series((dir / "dss.pvd").string());
  series.add_snapshot(0.5, "gamma_0.00pct");
  series.write();
  const std::string one = slurp(dir / "dss.pvd");
  series.add_snapshot(1.0, "gamma_4.00pct");
  series.write();
  const std::string two = slurp(dir / "dss.pvd");
  auto count = [](const std::string& s, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count(one, "<DataSet"), 3u);
  EXPECT_EQ(count(two, "<DataSet"), 6u);
  EXPECT_NE(two.find("timestep=\"1\" group=\"\" part=\"2\" file=\"gamma_4.00pct_walls.vtp\""),
            std::string::npos);
  EXPECT_EQ(count(two, "</VTKFile>"), 1u)
      << "the second write replaces the file, it does not append";
  EXPECT_FALSE(fs::exists(dir / "dss.pvd.tmp"));
}

TEST(VtkWriter, PvdSeriesReadsBackWhatItWroteSoAResumedRunExtendsIt) {
  const fs::path dir = fresh_dir("pvd_resume");
  const std::string path = (dir / "dss.pvd").string();
  io::PvdSeries first(path);
  EXPECT_EQ(first.load_existing(), 0u) << "no file yet";
  first.add_snapshot(0.125, "gamma_0.00pct");
  first.add(0.25, "odd & \"quoted\".vtp", 7);
  first.write();
  io::PvdSeries resumed(path);
  EXPECT_EQ(resumed.load_existing(), 4u);
  resumed.add_snapshot(0.5, "gamma_4.00pct");
  resumed.write();
  const std::string text = slurp(dir / "dss.pvd");
  EXPECT_NE(text.find("timestep=\"0.125\" group=\"\" part=\"0\" file=\"gamma_0.00pct_balls.vtp\""),
            std::string::npos);
  EXPECT_NE(text.find("part=\"7\" file=\"odd &amp; &quot;quoted&quot;.vtp\""), std::string::npos)
      << text;
  EXPECT_NE(text.find("timestep=\"0.5\" group=\"\" part=\"2\" file=\"gamma_4.00pct_walls.vtp\""),
            std::string::npos);
  EXPECT_EQ(resumed.size(), 7u);
}

TEST(VtkWriter, MissingFolderIsAnErrorNamingTheFile) {
  const dem::Simulation sim = test_fixture::make_packed_block(2, 2, 2, 2);
  const std::string dir = test_fixture::scratch_path("no_such_folder_vtk").string();
  fs::remove_all(dir);
  try {
    io::write_vtk_snapshot(sim, dir, "s");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("s_balls.vtp"), std::string::npos) << e.what();
  }
}

}  // namespace
