#!/usr/bin/env python3
"""The paddle's reflection coefficient in a channel closed by a wall (issue 11, must show 3;
docs/VALIDATION.md, "Wave channel", active absorption).

Usage: python3 tools/paddle_reflection.py FREQ RUN [REFERENCE] [--early T0,T1]
                                         [--gauges g_0,g_4,g_9] [--periods 4]

RUN, REFERENCE: output directories of `houle run` (probes.csv with the elevation gauges and
the `paddle` probe; scene.toml for the gauges' x). REFERENCE is the same channel with a
damping zone instead of the wall (the paddle's own wave, nothing returning).

In windows of --periods periods, Mansard & Funke (1980) on three gauges give the complex
amplitudes A_I (leaving the paddle) and A_R (returning to it) at x = 0. The paddle's
reflection coefficient is the change of the wave leaving the paddle that the returning wave
causes, over the returning wave:
  R_p = |A_I(window) - A_I(early)| / |A_R(window)|   (the run's own early window, before
                                                       the wall's reflection is back)
  R_p = |A_I(window) - A_I,ref(window)| / |A_R(window)|  (against REFERENCE)
A rigid paddle re-reflects the returning wave (R_p near 1), a perfectly absorbing one lets
it out (R_p = 0). Python 3.11, no packages.
"""
import cmath
import math
import sys
import tomllib


def load(d):
    rows = open(d + "/probes.csv").read().split("\n")
    names = rows[0].split(",")
    cols = {n: [] for n in names}
    for r in rows[1:]:
        if r.strip():
            for n, v in zip(names, r.split(",")):
                cols[n].append(float(v))
    return cols


def gauge_x(d, name):
    scene = tomllib.load(open(d + "/scene.toml", "rb"))
    base, _, idx = name.rpartition("_")
    for p in scene["probe"]:
        if p["name"] == base and isinstance(p.get("x"), dict):
            x = p["x"]
            return x["start"] + int(idx) * x["spacing"]
        if p["name"] == name:
            return p["x"]
    sys.exit(f"no gauge {name} in {d}/scene.toml")


def wavenumber(f, h, g=9.81):
    w = 2 * math.pi * f
    k = w * w / g
    for _ in range(100):
        t = math.tanh(k * h)
        k -= (g * k * t - w * w) / (g * t + g * k * h / math.cosh(k * h) ** 2)
    return k


def solve3(m, r):
    """Gaussian elimination, 3 x 3."""
    a = [row[:] + [v] for row, v in zip(m, r)]
    for i in range(3):
        p = max(range(i, 3), key=lambda j: abs(a[j][i]))
        a[i], a[p] = a[p], a[i]
        for j in range(i + 1, 3):
            f = a[j][i] / a[i][i]
            a[j] = [x - f * y for x, y in zip(a[j], a[i])]
    s = [0.0] * 3
    for i in (2, 1, 0):
        s[i] = (a[i][3] - sum(a[i][j] * s[j] for j in range(i + 1, 3))) / a[i][i]
    return s


def harmonic(t, e, w):
    """A with e ~ c + Re(A e^{iwt}), least squares."""
    m = [[0.0] * 3 for _ in range(3)]
    r = [0.0] * 3
    for ti, ei in zip(t, e):
        b = (1.0, math.cos(w * ti), math.sin(w * ti))
        for i in range(3):
            r[i] += b[i] * ei
            for j in range(3):
                m[i][j] += b[i] * b[j]
    s = solve3(m, r)
    return complex(s[1], -s[2])


def mansard_funke(a, x, k):
    s = sum(cmath.exp(2j * k * xp) for xp in x)
    det = 9.0 - abs(s) ** 2
    p = sum(cmath.exp(1j * k * xp) * ap for xp, ap in zip(x, a))
    q = sum(cmath.exp(-1j * k * xp) * ap for xp, ap in zip(x, a))
    return (3 * p - s * q) / det, (3 * q - s.conjugate() * p) / det


def separate(run, gauges, x, f, k, t0, t1):
    idx = [i for i, t in enumerate(run["time"]) if t0 <= t < t1]
    t = [run["time"][i] for i in idx]
    a = [harmonic(t, [run[g][i] for i in idx], 2 * math.pi * f) for g in gauges]
    return mansard_funke(a, x, k)


def main():
    args = sys.argv[1:]
    opts = {"--early": None, "--gauges": "g_0,g_4,g_9", "--periods": "4"}
    pos = []
    while args:
        a = args.pop(0)
        if a in opts:
            opts[a] = args.pop(0)
        elif a.startswith("--"):
            sys.exit(__doc__)
        else:
            pos.append(a)
    if len(pos) not in (2, 3):
        sys.exit(__doc__)
    f = float(pos[0])
    run = load(pos[1])
    ref = load(pos[2]) if len(pos) == 3 else None
    gauges = opts["--gauges"].split(",")
    x = [gauge_x(pos[1], g) for g in gauges]
    scene = tomllib.load(open(pos[1] + "/scene.toml", "rb"))
    depth = max(b["max"][1] for b in scene["fluid_box"]) - scene["tank"]["min"][1]
    k = wavenumber(f, depth)
    w = float(opts["--periods"]) / f
    early = None
    if opts["--early"]:
        e0, e1 = map(float, opts["--early"].split(","))
        early = separate(run, gauges, x, f, k, e0, e1)[0]
        print(f"early window {e0}-{e1} s: H_I {2e3 * abs(early):.2f} mm")
    print(f"gauges {gauges} at x = {[round(v, 4) for v in x]} m, L = {2 * math.pi / k:.4f} m")
    print("| window (s) | H_I (mm) | H_R (mm) | R_p (early) | R_p (reference) | paddle (mm) |")
    print("|---|---|---|---|---|---|")
    t = e1 if early is not None else 0.0
    end = run["time"][-1]
    while t + w <= end + 1e-9:
        ai, ar = separate(run, gauges, x, f, k, t, t + w)
        rp_e = f"{abs(ai - early) / abs(ar):.3f}" if early is not None else "–"
        rp_r = "–"
        if ref is not None and t + w <= ref["time"][-1] + 1e-9:
            bi, _ = separate(ref, gauges, x, f, k, t, t + w)
            rp_r = f"{abs(ai - bi) / abs(ar):.3f}"
        pad = [p for tt, p in zip(run["time"], run["paddle"]) if t <= tt < t + w]
        print(
            f"| {t:.2f}–{t + w:.2f} | {2e3 * abs(ai):.2f} | {2e3 * abs(ar):.2f} | {rp_e} | "
            f"{rp_r} | {1e3 * min(pad):+.2f} … {1e3 * max(pad):+.2f} |"
        )
        t += w


if __name__ == "__main__":
    main()
