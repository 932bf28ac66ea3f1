#!/usr/bin/python3
"""The same consolidation in dssdem and in LAMMPS, from the same grown specimen
(docs/VALIDATION.md, "The same consolidation in two codes").

usage: tools/lammps_consolidation.py [--case CASE] [--scale S] [--stiffness K,K,...]
                                     [--hold-steps N] [--out DIR] [--dssdem BIN] [--lmp LMP]

1. dssdem generates the case's specimen (`--stop-after generate`, `[output] balls_csv`): the
   grown, settled balls, `DIR/generate/balls_generated.csv`.
2. For each ball stiffness K (N/m, the case's K for balls and walls), both codes consolidate that
   same specimen: the caps close at the case's platen speed until their mean stress reaches the
   target, then each cap is servo-controlled on its own stress for `--hold-steps` steps (a fixed
   duration in both codes, so that neither stops on its own equilibrium test). dssdem runs the case
   with `balls_file` (no growth: the radii are final); LAMMPS runs tools/lammps/consolidation.lmp.
   Each code runs again from the same balls moved by 1e-12, 2e-12, ... of their coordinates
   (`--perturbations`): the spread of one code against itself, which a difference between the
   codes must exceed to mean anything.
3. Prints Markdown tables (DIR/lammps-consolidation.md), mean ± sd over the placements and each
   run: height, e of the whole specimen, the caps' stress, k0 of the lateral wall, e of the
   measurement sphere (one lens-volume formula applied to both codes' final positions, the
   sphere at the origin), the steps the caps took to reach the target.
Run again, it reuses the runs it finds in DIR.

Debian's python3 (/usr/bin/python3, standard library only) and LAMMPS (package lammps, `lmp`).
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
sys.path.insert(0, HERE)
from prep_study import edit_case  # noqa: E402  (one case editor for the study scripts)

DEFAULT_CASE = os.path.join(ROOT, "cases", "paper-as-stated", "K5e5-F0.2-100-D-M.toml")
DECK = os.path.join(HERE, "lammps", "consolidation.lmp")
TAG = "lammps_consolidation.py"
# dssdem with the law details of LAMMPS's gran/hooke/history (docs/PHYSICS.md, "Law details").
LAMMPS_DETAILS = {"coulomb_normal_force": '"total"', "shear_rotation": '"project"'}


def case_values(text):
    """{(section, key): value} of the scalar lines of a case file (numbers and strings)."""
    values, section = {}, ""
    for line in text.splitlines():
        m = re.match(r"\s*\[([A-Za-z_]+)\]", line)
        if m:
            section = m.group(1)
            continue
        m = re.match(r"\s*([A-Za-z_0-9]+)\s*=\s*([^#\[]+)", line)
        if m:
            raw = m.group(2).strip()
            try:
                values[(section, m.group(1))] = float(raw)
            except ValueError:
                values[(section, m.group(1))] = raw.strip('"')
    return values


def run(cmd, log_path, cwd=None):
    with open(log_path, "w") as log:
        code = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT, cwd=cwd)
    if code != 0:
        sys.exit(f"lammps_consolidation.py: {' '.join(cmd)} failed (exit {code}); see {log_path}")


def read_balls(path):
    """[(id, x, y, z, r)] from a ball CSV (id,x_m,y_m,z_m,radius_m) or a LAMMPS dump."""
    balls = []
    with open(path) as f:
        if path.endswith(".csv"):
            for row in csv.DictReader(f):
                balls.append((int(row["id"]), float(row["x_m"]), float(row["y_m"]),
                              float(row["z_m"]), float(row["radius_m"])))
        else:
            lines = f.read().splitlines()
            start = lines.index(next(l for l in lines if l.startswith("ITEM: ATOMS"))) + 1
            for line in lines[start:]:
                i, x, y, z, r = line.split()
                balls.append((int(i), float(x), float(y), float(z), float(r)))
    return balls


def write_balls_csv(balls, path):
    with open(path, "w") as f:
        f.write("id,x_m,y_m,z_m,radius_m\n")
        for i, x, y, z, r in balls:
            f.write(f"{i},{x!r},{y!r},{z!r},{r!r}\n")


def write_lammps_data(balls, radius_m, z0_m, density, path):
    margin = 0.002
    with open(path, "w") as f:
        f.write(f"dssdem specimen ({len(balls)} balls)\n\n{len(balls)} atoms\n1 atom types\n\n")
        f.write(f"{-radius_m - margin!r} {radius_m + margin!r} xlo xhi\n")
        f.write(f"{-radius_m - margin!r} {radius_m + margin!r} ylo yhi\n")
        f.write(f"{-z0_m - margin!r} {z0_m + margin!r} zlo zhi\n\nAtoms # sphere\n\n")
        for i, x, y, z, r in balls:
            f.write(f"{i} 1 {2 * r!r} {density!r} {x!r} {y!r} {z!r}\n")


def lens_volume(big_r, r, d):
    """Volume of a ball of radius r whose centre is d from the centre of a sphere of radius big_r,
    inside that sphere."""
    if d >= big_r + r:
        return 0.0
    if d + r <= big_r:
        return 4.0 / 3.0 * math.pi * r ** 3
    if d + big_r <= r:
        return 4.0 / 3.0 * math.pi * big_r ** 3
    return (math.pi * (big_r + r - d) ** 2
            * (d * d + 2 * d * r - 3 * r * r + 2 * d * big_r + 6 * r * big_r - 3 * big_r ** 2)
            / (12.0 * d))


def sphere_void_ratio(balls, sphere_r):
    solid = sum(lens_volume(sphere_r, r, math.sqrt(x * x + y * y + z * z)) for _, x, y, z, r in balls)
    return (4.0 / 3.0 * math.pi * sphere_r ** 3 - solid) / solid


def global_void_ratio(balls, radius_m, height_m):
    solid = sum(4.0 / 3.0 * math.pi * r ** 3 for *_, r in balls)
    return (math.pi * radius_m ** 2 * height_m - solid) / solid


def lammps_result(log_path):
    text = open(log_path).read()
    m = re.search(r"^end: step (\d+) height (\S+) m sigma_top (\S+) sigma_bottom (\S+) lateral (\S+) Pa",
                  text, re.M)
    c = re.search(r"^closed: step (\d+) height (\S+) m", text, re.M)
    if not m or not c:
        sys.exit(f"lammps_consolidation.py: no end line in {log_path}")
    h, s_top, s_bot, p_lat = (float(m.group(i)) for i in range(2, 6))
    return {"height_m": h, "sigma_top_Pa": s_top, "sigma_bottom_Pa": s_bot,
            "k0_wall": p_lat / (0.5 * (s_top + s_bot)), "closed_steps": int(c.group(1)),
            "closed_height_m": float(c.group(2))}


def dssdem_result(run_dir):
    s = json.load(open(os.path.join(run_dir, "summary.json")))
    rows = list(csv.DictReader(open(os.path.join(run_dir, "history.csv"))))
    last = rows[-1]
    log = open(os.path.join(run_dir, "log.txt")).read()
    m = re.search(r"reached by the platens after (\d+) steps", log)
    return {"closed_steps": int(m.group(1)) if m else "",
            "height_m": s["height_c_mm"] * 1e-3, "sigma_top_Pa": float(last["sigma_top_kPa"]) * 1e3,
            "sigma_bottom_Pa": float(last["sigma_bottom_kPa"]) * 1e3, "k0_wall": s["k0_wall"],
            "e_c_dssdem": s["e_c"], "e_c_global_dssdem": s["e_c_global"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default=DEFAULT_CASE)
    ap.add_argument("--scale", type=float, default=0.5)
    ap.add_argument("--stiffness", default="5e4,5e5", help="ball stiffnesses K, N/m")
    ap.add_argument("--hold-steps", type=int, default=50000)
    ap.add_argument("--perturbations", type=int, default=3,
                    help="runs of each code from the specimen moved by 1e-12, 2e-12, ... of its coordinates")
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "lammps-consolidation"))
    ap.add_argument("--dssdem", default=os.path.join(ROOT, "build", "release", "src", "dssdem"))
    ap.add_argument("--lmp", default="lmp")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    text = open(a.case).read()
    v = case_values(text)
    radius_m = 0.5e-3 * v[("specimen", "diameter_mm")] * a.scale
    z0_m = 0.5e-3 * v[("specimen", "height_mm")] * a.scale
    sphere_r = 1e-3 * v[("measurement", "sphere_radius_mm")] * a.scale
    density = 1000.0 * v[("specimen", "specific_gravity")]
    beta = v[("contact", "damping_ratio")]
    dt = v[("consolidation", "dt_s")]
    if v.get(("contact", "shear_damping_ratio"), 0.0) != 0.0 or v.get(("contact", "damping")) != "viscous":
        sys.exit("lammps_consolidation.py: the deck has the normal dashpot only "
                 "(damping = \"viscous\", shear_damping_ratio = 0)")

    # 1. The grown specimen.
    gen_dir = os.path.join(a.out, "generate")
    gen_csv = os.path.join(gen_dir, "balls_generated.csv")
    if not os.path.exists(gen_csv):
        gen_case = os.path.join(a.out, "generate.toml")
        open(gen_case, "w").write(edit_case(text, v[("", "id")], {"output": {"balls_csv": "true"}}, TAG))
        run([a.dssdem, "run", gen_case, "--out", gen_dir, "--force", "--scale", str(a.scale),
             "--threads", "1", "--stop-after", "generate"], os.path.join(a.out, "generate.log"))
    balls = read_balls(gen_csv)
    mass = density * 4.0 / 3.0 * math.pi * balls[0][4] ** 3
    if any(abs(b[4] - balls[0][4]) > 1e-12 * balls[0][4] for b in balls):
        sys.exit("lammps_consolidation.py: the deck's dashpots assume equal balls")
    # Placement p: every coordinate times (1 + p 1e-12), p = 0 the specimen itself. A chaotic
    # assembly goes from there to another, equally valid packing: the spread over p is one code's
    # spread against itself.
    placements = []
    for p in range(a.perturbations + 1):
        moved = [(i, x * (1 + p * 1e-12), y * (1 + p * 1e-12), z * (1 + p * 1e-12), r)
                 for i, x, y, z, r in balls]
        csv_path = os.path.join(a.out, f"balls-p{p}.csv")
        data_path = os.path.join(a.out, f"balls-p{p}.data")
        write_balls_csv(moved, csv_path)
        write_lammps_data(moved, radius_m, z0_m, density, data_path)
        placements.append((csv_path, data_path))

    rows = []
    for k_text in a.stiffness.split(","):
        k_ball = float(k_text)
        tag = f"K{k_text}"
        for p, (balls_csv, balls_data) in enumerate(placements):
            for variant, law in (("dssdem", {}), ("dssdem, LAMMPS's law details", LAMMPS_DETAILS)):
                name = "dssdem-lammps-law" if law else "dssdem"
                run_dir = os.path.join(a.out, f"{tag}-p{p}-{name}")
                edits = {
                    "specimen": {"diameter_mm": repr(2e3 * radius_m), "height_mm": repr(2e3 * z0_m),
                                 "n_balls": None, "balls_file": f'"{os.path.abspath(balls_csv)}"'},
                    "contact": {"stiffness_N_per_m": repr(k_ball), **law},
                    "walls": {"stiffness_N_per_m": repr(k_ball)},
                    "consolidation": {"unbalanced_ratio_tolerance": "1e-30",
                                      "equilibrium_max_steps": str(a.hold_steps)},
                    "measurement": {"sphere_radius_mm": repr(1e3 * sphere_r)},
                    "output": {"balls_csv": "true"},
                }
                case_path = run_dir + ".toml"
                open(case_path, "w").write(edit_case(text, f"{v[('', 'id')]}-{tag}", edits, TAG))
                if not os.path.exists(os.path.join(run_dir, "summary.json")):
                    run([a.dssdem, "run", case_path, "--out", run_dir, "--force", "--threads", "1",
                         "--stop-after", "consolidate"], run_dir + ".log")
                r = dssdem_result(run_dir)
                final = read_balls(os.path.join(run_dir, "balls_consolidated.csv"))
                r["e_global"] = global_void_ratio(final, radius_m, r["height_m"])
                r["e_sphere"] = sphere_void_ratio(final, sphere_r)
                rows.append((k_ball, variant, p, r))

            # LAMMPS: contact stiffness K/2 (two equal bodies in series), dashpots
            # 2 beta sqrt(k m*) written per unit reduced mass, m* = m/2 between balls and m
            # against a wall.
            kn = 0.5 * k_ball
            prefix = os.path.join(a.out, f"{tag}-p{p}-lammps")
            lmp_vars = {"data": os.path.abspath(balls_data), "radius": repr(radius_m),
                        "z0": repr(z0_m), "kn": repr(kn), "kt": repr(kn),
                        "gn_pair": repr(2 * beta * math.sqrt(kn / (0.5 * mass))),
                        "gn_wall": repr(2 * beta * math.sqrt(kn / mass)), "mass": repr(mass),
                        "mu": repr(v[("contact", "friction")]), "dt": repr(dt),
                        "speed": repr(1e-3 * v[("consolidation", "platen_speed_mm_per_s")]),
                        "sigma": repr(1e3 * v[("consolidation", "sigma_zz_kPa")]),
                        "vmax": repr(1e-3 * v[("consolidation", "platen_speed_mm_per_s")]),
                        "hold_steps": str(a.hold_steps), "out": os.path.abspath(prefix)}
            args = [x for kv in lmp_vars.items() for x in ("-var", *kv)]
            open(prefix + ".vars", "w").write(" ".join(args) + "\n")
            if not os.path.exists(prefix + "-balls.txt"):
                run([a.lmp, "-in", DECK, "-log", prefix + ".log", "-screen", "none", *args],
                    prefix + ".out")
            r = lammps_result(prefix + ".log")
            final = read_balls(prefix + "-balls.txt")
            r["e_global"] = global_void_ratio(final, radius_m, r["height_m"])
            r["e_sphere"] = sphere_void_ratio(final, sphere_r)
            rows.append((k_ball, "LAMMPS", p, r))

    keys = [("height_m", 1e3, 4), ("e_global", 1.0, 4), ("sigma_zz_Pa", 1e-3, 2),
            ("k0_wall", 1.0, 3), ("e_sphere", 1.0, 4)]
    for _, _, _, r in rows:
        r["sigma_zz_Pa"] = 0.5 * (r["sigma_top_Pa"] + r["sigma_bottom_Pa"])
    lines = ["| K kN/m | code | placements | height mm | e global | σ_zz caps kPa | k0 wall | e sphere |",
             "|---|---|---|---|---|---|---|---|"]
    groups = {}
    for k_ball, code, p, r in rows:
        groups.setdefault((k_ball, code), []).append(r)
    for (k_ball, code), rs in groups.items():
        cells = []
        for key, factor, digits in keys:
            vals = [factor * r[key] for r in rs]
            m = sum(vals) / len(vals)
            sd = math.sqrt(sum((x - m) ** 2 for x in vals) / (len(vals) - 1)) if len(vals) > 1 else 0.0
            cells.append(f"{m:.{digits}f} ± {sd:.{digits}f}")
        lines.append(f"| {k_ball / 1e3:g} | {code} | {len(rs)} | " + " | ".join(cells) + " |")
    lines += ["", "| K kN/m | code | placement | height mm | e global | σ_zz top / bottom kPa | k0 wall "
              "| e sphere | steps to the target |", "|---|---|---|---|---|---|---|---|---|"]
    for k_ball, code, p, r in rows:
        lines.append(f"| {k_ball / 1e3:g} | {code} | {p} | {1e3 * r['height_m']:.4f} | {r['e_global']:.4f} "
                     f"| {r['sigma_top_Pa'] / 1e3:.2f} / {r['sigma_bottom_Pa'] / 1e3:.2f} "
                     f"| {r['k0_wall']:.3f} | {r['e_sphere']:.4f} | {r.get('closed_steps', '')} |")
    table = "\n".join(lines) + "\n"
    open(os.path.join(a.out, "lammps-consolidation.md"), "w").write(table)
    print(table)
    for k_ball, code, p, r in rows:
        if "e_c_dssdem" in r and abs(r["e_c_dssdem"] - r["e_sphere"]) > 1e-3:
            print(f"warning: K {k_ball:g} placement {p}: dssdem's own sphere e_c {r['e_c_dssdem']:.4f} "
                  f"against this script's {r['e_sphere']:.4f}")


if __name__ == "__main__":
    main()
