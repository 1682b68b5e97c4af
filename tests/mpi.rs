//! The decomposition does not change the results: a dam break on 1, 2 and 3 MPI ranks, with
//! rebalancing, with host-imposed uneven slabs and with the Verlet integrator (whose previous
//! state migrates too), gives bitwise the same particle states (a fingerprint of every
//! particle's id, position, velocity and density after every step, and every particle's
//! state at the end), the same time steps and the same probe series as the serial library,
//! for the whole run. Load balance: right after every rebalance, max/mean particles per rank
//! is at most 1.05.
//!
//! Needs the Cargo feature `mpi` and `mpirun` (OpenMPI); the MPI host is
//! examples/mpi_check.rs, built here. Run: cargo test --release --features mpi --test mpi
#![cfg(feature = "mpi")]

use std::path::{Path, PathBuf};
use std::process::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// Builds examples/mpi_check (release) and returns its path.
fn mpi_check() -> PathBuf {
    static BUILT: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    BUILT
        .get_or_init(|| {
            let st = Command::new(env!("CARGO"))
                .args([
                    "build",
                    "--release",
                    "--features",
                    "mpi",
                    "--example",
                    "mpi_check",
                ])
                .current_dir(ROOT)
                .status()
                .expect("cargo build");
            assert!(st.success(), "building examples/mpi_check failed");
            // this test runs from <target dir>/release/deps: the example lies beside it, in
            // whichever target directory (CARGO_TARGET_DIR) the run uses
            let exe = std::env::current_exe().expect("the test's own path");
            exe.parent()
                .and_then(Path::parent)
                .expect("<target dir>/release")
                .join("examples/mpi_check")
        })
        .clone()
}

