//! The runner's command line and outputs, and instability reported as an error.

use houle::{HouleError, Simulation};
use std::process::Command;

fn hydrostatic_with(extra_output: &str) -> String {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/hydrostatic.toml"
    ))
    .unwrap();
    text.replace(
        "probe_interval = 0.01",
        &format!("probe_interval = 0.01\n{extra_output}"),
    )
}

/// `houle run SCENE --out OUT --end-time END --quiet`
fn run_quietly(
    scene: &std::path::Path,
    out: &std::path::Path,
    end: &str,
) -> std::process::ExitStatus {
    Command::new(env!("CARGO_BIN_EXE_houle"))
        .args(["run", scene.to_str().unwrap(), "--out"])
        .arg(out)
        .args(["--end-time", end, "--quiet"])
        .status()
        .unwrap()
}

#[test]
fn runner_writes_probes_and_vtk() {
    let dir = std::env::temp_dir().join(format!("houle_runner_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, hydrostatic_with("vtk_interval = 0.02")).unwrap();
    let out = dir.join("out");
    assert!(run_quietly(&scene, &out, "0.05").success());
    let csv = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "time,p_bottom,eta");
    // t = 0, 0.01, ..., 0.05
    assert_eq!(lines.len(), 1 + 6, "{csv}");
    let last: Vec<f64> = lines[6].split(',').map(|v| v.parse().unwrap()).collect();
    assert!((last[0] - 0.05).abs() < 1e-12);
    assert!(
        (last[1] - 4905.0).abs() < 0.05 * 4905.0,
        "bottom pressure {}",
        last[1]
    );
    // snapshots at 0, 0.02, 0.04, indexed by time in particles.pvd
    let pvd = std::fs::read_to_string(out.join("particles.pvd")).unwrap();
    for k in 0..3 {
        let f = out.join(format!("particles_{k:06}.vtp"));
        let snap = houle::vtk::read_vtp(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        assert_eq!(snap.points.len(), 3 * 625);
        assert!((snap.time.unwrap() - 0.02 * k as f64).abs() < 1e-12);
        let names: Vec<&str> = snap.arrays.iter().map(|a| a.0.as_str()).collect();
        assert_eq!(names, ["velocity", "density", "pressure", "id"]);
        assert!(
            pvd.contains(&format!("file=\"particles_{k:06}.vtp\"")),
            "{pvd}"
        );
    }
    assert_eq!(pvd.matches("<DataSet ").count(), 3, "{pvd}");
    assert!(!out.join("particles_000003.vtp").exists());
    // the work of the run, as the library counts it
    let work = std::fs::read_to_string(out.join("work.toml")).unwrap();
    let value = |key: &str| -> f64 {
        let line = work.lines().find(|l| l.starts_with(&format!("{key} = ")));
        line.unwrap_or_else(|| panic!("{key}: {work}"))
            .split(" = ")
            .nth(1)
            .unwrap()
            .parse()
            .unwrap()
    };
    let mut sim = Simulation::from_toml_str(&hydrostatic_with("")).unwrap();
    for k in 1..=5 {
        sim.advance(k as f64 * 0.01).unwrap(); // as the runner: to each probe row
    }
    let st = sim.stats();
    assert_eq!(value("particles"), 625.0);
    assert_eq!(value("steps"), st.steps as f64);
    assert_eq!(value("evaluations"), st.evaluations as f64);
    assert_eq!(value("pair_interactions"), st.pair_interactions as f64);
    let mean = st.pair_interactions as f64 / (625.0 * st.evaluations as f64);
    assert!((value("mean_neighbours") - mean).abs() < 1e-3, "{work}");
    assert!(
        value("threads") >= 1.0 && value("wall_seconds") >= 0.0,
        "{work}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn runner_ends_at_the_end_time_between_probe_rows() {
    // the end time is not a multiple of the interval (0.01 s): the last row is at the end
    // time, also when it comes before the first interval
    let dir = std::env::temp_dir().join(format!("houle_runner_end_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, hydrostatic_with("")).unwrap();
    for (end, times) in [
        ("0.035", vec![0.0, 0.01, 0.02, 0.03, 0.035]),
        ("0.004", vec![0.0, 0.004]),
    ] {
        let out = dir.join(format!("out_{end}"));
        assert!(run_quietly(&scene, &out, end).success(), "--end-time {end}");
        let csv = std::fs::read_to_string(out.join("probes.csv")).unwrap();
        let got: Vec<f64> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap().parse().unwrap())
            .collect();
        assert_eq!(got.len(), times.len(), "--end-time {end}: {csv}");
        for (g, t) in got.iter().zip(&times) {
            assert!((g - t).abs() < 1e-12, "--end-time {end}: {csv}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn runner_rejects_bad_command_lines() {
    let bin = env!("CARGO_BIN_EXE_houle");
    for args in [
        vec![],
        vec!["walk"],
        vec!["run", "scenes/dam_break.toml"],
        vec!["run", "--out", "/tmp/x"],
        vec![
            "run",
            "scenes/dam_break.toml",
            "--out",
            "/tmp/x",
            "--threads",
            "zero",
        ],
        vec!["run", "/nonexistent.toml", "--out", "/tmp/houle_never"],
    ] {
        let out = Command::new(bin)
            .args(&args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        assert!(!out.status.success(), "{args:?} should fail");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.starts_with("houle: "), "{args:?}: {err}");
    }
}

#[test]
fn instability_is_an_error_and_keeps_the_last_good_state() {
    // a drift limit far below what the first step produces
    let text = hydrostatic_with("").replace("[numerics]", "[numerics]\ndensity_drift_limit = 1e-9");
    let mut sim = Simulation::from_toml_str(&text).unwrap();
    let before = sim.positions();
    let rho_before = sim.densities();
    match sim.step() {
        Err(HouleError::Unstable(m)) => {
            assert!(
                m.contains("step 1") && m.contains("t = 0.000000 s") && m.contains("particle"),
                "{m}"
            );
            assert!(m.contains("density_drift_limit"), "{m}");
        }
        other => panic!("expected an instability, got {other:?}"),
    }
    assert_eq!(sim.time(), 0.0);
    assert_eq!(sim.positions(), before);
    assert_eq!(sim.densities(), rho_before);
    assert!(sim.has_failed());
    match sim.step() {
        Err(HouleError::Unstable(m)) => assert!(m.contains("failed earlier"), "{m}"),
        other => panic!("{other:?}"),
    }
    assert!(matches!(sim.advance(1.0), Err(HouleError::Unstable(_))));
    assert_eq!(sim.time(), 0.0);
}

#[test]
fn advance_lands_exactly_and_rejects_the_past() {
    let mut sim = Simulation::from_toml_str(&hydrostatic_with("")).unwrap();
    sim.advance(0.0123).unwrap();
    assert_eq!(sim.time(), 0.0123);
    assert!(matches!(
        sim.advance(0.01),
        Err(HouleError::InvalidArgument(_))
    ));
    assert!(matches!(
        sim.advance(f64::NAN),
        Err(HouleError::InvalidArgument(_))
    ));
    assert!(matches!(
        sim.step_limited(0.0),
        Err(HouleError::InvalidArgument(_))
    ));
    assert_eq!(sim.time(), 0.0123);
}

/// Without the Cargo feature `mpi`, `--mpi` is a clear error.
#[cfg(not(feature = "mpi"))]
#[test]
fn runner_without_mpi_refuses_the_mpi_flag() {
    let out = Command::new(env!("CARGO_BIN_EXE_houle"))
        .args([
            "run",
            "scenes/hydrostatic.toml",
            "--out",
            "/tmp/houle_never",
            "--mpi",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("built without MPI"), "{err}");
}

/// A reader that closes the pipe before the output (`houle plate-theory ... | head -c0`,
/// `houle --help | head -1`) ends the command quietly, not with a panic; a stdout that
/// cannot be written (/dev/full) is an error with a message and status 1.
#[test]
fn a_closed_stdout_is_no_panic() {
    use std::process::Stdio;
    let theory = [
        "plate-theory",
        "--depth",
        "0.2",
        "--submergence",
        "0.05",
        "--length",
        "0.25",
        "--frequency",
        "1.224",
    ];
    for args in [&theory[..], &["--help"][..]] {
        for _ in 0..3 {
            let mut child = Command::new(env!("CARGO_BIN_EXE_houle"))
                .args(args)
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap();
            drop(child.stdout.take());
            let out = child.wait_with_output().unwrap();
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(out.status.success(), "{args:?}: {err}");
            assert!(!err.contains("panicked"), "{args:?}: {err}");
        }
    }
    if let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") {
        let out = Command::new(env!("CARGO_BIN_EXE_houle"))
            .args(theory)
            .stdout(full)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(err.contains("houle: stdout:"), "{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

/// `output.vtk_format` and `output.fields`: the legacy files hold only the fields asked
/// for and no time series; the XML ones likewise; a restart continues particles.pvd with
/// the snapshots before its time and rewrites the one at it; bad names are refused.
/// Snapshots with the vorticity: its values are `Simulation::vorticity` of the state
/// written (recomputed from the checkpoint at the same time), and asking for it changes
/// nothing else (the probes bit for bit; legacy files carry it as a scalar).
#[test]
fn vorticity_snapshots_hold_the_particles_curl_and_change_nothing_else() {
    let dir = std::env::temp_dir().join(format!("houle_snapvort_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let run = |name: &str, extra: &str| {
        let scene = dir.join(format!("{name}.toml"));
        std::fs::write(&scene, hydrostatic_with(extra)).unwrap();
        let out = dir.join(name);
        let st = Command::new(env!("CARGO_BIN_EXE_houle"))
            .args(["run", scene.to_str().unwrap(), "--out"])
            .arg(&out)
            .args([
                "--end-time",
                "0.04",
                "--checkpoint-interval",
                "0.04",
                "--quiet",
            ])
            .status()
            .unwrap();
        assert!(st.success());
        out
    };
    let with = run(
        "with",
        "vtk_interval = 0.02\nfields = [\"id\", \"vorticity\"]",
    );
    let without = run("without", "vtk_interval = 0.02");
    let legacy = run(
        "legacy",
        "vtk_interval = 0.02\nvtk_format = \"legacy\"\nfields = [\"vorticity\"]",
    );
    let probes = |d: &std::path::Path| std::fs::read(d.join("probes.csv")).unwrap();
    assert_eq!(probes(&with), probes(&without));
    assert_eq!(probes(&with), probes(&legacy));
    let text = std::fs::read_to_string(legacy.join("particles_000002.vtk")).unwrap();
    assert!(text.contains("SCALARS vorticity double 1"));
    let snap = houle::vtk::read_vtp(&with.join("particles_000002.vtp")).unwrap();
    let w = snap.arrays.iter().find(|a| a.0 == "vorticity").unwrap();
    assert_eq!(w.1, 1);
    let sim = Simulation::load(with.join("checkpoint.houle")).unwrap();
    assert!((sim.time() - 0.04).abs() < 1e-12);
    let mine: std::collections::HashMap<u64, f64> =
        sim.ids().into_iter().zip(sim.vorticity()).collect();
    let ids = snap.array("id").unwrap();
    assert_eq!(ids.len(), mine.len());
    for (id, w) in ids.iter().zip(&w.2) {
        assert_eq!(mine[&(*id as u64)].to_bits(), w.to_bits(), "particle {id}");
    }
    // the still tank's particles barely turn
    let largest = w.2.iter().fold(0.0f64, |m, w| m.max(w.abs()));
    assert!(largest > 0.0 && largest < 1.0, "{largest}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn snapshot_formats_fields_and_restart() {
    let dir = std::env::temp_dir().join(format!("houle_snapfmt_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("legacy.toml");
    std::fs::write(
        &scene,
        hydrostatic_with("vtk_interval = 0.02\nvtk_format = \"legacy\"\nfields = [\"pressure\"]"),
    )
    .unwrap();
    let out = dir.join("legacy");
    assert!(run_quietly(&scene, &out, "0.02").success());
    let text = std::fs::read_to_string(out.join("particles_000001.vtk")).unwrap();
    assert!(text.starts_with("# vtk DataFile Version 3.0"));
    assert!(text.contains("POINTS 625 double") && text.contains("SCALARS pressure double 1"));
    assert!(!text.contains("velocity") && !text.contains("density"));
    assert!(!out.join("particles.pvd").exists() && !out.join("particles_000001.vtp").exists());

    let scene = dir.join("xml.toml");
    let fields = "vtk_interval = 0.02\nfields = [\"id\", \"density\"]";
    std::fs::write(&scene, hydrostatic_with(fields)).unwrap();
    let out = dir.join("xml");
    let st = std::process::Command::new(env!("CARGO_BIN_EXE_houle"))
        .args(["run", scene.to_str().unwrap(), "--out"])
        .arg(&out)
        .args([
            "--end-time",
            "0.04",
            "--checkpoint-interval",
            "0.02",
            "--quiet",
        ])
        .status()
        .unwrap();
    assert!(st.success());
    let snap = houle::vtk::read_vtp(&out.join("particles_000002.vtp")).unwrap();
    let names: Vec<&str> = snap.arrays.iter().map(|a| a.0.as_str()).collect();
    assert_eq!(names, ["id", "density"]);
    // the ids: every particle once
    let mut ids = snap.array("id").unwrap().to_vec();
    ids.sort_by(f64::total_cmp);
    assert!(ids.iter().enumerate().all(|(k, &i)| i == k as f64));
    // a restart from the checkpoint at 0.04 to 0.08: one series of 0, 0.02, ..., 0.08; then
    // again from the same checkpoint to 0.06: the entries after 0.04 of the first go
    let mid = dir.join("mid.houle");
    std::fs::copy(out.join("checkpoint.houle"), &mid).unwrap();
    let restart = |end: &str| {
        let st = std::process::Command::new(env!("CARGO_BIN_EXE_houle"))
            .args(["run", "--restart"])
            .arg(&mid)
            .arg("--out")
            .arg(&out)
            .args(["--end-time", end, "--quiet"])
            .status()
            .unwrap();
        assert!(st.success());
        let pvd = std::fs::read_to_string(out.join("particles.pvd")).unwrap();
        let files: Vec<String> = pvd
            .lines()
            .filter_map(|l| l.split("file=\"").nth(1))
            .map(|r| r.split('"').next().unwrap().to_string())
            .collect();
        files
    };
    for (end, count) in [("0.08", 5), ("0.06", 4)] {
        let files = restart(end);
        let want: Vec<String> = (0..count)
            .map(|k| format!("particles_{k:06}.vtp"))
            .collect();
        assert_eq!(files, want, "restart to {end}");
        for (k, f) in want.iter().enumerate() {
            let t = houle::vtk::read_vtp(&out.join(f)).unwrap().time.unwrap();
            assert!((t - 0.02 * k as f64).abs() < 1e-12, "{f}: t = {t}");
        }
    }

    for (extra, key, value) in [
        ("fields = [\"vorticty\"]", "fields", "vorticty"),
        ("fields = [\"curl\"]", "fields", "curl"),
        (
            "fields = [\"pressure\", \"pressure\"]",
            "output.fields",
            "pressure",
        ),
        ("vtk_format = \"vtu\"", "vtk_format", "vtu"),
    ] {
        let e = Simulation::from_toml_str(&hydrostatic_with(extra))
            .err()
            .unwrap_or_else(|| panic!("{extra} was accepted"))
            .to_string();
        assert!(e.contains(key) && e.contains(value), "{extra}: {e}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
