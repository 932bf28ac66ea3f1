#!/usr/bin/env python3
"""Writes balls.csv for the settling-column example: balls of radius 0.8-1.0 mm placed at random,
without overlap, inside a cylinder of radius 6 mm between z = 1 mm and z = 45 mm, at rest.
Seeded, so the file is reproducible: python3 generate_balls.py > balls.csv"""
import math
import random

random.seed(1)
CYLINDER_RADIUS, Z_LOW, Z_HIGH, COUNT = 6.0e-3, 1.0e-3, 45.0e-3, 150
balls = []
while len(balls) < COUNT:
    r = random.uniform(0.8e-3, 1.0e-3)
    reach = CYLINDER_RADIUS - r - 0.05e-3
    x, y = random.uniform(-reach, reach), random.uniform(-reach, reach)
    if math.hypot(x, y) > reach:
        continue
    z = random.uniform(Z_LOW, Z_HIGH)
    if all((x - bx) ** 2 + (y - by) ** 2 + (z - bz) ** 2 > (r + br + 0.05e-3) ** 2
           for bx, by, bz, br in balls):
        balls.append((x, y, z, r))
print("id,x_m,y_m,z_m,radius_m")
for i, (x, y, z, r) in enumerate(balls, start=1):
    print(f"{i},{x:.6e},{y:.6e},{z:.6e},{r:.6e}")
