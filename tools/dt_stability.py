#!/usr/bin/python3
"""The time-step limit measured, not bounded (docs/PHYSICS.md, "Measured stability limits").

For each configuration (contact stiffness K and shear dashpot ratio, on the reference case), the
consolidation stage is run with time steps between the assembly bound and the single-contact bound
(`dssdem check` prints both), and the largest stable one is found by bisection on a logarithmic
scale. A consolidation is stable when the run ends with exit code 0 and reaches equilibrium (the
case's unbalanced-force ratio of 1e-3 with both caps within 0.5 kPa): an unstable one either heats
up and never gets quiet, or its own check stops it with exit code 3. The kinetic energy at the end
is reported beside.

usage: tools/dt_stability.py [--out DIR] [--scale S] [--iterations N] [--seed S] [--dssdem BIN]
Writes DIR/dt-stability.md (the table). Debian's /usr/bin/python3, standard library only.
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BASE_CASE = os.path.join(ROOT, "cases", "paper-as-stated", "K5e5-F0.2-100-D-M.toml")
sys.path.insert(0, HERE)
from prep_study import edit_case  # noqa: E402  (the same case editor)

# (name, K in N/m, damping kind, damping_ratio, shear_damping_ratio)
CONFIGS = [
    ("K5e5-shear0", 5.0e5, "viscous", 0.7, 0.0),
    ("K5e5-shear0.35", 5.0e5, "viscous", 0.7, 0.35),
    ("K5e5-shear0.7", 5.0e5, "viscous", 0.7, 0.7),
    ("K5e4-shear0", 5.0e4, "viscous", 0.7, 0.0),
    ("K5e4-shear0.7", 5.0e4, "viscous", 0.7, 0.7),
    ("K5e5-local0.7", 5.0e5, "local", 0.7, None),
]

def bounds(dssdem, case):
    out = subprocess.run([dssdem, "check", case, "--unchecked-time-step"], capture_output=True,
                         text=True)
    m = re.search(r"dt consolidation: .*?assembly bound ([0-9.e+-]+) s.*?single-contact bound "
                  r"([0-9.e+-]+) s", out.stdout + out.stderr)
    if not m:
        sys.exit(f"dt_stability: cannot read the bounds of {case}:\n{out.stdout}{out.stderr}")
    return float(m.group(1)), float(m.group(2))


def consolidate(dssdem, case, out_dir, scale):
    cmd = [dssdem, "run", case, "--out", out_dir, "--force", "--quiet", "--threads", "1",
           "--stop-after", "consolidate", "--unchecked-time-step"]
    if scale != "1":
        cmd += ["--scale", scale]
    code = subprocess.run(cmd, capture_output=True, text=True).returncode
    s = {}
    if os.path.exists(os.path.join(out_dir, "summary.json")):
        s = json.load(open(os.path.join(out_dir, "summary.json")))
    ke = None
    hist = os.path.join(out_dir, "history.csv")
    if os.path.exists(hist):
        rows = list(csv.DictReader(open(hist)))
        if rows:
            ke = float(rows[-1]["kinetic_energy_J"])
    stable = code == 0 and s.get("consolidation_equilibrium_reached") is True
    return stable, code, ke, s.get("consolidation_unbalanced_ratio")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="results/dt-stability")
    p.add_argument("--scale", default="0.5")
    p.add_argument("--iterations", type=int, default=5)
    p.add_argument("--seed", default="1")
    p.add_argument("--only", default="")
    p.add_argument("--dssdem", default=os.path.join(ROOT, "build", "release", "src", "dssdem"))
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    base = open(BASE_CASE).read()
    rows = []
    for name, k, kind, ratio, shear in CONFIGS:
        if a.only and name not in a.only.split(","):
            continue
        contact = {"stiffness_N_per_m": f"{k:g}", "damping": f'"{kind}"',
                   "damping_ratio": f"{ratio}",
                   "shear_damping_ratio": None if shear is None else f"{shear}"}
        edits = {"contact": contact, "walls": {"stiffness_N_per_m": f"{k:g}"},
                 "specimen": {"seed": a.seed}}

        def case_at(dt):
            e = dict(edits)
            e["consolidation"] = {"dt_s": f"{dt:.6e}"}
            path = os.path.join(a.out, f"{name}-{dt:.3e}.toml")
            with open(path, "w") as f:
                f.write(edit_case(base, f"dt-{name}", e))
            return path

        lo_bound, hi_bound = bounds(a.dssdem, case_at(1.0e-7))
        tried = []

        def trial(dt):
            stable, code, ke, unb = consolidate(a.dssdem, case_at(dt),
                                                os.path.join(a.out, f"{name}-{dt:.3e}"), a.scale)
            tried.append((dt, stable, code, ke, unb))
            print(f"dt_stability: {name} dt {dt:.3e} s: {'stable' if stable else 'UNSTABLE'} "
                  f"(exit {code}, kinetic energy {ke}, unbalanced ratio {unb})", flush=True)
            return stable

        # The largest stable dt in [assembly bound, single-contact bound], by bisection in log dt.
        lo, hi = lo_bound, hi_bound * 0.999
        if trial(hi):
            limit = hi
        elif not trial(lo):
            limit = None  # unstable even at the assembly bound
        else:
            for _ in range(a.iterations):
                mid = math.sqrt(lo * hi)
                if trial(mid):
                    lo = mid
                else:
                    hi = mid
            limit = lo
        rows.append((name, k, kind, ratio, shear, lo_bound, hi_bound, limit, hi if limit != hi else None))
    with open(os.path.join(a.out, "dt-stability.md"), "w") as f:
        f.write(f"Consolidation of the reference case at scale {a.scale}, seed {a.seed}, to "
                f"equilibrium at 100 kPa; stable: exit 0 and equilibrium reached.\n\n")
        f.write("| configuration | K N/m | damping | β_n | β_s | assembly bound s | single-contact "
                "bound s | largest stable dt s | first unstable dt s | stable / assembly bound |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|\n")
        for name, k, kind, ratio, shear, lo_b, hi_b, limit, first_bad in rows:
            ratio_txt = f"{limit / lo_b:.2f}" if limit else "< 1"
            f.write(f"| {name} | {k:g} | {kind} | {ratio} | {'—' if shear is None else shear} | "
                    f"{lo_b:.3g} | {hi_b:.3g} | {limit if limit is None else f'{limit:.3g}'} | "
                    f"{'—' if first_bad is None else f'{first_bad:.3g}'} | {ratio_txt} |\n")
    print(f"dt_stability: table in {a.out}/dt-stability.md")


if __name__ == "__main__":
    main()
