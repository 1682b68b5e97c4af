#!/usr/bin/env python3
"""The seed's Figure 7 from runs of scripts/plate_validation.sh: for each run directory,
|R| by the envelope (analysis "R") and by Mansard & Funke (analysis "R_mf") on the same
run, |T| = the downstream incident height (analysis "T") over the upstream one, next to
linear theory (`houle plate-theory`, the thin plate); the vertical force's first harmonic
over the same window against the theory's heave force for the measured incident amplitude.

    tools/plate_reflection.py HOULE DIR... [--png FILE] [--json FILE]

Where the empty channel of a run was run too (scripts/plate_validation.sh with EMPTY=1:
the directory empty_<name> beside <name>), its own ratio of the downstream to the upstream
incident height (the channel's decay between the arrays, tau) calibrates |T|: T / tau,
the transmission of the plate alone; the empty channel's reflection (the damping zone's)
is given too.

Prints a markdown table. The PNG (matplotlib, if installed) draws the theory's curve over
0.6-2.0 Hz and each run's points.
"""

import json
import math
import os
import re
import subprocess
import sys

RHO, G = 1000.0, 9.81


def theory(houle, f):
    out = subprocess.run(
        [houle, "plate-theory", "--depth", "0.2", "--submergence", "0.05", "--length", "0.25",
         "--frequency", str(f), "--json"],
        check=True, capture_output=True, text=True,
    ).stdout
    return json.loads(out)


def key(text, name):
    m = re.search(rf"(?m)^{name} = ([^\s#]+)", text)
    return float(m.group(1))


def harmonic(probes, column, f, t0, t1):
    """Amplitude of the first harmonic of a probes.csv column over [t0, t1)."""
    with open(probes) as fh:
        header = fh.readline().strip().split(",")
        j = header.index(column)
        ts, ys = [], []
        for line in fh:
            r = line.split(",")
            t = float(r[0])
            if t0 <= t < t1:
                ts.append(t)
                ys.append(float(r[j]))
    m = sum(ys) / len(ys)
    w = 2 * math.pi * f
    c = sum((y - m) * math.cos(w * t) for t, y in zip(ts, ys)) * 2 / len(ys)
    s = sum((y - m) * math.sin(w * t) for t, y in zip(ts, ys)) * 2 / len(ys)
    return math.hypot(c, s)


def run(houle, d):
    text = open(f"{d}/input.toml").read()
    f, dx, amp = key(text, "frequency"), key(text, "dx"), key(text, "amplitude")
    window = [float(x) for x in re.search(r"(?m)^window = \[(.*)\]", text).group(1).split(",")]
    a = json.load(open(f"{d}/analysis.json"))
    for name in ("R", "R_mf", "T"):
        if "error" in a[name]:
            sys.exit(f"{d}: analysis {name}: {a[name]['error']}")
    th = theory(houle, f)
    hi = a["R"]["incident_height"]
    fy = harmonic(f"{d}/probes.csv", "F_y", f, *window)
    heave = math.hypot(*th["heave"]) * RHO * G * hi / 2
    wall = open(f"{d}/wall_seconds").read().strip() if os.path.exists(f"{d}/wall_seconds") else "?"
    head, base = os.path.split(os.path.normpath(d))
    empty = os.path.join(head, "empty_" + base)
    tau = r_empty = None
    if os.path.exists(f"{empty}/analysis.json"):
        e = json.load(open(f"{empty}/analysis.json"))
        tau = e["T"]["incident_height"] / e["R"]["incident_height"]
        r_empty = e["R"]["reflection_coefficient"]
    return {
        "tau_empty": tau, "R_empty": r_empty,
        "dir": d, "frequency": f, "dx": dx, "amplitude": amp, "window": window,
        "R_envelope": a["R"]["reflection_coefficient"], "R_mansard_funke": a["R_mf"]["reflection_coefficient"],
        "T": a["T"]["incident_height"] / hi, "incident_height": hi,
        "R_theory": th["reflection_coefficient"], "T_theory": th["transmission_coefficient"],
        "force_y": fy, "force_y_theory": heave, "wall_seconds": wall,
    }


def main():
    args = sys.argv[1:]
    png = jsn = None
    if "--png" in args:
        i = args.index("--png")
        png = args[i + 1]
        del args[i:i + 2]
    if "--json" in args:
        i = args.index("--json")
        jsn = args[i + 1]
        del args[i:i + 2]
    houle, dirs = args[0], args[1:]
    rows = [run(houle, d) for d in dirs]
    print("| f (Hz) | depth/dx | paddle a (mm) | H_i (mm) | R envelope | R Mansard-Funke | R theory | "
          "envelope − theory | T | T theory | R² + T² | empty channel: tau, R | T / tau | "
          "F_y (N/m) | F_y theory (N/m) | wall (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['frequency']} | {0.2 / r['dx']:.0f} | {r['amplitude'] * 1e3:.2f} | "
              f"{r['incident_height'] * 1e3:.2f} | {r['R_envelope']:.3f} | {r['R_mansard_funke']:.3f} | "
              f"{r['R_theory']:.3f} | {r['R_envelope'] - r['R_theory']:+.3f} | {r['T']:.3f} | "
              f"{r['T_theory']:.3f} | {r['R_envelope'] ** 2 + r['T'] ** 2:.3f} | "
              + (f"{r['tau_empty']:.3f}, {r['R_empty']:.3f} | {r['T'] / r['tau_empty']:.3f} | "
                 if r["tau_empty"] else "| | ")
              + f"{r['force_y']:.2f} | "
              f"{r['force_y_theory']:.2f} | {r['wall_seconds']} |")
    if jsn:
        json.dump(rows, open(jsn, "w"), indent=1)
    if png:
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("plate_reflection.py: no matplotlib, no PNG", file=sys.stderr)
            return
        fs = [0.6 + 0.02 * i for i in range(71)]
        ths = [theory(houle, f) for f in fs]
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        ax.plot(fs, [t["reflection_coefficient"] for t in ths], "k-", label="|R| linear theory")
        ax.plot(fs, [t["transmission_coefficient"] for t in ths], "k--", label="|T| linear theory")
        for amp in sorted({r["amplitude"] for r in rows}):
            for dx in sorted({r["dx"] for r in rows}):
                sel = [r for r in rows if r["amplitude"] == amp and r["dx"] == dx]
                if not sel:
                    continue
                lab = f"a = {amp * 1e3:g} mm, depth/dx = {0.2 / dx:.0f}"
                ax.plot([r["frequency"] for r in sel], [r["R_envelope"] for r in sel], "o",
                        label=f"|R| envelope, {lab}")
                ax.plot([r["frequency"] for r in sel], [r["R_mansard_funke"] for r in sel], "x",
                        label=f"|R| Mansard-Funke, {lab}")
                ax.plot([r["frequency"] for r in sel], [r["T"] for r in sel], "s", mfc="none",
                        label=f"|T|, {lab}")
        ax.set_xlabel("f (Hz)")
        ax.set_ylabel("coefficient")
        ax.set_ylim(0, 1.05)
        ax.set_title("Submerged plate B = 0.25 m, top 0.05 m below the surface, h = 0.2 m")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(png, dpi=120)


if __name__ == "__main__":
    main()
