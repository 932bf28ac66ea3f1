#!/usr/bin/python3
"""The paper's five conclusions (its section 5) as numbers, from a `dssdem sweep --seeds` folder of
the eight Table 2 cases (DIR/<case id>/seed-<S>/history.csv and summary.json). Prints Markdown:
mean ± sd over the seeds of each case, and for each conclusion the measured number beside the
paper's words. Debian's python3 (/usr/bin/python3), standard library only.
usage: paper_conclusions.py SWEEP_DIR"""
import csv
import json
import math
import pathlib
import sys

K_HIGH, K_LOW = "K5e5-F0.2", "K5e4-F0.2"
STRESSES = (100, 150, 200)
FRICTION_SERIES = ("K5e4-F0.2-100-D-M", "K5e4-F0.25-100-D-M", "K5e4-F0.3-100-D-M")
# The stress-ratio curves are compared from 0.5 % on: below it tau/sigma is near zero and a
# relative spread says nothing.
GAMMA_GRID = [0.5 + 0.25 * i for i in range(39)]  # 0.5 ... 10 %


def mean_sd(values):
    v = [x for x in values if x is not None and not math.isnan(x)]
    if not v:
        return None, None, 0
    m = sum(v) / len(v)
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0
    return m, sd, len(v)


def fmt(values, digits):
    m, sd, n = mean_sd(values)
    if m is None:
        return "—"
    return f"{m:.{digits}f} ± {sd:.{digits}f}"


