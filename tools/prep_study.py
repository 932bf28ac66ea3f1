#!/usr/bin/python3
"""The preparation study (docs/VALIDATION.md, "The preparation study"): how the consolidated
specimen of the reference case depends on each choice of its preparation that the paper leaves
open, one at a time from the paper read literally (cases/paper-as-stated/), over several seeds.

usage: tools/prep_study.py [--out DIR] [--seeds N] [--scale S] [--only NAME,...] [--dssdem BIN]
                           [--jobs J] [--list]

Writes one case file per variant into DIR/cases/, runs them all with
`dssdem sweep --seeds N --stop-after consolidate` into DIR/runs/ (run again, it goes on where it
stopped), then DIR/prep-study.md (the table) and DIR/prep-study-e_c.png/.svg (e_c against each
variant, the bar spanning the seeds). Uses Debian's /usr/bin/python3 (standard library only) and
gnuplot.
"""
import argparse
import csv
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BASE_CASE = os.path.join(ROOT, "cases", "paper-as-stated", "K5e5-F0.2-100-D-M.toml")
PAPER_E_C = 0.614  # the paper's Table 2, K = 500 kN/m, F = 0.2, 100 kPa (measurement sphere)
PAPER_K0 = 0.73

# (name, factor, what it changes, edits {section: {key: TOML value}}), one factor at a time.
VARIANTS = [
    ("reference", "protocol", "cases/paper-as-stated/ (10,000 balls)", {}),
    ("balls-10500", "number of balls", "10,500 balls", {"specimen": {"n_balls": "10500"}}),
    ("balls-11000", "number of balls", "11,000 balls", {"specimen": {"n_balls": "11000"}}),
    ("balls-11500", "number of balls", "11,500 balls", {"specimen": {"n_balls": "11500"}}),
    ("growth-friction-F", "friction while growing", "F = 0.2 set before growth",
     {"generation": {"friction": "0.2"}}),
    ("damping-local", "damping", "PFC's local damping 0.7 in place of the viscous dashpot",
     {"contact": {"damping": '"local"', "damping_ratio": "0.7", "shear_damping_ratio": None}}),
    ("multiplier-2", "growth", "placement at r/2 (radius multiplier 2; dt 0.25e-6 s)",
     {"generation": {"radius_multiplier": "2.0", "dt_s": "0.25e-6"}}),
    ("growth-20k", "growth", "growth over 20,000 steps (10 ms)",
     {"generation": {"growth_steps": "20000"}}),
    ("growth-80k", "growth", "growth over 80,000 steps (40 ms)",
     {"generation": {"growth_steps": "80000"}}),
    ("settle-0.01", "settling", "settled to a mean speed of 0.01 mm/s",
     {"generation": {"settle_speed_mm_per_s": "0.01", "settle_max_steps": "400000"}}),
    ("equilibrium-1e-4", "end of consolidation", "unbalanced-force ratio 1e-4",
     {"consolidation": {"unbalanced_ratio_tolerance": "1.0e-4"}}),
]

COLUMNS = ["e_c", "e_c_global", "k0", "k0_wall", "sigma_zz_c_kPa", "height_c_mm"]


def edit_case(text, case_id, edits, tag="prep study"):
    """The case text with `id` replaced and each [section] key set (None: removed); keys a
    section lacks are added at its end, each marked with a comment `tag`."""
    lines = text.splitlines()
    out, section, pending = [], "", {s: dict(kv) for s, kv in edits.items()}

    def flush(sec):
        for key, value in pending.pop(sec, {}).items():
            if value is not None:
                out.append(f"{key} = {value}  # {tag}")

    for line in lines:
        m = re.match(r"\s*\[([A-Za-z_]+)\]\s*(#.*)?$", line)
        if m:
            flush(section)
            section = m.group(1)
            out.append(line)
            continue
        m = re.match(r"\s*([A-Za-z_0-9]+)\s*=", line)
        if m and section == "" and m.group(1) == "id":
            out.append(f'id = "{case_id}"')
            continue
        if m and m.group(1) in pending.get(section, {}):
            value = pending[section].pop(m.group(1))
            if value is not None:
                out.append(f"{m.group(1)} = {value}  # {tag} (was: {line.strip()})")
            continue
        out.append(line)
    flush(section)
    for sec in list(pending):
        if any(v is not None for v in pending[sec].values()):
            out.append(f"\n[{sec}]")
            flush(sec)
    return "\n".join(out) + "\n"


def fmt_stat(row, col, digits=3):
    mean, sd = row.get(f"{col}_mean", ""), row.get(f"{col}_sd", "")
    lo, hi = row.get(f"{col}_min", ""), row.get(f"{col}_max", "")
    if mean == "":
        return "—"
    text = f"{float(mean):.{digits}f}"
    if sd != "":
        text += f" ± {float(sd):.{digits}f}"
    return text + f" ({float(lo):.{digits}f}–{float(hi):.{digits}f})"


