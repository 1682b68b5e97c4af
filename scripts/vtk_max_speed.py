#!/usr/bin/env python3
"""The largest particle speed in each VTK snapshot of a run (DIR/particles_*.vtk, the
legacy ASCII files of `houle run` with output.vtk_interval), and where it is.

Usage: scripts/vtk_max_speed.py DIR [xmin xmax ymin ymax]
With a box, also the mean speed of the particles inside it (e.g. around a plate).
Python 3 only, no packages.
"""
import glob
import math
import sys


def read(path):
    lines = open(path).read().split("\n")
    t = float(lines[1].split("t = ")[1])
    pts, vel, i = [], [], 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("POINTS"):
            n = int(line.split()[1])
            pts = [tuple(map(float, lines[i + 1 + k].split()[:2])) for k in range(n)]
            i += n
        elif line.startswith("VECTORS velocity"):
            vel = [tuple(map(float, lines[i + 1 + k].split()[:2])) for k in range(n)]
            i += n
        i += 1
    return t, pts, vel


def main():
    if len(sys.argv) not in (2, 6):
        sys.exit(__doc__)
    box = list(map(float, sys.argv[2:])) if len(sys.argv) == 6 else None
    files = sorted(glob.glob(sys.argv[1] + "/particles_*.vtk"))
    if not files:
        sys.exit("no particles_*.vtk in " + sys.argv[1])
    for f in files:
        t, p, v = read(f)
        speed = [math.hypot(*u) for u in v]
        k = max(range(len(speed)), key=lambda i: speed[i])
        line = "t = %.3f s: max |u| = %.4f m/s at (%.3f, %.3f)" % (t, speed[k], *p[k])
        if box:
            inside = [s for s, x in zip(speed, p)
                      if box[0] < x[0] < box[1] and box[2] < x[1] < box[3]]
            line += ", mean in the box %.4f m/s" % (sum(inside) / max(1, len(inside)))
        print(line)


main()
