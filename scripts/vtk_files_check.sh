#!/usr/bin/env bash
# The snapshot files as ParaView reads them (docs/SCENE.md, [output]): a serial run and,
# when an MPI build of the runner is given, the same scene on 3 ranks, checked by
# tools/check_vtk_series.py with the `vtk` package's XML readers (installed here in a
# virtual environment, target/vtk-venv, once).
# Usage: scripts/vtk_files_check.sh [MPI_HOULE]   (e.g. target/mpi/release/houle)
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/vtk-venv
if ! "$venv/bin/python" -c "import vtkmodules.vtkIOXML" 2>/dev/null; then
    rm -rf "$venv"
    if ! python3 -m venv "$venv"; then
        # Debian's python3 makes a virtual environment only with python3-venv (ensurepip)
        echo "vtk_files_check: installing python3-venv" >&2
        sudo=()
        [ "$(id -u)" -eq 0 ] || sudo=(sudo)
        "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
        "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
            --no-install-recommends python3-venv
        rm -rf "$venv"
        python3 -m venv "$venv"
    fi
    "$venv/bin/pip" install --quiet vtk
fi
out=target/vtk-files
rm -rf "$out" && mkdir -p "$out"
# the still tank with a plate (1,575 particles), here no-slip (with the laminar viscosity),
# a snapshot every 0.05 s to 0.2 s with the vorticity among the fields
sed -e 's/^probe_interval = 0.05/probe_interval = 0.05\nvtk_interval = 0.05\nfields = ["velocity", "density", "pressure", "id", "vorticity"]/' \
    -e 's/^viscosity = { artificial = 0.01 }/viscosity = { artificial = 0.01, laminar = 1e-6 }/' \
    -e 's/^name = "plate"/name = "plate"\nwall = "no_slip"/' \
    tests/data/plate_still_tank.toml > "$out/scene.toml"
grep -q '^vtk_interval' "$out/scene.toml"
grep -q '^wall = "no_slip"' "$out/scene.toml"
grep -q 'laminar = 1e-6' "$out/scene.toml"
n=$(target/release/houle run "$out/scene.toml" --out "$out/serial" --end-time 0.2 --quiet \
    && grep '^particles' "$out/serial/work.toml" | sed 's/.*= //')
"$venv/bin/python" tools/check_vtk_series.py "$out/serial" "$n" 1
if [ -n "${1:-}" ]; then
    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 RAYON_NUM_THREADS=1 \
        timeout --kill-after=10 300 mpirun -np 3 --oversubscribe --bind-to none \
        "$1" run "$out/scene.toml" --out "$out/mpi" --end-time 0.2 --mpi --quiet
    "$venv/bin/python" tools/check_vtk_series.py "$out/mpi" "$n" 1
    # the 3 ranks' snapshots hold the serial run's values, particle by particle (by id),
    # bit for bit: the vorticity too, whose sums run over the halo across the slabs
    python3 - "$out" <<'PY'
import os, sys
sys.path.insert(0, "tools")
import vtp
out = sys.argv[1]
last = sorted(f for f in os.listdir(f"{out}/serial") if f.endswith(".vtp") and f.startswith("particles_"))[-1]
serial = vtp.read(f"{out}/serial/{last}")
par = [vtp.read(f"{out}/mpi/{last[:-4]}_rank{r}.vtp") for r in range(3)]
def by_id(snaps):
    return {i: tuple(s.arrays[k][j] for k in ("velocity", "pressure", "vorticity"))
            for s in snaps for j, i in enumerate(s.arrays["id"])}
a, b = by_id([serial]), by_id(par)
assert a == b, "the MPI snapshot's values differ from the serial run's"
assert any(v[2] != 0.0 for v in a.values()), "no vorticity at all"
print(f"{last}: the 3 ranks' pieces hold the serial run's velocity, pressure and vorticity, bit for bit ({len(a)} particles)")
PY
fi
