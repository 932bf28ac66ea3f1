#!/usr/bin/env python3
"""How uniform is the vertical stress in a specimen? Reads a run's force-chain snapshot
(forcechains/contacts_gamma_<g>pct.csv: ball-ball contacts, both centres, contact point, normal
and shear force magnitudes) and prints sigma_zz from the normal forces alone, Love's formula
sigma_zz = (1/V) sum_c f_n l_z^2 / |l| (l the branch vector, compression positive):

- in spheres of several radii at the specimen centre, two ways: contacts whose point is inside,
  and the measurement sphere's way (balls whose centre is inside, each with its branches to its
  contact points; PFC 3.1, without its (1 - n)/sum V_b correction, so divided by the sphere volume);
- in rings about the axis and in layers across the height.

Ball-wall contacts are not in the file, so whole-specimen or near-cap sums read low; shear forces
are left out (their direction is not in the file), a few per cent at the end of consolidation.

usage: tools/stress_profile.py RUN_DIR [GAMMA_PCT]    (default 0.00: end of consolidation)
"""
import csv
import json
import math
import os
import sys


def read_contacts(path):
    with open(path, newline="") as f:
        rows = csv.DictReader(f)
        out = []
        for r in rows:
            a = (float(r["x1_m"]), float(r["y1_m"]), float(r["z1_m"]))
            b = (float(r["x2_m"]), float(r["y2_m"]), float(r["z2_m"]))
            c = (float(r["cx_m"]), float(r["cy_m"]), float(r["cz_m"]))
            out.append((a, b, c, float(r["fn_N"])))
        return out


def norm(v):
    return math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])


def main(argv):
    if len(argv) not in (2, 3):
        print(__doc__)
        return 2
    run_dir = argv[1]
    gamma = float(argv[2]) if len(argv) == 3 else 0.0
    path = os.path.join(run_dir, "forcechains", f"contacts_gamma_{gamma:.2f}pct.csv")
    contacts = read_contacts(path)
    with open(os.path.join(run_dir, "case.toml")) as f:
        text = f.read()
    diameter = float(text.split("diameter_mm = ")[1].split("\n")[0]) * 1e-3
    radius = 0.5 * diameter
    zs = [c[2][2] for c in contacts]
    height = max(zs) - min(zs) + 2e-3  # contact points span the height less about a ball diameter
    summary_path = os.path.join(run_dir, "summary.json")
    caps = None
    if os.path.exists(summary_path):
        with open(summary_path) as f:
            caps = json.load(f).get("sigma_zz_c_caps_kPa")
    print(f"{path}: {len(contacts)} ball-ball contacts; caps sigma_zz {caps} kPa")

    print("\nspheres at the centre: sigma_zz, kPa")
    print("radius mm | contact points inside | balls inside (sphere's way) | balls")
    for rs_mm in (4, 6, 8, 10, 12):
        rs = rs_mm * 1e-3
        vol = 4.0 / 3.0 * math.pi * rs ** 3
        love = sphere = 0.0
        balls = set()
        for a, b, c, fn in contacts:
            l = (b[0] - a[0], b[1] - a[1], b[2] - a[2])
            length = norm(l)
            nz = l[2] / length
            if norm(c) < rs:
                love += fn * length * nz * nz
            for x in (a, b):
                if norm(x) < rs:
                    balls.add(x)
                    sphere += abs((c[2] - x[2]) * fn * nz)
        print(f"{rs_mm:9d} | {love / vol / 1e3:21.1f} | {sphere / vol / 1e3:27.1f} | {len(balls)}")

    print("\nrings about the axis, whole height: sigma_zz, kPa (contact points inside)")
    edges = [0.0, 0.008, 0.016, 0.024, 0.030, radius + 1e-9]
    for lo, hi in zip(edges, edges[1:]):
        vol = math.pi * (hi * hi - lo * lo) * height
        s = n = 0
        for a, b, c, fn in contacts:
            if lo <= math.hypot(c[0], c[1]) < hi:
                l = (b[0] - a[0], b[1] - a[1], b[2] - a[2])
                s += fn * l[2] * l[2] / norm(l)
                n += 1
        print(f"  r {lo * 1e3:4.1f}-{min(hi, radius) * 1e3:4.1f} mm: {s / vol / 1e3:6.1f}  ({n} contacts)")

    print("\nfifths of the height, whole cross-section: sigma_zz, kPa (the outer two miss the caps' contacts)")
    z0 = min(zs) - 1e-3
    for k in range(5):
        lo, hi = z0 + k * height / 5, z0 + (k + 1) * height / 5
        s = sum(fn * (b[2] - a[2]) ** 2 / norm((b[0] - a[0], b[1] - a[1], b[2] - a[2]))
                for a, b, c, fn in contacts if lo <= c[2] < hi)
        print(f"  z {lo * 1e3:6.2f} to {hi * 1e3:6.2f} mm: {s / (math.pi * radius * radius * height / 5) / 1e3:6.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