fn tmp(name: &str) -> PathBuf {
    let d = Path::new(ROOT).join("target/test-mpi");
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// The dam break of scenes/dam_break.toml with `dx` and the integrator changed.
fn scene(name: &str, dx: &str, integrator: &str) -> PathBuf {
    let text = std::fs::read_to_string(Path::new(ROOT).join("scenes/dam_break.toml")).unwrap();
    let text: String = text
        .lines()
        .map(|l| {
            if l.starts_with("dx =") {
                format!("dx = {dx}")
            } else if l.starts_with("integrator =") {
                format!("integrator = \"{integrator}\"")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let p = tmp(name);
    std::fs::write(&p, text).unwrap();
    p
}

struct Run {
    log: String,
    stderr: String,
}

/// Runs mpi_check serially (ranks = 0) or under mpirun with `ranks` ranks.
fn run(ranks: usize, threads: usize, scene: &Path, out: &str, extra: &[&str]) -> Run {
    let exe = mpi_check();
    let out = tmp(out);
    let mut cmd = if ranks == 0 {
        let mut c = Command::new(&exe);
        c.arg("--serial");
        c
    } else {
        let mut c = mpirun(ranks);
        c.arg(&exe);
        c
    };
    cmd.arg(scene)
        .arg("--out")
        .arg(&out)
        .args(extra)
        .env("RAYON_NUM_THREADS", threads.to_string());
    let o = cmd.output().expect("mpirun (install openmpi-bin)");
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(o.status.success(), "{ranks} ranks failed:\n{stderr}");
    Run {
        log: std::fs::read_to_string(&out).unwrap(),
        stderr,
    }
}

/// First differing line between two runs, for the failure message.
fn first_difference(a: &str, b: &str) -> String {
    for (i, (x, y)) in a.lines().zip(b.lines()).enumerate() {
        if x != y {
            return format!("line {}:\n  serial: {x}\n  mpi:    {y}", i + 1);
        }
    }
    format!(
        "lengths differ: {} vs {} lines",
        a.lines().count(),
        b.lines().count()
    )
}

fn worst_imbalance(stderr: &str) -> f64 {
    let key = "worst max/mean after rebalance ";
    let line = stderr
        .lines()
        .find(|l| l.contains(key))
        .expect("summary line");
    let v = &line[line.find(key).unwrap() + key.len()..];
    v.trim().parse().unwrap()
}

fn assert_same(serial: &Run, mpi: &Run, what: &str) {
    assert!(
        serial.log == mpi.log,
        "{what}: differs from the serial run at {}",
        first_difference(&serial.log, &mpi.log)
    );
}

/// The whole 2 s dam break at dx = 0.024 m (1250 particles, about 2400 steps). Out of CI
/// since 2026-12-23, to keep the suite within its time (1, 2 and 3 ranks with rebalancing
/// stay in CI through the Verlet, wave-channel, plate and 3D tests); run by
/// `cargo test --release --features mpi --test mpi -- --ignored`.
#[test]
#[ignore = "long: cargo test --release --features mpi --test mpi -- --ignored"]
fn whole_dam_break_is_bitwise_serial_on_1_2_3_ranks() {
    let sc = scene("coarse_rk2.toml", "0.024", "rk2");
    let serial = run(0, 1, &sc, "coarse_serial.txt", &["--probe-every", "10"]);
    let steps = serial.log.lines().filter(|l| !l.starts_with("p ")).count();
    assert!(steps > 1000, "{steps} steps");
    for (ranks, extra, what) in [
        (1, vec![], "1 rank"),
        (2, vec![], "2 ranks, rebalance every 100 steps (default)"),
        (2, vec!["--rebalance", "0"], "2 ranks, no rebalancing"),
        (
            3,
            vec!["--rebalance", "7"],
            "3 ranks, rebalance every 7 steps",
        ),
        (
            3,
            vec!["--slabs", "0,0.5,0.53,3.2196"],
            "3 ranks, host slabs [0, 0.5), [0.5, 0.53), [0.53, 3.2196]",
        ),
    ] {
        let mut args = vec!["--probe-every", "10"];
        args.extend(extra.iter());
        let name = format!("coarse_{ranks}_{}.txt", what.len());
        let m = run(ranks, 1, &sc, &name, &args);
        assert_same(&serial, &m, what);
        if what.contains("rebalance every") {
            let worst = worst_imbalance(&m.stderr);
            assert!(
                worst <= 1.05,
                "{what}: max/mean particles per rank {worst} > 1.05 after a rebalance"
            );
        }
    }
}

/// Positions set by the host (`--shift 0.5`: the column moved 0.5 m along the tank before
/// the first step, many particles into another rank's slab, which set_positions hands
/// them to): bitwise the serial run on 2 and 3 ranks.
#[test]
fn host_set_positions_are_bitwise_serial_on_2_and_3_ranks() {
    let sc = scene("shift.toml", "0.03", "rk2");
    let args = ["--end-time", "0.1", "--shift", "0.5"];
    let serial = run(0, 1, &sc, "shift_serial.txt", &args);
    for ranks in [2, 3] {
        let m = run(ranks, 1, &sc, &format!("shift_{ranks}.txt"), &args);
        assert_same(
            &serial,
            &m,
            &format!("positions set by the host, {ranks} ranks"),
        );
    }
}

/// Verlet keeps the previous step's state, which migrates with the particle.
#[test]
fn verlet_is_bitwise_serial_on_3_ranks_with_rebalancing() {
    let sc = scene("coarse_verlet.toml", "0.024", "verlet");
    let args = [
        "--end-time",
        "1.0",
        "--probe-every",
        "10",
        "--rebalance",
        "13",
    ];
    let serial = run(0, 1, &sc, "verlet_serial.txt", &args);
    let m = run(3, 1, &sc, "verlet_3.txt", &args);
    assert_same(&serial, &m, "Verlet, 3 ranks");
    assert!(worst_imbalance(&m.stderr) <= 1.05);
}

/// The shipped scene (5000 particles) through the column's collapse, its particles
/// crossing the slab boundary as the surge spreads and the rebalancing moves it, with
/// rayon threads inside each rank. To 0.3 s (about 87 s to 0.6 s on 2 cores; the
/// impact on the right wall, at 0.61 s, is in the ctest MPI dam breaks, to 0.7 s, and in
/// the ignored whole dam break).
#[test]
fn shipped_dam_break_is_bitwise_serial_on_2_ranks_of_2_threads() {
    let sc = Path::new(ROOT).join("scenes/dam_break.toml");
    let args = [
        "--end-time",
        "0.3",
        "--probe-every",
        "5",
        "--rebalance",
        "50",
    ];
    let serial = run(0, 2, &sc, "fine_serial.txt", &args);
    let m = run(2, 2, &sc, "fine_2x2.txt", &args);
    assert_same(&serial, &m, "dam_break.toml, 2 ranks x 2 threads");
    assert!(worst_imbalance(&m.stderr) <= 1.05);
}

/// `mpirun -np RANKS` with what OpenMPI needs here (root, more ranks than cores, no
/// binding) and one rayon thread per rank, killed after 10 minutes (a deadlock between
/// ranks fails the test instead of hanging the suite).
fn mpirun(ranks: usize) -> Command {
    let mut cmd = Command::new("timeout");
    cmd.args([
        "--kill-after=10",
        "600",
        "mpirun",
        "-np",
        &ranks.to_string(),
        "--oversubscribe",
        "--bind-to",
        "none",
    ])
    .env("RAYON_NUM_THREADS", "1")
    .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
    .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    .env("OMPI_MCA_rmaps_base_oversubscribe", "1");
    cmd
}

/// `mpirun -np 3 houle run SCENE --out DIR --mpi` writes the serial runner's probes.csv,
/// byte for byte; a scene that cannot be read fails on every rank (no hang).
#[test]
fn runner_under_mpirun_writes_the_serial_probes() {
    let houle = env!("CARGO_BIN_EXE_houle");
    let sc = scene("runner_coarse.toml", "0.024", "rk2");
    let (ser, par) = (tmp("runner_serial"), tmp("runner_mpi"));
    let st = Command::new(houle)
        .args(["run"])
        .arg(&sc)
        .arg("--out")
        .arg(&ser)
        .args(["--end-time", "0.6", "--quiet", "--threads", "1"])
        .status()
        .unwrap();
    assert!(st.success());
    let o = mpirun(3)
        .arg(houle)
        .arg("run")
        .arg(&sc)
        .arg("--out")
        .arg(&par)
        .args(["--end-time", "0.6", "--mpi"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("1250 particles on 3 ranks"), "{err}");
    let a = std::fs::read_to_string(ser.join("probes.csv")).unwrap();
    let b = std::fs::read_to_string(par.join("probes.csv")).unwrap();
    assert_eq!(a.lines().count(), 602, "header + 601 rows");
    assert!(a == b, "probes.csv differ at {}", first_difference(&a, &b));

    let o = mpirun(2)
        .arg(houle)
        .args(["run", "/nonexistent/scene.toml", "--out"])
        .arg(tmp("runner_missing"))
        .arg("--mpi")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("cannot read scene"), "{err}");
}

/// Snapshots under MPI (`output.vtk_interval`): each rank writes its piece
/// particles_NNNNNN_rankR.vtp, rank 0 the particles_NNNNNN.pvtp naming the three and the
/// time series particles.pvd over the .pvtp files; the pieces together are the serial
/// snapshot, bit for bit (the still tank with a plate that the slabs cut).
#[test]
fn runner_under_mpirun_writes_one_dataset_per_snapshot() {
    let houle = env!("CARGO_BIN_EXE_houle");
    let text =
        std::fs::read_to_string(Path::new(ROOT).join("tests/data/plate_still_tank.toml")).unwrap();
    let sc = tmp("snapshots.toml");
    let text = text.replace(
        "probe_interval = 0.05",
        "probe_interval = 0.05\nvtk_interval = 0.05",
    );
    assert!(text.contains("vtk_interval"));
    std::fs::write(&sc, text).unwrap();
    let (ser, par) = (tmp("snap_serial"), tmp("snap_mpi"));
    let _ = std::fs::remove_dir_all(&par);
    let st = Command::new(houle)
        .arg("run")
        .arg(&sc)
        .arg("--out")
        .arg(&ser)
        .args(["--end-time", "0.1", "--quiet", "--threads", "1"])
        .status()
        .unwrap();
    assert!(st.success());
    let o = mpirun(3)
        .arg(houle)
        .arg("run")
        .arg(&sc)
        .arg("--out")
        .arg(&par)
        .args(["--end-time", "0.1", "--mpi"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let pvd = std::fs::read_to_string(par.join("particles.pvd")).unwrap();
    let by_id = |v: &houle::vtk::Vtp| -> Vec<(u64, [u64; 3], u64)> {
        let id = v.array("id").unwrap();
        let p = v.array("pressure").unwrap();
        let mut rows: Vec<_> = (0..id.len())
            .map(|i| {
                let x = &v.points[3 * i..3 * i + 3];
                (
                    id[i] as u64,
                    [0, 1, 2].map(|a| x[a].to_bits()),
                    p[i].to_bits(),
                )
            })
            .collect();
        rows.sort();
        rows
    };
    for k in 0..3 {
        let name = format!("particles_{k:06}.pvtp");
        assert!(pvd.contains(&format!("file=\"{name}\"")), "{pvd}");
        let pvtp = std::fs::read_to_string(par.join(&name)).unwrap();
        let mut all = houle::vtk::Vtp {
            time: None,
            points: Vec::new(),
            arrays: vec![
                ("id".into(), 1, Vec::new()),
                ("pressure".into(), 1, Vec::new()),
            ],
        };
        for r in 0..3 {
            let piece = format!("particles_{k:06}_rank{r}.vtp");
            assert!(pvtp.contains(&format!("Source=\"{piece}\"")), "{pvtp}");
            let v = houle::vtk::read_vtp(&par.join(&piece)).unwrap();
            assert!(
                !v.points.is_empty(),
                "{piece} is empty: the slabs do not cut the tank"
            );
            all.points.extend_from_slice(&v.points);
            for a in 0..2 {
                let name = all.arrays[a].0.clone();
                all.arrays[a].2.extend_from_slice(v.array(&name).unwrap());
            }
        }
        let one = houle::vtk::read_vtp(&ser.join(format!("particles_{k:06}.vtp"))).unwrap();
        assert!(
            by_id(&all) == by_id(&one),
            "snapshot {k}: the pieces differ from serial"
        );
    }
    assert!(par.join("plates.vtp").exists());
}

/// 3D is the same code: a coarse 3D dam break (2000 particles, five slip walls, corner
/// ghosts in 3D) on 3 ranks with rebalancing every 10 steps.
#[test]
fn dam_break_3d_is_bitwise_serial_on_3_ranks() {
    let text = r#"
dim = 3
end_time = 0.04
[fluid]
gravity = [0.0, 0.0, -9.81]
reference_depth = 0.3
[numerics]
dx = 0.03
kernel = "gaussian"
h_over_dx = 1.33
integrator = "rk2"
cfl = 0.2
viscosity = { artificial = 0.02 }
density_diffusion = { delta = 0.1 }
ghost_pressure = "hydrostatic"
[tank]
min = [0.0, 0.0, 0.0]
max = [1.6, 0.3, 0.9]
walls = ["left", "right", "front", "back", "bottom"]
[[fluid_box]]
min = [0.0, 0.0, 0.0]
max = [0.6, 0.3, 0.3]
[[probe]]
name = "p_wall"
kind = "pressure"
position = [0.0, 0.15, 0.05]
[[probe]]
name = "front"
kind = "front"
[[probe]]
name = "eta"
kind = "elevation"
position = [0.3, 0.15]
"#;
    let sc = tmp("dam_break_3d.toml");
    std::fs::write(&sc, text).unwrap();
    let args = ["--rebalance", "10"];
    let serial = run(0, 1, &sc, "3d_serial.txt", &args);
    let m = run(3, 1, &sc, "3d_3.txt", &args);
    assert_same(&serial, &m, "3D, 3 ranks");
    assert!(worst_imbalance(&m.stderr) <= 1.05);
}

/// Checkpoint and restart across decompositions: a checkpoint written on 3 ranks holds
/// exactly the particles of the serial run's (every particle's bits, time, step count),
/// and loaded on 1 and on 2 ranks it continues to the end with the probes.csv and the
/// final particles of the run that never stopped.
#[test]
fn checkpoint_on_3_ranks_restarts_on_1_and_2() {
    use houle::checkpoint::Checkpoint;
    let houle = env!("CARGO_BIN_EXE_houle");
    let sc = scene("ckpt_coarse.toml", "0.024", "verlet");
    let serial = |out: &Path, args: &[&str]| {
        let o = Command::new(houle)
            .arg("run")
            .args(args)
            .arg("--out")
            .arg(out)
            .args(["--quiet", "--threads", "1"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let parallel = |ranks: usize, out: &Path, args: &[&str]| {
        let o = mpirun(ranks)
            .arg(houle)
            .arg("run")
            .args(args)
            .arg("--out")
            .arg(out)
            .args(["--quiet", "--mpi"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let sc = sc.to_str().unwrap();
    let (straight, half, p3) = (tmp("ckpt_straight"), tmp("ckpt_half"), tmp("ckpt_p3"));
    let ckpt = "--checkpoint-interval";
    serial(&straight, &[sc, "--end-time", "0.3", ckpt, "1"]);
    serial(&half, &[sc, "--end-time", "0.15", ckpt, "1"]);
    parallel(3, &p3, &[sc, "--end-time", "0.15", ckpt, "1"]);
    let a = Checkpoint::read(&half.join("checkpoint.houle")).unwrap();
    let b = Checkpoint::read(&p3.join("checkpoint.houle")).unwrap();
    let same = |a: &Checkpoint, b: &Checkpoint| {
        a.scene == b.scene
            && a.time.to_bits() == b.time.to_bits()
            && a.last_dt.to_bits() == b.last_dt.to_bits()
            && a.counters[..2] == b.counters[..2]
            && a.ids == b.ids
            && [(&a.x, &b.x), (&a.v, &b.v), (&a.rho, &b.rho)]
                .iter()
                .all(|(p, q)| {
                    p.iter()
                        .zip(q.iter())
                        .all(|(x, y)| x.to_bits() == y.to_bits())
                })
            && a.prev == b.prev
    };
    assert!(
        same(&a, &b),
        "the 3-rank checkpoint differs from the serial one"
    );
    assert!(a.prev.is_some(), "Verlet's previous state is saved");
    let want = std::fs::read_to_string(straight.join("probes.csv")).unwrap();
    let end = Checkpoint::read(&straight.join("checkpoint.houle")).unwrap();
    for ranks in [1, 2] {
        let out = tmp(&format!("ckpt_resumed_{ranks}"));
        std::fs::create_dir_all(&out).unwrap();
        std::fs::copy(p3.join("probes.csv"), out.join("probes.csv")).unwrap();
        let from = p3.join("checkpoint.houle");
        let args = [
            "--restart",
            from.to_str().unwrap(),
            "--end-time",
            "0.3",
            ckpt,
            "1",
        ];
        if ranks == 1 {
            serial(&out, &args);
        } else {
            parallel(ranks, &out, &args);
        }
        let got = std::fs::read_to_string(out.join("probes.csv")).unwrap();
        assert!(
            got == want,
            "{ranks} rank(s): probes.csv differ at {}",
            first_difference(&want, &got)
        );
        let fin = Checkpoint::read(&out.join("checkpoint.houle")).unwrap();
        assert!(
            same(&end, &fin),
            "{ranks} rank(s): the final particles differ"
        );
    }
}

/// The wave channel (issue 11): the moving piston's ghosts and the damping zone live on
/// whichever ranks hold them; a coarse channel (tests/data/wave_channel_regular.toml with
/// a damping zone, 1000 particles, the piston crossing the first slab's particles' halo)
/// is bitwise serial on 2 and 3 ranks with rebalancing every 13 steps.
#[test]
fn wave_channel_is_bitwise_serial_on_2_and_3_ranks_with_rebalancing() {
    let text =
        std::fs::read_to_string(Path::new(ROOT).join("tests/data/wave_channel_regular.toml"))
            .unwrap();
    let sc = tmp("wave_channel.toml");
    std::fs::write(&sc, text.replace("[[probe]]", "[damping]\n\n[[probe]]")).unwrap();
    let args = [
        "--end-time",
        "1.5",
        "--probe-every",
        "10",
        "--rebalance",
        "13",
    ];
    let serial = run(0, 1, &sc, "wave_serial.txt", &args);
    for ranks in [2, 3] {
        let m = run(ranks, 1, &sc, &format!("wave_{ranks}.txt"), &args);
        assert_same(&serial, &m, &format!("wave channel, {ranks} ranks"));
    }
}

/// An absorbing paddle (wavemaker::absorption): its gauges are read collectively, so its
/// correction, and with it the piston, is the same on every rank: the coarse channel with
/// `absorption = true` (sampling from 0.63 s, correcting from 1.3 s) is bitwise serial on 2
/// and 3 ranks with rebalancing.
#[test]
fn absorbing_wave_channel_is_bitwise_serial_on_2_and_3_ranks() {
    let text =
        std::fs::read_to_string(Path::new(ROOT).join("tests/data/wave_channel_regular.toml"))
            .unwrap();
    let sc = tmp("wave_absorbing.toml");
    let text = text
        .replace(
            "[[probe]]",
            "[damping]\n\n[[probe]]\nname = \"paddle\"\nkind = \"wavemaker\"\n\n[[probe]]",
        )
        .replace(
            "frequency = 1.5",
            "frequency = 1.5\nabsorption = true\nramp = 0.1",
        );
    std::fs::write(&sc, text).unwrap();
    let args = [
        "--end-time",
        "2.5",
        "--probe-every",
        "10",
        "--rebalance",
        "13",
    ];
    let serial = run(0, 1, &sc, "wave_absorbing_serial.txt", &args);
    for ranks in [2, 3] {
        let m = run(ranks, 1, &sc, &format!("wave_absorbing_{ranks}.txt"), &args);
        assert_same(
            &serial,
            &m,
            &format!("absorbing wave channel, {ranks} ranks"),
        );
    }
}

/// The wave channel saved on 3 ranks (a damping zone, an in-run analysis spanning the save)
/// and restarted on 1 and on 2 ends as the uninterrupted serial run: probes.csv and
/// analysis.json byte for byte.
#[test]
fn wave_channel_checkpoint_on_3_ranks_restarts_on_1_and_2() {
    let houle = env!("CARGO_BIN_EXE_houle");
    let text =
        std::fs::read_to_string(Path::new(ROOT).join("tests/data/wave_channel_regular.toml"))
            .unwrap()
            .replace(
                "[output]",
                "[damping]\n[[analysis]]\nname = \"R\"\nkind = \"reflection\"\n\
                 method = \"mansard-funke\"\ngauges = [\"g_0\", \"g_1\", \"g_3\"]\n\
                 frequency = 1.5\nwindow = [0.2, 1.0]\n[output]",
            );
    let sc = tmp("wave_ckpt.toml");
    std::fs::write(&sc, text).unwrap();
    let sc = sc.to_str().unwrap();
    let go = |ranks: usize, out: &Path, args: &[&str]| {
        let mut c = if ranks == 1 {
            Command::new(houle)
        } else {
            let mut c = mpirun(ranks);
            c.arg(houle);
            c
        };
        c.arg("run").args(args).arg("--out").arg(out).arg("--quiet");
        if ranks > 1 {
            c.arg("--mpi");
        } else {
            c.args(["--threads", "1"]);
        }
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let (straight, p3) = (tmp("wave_ckpt_straight"), tmp("wave_ckpt_p3"));
    let ckpt = "--checkpoint-interval";
    go(1, &straight, &[sc, "--end-time", "1.0", ckpt, "5"]);
    go(3, &p3, &[sc, "--end-time", "0.5", ckpt, "5"]);
    for ranks in [1, 2] {
        let out = tmp(&format!("wave_ckpt_resumed_{ranks}"));
        std::fs::create_dir_all(&out).unwrap();
        std::fs::copy(p3.join("probes.csv"), out.join("probes.csv")).unwrap();
        let from = p3.join("checkpoint.houle");
        go(
            ranks,
            &out,
            &[
                "--restart",
                from.to_str().unwrap(),
                "--end-time",
                "1.0",
                ckpt,
                "5",
            ],
        );
        for f in ["probes.csv", "analysis.json"] {
            let want = std::fs::read_to_string(straight.join(f)).unwrap();
            let got = std::fs::read_to_string(out.join(f)).unwrap();
            assert!(
                got == want,
                "{ranks} rank(s): {f} differs at {}",
                first_difference(&want, &got)
            );
        }
    }
}

/// Viscous flow (issue 13): a layer of water on a no-slip bed, periodic along x, its upper
/// half started at 1 m/s (laminar and artificial viscosity): the particles cross the seam
/// and the slabs' boundaries, the halo wraps around the periodic x (the last slab's
/// particles are the first slab's neighbours). Bitwise serial on 1, 2 and 3 ranks with
/// rebalancing every 17 steps.
#[test]
fn periodic_no_slip_flow_is_bitwise_serial_on_1_2_3_ranks() {
    let sc = tmp("periodic_shear.toml");
    std::fs::write(
        &sc,
        r#"dim = 2
end_time = 0.4
[fluid]
gravity = [0.0, -9.81]
reference_depth = 0.1
[numerics]
dx = 0.01
viscosity = { laminar = 1.0e-4, artificial = 0.01 }
density_diffusion = { delta = 0.1 }
ghost_pressure = "hydrostatic"
[tank]
min = [0.0, 0.0]
max = [0.6, 0.3]
walls = ["bottom"]
wall_condition = "no_slip"
periodic = ["x"]
[[fluid_box]]
min = [0.0, 0.0]
max = [0.6, 0.05]
[[fluid_box]]
min = [0.0, 0.05]
max = [0.6, 0.1]
velocity = [1.0, 0.0]
[[probe]]
name = "u"
kind = "velocity"
position = [0.3, 0.07]
"#,
    )
    .unwrap();
    let args = ["--probe-every", "10", "--rebalance", "17"];
    let serial = run(0, 1, &sc, "periodic_serial.txt", &args);
    for ranks in [1, 2, 3] {
        let m = run(ranks, 1, &sc, &format!("periodic_{ranks}.txt"), &args);
        assert_same(
            &serial,
            &m,
            &format!("periodic no-slip flow, {ranks} ranks"),
        );
    }
}

/// The still tank with a plate (tests/data/plate_still_tank.toml): the slab bounds cut the
/// plate (x = 0.3 .. 0.55; 2 ranks split near x = 0.4, 3 near 0.27 and 0.53) and the
/// rebalancing moves them; every particle's bits, dt and the probes, the force probe on
/// the plate included, are the serial run's after every 10th step.
#[test]
fn plate_tank_is_bitwise_serial_on_2_and_3_ranks_with_a_slab_cutting_the_plate() {
    plate_scene_is_bitwise_serial_on_2_and_3_ranks(
        "tests/data/plate_still_tank.toml",
        "plate",
        "plate tank",
    );
}

/// A stream along a plate in a periodic channel (scenes/plate_stream.toml): the slabs wrap
/// round the periodic x and cut the plate (x = 0.38 .. 0.63); every particle's bits, dt and
/// the probes, the plate's force included, are the serial run's after every 10th step.
#[test]
fn plate_stream_is_bitwise_serial_on_2_and_3_ranks_across_the_periodic_seam() {
    plate_scene_is_bitwise_serial_on_2_and_3_ranks(
        "scenes/plate_stream.toml",
        "stream",
        "plate stream",
    );
}

/// No-slip plates (issue 14): scenes/plate_stream.toml with the laminar viscosity and a
/// no-slip plate, whose nodes read their viscous velocity by the finite particle method at
/// their mirror points on the rank owning each: the slabs cut the plate and wrap round the
/// periodic x; every particle's bits, dt and the probes, the plate's force (viscous part
/// included) are the serial run's on 1, 2 and 3 ranks.
#[test]
fn no_slip_plate_stream_is_bitwise_serial_on_1_2_3_ranks() {
    let text = std::fs::read_to_string(Path::new(ROOT).join("scenes/plate_stream.toml")).unwrap();
    let from = ["viscosity = { artificial = 0.01 }", "wall = \"slip\""];
    assert!(from.iter().all(|f| text.contains(f)));
    let text = text
        .replace(from[0], "viscosity = { artificial = 0.01, laminar = 1e-4 }")
        .replace(from[1], "wall = \"no_slip\"");
    let sc = tmp("no_slip_stream.toml");
    std::fs::write(&sc, text).unwrap();
    plate_scene_is_bitwise_serial(&sc, "no_slip", "no-slip plate stream", &[1, 2, 3]);
}

/// A plate scene (relative to the repository) over 0.3 s, rebalanced every 13 steps: every
/// particle's bits, dt and the probes after every 10th step on 2 and 3 ranks are the
/// serial run's.
fn plate_scene_is_bitwise_serial_on_2_and_3_ranks(scene: &str, tag: &str, what: &str) {
    plate_scene_is_bitwise_serial(&Path::new(ROOT).join(scene), tag, what, &[2, 3]);
}

/// The scene `sc` over 0.3 s, rebalanced every 13 steps, on each of `ranks`: every
/// particle's bits, dt and the probes after every 10th step are the serial run's.
fn plate_scene_is_bitwise_serial(sc: &Path, tag: &str, what: &str, ranks: &[usize]) {
    let args = [
        "--end-time",
        "0.3",
        "--probe-every",
        "10",
        "--rebalance",
        "13",
    ];
    let serial = run(0, 1, sc, &format!("{tag}_serial.txt"), &args);
    for &ranks in ranks {
        let m = run(ranks, 1, sc, &format!("{tag}_{ranks}.txt"), &args);
        assert_same(&serial, &m, &format!("{what}, {ranks} ranks"));
    }
}
