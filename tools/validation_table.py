#!/usr/bin/env python3
"""Prints the Table 2 comparison (Markdown) from a `dssdem sweep` table, beside the paper's values.
Given sweep.csv (one run per case) it prints one row per run; given sweep-stats.csv (a sweep with
--seeds) it prints the mean ± sd over the seeds and whether e_c is within ±0.015 and k0 within
±0.05 of the paper's (the goal of docs/VALIDATION.md).
usage: validation_table.py SWEEP_CSV | SWEEP_STATS_CSV"""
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


def stat(row, key, digits):
    m, sd = row.get(f"{key}_mean", ""), row.get(f"{key}_sd", "")
    if m == "":
        return "—"
    return f"{float(m):.{digits}f}" + (f" ± {float(sd):.{digits}f}" if sd != "" else "")


def within(row, key, paper, tol):
    m = row.get(f"{key}_mean", "")
    if m == "" or paper is None:
        return ""
    d = float(m) - paper
    return f" {'✓' if abs(d) <= tol else '✗'} {d:+.3f}"


def main_stats(rows):
    print("| case | seeds | σ'zzc kPa (paper) | e_c (paper) | e_c global | k0 (paper) | k0 wall "
          "| peak τ/σ | τ/σ at 5 % | ε_v at 5 % % | k at 5 % |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    hits = {"e_c": 0, "k0": 0}
    for r in rows:
        p = PAPER.get(r["case_id"], (None, None, None))
        ref = lambda v, f: f" ({f.format(v)})" if v is not None else ""
        e_ok, k_ok = within(r, "e_c", p[1], 0.015), within(r, "k0", p[2], 0.05)
        hits["e_c"] += "✓" in e_ok
        hits["k0"] += "✓" in k_ok
        print(f"| {r['case_id']} | {r['completed']}/{r['seeds']} "
              f"| {stat(r, 'sigma_zz_c_kPa', 1)}{ref(p[0], '{:.1f}')} "
              f"| {stat(r, 'e_c', 3)}{ref(p[1], '{:.3f}')}{e_ok} | {stat(r, 'e_c_global', 3)} "
              f"| {stat(r, 'k0', 2)}{ref(p[2], '{:.2f}')}{k_ok} | {stat(r, 'k0_wall', 2)} "
              f"| {stat(r, 'peak_stress_ratio', 3)} | {stat(r, 'stress_ratio_at_5pct', 3)} "
              f"| {stat(r, 'eps_v_at_5pct', 2)} | {stat(r, 'k_at_5pct', 2)} |")
    print(f"\nWithin the goal (mean over seeds): e_c ±0.015 in {hits['e_c']} of {len(rows)} cases, "
          f"k0 ±0.05 in {hits['k0']} of {len(rows)}.")


def main(path):
    rows = list(csv.DictReader(open(path, newline="")))
    if rows and "e_c_mean" in rows[0]:
        return main_stats(rows)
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
