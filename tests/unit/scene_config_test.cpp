// io::read_scene: the generic scene file (docs/CASE-FILES.md), its documented defaults, the
// stiffness conventions and its error messages.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <variant>

#include "dem/material.hpp"
#include "io/input_error.hpp"
#include "io/scene_config.hpp"
#include "scratch_files.hpp"

namespace {

class SceneConfig : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    test_files::write_text(path(), text);
    return path();
  }
  std::string error_reading(const std::string& text) {
    try {
      io::read_scene(write(text));
    } catch (const io::InputError& e) {
      return e.what();
    }
    return "";
  }
  void expect_parts(const std::string& message, std::initializer_list<std::string> parts) {
    ASSERT_FALSE(message.empty()) << "no InputError was thrown";
    for (const std::string& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos)
          << "\"" << part << "\" missing in: " << message;
    }
  }
  std::string path() const { return dir_ / "scene.toml"; }

  test_files::ScratchDir dir_{"dssdem-scene-config"};
};

const char* kMinimal = "[scene]\nsteps = 10\n[particles]\nfile = \"balls.csv\"\n";

TEST_F(SceneConfig, DefaultsOfAMinimalScene) {
  const io::SceneConfig cfg = io::read_scene(write(kMinimal));
  EXPECT_EQ(cfg.file, path());
  EXPECT_FALSE(cfg.dt_s.has_value()) << "absent dt_s means: derived from the critical step";
  EXPECT_EQ(cfg.steps, 10);
  EXPECT_EQ(cfg.output_every, 0) << "0: only the final state";
  EXPECT_EQ(cfg.gravity_m_s2.x, 0.0);
  EXPECT_EQ(cfg.gravity_m_s2.y, 0.0);
  EXPECT_EQ(cfg.gravity_m_s2.z, 0.0);
  EXPECT_FALSE(cfg.skin_m.has_value());
  // docs/CASE-FILES.md: density from specific gravity 2.67, K = 5e5 N/m (ball property, kn = ks =
  // K), viscous damping 0.7 for normal and shear unless shear_damping_ratio is given.
  EXPECT_EQ(cfg.material.density_kg_m3, 2670.0);
  EXPECT_EQ(cfg.material.normal_stiffness_N_per_m, 5.0e5);
  EXPECT_EQ(cfg.material.shear_stiffness_N_per_m, 5.0e5);
  EXPECT_EQ(cfg.material.friction, dem::Material{}.friction) << "the engine's own default";
  EXPECT_EQ(cfg.damping.normal_ratio, 0.7);
  EXPECT_EQ(cfg.damping.shear_ratio, 0.7);
  EXPECT_EQ(cfg.damping.local_alpha, 0.0);
  EXPECT_TRUE(cfg.walls.empty()) << "walls are optional";
  // A relative ball file is read from the scene file's folder.
  EXPECT_EQ(std::filesystem::path(cfg.particles_file), std::filesystem::path(dir_ / "balls.csv"));
}

