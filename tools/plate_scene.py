#!/usr/bin/env python3
"""The seed's plate channel (scenes/plate_channel.toml) at one frequency, resolution and
paddle amplitude, for scripts/plate_validation.sh.

    tools/plate_scene.py SCENE FREQUENCY DX AMPLITUDE [ROUND_TRIPS] [--lead X] [--length L]
        > input.toml

--lead moves the plate (its leading edge to X m from the piston, the scene's 1.875 by
default), --length shortens or lengthens the channel (the tank and the water end at L m;
the damping zone stays the last wavelength): a shorter channel costs less and its
plate-paddle round trips are shorter. `--lead auto` puts the first upstream gauge one depth
from the piston (at least 1.0 m for the plate's lead, on a 0.05 m grid: the plate's faces
stay on the particle lattice); `--length auto` leaves one wavelength of damping past the
last downstream gauge (on a 0.1 m grid). --no-plate: the same channel, gauges and analyses
without the plate (and its force probe): the empty channel's own decay between the two
arrays, to calibrate |T| against.

Linear theory (depth 0.2 m) gives the wavelength L and the group velocity cg. The gauges:
15 upstream every L/24 (a span of 7/12 L, at least the half wavelength the envelope method
needs), the last one depth (0.2 m) before the plate's leading edge, out of its evanescent
field; 15 downstream every L/24 from 0.2 m past the trailing edge. Mansard & Funke on the
upstream gauges 0, 2 and 7 (spacings L/12 and 7L/24, far from the method's singularities).

The window: the reflection between the plate and the paddle fills in over round trips of
2 x_plate / cg (5 s at 1.224 Hz). It starts after the ramp (two periods), the front's
travel to the plate, ROUND_TRIPS (default 2) round trips and two more periods, rounded up
to a whole number of periods from t = 0, and lasts six periods.
Prints the scene; the window and the run's end on stderr as `window T0 T1`.
"""

import argparse
import math
import re
import sys

DEPTH, G = 0.2, 9.81
LEAD, TRAIL = 1.875, 2.125  # the plate's ends in the scene (m)


def linear(f):
    w = 2 * math.pi * f
    k = w * w / G / math.sqrt(math.tanh(w * w / G * DEPTH))
    for _ in range(60):
        t = math.tanh(k * DEPTH)
        k -= (G * k * t - w * w) / (G * t + G * k * DEPTH * (1 - t * t))
    cg = 0.5 * w / k * (1 + 2 * k * DEPTH / math.sinh(2 * k * DEPTH))
    return 2 * math.pi / k, cg


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scene")
    ap.add_argument("frequency", type=float)
    ap.add_argument("dx", type=float)
    ap.add_argument("amplitude", type=float)
    ap.add_argument("round_trips", type=int, nargs="?", default=2)
    ap.add_argument("--lead", default=str(LEAD))
    ap.add_argument("--length")
    ap.add_argument("--no-plate", action="store_true")
    a = ap.parse_args()
    scene, f, dx, amp, trips = a.scene, a.frequency, a.dx, a.amplitude, a.round_trips
    L, cg = linear(f)
    T = 1 / f
    n = 15
    s = L / 24
    if a.lead == "auto":
        lead = max(1.0, math.ceil((2 * DEPTH + (n - 1) * s) / 0.05 - 1e-9) * 0.05)
    else:
        lead = float(a.lead)
    trail = lead + (TRAIL - LEAD)
    up0 = lead - DEPTH - (n - 1) * s
    dn0 = trail + DEPTH
    if up0 < DEPTH - 1e-9:
        sys.exit(f"plate_scene.py: --lead {lead} puts the first gauge {up0:.3f} m from the "
                 f"piston, less than one depth (at {f} Hz the gauges span {(n - 1) * s:.3f} m)")
    length = None
    if a.length == "auto":
        length = math.ceil((dn0 + (n - 1) * s + L) / 0.1 - 1e-9) * 0.1
    elif a.length is not None:
        length = float(a.length)
    t0 = 2 * T + lead / cg + trips * 2 * lead / cg + 2 * T
    t0 = math.ceil(t0 / T) * T
    t1 = t0 + 6 * T
    text = open(scene).read()
    subs = [
        (r"(?m)^end_time = .*$", f"end_time = {t1 + 0.05:.3f}"),
        (r"(?m)^dx = .*$", f"dx = {dx}"),
        (r"(?m)^amplitude = .*$", f"amplitude = {amp}"),
        (r"(?m)^frequency = .*$", f"frequency = {f}"),
        (r"(?m)^window = .*$", f"window = [{t0:.4f}, {t1:.4f}]"),
        (
            r'(?m)^(name = "g"\nkind = "elevation"\n)x = .*$',
            rf"\g<1>x = {{ start = {up0:.5f}, spacing = {s:.5f}, count = {n} }}",
        ),
        (
            r'(?m)^(name = "t"\nkind = "elevation"\n)x = .*$',
            rf"\g<1>x = {{ start = {dn0:.5f}, spacing = {s:.5f}, count = {n} }}",
        ),
    ]
    if lead != LEAD:
        subs.append((rf"(?m)^min = \[{LEAD}, ", f"min = [{lead:.5f}, "))
        subs.append((rf"(?m)^max = \[{TRAIL}, ", f"max = [{trail:.5f}, "))
    if length is not None:
        if length < dn0 + (n - 1) * s + L - 1e-9:
            sys.exit(f"plate_scene.py: --length {length} leaves less than a wavelength of "
                     "damping past the downstream gauges")
        subs.append((r"(?m)^max = \[5\.0, 0\.4\]$", f"max = [{round(length, 2)}, 0.4]"))
        subs.append((r"(?m)^max = \[5\.0, 0\.2\]$", f"max = [{round(length, 2)}, 0.2]"))
    for pat, rep in subs:
        text, k = re.subn(pat, rep, text)
        if k == 0:
            sys.exit(f"plate_scene.py: {pat!r} not found in {scene}")

    if a.no_plate:
        for table in (r"\[\[plate\]\]\n", r'\[\[probe\]\]\nname = "F"\n'):
            text, k = re.subn(rf"(?s){table}.*?\n\n", "", text, count=1)
            if k == 0:
                sys.exit(f"plate_scene.py: {table!r} not found in {scene}")

    def gauges(prefix):
        return "gauges = [" + ", ".join(f'"{prefix}_{i}"' for i in range(n)) + "]"

    # the analyses' gauge lists, in the order R (upstream envelope), R_mf, T (downstream)
    lists = iter([gauges("g"), 'gauges = ["g_0", "g_2", "g_7"]', gauges("t")])
    text = re.sub(r"(?m)^gauges = .*$", lambda _: next(lists), text)
    print(text, end="")
    print(f"window {t0:.4f} {t1:.4f}", file=sys.stderr)


if __name__ == "__main__":
    main()
