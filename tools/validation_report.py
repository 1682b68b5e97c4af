#!/usr/bin/env python3
"""Plots and tables for docs/VALIDATION.md from the runner's output.

Reads out/dam_break/probes.csv (scenes/dam_break.toml) and out/martin_moyce/probes.csv
(scenes/martin_moyce.toml), and the experimental data in tests/data. Writes
docs/img/dam_break_pressure.png and docs/img/martin_moyce_front.png and prints the tables.
Run through scripts/validate.sh.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
G = 9.81


def read_probes(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    head = rows[0]
    cols = {h: [float(r[i]) for r in rows[1:]] for i, h in enumerate(head)}
    return cols


def interp(x, xs, ys):
    for i in range(len(xs) - 1):
        if xs[i] <= x <= xs[i + 1]:
            return ys[i] + (ys[i + 1] - ys[i]) * (x - xs[i]) / (xs[i + 1] - xs[i])
    return float("nan")


def window_mean(x, xs, ys, half):
    sel = [y for t, y in zip(xs, ys) if abs(t - x) <= half]
    return sum(sel) / len(sel) if sel else float("nan")


def dam_break():
    H, rho = 0.6, 1000.0
    p = read_probes(os.path.join(ROOT, "out/dam_break/probes.csv"))
    s = math.sqrt(G / H)
    T = [t * s for t in p["time"]]
    P1 = [v / (rho * G * H) for v in p["p1"]]
    P012 = [v / (rho * G * H) for v in p["p1_012"]]
    exp_t, exp_p = [], []
    with open(os.path.join(ROOT, "tests/data/buchner_2002_P1.csv")) as f:
        for r in list(csv.reader(f))[1:]:
            exp_t.append(float(r[0]))
            exp_p.append(float(r[1]))
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(T, P1, lw=0.4, color="0.7", label="Houle p1 (0.16 m), raw samples every 1 ms")
    half = 0.05
    Ts = [x / 100 for x in range(200, int(T[-1] * 100))]
    ax.plot(Ts, [window_mean(x, T, P1, half) for x in Ts], color="C0",
            label="Houle p1 (0.16 m), mean over ±0.05 in t√(g/H)")
    ax.plot(Ts, [window_mean(x, T, P012, half) for x in Ts], color="C2",
            label="Houle p1_012 (0.12 m), same mean")
    ax.plot(exp_t, exp_p, "k.", ms=4, label="Buchner 2002, P1 (experiment)")
    ax.set_xlim(2.0, min(7.0, T[-1]))
    ax.set_ylim(-0.5, 2.0)
    ax.set_xlabel("t √(g/H)")
    ax.set_ylabel("p / (ρ g H)")
    ax.set_title("Dam break H = 0.6 m, dx = 0.012 m (5000 particles): right-wall pressure")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(ROOT, "docs/img/dam_break_pressure.png"), dpi=110)
    print("| t√(g/H) | experiment P1 | Houle p1 (0.16 m) | Houle p1_012 (0.12 m) |")
    print("|---|---|---|---|")
    for x in [2.55, 2.62, 2.77, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 5.84, 6.2]:
        if x > T[-1]:
            continue
        e = interp(x, exp_t, exp_p)
        print(f"| {x:.2f} | {e:.2f} | {window_mean(x, T, P1, half):.2f} | {window_mean(x, T, P012, half):.2f} |")
    rise = next(t for t, v in zip(T, P1) if v >= 0.1)
    rise_e = next(t for t, v in zip(exp_t, exp_p) if t > 2.0 and v >= 0.1)
    print(f"\nfirst sample with p1 >= 0.1 rho g H: t√(g/H) = {rise:.3f} (experiment {rise_e:.3f})")


def martin_moyce():
    a = 0.05715
    p = read_probes(os.path.join(ROOT, "out/martin_moyce/probes.csv"))
    s = math.sqrt(2 * G / a)
    T = [t * s for t in p["time"]]
    Z = [x / a for x in p["front"]]
    ref = []
    with open(os.path.join(ROOT, "tests/data/martin_moyce_1952_n2_2_front.txt")) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            ref.append(tuple(map(float, line.split())))
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.plot(T, Z, color="C0", label="Houle, dx = a/40")
    ax.plot([r[0] for r in ref], [r[1] for r in ref], "ks", ms=4, label="Martin & Moyce 1952 (n² = 2)")
    ax.plot([0, 3.3], [1, 1 + 2 * 3.3], "--", color="0.6", lw=0.8, label="Ritter (shallow water, Z = 1 + 2T)")
    ax.axvspan(1, 3, color="0.93")
    ax.set_xlim(0, 3.4)
    ax.set_ylim(1, 5)
    ax.set_xlabel("T = t √(2g/a)")
    ax.set_ylabel("Z = x_front / a")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(ROOT, "docs/img/martin_moyce_front.png"), dpi=110)
    print("\n| T | experiment Z | Houle Z | error |")
    print("|---|---|---|---|")
    for t, z in ref:
        if 1 <= t <= 3:
            zs = interp(t, T, Z)
            print(f"| {t:.2f} | {z:.2f} | {zs:.3f} | {100 * (zs - z) / z:+.1f} % |")


if __name__ == "__main__":
    dam_break()
    martin_moyce()
    sys.exit(0)