TEST_F(SceneConfig, ReadsEveryKey) {
  const io::SceneConfig cfg =
      io::read_scene(write("[scene]\n"
                           "dt_s = 2.0e-7\n"
                           "steps = 100\n"
                           "output_every = 25\n"
                           "gravity_m_s2 = [0.0, 0.0, -9.81]\n"
                           "skin_m = 1.0e-4\n"
                           "[material]\n"
                           "density_kg_m3 = 1000.0\n"
                           "stiffness_N_per_m = 2.0e5\n"
                           "shear_stiffness_N_per_m = 1.0e5\n"
                           "friction = 0.25\n"
                           "damping = \"viscous\"\n"
                           "damping_ratio = 0.5\n"
                           "shear_damping_ratio = 0.2\n"
                           "[particles]\n"
                           "file = \"/data/balls.csv\"\n"
                           "[[walls]]\n"
                           "type = \"plane\"\n"
                           "name = \"cap\"\n"
                           "point_m = [0.0, 0.0, -0.01]\n"
                           "normal = [0.0, 0.0, 2.0]\n"
                           "velocity_m_s = [0.001, 0.0, 0.0]\n"
                           "stiffness_N_per_m = 3.0e5\n"
                           "friction = 10.0\n"
                           "[[walls]]\n"
                           "type = \"cylinder\"\n"
                           "center_m = [0.0, 0.0, 0.001]\n"
                           "axis = [0.0, 0.0, 1.0]\n"
                           "radius_m = 0.035\n"
                           "spin_rate_rad_s = 2.5\n"
                           "half_length_m = 0.01\n"));
  EXPECT_EQ(*cfg.dt_s, 2.0e-7);
  EXPECT_EQ(cfg.output_every, 25);
  EXPECT_EQ(cfg.gravity_m_s2.z, -9.81);
  EXPECT_EQ(*cfg.skin_m, 1.0e-4);
  EXPECT_EQ(cfg.material.density_kg_m3, 1000.0);
  EXPECT_EQ(cfg.material.normal_stiffness_N_per_m, 2.0e5);
  EXPECT_EQ(cfg.material.shear_stiffness_N_per_m, 1.0e5);
  EXPECT_EQ(cfg.material.friction, 0.25);
  EXPECT_EQ(cfg.damping.normal_ratio, 0.5);
  EXPECT_EQ(cfg.damping.shear_ratio, 0.2);
  EXPECT_EQ(cfg.particles_file, "/data/balls.csv") << "an absolute path is kept";
  ASSERT_EQ(cfg.walls.size(), 2u);
  const dem::Wall& cap = cfg.walls[0];
  EXPECT_EQ(cap.name, "cap");
  EXPECT_EQ(cap.normal_stiffness_N_per_m, 3.0e5);
  EXPECT_EQ(cap.shear_stiffness_N_per_m, 3.0e5) << "shear stiffness defaults to the normal one";
  EXPECT_EQ(cap.friction, 10.0);
  const auto* plane = std::get_if<dem::PlaneWall>(&cap.shape);
  ASSERT_NE(plane, nullptr);
  EXPECT_DOUBLE_EQ(plane->normal.z, 1.0) << "the normal is normalised";
  EXPECT_EQ(plane->point_m.z, -0.01);
  EXPECT_EQ(plane->velocity_m_s.x, 0.001);
  const dem::Wall& lateral = cfg.walls[1];
  EXPECT_EQ(lateral.name, "cylinder") << "a wall's name defaults to its type";
  EXPECT_EQ(lateral.normal_stiffness_N_per_m, 5.0e5);
  EXPECT_EQ(lateral.friction, 0.0);
  const auto* cyl = std::get_if<dem::CylinderWall>(&lateral.shape);
  ASSERT_NE(cyl, nullptr);
  EXPECT_EQ(cyl->radius_m, 0.035);
  EXPECT_EQ(cyl->spin_rate_rad_s, 2.5);
  EXPECT_EQ(cyl->half_length_m, 0.01);
  EXPECT_EQ(cyl->spin_axis.y, 1.0) << "the lateral wall rotates about y (docs/PHYSICS.md)";
  EXPECT_EQ(cyl->spin_point_m.z, 0.001) << "the spin point defaults to the centre";
}

TEST_F(SceneConfig, LocalDamping) {
  const io::SceneConfig cfg = io::read_scene(
      write("[scene]\nsteps = 1\n[material]\ndamping = \"local\"\ndamping_ratio = 0.7\n"
            "[particles]\nfile = \"b.csv\"\n"));
  EXPECT_EQ(cfg.damping.local_alpha, 0.7);
  EXPECT_EQ(cfg.damping.normal_ratio, 0.0);
  EXPECT_EQ(cfg.damping.shear_ratio, 0.0);
  const io::SceneConfig none = io::read_scene(
      write("[scene]\nsteps = 1\n[material]\ndamping = \"none\"\n[particles]\nfile = \"b.csv\"\n"));
  EXPECT_EQ(none.damping.local_alpha, 0.0);
  EXPECT_EQ(none.damping.normal_ratio, 0.0);
  EXPECT_EQ(none.damping.shear_ratio, 0.0);
}

