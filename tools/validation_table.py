#!/usr/bin/env python3
"""Prints the Table 2 comparison (Markdown) from a `dssdem sweep` table, beside the paper's values.
usage: validation_table.py SWEEP_CSV"""
import csv
import sys

# The paper's Table 2: sigma'_zzc (kPa), e_c, k0 (the measurement sphere at the end of consolidation).
PAPER = {
    "K5e5-F0.2-100-D-M": (101.9, 0.614, 0.73),
    "K5e5-F0.2-150-D-M": (149.3, 0.612, 0.70),
    "K5e5-F0.2-200-D-M": (197.0, 0.610, 0.68),
    "K5e4-F0.2-100-D-M": (100.4, 0.596, 0.68),
    "K5e4-F0.2-150-D-M": (149.3, 0.576, 0.68),
    "K5e4-F0.2-200-D-M": (199.0, 0.553, 0.74),
    "K5e4-F0.25-100-D-M": (98.7, 0.601, 0.69),
    "K5e4-F0.3-100-D-M": (100.3, 0.602, 0.67),
}


def num(row, key, fmt="{:.3f}"):
    v = row.get(key, "")
    return fmt.format(float(v)) if v not in ("", "null") else "—"


def main(path):
    rows = list(csv.DictReader(open(path, newline="")))
    print("| case | balls | σ'zzc kPa (paper) | e_c (paper) | e_c global | k0 (paper) | k0 wall "
          "| peak τ/σ | γ at peak % | τ/σ at 5 % | ε_v at 5 % | k at 5 % | wall s | exit |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        p = PAPER.get(r["case_id"], (None, None, None))
        ref = lambda v, f: f" ({f.format(v)})" if v is not None else ""
        print(f"| {r['case_id']} | {r.get('n_balls', '')} | {num(r, 'sigma_zz_c_kPa', '{:.1f}')}{ref(p[0], '{:.1f}')} "
              f"| {num(r, 'e_c')}{ref(p[1], '{:.3f}')} | {num(r, 'e_c_global')} | {num(r, 'k0', '{:.2f}')}{ref(p[2], '{:.2f}')} "
              f"| {num(r, 'k0_wall', '{:.2f}')} | {num(r, 'peak_stress_ratio')} | {num(r, 'gamma_at_peak_pct', '{:.2f}')} "
              f"| {num(r, 'stress_ratio_at_5pct')} | {num(r, 'eps_v_at_5pct', '{:.2f}')} | {num(r, 'k_at_5pct', '{:.2f}')} "
              f"| {num(r, 'wall_seconds', '{:.0f}')} | {r.get('exit_code', '')} |")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]) if len(sys.argv) == 2 else print(__doc__) or 2)
