// Force-chain statistics behind the report's Fig. 9 and rose figures: the central cross-section
// slab, the orientation of contacts in the x-z plane, the rose (polar histogram) of strong
// contacts and their principal direction.
#pragma once

#include <cstddef>
#include <vector>

#include "results/force_chains.hpp"

namespace report {

// Mean distance between the two centres of a contact, m (about one ball diameter); 0 if none.
double mean_branch_length_m(const std::vector<results::ForceChainContact>& contacts);

// Mean y of the contact points, m: the slab's mid-plane (the specimen centre, y = 0 in dssdem's
// frame, but taken from the data so that any frame works).
double mean_contact_y_m(const std::vector<results::ForceChainContact>& contacts);

// Indices of the contacts whose contact point lies within half_thickness_m of the plane y = y_mid:
// the central x-z cross-section of the paper's Fig. 9.
std::vector<std::size_t> slab_contacts(const std::vector<results::ForceChainContact>& contacts,
                                       double y_mid_m, double half_thickness_m);

// Orientation of the branch vector (second - first) projected on the x-z plane, in degrees from
// +x toward +z, folded to [0, 180): a contact has no sense, so 10 and 190 degrees are one
// direction. Vertical is 90.
double xz_orientation_deg(const results::ForceChainContact& c);

// Rose of the strong contacts (fn above the mean fn of all contacts: dss::StrongFabric, which the
// DSS run's fabric_angle_deg takes from the contacts inside its measurement sphere).
struct Rose {
  double bin_deg = 10.0;
  std::vector<double> percent;  // share of strong contacts per bin over [0, 180), %; sums to 100
  std::size_t strong_count = 0;
  double mean_fn_N = 0.0;
  // Major direction of the strong contacts' x-z fabric tensor F = <m m^T> (m the unit projected
  // branch vector), degrees from +x toward +z in [0, 180): 90 is vertical chains (90 plus
  // dss::principal_angle_rad in degrees).
  double principal_deg = 90.0;
  double anisotropy = 0.0;  // (F1 - F2) / (F1 + F2), 0 isotropic, 1 all along one line
};

// bin_deg must divide 180.
Rose strong_contact_rose(const std::vector<results::ForceChainContact>& contacts,
                         double bin_deg = 10.0);

}  // namespace report