// The law details (docs/PHYSICS.md, "Law details"): PFC's by default, LAMMPS's by name, and a
// name that is neither refused with the key and the choices.
TEST_F(SceneConfig, LawDetails) {
  const io::SceneConfig pfc = io::read_scene(write(kMinimal));
  EXPECT_EQ(pfc.law.coulomb_normal, dem::CoulombNormal::spring);
  EXPECT_EQ(pfc.law.shear_rotation, dem::ShearRotation::keep_length);
  const io::SceneConfig lammps =
      io::read_scene(write("[scene]\nsteps = 1\n[material]\ncoulomb_normal_force = \"total\"\n"
                           "shear_rotation = \"project\"\n[particles]\nfile = \"b.csv\"\n"));
  EXPECT_EQ(lammps.law.coulomb_normal, dem::CoulombNormal::total);
  EXPECT_EQ(lammps.law.shear_rotation, dem::ShearRotation::project);
  expect_parts(error_reading("[scene]\nsteps = 1\n[material]\ncoulomb_normal_force = \"dashpot\"\n"
                             "[particles]\nfile = \"b.csv\"\n"),
               {"coulomb_normal_force", "spring", "total"});
}

TEST_F(SceneConfig, ContactConventionDoublesTheStoredStiffness) {
  // "contact": the value is what a contact between two such bodies gets, K/2 = value, so the
  // stored ball (and wall) property is twice the value; shear follows unless given.
  const io::SceneConfig cfg = io::read_scene(
      write("[scene]\nsteps = 1\n"
            "[material]\nstiffness_convention = \"contact\"\nstiffness_N_per_m = 1.0e5\n"
            "[particles]\nfile = \"b.csv\"\n"
            "[[walls]]\ntype = \"plane\"\nstiffness_N_per_m = 4.0e5\n"));
  EXPECT_EQ(cfg.material.normal_stiffness_N_per_m, 2.0e5);
  EXPECT_EQ(cfg.material.shear_stiffness_N_per_m, 2.0e5);
  ASSERT_EQ(cfg.walls.size(), 1u);
  EXPECT_EQ(cfg.walls[0].normal_stiffness_N_per_m, 8.0e5);
  EXPECT_EQ(cfg.walls[0].shear_stiffness_N_per_m, 8.0e5);
  // A ball-ball contact then gets exactly the given value.
  const dem::MaterialTable mt({cfg.material}, cfg.damping);
  EXPECT_EQ(mt.pair(0, 0).kn, 1.0e5);
  EXPECT_EQ(mt.pair(0, 0).ks, 1.0e5);

  const io::SceneConfig ball =
      io::read_scene(write("[scene]\nsteps = 1\n[material]\nstiffness_N_per_m = "
                           "1.0e5\n[particles]\nfile = \"b.csv\"\n"));
  EXPECT_EQ(ball.material.normal_stiffness_N_per_m, 1.0e5) << "the default convention is \"ball\"";
}

TEST_F(SceneConfig, StepsIsRequired) {
  const std::string message =
      error_reading("[scene]\ndt_s = 1e-6\n[particles]\nfile = \"b.csv\"\n");
  // "[section] key" as in every other message.
  expect_parts(message, {path() + ":1:", "[scene] steps", "required"});
}

TEST_F(SceneConfig, ParticleFileIsRequired) {
  const std::string message = error_reading("[scene]\nsteps = 1\n[particles]\n");
  expect_parts(message, {path(), "[particles] file", "required"});
  // The line to point at is the [particles] header (line 3), where the key must be added.
  EXPECT_NE(message.find(path() + ":3:"), std::string::npos) << "no line number in: " << message;
}

