#!/usr/bin/env python3
"""Writes data.csv for model.yaml: a simulated run with ground truth (run once; the output is
checked in). Every noise sample lies strictly inside its bound (at most 90 % of the half-width),
so the rounding of the written values to 6 decimals cannot push the data outside the model."""
import math
import random

DT = 0.1
STEPS = 40
Q = (0.0005, 0.01)   # process noise half-widths
R = 0.05             # observation noise half-width
X0_BOX = (0.5, 0.2)  # initial set half-widths around 0
MISSING = {7, 23, 24}  # steps without an observation
MARGIN = 0.9

rng = random.Random(20240501)
r6 = lambda v: round(v, 6)
x = [r6(rng.uniform(-MARGIN, MARGIN) * X0_BOX[0]), r6(rng.uniform(-MARGIN, MARGIN) * X0_BOX[1])]
rows = ["t,u0,y0,x0,x1"]
for t in range(STEPS):
    u = r6(0.5 * math.sin(2 * math.pi * t / 20))
    if t in MISSING:
        y = ""
    else:
        y = "%.6f" % (x[0] + rng.uniform(-MARGIN, MARGIN) * R)
    rows.append("%d,%.6f,%s,%.6f,%.6f" % (t, u, y, x[0], x[1]))
    w = [rng.uniform(-MARGIN, MARGIN) * q for q in Q]
    x = [r6(x[0] + DT * x[1] + DT * DT / 2 * u + w[0]), r6(x[1] + DT * u + w[1])]

with open("data.csv", "w") as f:
    f.write("\n".join(rows) + "\n")
