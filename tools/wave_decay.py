#!/usr/bin/env python3
"""The wave height along the study's wave channel, per kernel and resolution (the wave
channel issue's must-show 2): a table and a PNG from the study's cached runs.

    tools/wave_decay.py [--runs r10_gaussian_1.33,r20_wendland_1.5,...] [--out PNG] [--record CSV]

For each run out/study/wc/RUN/threads_1/probes.csv (or threads_2) (`python3 tools/study.py --cases wc
--only RUN` makes it) the first-harmonic height at the 16 gauges from L/2 to 2L over the
study's window, as tools/study_cases.py's WaveChannel fits it, over Biésel's height; the
decay per wavelength (1 − exp(L s), s the least-squares slope of ln H) and over two
wavelengths; the particles per wave height and per wavelength. The heights of every
cached run are recorded in --record (docs/data/wave_decay.csv: run, x, height, wavelength,
Biésel's height, one row per gauge), replacing that run's rows; a run not cached is read
from there (the study's cache, out/study, is not in git and some runs take hours), and
skipped with a note when it is in neither. The PNG needs matplotlib.
"""
import argparse, math, os, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_cases  # noqa: E402
import wave_heights  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RUNS = [f"r{r}_{k}" for k in ("gaussian_1.33", "wendland_1.5") for r in (10, 20, 40, 80)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", default=",".join(RUNS))
    ap.add_argument("--out")
    ap.add_argument("--record", default=os.path.join(ROOT, "docs/data/wave_decay.csv"))
    a = ap.parse_args()
    case = study_cases.CASES["wc"]
    recorded = read_record(a.record)
    rows = []
    for run in a.runs.split(","):
        got = cached_heights(case, run)
        if got is not None:
            recorded[run] = got
        elif run in recorded:
            print(f"{run}: not cached, read from {os.path.relpath(a.record, ROOT)}")
            got = recorded[run]
        else:
            print(f"{run}: neither cached nor in {os.path.relpath(a.record, ROOT)}, skipped")
            continue
        xs, hs, wavelength, biesel = got
        s = wave_heights.slope([(x, math.log(h)) for x, h in zip(xs, hs)])
        per_l = 1 - math.exp(s * wavelength)
        ratio = int(run.split("_")[0][1:])
        dx = case.depth / ratio
        rows.append((run, ratio, xs, hs, wavelength, biesel, per_l))
        print(f"| {run} | {biesel / dx:.1f} / {wavelength / dx:.0f} | {100 * (hs[0] / biesel - 1):+.2f} % | "
              f"{100 * (hs[-1] / biesel - 1):+.2f} % | {100 * per_l:.2f} % | {100 * (1 - (1 - per_l) ** 2):.2f} % |")
    write_record(a.record, recorded)
    if a.out and rows:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 4.2))
        colours = {10: "tab:red", 20: "tab:orange", 40: "tab:green", 80: "tab:blue"}
        for run, ratio, xs, hs, wavelength, biesel, per_l in rows:
            style = "-" if "gaussian" in run else "--"
            ax.plot([x / wavelength for x in xs], [h / biesel for h in hs], style, marker="o", ms=3,
                    color=colours.get(ratio, "k"),
                    label=f"{run.split('_', 1)[1].replace('_', ' ')}, d/dx = {ratio}: {100 * per_l:.2f} %/L")
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_xlabel("distance from the paddle / L")
        ax.set_ylabel("H / H Biésel")
        ax.set_title("1.224 Hz wave channel (α = 0.01): height along the channel")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(a.out, dpi=120)
        print(f"wrote {a.out}")
    return 0


def cached_heights(case, run):
    """(gauge x, first-harmonic heights, wavelength, Biésel's height) of a finished cached
    run, or None."""
    # the study's runs give the same probes bit for bit on every thread count
    for t in (1, 2):
        probes = os.path.join(ROOT, "out/study/wc", run, f"threads_{t}", "probes.csv")
        if os.path.exists(probes):
            break
    else:
        return None
    last = open(probes).read().rstrip("\n").rsplit("\n", 1)[-1].split(",")[0]
    if float(last) < case.window[1] - 1e-9:
        print(f"{run}: not finished ({probes} ends at t = {last} s)")
        return None
    return case.heights(os.path.dirname(probes))


def read_record(path):
    """{run: (xs, heights, wavelength, Biésel's height)} from the record, {} without one."""
    out = {}
    if not os.path.exists(path):
        return out
    with open(path) as f:
        next(f)
        for line in f:
            run, x, h, wavelength, biesel = line.strip().split(",")
            xs, hs, _, _ = out.setdefault(run, ([], [], float(wavelength), float(biesel)))
            xs.append(float(x))
            hs.append(float(h))
    return out


def write_record(path, recorded):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write("run,x_m,height_m,wavelength_m,biesel_height_m\n")
        for run in sorted(recorded):
            xs, hs, wavelength, biesel = recorded[run]
            for x, h in zip(xs, hs):
                f.write(f"{run},{x!r},{h!r},{wavelength!r},{biesel!r}\n")


if __name__ == "__main__":
    sys.exit(main())