TEST_F(SceneConfig, UnknownKeysAreRefusedWithASuggestion) {
  expect_parts(error_reading("[scene]\nsteps = 1\ndt = 1e-6\n[particles]\nfile = \"b.csv\"\n"),
               {path() + ":3:", "[scene]", "unknown key \"dt\"", "did you mean \"dt_s\"?"});
  expect_parts(error_reading("[scene]\nsteps = 1\n[particles]\nfile = \"b.csv\"\n[[walls]]\n"
                             "type = \"plane\"\nfriction = 0.1\nstifness_N_per_m = 1e5\n"),
               {path() + ":8:", "[walls[0]]", "unknown key \"stifness_N_per_m\"",
                "did you mean \"stiffness_N_per_m\"?"});
  expect_parts(error_reading("[scene]\nsteps = 1\n[particles]\nfile = \"b.csv\"\n[walls]\n"),
               {path(), "walls", "an array of tables"});
  expect_parts(error_reading("[scene]\nsteps = 1\n[particles]\nfile = \"b.csv\"\n[solver]\n"),
               {path(), "unknown key \"solver\""});
}

TEST_F(SceneConfig, PhysicallyImpossibleValuesAreRefused) {
  expect_parts(error_reading("[scene]\nsteps = 1\n[material]\nstiffness_N_per_m = -5e5\n"
                             "[particles]\nfile = \"b.csv\"\n"),
               {path() + ":4:", "[material] stiffness_N_per_m", "found -500000", "> 0"});
  expect_parts(error_reading("[scene]\nsteps = 1\n[material]\nfriction = -0.2\n"
                             "[particles]\nfile = \"b.csv\"\n"),
               {path() + ":4:", "[material] friction", ">= 0"});
  expect_parts(error_reading("[scene]\nsteps = 1\ndt_s = 0.0\n[particles]\nfile = \"b.csv\"\n"),
               {path() + ":3:", "[scene] dt_s", "> 0"});
  expect_parts(error_reading("[scene]\nsteps = -1\n[particles]\nfile = \"b.csv\"\n"),
               {path() + ":2:", "[scene] steps", "found -1"});
  expect_parts(error_reading("[scene]\nsteps = 1\n[material]\ndamping_ratio = 1.2\n"
                             "[particles]\nfile = \"b.csv\"\n"),
               {path() + ":4:", "[material] damping_ratio", "[0, 1]"});
  expect_parts(error_reading("[scene]\nsteps = 1\n[material]\ndamping = \"local\"\n"
                             "shear_damping_ratio = 0.3\n[particles]\nfile = \"b.csv\"\n"),
               {path() + ":5:", "shear_damping_ratio", "local"});
  expect_parts(error_reading("[scene]\nsteps = 1\n[particles]\nfile = \"b.csv\"\n[[walls]]\n"
                             "type = \"plane\"\nnormal = [0.0, 0.0, 0.0]\n"),
               {path() + ":7:", "normal", "zero vector"});
  expect_parts(error_reading("[scene]\nsteps = 1\n[particles]\nfile = \"b.csv\"\n[[walls]]\n"
                             "type = \"cylinder\"\nradius_m = 0.0\n"),
               {path() + ":7:", "radius_m", "> 0"});
  expect_parts(error_reading("[scene]\nsteps = 1\n[particles]\nfile = \"b.csv\"\n[[walls]]\n"
                             "type = \"sphere\"\n"),
               {path() + ":6:", "type", "\"plane\"", "\"cylinder\""});
}

TEST_F(SceneConfig, SyntaxErrorNamesTheLine) {
  expect_parts(error_reading("[scene]\nsteps = 1\n[particles\nfile = \"b.csv\"\n"),
               {path() + ":3:", "TOML syntax error"});
}

}  // namespace
