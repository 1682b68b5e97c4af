#!/usr/bin/env python3
"""The force on the plate under waves (issue 12, "must show" 5): the `force` probe's F_y
and F_moment of a plate-channel run over its analysis window, with their first harmonics
and the linear theory's heave force and pitch moment for the run's measured incident
height (`houle plate-theory`, the seed's plate), drawn as mean ± amplitude.

    tools/plate_force.py HOULE DIR --out FILE.png [--submergence 0.05]

Prints the amplitudes; needs matplotlib for the PNG (`pip install --user matplotlib`).
"""

import argparse
import json
import math
import re
import subprocess

RHO, G = 1000.0, 9.81


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("houle")
    ap.add_argument("dir")
    ap.add_argument("--out", required=True)
    ap.add_argument("--submergence", type=float, default=0.05)
    a = ap.parse_args()
    text = open(f"{a.dir}/input.toml").read()
    f = float(re.search(r"(?m)^frequency = ([^\s#]+)", text).group(1))
    t0, t1 = (float(x) for x in re.search(r"(?m)^window = \[(.*)\]", text).group(1).split(","))
    hi = json.load(open(f"{a.dir}/analysis.json"))["R"]["incident_height"]
    th = json.loads(subprocess.run(
        [a.houle, "plate-theory", "--depth", "0.2", "--submergence", str(a.submergence),
         "--length", "0.25", "--frequency", str(f), "--json"],
        check=True, capture_output=True, text=True).stdout)
    with open(f"{a.dir}/probes.csv") as fh:
        head = fh.readline().strip().split(",")
        jy, jm = head.index("F_y"), head.index("F_moment")
        rows = [[float(v) for v in l.split(",")] for l in fh if l.strip()]
    rows = [r for r in rows if t0 <= r[0] < t1]
    ts = [r[0] for r in rows]
    w = 2 * math.pi * f
    out = {}
    fig = None
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(2, 1, figsize=(7.0, 5.2), sharex=True)
    except ImportError:
        print("plate_force.py: no matplotlib, no PNG")
    for k, (j, name, unit, load) in enumerate(
            [(jy, "F_y", "N/m", "heave"), (jm, "F_moment", "N m/m", "pitch")]):
        ys = [r[j] for r in rows]
        m = sum(ys) / len(ys)
        c = sum((y - m) * math.cos(w * t) for t, y in zip(ts, ys)) * 2 / len(ys)
        s = sum((y - m) * math.sin(w * t) for t, y in zip(ts, ys)) * 2 / len(ys)
        amp = math.hypot(c, s)
        theory = math.hypot(*th[load]) * RHO * G * hi / 2
        out[name] = (m, amp, theory)
        print(f"{name}: mean {m:.3f} {unit}, first harmonic {amp:.3f}, linear theory "
              f"{theory:.3f} ({amp / theory:.2f} of it) for H_i = {hi * 1e3:.2f} mm")
        if fig:
            ax = axes[k]
            ax.plot(ts, ys, "k-", lw=0.8, label=f"{name} (SPH)")
            ax.plot(ts, [m + c * math.cos(w * t) + s * math.sin(w * t) for t in ts], "b--",
                    lw=0.8, label=f"its first harmonic, {amp:.3g}")
            for sign in (1, -1):
                ax.axhline(m + sign * theory, color="r", lw=0.8,
                           label=f"mean ± linear theory, {theory:.3g}" if sign == 1 else None)
            ax.set_ylabel(f"{name} ({unit})")
            ax.legend(fontsize=7, loc="upper right")
    if fig:
        axes[1].set_xlabel("t (s)")
        axes[0].set_title(f"Plate force at {f} Hz, H_i = {hi * 1e3:.1f} mm ({a.dir.rstrip('/')})",
                          fontsize=8)
        fig.tight_layout()
        fig.savefig(a.out, dpi=120)


if __name__ == "__main__":
    main()
