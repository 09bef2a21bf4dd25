#!/usr/bin/env python3
"""Writes Haar-random unit quaternions [x, y, z, w] as CSV (Shoemake's method, stdlib only).

    python3 examples/make_orientations.py 200 7 > examples/orientations.csv
"""
import math
import random
import sys

count = int(sys.argv[1]) if len(sys.argv) > 1 else 200
rng = random.Random(int(sys.argv[2]) if len(sys.argv) > 2 else 7)
print("x,y,z,w")
for _ in range(count):
    u1, u2, u3 = rng.random(), rng.random(), rng.random()
    a, b = math.sqrt(1 - u1), math.sqrt(u1)
    t2, t3 = 2 * math.pi * u2, 2 * math.pi * u3
    print(f"{a * math.sin(t2)!r},{a * math.cos(t2)!r},{b * math.sin(t3)!r},{b * math.cos(t3)!r}")
