// The reference paper's tables ("Discrete element modeling of direct simple shear response of
// granular soils and model validation using laboratory element tests"), for the report's case
// table: Table 1 (the lab tests at the end of consolidation) and Table 2 (the PFC3D simulations).
#pragma once

#include <array>
#include <string_view>

namespace report {

// Table 1: a drained monotonic DSS test on air-pluviated 2 mm glass beads.
struct PaperLabTest {
  std::string_view id;
  double e_c;             // void ratio at the end of consolidation
  double sigma_zz_c_kPa;  // sigma'_zzc
};

inline constexpr std::array<PaperLabTest, 4> kPaperTable1 = {{
    {"GLS-2mm-100-D-M", 0.6, 100.7},
    {"GLS-2mm-100-D-M-R", 0.606, 100.6},
    {"GLS-2mm-150-D-M", 0.598, 151.0},
    {"GLS-2mm-200-D-M", 0.593, 200.4},
}};

// Table 2: one PFC3D simulation; K is the ball property (kn = ks = K), F the ball-ball friction.
struct PaperSimulation {
  std::string_view id;
  double stiffness_kN_per_m;  // K
  double friction;            // F
  double sigma_zz_c_kPa;      // sigma'_zzc reached
  double e_c;                 // void ratio at the end of consolidation (measurement sphere)
  double k0;                  // sigma'_xxo / sigma'_zzc
};

inline constexpr std::array<PaperSimulation, 8> kPaperTable2 = {{
    {"K5e5-F0.2-100-D-M", 500, 0.2, 101.9, 0.614, 0.73},
    {"K5e5-F0.2-150-D-M", 500, 0.2, 149.3, 0.612, 0.70},
    {"K5e5-F0.2-200-D-M", 500, 0.2, 197.0, 0.610, 0.68},
    {"K5e4-F0.2-100-D-M", 50, 0.2, 100.4, 0.596, 0.68},
    {"K5e4-F0.2-150-D-M", 50, 0.2, 149.3, 0.576, 0.68},
    {"K5e4-F0.2-200-D-M", 50, 0.2, 199.0, 0.553, 0.74},
    {"K5e4-F0.25-100-D-M", 50, 0.25, 98.7, 0.601, 0.69},
    {"K5e4-F0.3-100-D-M", 50, 0.3, 100.3, 0.602, 0.67},
}};

inline const PaperSimulation* find_paper_simulation(std::string_view id) {
  for (const PaperSimulation& s : kPaperTable2) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

inline const PaperLabTest* find_paper_lab_test(std::string_view id) {
  for (const PaperLabTest& t : kPaperTable1) {
    if (t.id == id) return &t;
  }
  return nullptr;
}

}  // namespace report