def write_table(stats, variants, path, seeds, scale):
    with open(path, "w") as f:
        f.write(f"Consolidation of the reference case (K = 500 kN/m, F = 0.2, 100 kPa) at scale "
                f"{scale}, {seeds} seeds per variant: mean ± sd (min–max). Paper: e_c "
                f"{PAPER_E_C}, k0 {PAPER_K0}.\n\n")
        f.write("| variant | factor | what changes | runs | e_c (sphere) | e_c global | k0 (sphere) "
                "| k0 wall | σ'zzc sphere kPa | h_c mm |\n|---|---|---|---|---|---|---|---|---|---|\n")
        for name, factor, what, _ in variants:
            row = stats.get(f"prep-{name}")
            if row is None:
                f.write(f"| {name} | {factor} | {what} | not run | | | | | | |\n")
                continue
            f.write(f"| {name} | {factor} | {what} | {row['completed']}/{row['seeds']} | "
                    f"{fmt_stat(row, 'e_c')} | {fmt_stat(row, 'e_c_global')} | "
                    f"{fmt_stat(row, 'k0', 2)} | {fmt_stat(row, 'k0_wall', 2)} | "
                    f"{fmt_stat(row, 'sigma_zz_c_kPa', 1)} | {fmt_stat(row, 'height_c_mm', 2)} |\n")


def draw_figure(stats, variants, out_dir):
    rows = [(k, name, stats[f"prep-{name}"]) for k, (name, *_rest) in enumerate(variants)
            if f"prep-{name}" in stats and stats[f"prep-{name}"].get("e_c_mean", "") != ""]
    if not rows:
        return
    dat = os.path.join(out_dir, "prep-study-e_c.dat")
    with open(dat, "w") as f:
        f.write("# index name e_c_mean e_c_min e_c_max e_c_sd e_g_mean e_g_min e_g_max\n")
        for i, (_, name, r) in enumerate(rows):
            sd = r["e_c_sd"] or "0"
            f.write(f"{i} {name} {r['e_c_mean']} {r['e_c_min']} {r['e_c_max']} {sd} "
                    f"{r['e_c_global_mean']} {r['e_c_global_min']} {r['e_c_global_max']}\n")
    base = os.path.join(out_dir, "prep-study-e_c")
    body = f"""
set ylabel 'void ratio after consolidation'
set xtics rotate by -40 left noenhanced
set key outside top center horizontal
set grid ytics
set xrange [-0.6:{len(rows) - 0.4}]
set bmargin 8
plot '{dat}' using ($1-0.1):3:4:5:xtic(2) with yerrorbars pt 7 lc rgb '#0072B2' title 'e_c, measurement sphere (mean; bar: min-max of the seeds)', \\
     '' using ($1+0.1):7:8:9 with yerrorbars pt 5 lc rgb '#E69F00' title 'e_c, whole specimen', \\
     {PAPER_E_C} with lines dt 2 lc rgb '#000000' title 'paper, Table 2 (sphere)'
"""
    script = (f"set terminal pngcairo size 1000,600 font ',11'\nset output '{base}.png'\n{body}\n"
              f"set terminal svg size 1000,600 font ',11'\nset output '{base}.svg'\n{body}\n")
    subprocess.run(["gnuplot"], input=script, text=True, check=True)


def read_stats(path):
    if not os.path.exists(path):
        return {}
    with open(path, newline="") as f:
        return {r["case_id"]: r for r in csv.DictReader(f)}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="results/prep-study")
    p.add_argument("--seeds", default="5")
    p.add_argument("--scale", default="1")
    p.add_argument("--only", default="", help="comma-separated variant names (default: all)")
    p.add_argument("--dssdem", default=os.path.join(ROOT, "build", "release", "src", "dssdem"))
    p.add_argument("--jobs", default="")
    p.add_argument("--list", action="store_true", help="list the variants and stop")
    a = p.parse_args()
    variants = VARIANTS
    if a.only:
        names = a.only.split(",")
        unknown = [n for n in names if n not in {v[0] for v in VARIANTS}]
        if unknown:
            sys.exit(f"prep_study: --only: unknown variant(s) {', '.join(unknown)}; "
                     f"expected some of {', '.join(v[0] for v in VARIANTS)}")
        variants = [v for v in VARIANTS if v[0] in names]
    if a.list:
        for name, factor, what, _ in variants:
            print(f"{name:20} {factor:24} {what}")
        return
    cases_dir = os.path.join(a.out, "cases")
    os.makedirs(cases_dir, exist_ok=True)
    base = open(BASE_CASE).read()
    files = []
    for name, _factor, _what, edits in variants:
        path = os.path.join(cases_dir, f"{name}.toml")
        text = edit_case(base, f"prep-{name}", edits)
        if not os.path.exists(path) or open(path).read() != text:
            with open(path, "w") as f:
                f.write(text)
        files.append(path)
    cmd = [a.dssdem, "sweep", *files, "--seeds", a.seeds, "--stop-after", "consolidate",
           "--out", os.path.join(a.out, "runs")]
    if a.scale != "1":
        cmd += ["--scale", a.scale]
    if a.jobs:
        cmd += ["--jobs", a.jobs]
    print("prep_study:", " ".join(cmd), flush=True)
    code = subprocess.run(cmd).returncode
    stats = read_stats(os.path.join(a.out, "runs", "sweep-stats.csv"))
    write_table(stats, variants, os.path.join(a.out, "prep-study.md"), a.seeds, a.scale)
    draw_figure(stats, variants, a.out)
    print(f"prep_study: table in {a.out}/prep-study.md, figure {a.out}/prep-study-e_c.png")
    sys.exit(code)


if __name__ == "__main__":
    main()
