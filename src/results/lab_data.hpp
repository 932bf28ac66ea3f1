// Laboratory DSS test data (docs/LAB-DATA.md): a CSV file whose leading '#' lines carry the test's
// identity and consolidation state as `# key = value`, then the column header
// gamma_pct,tau_xz_kPa,sigma_zz_kPa,eps_v_pct and one row per reading (possibly none).
#pragma once

#include <string>
#include <vector>

namespace results {

// One reading of a drained DSS test. sigma_zz_kPa and eps_v_pct are NaN where the file leaves
// them empty (not measured). Signs as everywhere in dssdem: compression and contraction positive.
struct LabPoint {
  double gamma_pct;     // shear strain gamma_xz, %
  double tau_xz_kPa;    // shear stress on the horizontal plane, kPa
  double sigma_zz_kPa;  // vertical effective stress, kPa
  double eps_v_pct;     // volumetric strain, %, contraction positive
};

struct LabTest {
  std::string file;             // where it was read from, for messages
  std::string test_id;          // e.g. GLS-2mm-100-D-M
  double e_c = 0.0;             // void ratio at the end of consolidation
  double sigma_zz_c_kPa = 0.0;  // vertical effective consolidation stress sigma'_zzc, kPa
  std::string material;         // optional free text
  std::string source;           // optional: where the numbers come from
  std::vector<LabPoint> points;

  // tau_xz / sigma'_zz of a point: its own sigma_zz where measured, else sigma'_zzc.
  double stress_ratio(const LabPoint& p) const;
};

// Reads and checks a lab file; every defect throws io::InputError naming the file, the line, the
// key or column and what was expected.
LabTest read_lab_test(const std::string& path);

// The keys a lab file's header may hold, required ones first.
const std::vector<std::string>& lab_header_keys();

}  // namespace results
