// SceneConfig: a generic engine scene (`dssdem scene`), read from TOML (docs/CASE-FILES.md,
// "Scene").
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dem/material.hpp"
#include "dem/walls.hpp"
#include "io/ball_csv.hpp"

namespace io {

struct SceneConfig {
  std::string file;            // the scene file, for messages
  std::optional<double> dt_s;  // absent: a quarter of the critical time step
  std::string dt_where;        // "file:line: [scene] dt_s", for the time step's refusal
  std::int64_t steps = 0;
  std::int64_t output_every = 0;  // 0: only the final state
  dem::Vec3 gravity_m_s2;
  std::optional<double> skin_m;
  dem::Material material;
  dem::Damping damping;
  dem::LawDetails law;
  std::string particles_file;  // resolved against the scene's folder
  std::vector<dem::Wall> walls;
};

// Reads and checks a scene file (throws InputError); the ball file is checked by read_ball_csv.
SceneConfig read_scene(const std::string& path);
// The same for a scene's text already read (`path` stands for the file: messages, the ball file).
SceneConfig read_scene_text(const std::string& text, const std::string& path);

// Reads the [material] damping keys shared with DSS cases: damping = "viscous" | "local" |
// "none", damping_ratio, shear_damping_ratio.
class TableReader;
dem::Damping read_damping(TableReader& t);

// The names of the law details (docs/PHYSICS.md, "Law details") in scene files' [material] and
// cases' [contact], the default first: one table for both readers.
const std::vector<std::pair<std::string, dem::CoulombNormal>>& coulomb_normal_names();
const std::vector<std::pair<std::string, dem::ShearRotation>>& shear_rotation_names();

}  // namespace io
