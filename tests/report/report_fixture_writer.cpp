// Writes synthetic results folders for the report page check (check_report_page.py):
// DIR/run100 and DIR/run200 (two stress levels, overlaid as in the paper's Fig. 5) and
// DIR/lab_synthetic.csv, a made-up lab file with rows.
#include <fmt/format.h>

#include <cmath>
#include <fstream>

#include "run_fixture.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    fmt::print(stderr, "usage: report_fixture_writer DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  test_fixture::SyntheticRun a;
  test_fixture::write_synthetic_run(dir + "/run100", a);
  test_fixture::SyntheticRun b;
  b.case_id = "K5e5-F0.2-200-D-M";
  b.sigma_zz_kPa = 200.0;
  test_fixture::write_synthetic_run(dir + "/run200", b);
  std::ofstream lab(dir + "/lab_synthetic.csv");
  lab << "# test_id = SYNTHETIC-LAB-100\n# e_c = 0.6\n# sigma_zz_c_kPa = 100\n"
         "# source = made-up numbers for a test, not a measurement\n"
         "gamma_pct,tau_xz_kPa,sigma_zz_kPa,eps_v_pct\n";
  for (int i = 0; i <= 20; ++i) {
    const double g = 0.5 * i;
    lab << fmt::format("{:.2f},{:.3f},100,{:.3f}\n", g, 48.0 * (1.0 - std::exp(-g / 1.0)),
                       0.8 * (1.0 - std::exp(-g / 2.0)));
  }
  return lab ? 0 : 1;
}
