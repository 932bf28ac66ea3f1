// Force chains: every ball-ball contact of a Simulation as one CSV row, the data that
// `dssdem report` draws as the paper's Fig. 9 (a cross-section slab) and as a rose of
// strong-contact orientations.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dem/simulation.hpp"
#include "io/snapshot_slab.hpp"

namespace results {

// The header of a force-chain file; one row per touching ball pair follows.
// x1..z1: centre of the pair's owner ball, x2..z2: its partner, cx..cz: the contact point (m);
// fn_N: normal spring force (>= 0, compression); fs_N: magnitude of the elastic shear force.
inline constexpr const char* kForceChainHeader =
    "x1_m,y1_m,z1_m,x2_m,y2_m,z2_m,cx_m,cy_m,cz_m,fn_N,fs_N";

// Writes the file at `path` (its folder must exist); the contacts are those of the last force
// pass (dem::for_each_ball_contact), with a slab only those between two balls in it. Throws
// std::runtime_error when the file cannot be written.
void write_force_chains(const dem::Simulation& sim, const std::string& path,
                        const io::SnapshotSlab& slab = {});

// One row of a force-chain file.
struct ForceChainContact {
  dem::Vec3 first_m, second_m;  // the two ball centres
  dem::Vec3 point_m;            // contact point
  double fn_N = 0.0;            // normal force, >= 0
  double fs_N = 0.0;            // shear force magnitude, >= 0
};

// Reads a force-chain file; a wrong header, field count or number throws io::InputError naming
// the file, line and column.
std::vector<ForceChainContact> read_force_chains(const std::string& path);

// The name `run` gives the file at shear strain gamma_pct: "contacts_gamma_4.00pct.csv".
std::string force_chain_file_name(double gamma_pct);
// The strain in such a name ("contacts_gamma_4.00pct.csv" -> 4.0); nullopt for other names.
std::optional<double> force_chain_gamma_pct(const std::string& file_name);

}  // namespace results
