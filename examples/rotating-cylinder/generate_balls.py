#!/usr/bin/env python3
"""Writes balls.csv for the rotating-cylinder example: balls of radius 0.8-1.0 mm placed at random,
without overlap, in the lower half of a drum of radius 10 mm whose axis is y, between the end
caps at y = -3.2 mm and y = 3.2 mm, at rest. Seeded: python3 generate_balls.py > balls.csv"""
import math
import random

random.seed(2)
DRUM_RADIUS, HALF_WIDTH, COUNT, GAP = 10.0e-3, 3.2e-3, 120, 0.05e-3
balls = []
while len(balls) < COUNT:
    r = random.uniform(0.8e-3, 1.0e-3)
    reach = DRUM_RADIUS - r - GAP
    x, z = random.uniform(-reach, reach), random.uniform(-reach, 0.3e-3)
    y = random.uniform(-HALF_WIDTH + r + GAP, HALF_WIDTH - r - GAP)
    if math.hypot(x, z) > reach:
        continue
    if all((x - bx) ** 2 + (y - by) ** 2 + (z - bz) ** 2 > (r + br + GAP) ** 2
           for bx, by, bz, br in balls):
        balls.append((x, y, z, r))
print("id,x_m,y_m,z_m,radius_m")
for i, (x, y, z, r) in enumerate(balls, start=1):
    print(f"{i},{x:.6e},{y:.6e},{z:.6e},{r:.6e}")