def read_history(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = {}
    for key in rows[0]:
        try:
            cols[key] = [float(r[key]) if r[key] not in ("", "nan") else math.nan for r in rows]
        except ValueError:
            pass
    return cols


def at(cols, key, gamma_pct):
    """Linear interpolation of column `key` at shear strain gamma_pct (None past the run's end)."""
    g, y = cols["gamma_pct"], cols[key]
    for i in range(1, len(g)):
        if g[i - 1] <= gamma_pct <= g[i] and g[i] > g[i - 1]:
            t = (gamma_pct - g[i - 1]) / (g[i] - g[i - 1])
            return y[i - 1] + t * (y[i] - y[i - 1])
    return None


class Run:
    def __init__(self, folder):
        self.summary = json.loads((folder / "summary.json").read_text())
        self.history = read_history(folder / "history.csv")

    def value(self, key):
        v = self.summary.get(key)
        return float(v) if isinstance(v, (int, float)) else None

    def at(self, key, gamma_pct):
        return at(self.history, key, gamma_pct)


def load(sweep_dir):
    runs = {}
    for case_dir in sorted(p for p in sweep_dir.iterdir() if p.is_dir()):
        seeds = []
        for seed_dir in sorted(case_dir.glob("seed-*")):
            if (seed_dir / "summary.json").exists() and (seed_dir / "history.csv").exists():
                run = Run(seed_dir)
                if run.value("gamma_max_pct") and run.summary.get("exit_code", 0) == 0:
                    seeds.append(run)
        if seeds:
            runs[case_dir.name] = seeds
    return runs


def case_id(group, stress):
    return f"{group}-{stress}-D-M"


def mean_curve(seeds, key):
    out = []
    for g in GAMMA_GRID:
        v = [s.at(key, g) for s in seeds]
        v = [x for x in v if x is not None]
        out.append(sum(v) / len(v) if len(v) == len(seeds) else None)
    return out


def spread_pct(curves):
    """Largest and mean (max - min) / mean over the grid, in %, of curves on GAMMA_GRID."""
    spreads = []
    for vals in zip(*curves):
        if any(v is None for v in vals):
            continue
        m = sum(vals) / len(vals)
        if m > 0:
            spreads.append(100.0 * (max(vals) - min(vals)) / m)
    if not spreads:
        return None, None
    return max(spreads), sum(spreads) / len(spreads)


def difference(a, b):
    """Mean of a minus mean of b, with the standard error of that difference."""
    ma, sa, na = mean_sd(a)
    mb, sb, nb = mean_sd(b)
    if ma is None or mb is None:
        return "—"
    se = math.sqrt((sa * sa) / max(na, 1) + (sb * sb) / max(nb, 1))
    return f"{ma - mb:+.3f} ± {se:.3f}"


def main(sweep_dir):
    runs = load(pathlib.Path(sweep_dir))
    if not runs:
        sys.exit(f"paper_conclusions.py: no finished sheared runs under {sweep_dir}")

    print("| case | seeds | ε_v at 5 % (%) | ε_v at 10 % (%) | peak τ/σ | γ at peak % "
          "| k0 sphere → k at 5 % | k0 wall → k_wall at 5 % | σ1 angle at 0 / 5 % (°) "
          "| fabric angle at 0 / 5 % (°) | σ'zzc sphere / caps |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for cid, seeds in runs.items():
        eps5 = [s.at("eps_v_pct", 5.0) for s in seeds]
        eps10 = [s.at("eps_v_pct", 9.99) for s in seeds]
        ratio = [s.value("sigma_zz_c_kPa") / s.value("sigma_zz_c_caps_kPa") for s in seeds
                 if s.value("sigma_zz_c_kPa") and s.value("sigma_zz_c_caps_kPa")]
        print(f"| {cid} | {len(seeds)} | {fmt(eps5, 2)} | {fmt(eps10, 2)} "
              f"| {fmt([s.value('peak_stress_ratio') for s in seeds], 3)} "
              f"| {fmt([s.value('gamma_at_peak_pct') for s in seeds], 1)} "
              f"| {fmt([s.value('k0') for s in seeds], 2)} → "
              f"{fmt([s.at('k_ms', 5.0) for s in seeds], 2)} "
              f"| {fmt([s.value('k0_wall') for s in seeds], 2)} → "
              f"{fmt([s.at('k_wall', 5.0) for s in seeds], 2)} "
              f"| {fmt([s.value('sigma1_angle_c_deg') for s in seeds], 1)} / "
              f"{fmt([s.value('sigma1_angle_at_5pct_deg') for s in seeds], 1)} "
              f"| {fmt([s.value('fabric_angle_c_deg') for s in seeds], 1)} / "
              f"{fmt([s.value('fabric_angle_at_5pct_deg') for s in seeds], 1)} "
              f"| {fmt(ratio, 3)} |")

    print("\n**(ii) Contraction against σ'zz** (ε_v in %, contraction positive; the difference "
          "of the means ± its standard error):\n")
    print("| K | ε_v at 5 %: 100 / 150 / 200 kPa | 200 − 100 kPa at 5 % | ε_v at 10 %: 100 / 150 / 200 kPa "
          "| 200 − 100 kPa at 10 % |")
    print("|---|---|---|---|---|")
    for group in (K_HIGH, K_LOW):
        ids = [case_id(group, s) for s in STRESSES]
        if not all(i in runs for i in ids):
            continue
        e5 = [[s.at("eps_v_pct", 5.0) for s in runs[i]] for i in ids]
        e10 = [[s.at("eps_v_pct", 9.99) for s in runs[i]] for i in ids]
        print(f"| {group} | {' / '.join(fmt(v, 2) for v in e5)} | {difference(e5[2], e5[0])} "
              f"| {' / '.join(fmt(v, 2) for v in e10)} | {difference(e10[2], e10[0])} |")

    print("\n**(iii) Stress-ratio curves across σ'zz**: the spread (max − min) / mean of the three "
          "stresses' mean curves, γ = 0.5–10 %, beside the spread of one case's seeds:\n")
    print("| K | largest spread across σ'zz % | mean spread across σ'zz % | largest spread over one case's seeds % |")
    print("|---|---|---|---|")
    for group in (K_HIGH, K_LOW):
        ids = [case_id(group, s) for s in STRESSES]
        if not all(i in runs for i in ids):
            continue
        across = spread_pct([mean_curve(runs[i], "stress_ratio") for i in ids])
        within = max((spread_pct([mean_curve([s], "stress_ratio") for s in runs[i]])[0] or 0.0)
                     for i in ids)
        print(f"| {group} | {across[0]:.1f} | {across[1]:.1f} | {within:.1f} |")

    if all(i in runs for i in FRICTION_SERIES):
        print("\n**F against the stress ratio and ε_v** (K = 50 kN/m, 100 kPa; F = 0.2 / 0.25 / 0.3): "
              "peak τ/σ " + " / ".join(fmt([s.value("peak_stress_ratio") for s in runs[i]], 3)
                                      for i in FRICTION_SERIES)
              + "; ε_v at 5 % " + " / ".join(fmt([s.at("eps_v_pct", 5.0) for s in runs[i]], 2)
                                            for i in FRICTION_SERIES) + " %.")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
