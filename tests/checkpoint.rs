//! Checkpoint and restart (issue 16): a run 0 → T equals 0 → T/2, save, load, T/2 → T in
//! every particle's bits, dt, step count and probes, for every integrator, in this process
//! and (through the runner) in a new one; damaged files are refused with a message.

use houle::Simulation;
use houle::checkpoint::Checkpoint;
use std::path::{Path, PathBuf};

/// The dam break at dx = 0.03 (800 particles) with `integrator`.
fn dam_break(integrator: &str) -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/dam_break.toml"
    ))
    .unwrap()
    .replace("dx = 0.012", "dx = 0.03")
    .replace(
        "integrator = \"rk2\"",
        &format!("integrator = \"{integrator}\""),
    )
    .replace("probe_interval = 0.001", "probe_interval = 0.005")
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("houle_ckpt_{}_{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Everything that must be equal after a restart: the checkpoint of the state.
fn fingerprint(sim: &Simulation, path: &Path) -> Vec<u8> {
    sim.save(path).unwrap();
    std::fs::read(path).unwrap()
}

#[test]
fn restart_is_bitwise_for_every_integrator() {
    const T: f64 = 0.08;
    for integrator in ["rk2", "rk4", "symplectic", "verlet"] {
        let d = dir(integrator);
        let text = dam_break(integrator);
        let mut straight = Simulation::from_toml_str(&text).unwrap();
        let mut first = Simulation::from_toml_str(&text).unwrap();
        straight.advance(T / 2.0).unwrap();
        first.advance(T / 2.0).unwrap();
        let half = d.join("half.houle");
        first.save(&half).unwrap();
        drop(first);
        let mut resumed = Simulation::load(&half).unwrap();
        assert_eq!(resumed.time(), T / 2.0);
        for k in 1..=8 {
            let t = T / 2.0 + k as f64 * T / 16.0;
            straight.advance(t).unwrap();
            resumed.advance(t).unwrap();
            assert_eq!(straight.last_dt().to_bits(), resumed.last_dt().to_bits());
            let (a, b) = (straight.probe_values(), resumed.probe_values());
            assert!(
                a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()),
                "{integrator}: probes at t = {t}: {a:?} vs {b:?}"
            );
        }
        assert_eq!(straight.stats().steps, resumed.stats().steps);
        let (fa, fb) = (
            fingerprint(&straight, &d.join("a.houle")),
            fingerprint(&resumed, &d.join("b.houle")),
        );
        assert!(fa == fb, "{integrator}: the final states differ");
        let c = Checkpoint::decode(&fa, "a").unwrap();
        assert_eq!(c.prev.is_some(), integrator == "verlet");
        let _ = std::fs::remove_dir_all(&d);
    }
}

/// `houle run ARGS --quiet --threads 1`; panics with stderr on failure.
fn runner(args: &[&str]) {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_houle"))
        .arg("run")
        .args(args)
        .args(["--quiet", "--threads", "1"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Through the runner, in new processes: 0 → T in one run equals 0 → T/2, then a restart
/// from the checkpoint to T, in probes.csv (byte for byte: every probe, every row once) and
/// in the final checkpoint (every particle's bits, dt, step count, counters) — also when
/// the first run went on past its checkpoint and was killed (rows after it are dropped).
#[test]
fn runner_restart_continues_bit_for_bit() {
    for integrator in ["rk2", "rk4", "symplectic", "verlet"] {
        let d = dir(&format!("runner_{integrator}"));
        let scene = d.join("scene.toml");
        std::fs::write(&scene, dam_break(integrator)).unwrap();
        let (a, b) = (d.join("a"), d.join("b"));
        runner(&[
            s(&scene),
            "--out",
            s(&a),
            "--end-time",
            "0.1",
            "--checkpoint-interval",
            "0.05",
        ]);
        runner(&[
            s(&scene),
            "--out",
            s(&b),
            "--end-time",
            "0.07",
            "--checkpoint-interval",
            "0.05",
        ]);
        // the checkpoint at 0.05; probes.csv goes on to 0.07 (as if killed later)
        let ckpt = b.join("checkpoint.houle");
        let mid = d.join("mid.houle");
        runner(&[
            s(&scene),
            "--out",
            s(&d.join("m")),
            "--end-time",
            "0.05",
            "--checkpoint-interval",
            "1",
        ]);
        std::fs::copy(d.join("m/checkpoint.houle"), &mid).unwrap();
        assert_eq!(Checkpoint::read(&mid).unwrap().time, 0.05);
        runner(&[
            "--restart",
            s(&mid),
            "--out",
            s(&b),
            "--end-time",
            "0.1",
            "--checkpoint-interval",
            "0.05",
        ]);
        let (pa, pb) = (
            std::fs::read_to_string(a.join("probes.csv")).unwrap(),
            std::fs::read_to_string(b.join("probes.csv")).unwrap(),
        );
        assert_eq!(pa.lines().count(), 1 + 21, "{integrator}");
        assert!(pa == pb, "{integrator}: probes.csv differ");
        let (ca, cb) = (
            std::fs::read(a.join("checkpoint.houle")).unwrap(),
            std::fs::read(&ckpt).unwrap(),
        );
        assert!(ca == cb, "{integrator}: the final checkpoints differ");
        let _ = std::fs::remove_dir_all(&d);
    }
}

/// A run killed (SIGKILL) while writing a checkpoint keeps the previous one whole, and a
/// restart from it ends as an uninterrupted run. The write is held half-way by the test
/// hook HOULE_TEST_CHECKPOINT_PAUSE_MS so that the kill lands inside it.
#[test]
fn a_kill_while_writing_keeps_the_previous_checkpoint() {
    let d = dir("kill");
    let scene = d.join("scene.toml");
    std::fs::write(&scene, dam_break("rk2")).unwrap();
    let (a, b) = (d.join("a"), d.join("b"));
    runner(&[s(&scene), "--out", s(&a), "--end-time", "0.1"]);
    // a first checkpoint at 0.05, written without a pause
    runner(&[
        s(&scene),
        "--out",
        s(&b),
        "--end-time",
        "0.05",
        "--checkpoint-interval",
        "1",
    ]);
    let ckpt = b.join("checkpoint.houle");
    let before = std::fs::read(&ckpt).unwrap();
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_houle"))
        .args([
            "run",
            "--restart",
            s(&ckpt),
            "--out",
            s(&b),
            "--end-time",
            "0.1",
        ])
        .args(["--checkpoint-interval", "0.02", "--quiet", "--threads", "1"])
        .env("HOULE_TEST_CHECKPOINT_PAUSE_MS", "60000")
        .spawn()
        .unwrap();
    let tmp = b.join(format!("checkpoint.houle.tmp-{}", child.id()));
    let t0 = std::time::Instant::now();
    while std::fs::metadata(&tmp).map_or(true, |m| m.len() == 0) {
        assert!(t0.elapsed().as_secs() < 60, "no checkpoint write began");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(tmp.exists(), "the half-written file is the temporary one");
    assert!(
        std::fs::read(&ckpt).unwrap() == before,
        "the previous checkpoint changed"
    );
    runner(&["--restart", s(&ckpt), "--out", s(&b), "--end-time", "0.1"]);
    let (pa, pb) = (
        std::fs::read_to_string(a.join("probes.csv")).unwrap(),
        std::fs::read_to_string(b.join("probes.csv")).unwrap(),
    );
    assert!(
        pa == pb,
        "probes.csv after the restart differ from the uninterrupted run's"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// A real checkpoint of the coarse dam break (Verlet: the previous state is in it).
fn sample_file(d: &Path) -> (PathBuf, Vec<u8>) {
    let mut sim = Simulation::from_toml_str(&dam_break("verlet")).unwrap();
    sim.advance(0.01).unwrap();
    let p = d.join("sample.houle");
    sim.save(&p).unwrap();
    let b = std::fs::read(&p).unwrap();
    (p, b)
}

fn load_error(d: &Path, bytes: &[u8]) -> String {
    let p = d.join("damaged.houle");
    std::fs::write(&p, bytes).unwrap();
    match Simulation::load(&p) {
        Ok(_) => panic!("a damaged checkpoint loaded"),
        Err(e) => e.to_string(),
    }
}

/// Damaged files are refused with a message naming the file: truncated anywhere, a byte
/// changed in the header, the scene, the particles or the checksum, a newer format, a
/// header whose dimension disagrees with its scene, a file that is not a checkpoint.
#[test]
fn damaged_checkpoints_are_refused() {
    let d = dir("damaged");
    let (_, good) = sample_file(&d);
    let scene_at = 96;
    let body_at = good.len() / 2;
    for cut in [0, 7, 50, 96, body_at, good.len() - 9, good.len() - 1] {
        let e = load_error(&d, &good[..cut]);
        assert!(e.contains("damaged.houle"), "{e}");
    }
    for (at, what) in [
        (2, "magic"),
        (30, "header"),
        (scene_at + 3, "scene"),
        (body_at, "particles"),
        (good.len() - 3, "checksum"),
    ] {
        let mut b = good.clone();
        b[at] ^= 0x01;
        let e = load_error(&d, &b);
        assert!(
            e.contains("damaged") || e.contains("not a houle checkpoint") || e.contains("needs"),
            "{what}: {e}"
        );
    }
    let mut newer = good.clone();
    newer[8] = 9;
    assert!(load_error(&d, &newer).contains("newer houle"));
    // another dimension: the header says 3D, the scene is 2D (checksum made valid again)
    let mut other = good.clone();
    other[12] = 3;
    let c = Checkpoint::decode(&good, "x").unwrap();
    let n = c.ids.len();
    let mut c3 = c.clone();
    c3.dim = 3;
    c3.x = vec![0.0; 3 * n];
    c3.v = vec![0.0; 3 * n];
    c3.prev = Some((vec![0.0; 3 * n], vec![0.0; 3 * n], vec![1000.0; n]));
    let e = load_error(&d, &c3.encode());
    assert!(
        e.contains("dim = 3 in the header and 2 in its scene"),
        "{e}"
    );
    assert!(load_error(&d, &other).contains("damaged"));
    assert!(load_error(&d, b"dim = 2\n").contains("not a houle checkpoint"));
    let _ = std::fs::remove_dir_all(&d);
}

/// A path that cannot be written: an error naming it, the old file untouched, no
/// temporary left; a failed simulation is not saved.
#[test]
fn a_failed_save_changes_nothing() {
    let d = dir("unwritable");
    let (p, good) = sample_file(&d);
    let sim = Simulation::load(&p).unwrap();
    let e = sim
        .save(d.join("no/such/dir/c.houle"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("no/such/dir/c.houle"), "{e}");
    // a directory in the way of the rename: the file stays as it was
    let blocked = d.join("blocked.houle");
    std::fs::create_dir_all(blocked.join("x")).unwrap();
    assert!(sim.save(&blocked).is_err());
    assert!(blocked.join("x").is_dir());
    assert_eq!(std::fs::read(&p).unwrap(), good);
    let leftovers: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    let mut failing = Simulation::from_toml_str(
        &dam_break("rk2")
            .replace("density_drift_limit", "x")
            .replace(
                "ghost_pressure = \"hydrostatic\"",
                "ghost_pressure = \"hydrostatic\"\ndensity_drift_limit = 1e-12",
            ),
    )
    .unwrap();
    assert!(failing.step().is_err());
    let e = failing
        .save(d.join("failed.houle"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("not saved"), "{e}");
    assert!(!d.join("failed.houle").exists());
    let _ = std::fs::remove_dir_all(&d);
}

/// The loader never crashes: 2000 random damages of a real file (bytes flipped, inserted,
/// removed, the file cut), each refused or, when the damage misses everything checked,
/// loaded and stepped.
#[test]
fn the_loader_survives_a_fuzz() {
    let d = dir("loader_fuzz");
    let (_, good) = sample_file(&d);
    let mut state = 0x1234_5678_9abc_def0u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let (mut refused, mut loaded) = (0, 0);
    for _ in 0..2000 {
        let mut b = good.clone();
        for _ in 0..1 + next() % 4 {
            let i = (next() % b.len() as u64) as usize;
            match next() % 4 {
                0 => b[i] ^= 1 << (next() % 8),
                1 => b[i] = next() as u8,
                2 => b.truncate(i),
                _ => b.insert(i, next() as u8),
            }
            if b.is_empty() {
                break;
            }
        }
        let p = d.join("fuzzed.houle");
        std::fs::write(&p, &b).unwrap();
        match Simulation::load(&p) {
            Err(e) => {
                assert!(e.to_string().contains("fuzzed.houle"), "{e}");
                refused += 1;
            }
            Ok(mut sim) => {
                let _ = sim.step();
                loaded += 1;
            }
        }
    }
    eprintln!("loader fuzz: {refused} refused, {loaded} loaded");
    assert!(refused > 1900);
    let _ = std::fs::remove_dir_all(&d);
}

/// The coarse wave channel of tests/data (a regular paddle, or the host's with a paddle set
/// before the save and stepped after the load), with a damping zone and an in-run
/// reflection analysis whose window spans the save: 0 → T equals 0 → T/2, save, load,
/// T/2 → T bit for bit, the analysis included (the piston's place follows from the time;
/// the host's paddle and the analysis' samples are in the checkpoint); and an absorbing
/// paddle saved while its correction is under way (its samples and correction are in the
/// checkpoint).
#[test]
fn the_wave_channel_restarts_bit_for_bit() {
    let regular = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/wave_channel_regular.toml"
    ))
    .unwrap()
    .replace(
        "[[probe]]",
        "[damping]\n\n[[probe]]\nname = \"paddle\"\nkind = \"wavemaker\"\n\n[[probe]]",
    )
    .replace(
        "[output]",
        "[[analysis]]\nname = \"R\"\nkind = \"reflection\"\nmethod = \"mansard-funke\"\n\
         gauges = [\"g_0\", \"g_1\", \"g_3\"]\nfrequency = 1.5\nwindow = [0.0, 0.7]\n\n[output]",
    );
    let host = regular
        .replace(
            "motion = \"regular\"\namplitude = 0.004\nfrequency = 1.5",
            "motion = \"host\"",
        )
        .replace("[damping]", "[damping]\nx_start = 1.2");
    // sampling from 0.63 s, the first estimate at 1.3 s: saved at 1.6 s
    let absorbing = regular.replace(
        "amplitude = 0.004\nfrequency = 1.5",
        "amplitude = 0.004\nfrequency = 1.5\nabsorption = true\nramp = 0.1",
    );
    for (name, text, span) in [
        ("regular", regular, 0.8),
        ("host", host, 0.8),
        ("absorbing", absorbing, 3.2),
    ] {
        let is_host = name == "host";
        let d = dir(&format!("wave_{name}"));
        // the host's paddle: a slow push, set before each step
        let paddle = |t: f64| (0.002 * (3.0 * t).sin(), 0.006 * (3.0 * t).cos());
        let step_to = |sim: &mut Simulation, t_end: f64| {
            if !is_host {
                return sim.advance(t_end).unwrap();
            }
            while sim.time() < t_end {
                let (x, u) = paddle(sim.time());
                sim.set_wavemaker(x, u).unwrap();
                sim.step_limited(t_end - sim.time()).unwrap();
            }
        };
        let mut straight = Simulation::from_toml_str(&text).unwrap();
        let mut first = Simulation::from_toml_str(&text).unwrap();
        step_to(&mut straight, span / 2.0);
        step_to(&mut first, span / 2.0);
        if is_host {
            // set before the save, stepped after the load
            let (x, u) = paddle(span / 2.0);
            straight.set_wavemaker(x, u).unwrap();
            first.set_wavemaker(x, u).unwrap();
        }
        let half = d.join("half.houle");
        first.save(&half).unwrap();
        drop(first);
        let mut resumed = Simulation::load(&half).unwrap();
        assert_eq!(
            resumed.wavemaker_motion(),
            straight.wavemaker_motion(),
            "{name}"
        );
        if is_host {
            straight.step().unwrap();
            resumed.step().unwrap();
        }
        for k in 1..=6 {
            let t = span / 2.0 + k as f64 * span / 12.0;
            step_to(&mut straight, t);
            step_to(&mut resumed, t);
            let (a, b) = (straight.probe_values(), resumed.probe_values());
            assert!(
                a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()),
                "{name}: probes at t = {t}: {a:?} vs {b:?}"
            );
        }
        assert_eq!(straight.stats().steps, resumed.stats().steps);
        let (fa, fb) = (
            fingerprint(&straight, &d.join("a.houle")),
            fingerprint(&resumed, &d.join("b.houle")),
        );
        assert!(fa == fb, "{name}: the final states differ");
        let (ra, rb) = (
            straight.reflection("R").unwrap(),
            resumed.reflection("R").unwrap(),
        );
        assert_eq!(ra, rb, "{name}: the analysis differs");
        assert!(ra.samples > 20, "{} samples", ra.samples);
        let c = Checkpoint::decode(&fa, "a").unwrap();
        assert_eq!(c.wavemaker.is_some(), name != "regular");
        if name == "absorbing" {
            let w = c.wavemaker.as_ref().unwrap();
            assert!(w[0] != 0.0 && w[5] == 20.0, "{:?}", &w[..6]);
        }
        assert!(!c.analyses.is_empty());
        let _ = std::fs::remove_dir_all(&d);
    }
}

/// The wave channel through the runner, in new processes: 0 → 1 s equals 0 → 0.5 s, save,
/// `houle run --restart` to 1 s, in probes.csv, analysis.json (an in-run analysis whose
/// window spans the restart) and the final checkpoint, byte for byte.
#[test]
fn the_wave_channel_restarts_bit_for_bit_in_new_processes() {
    let d = dir("runner_wave");
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/wave_channel_regular.toml"
    ))
    .unwrap()
    .replace(
        "[output]",
        "[damping]\n[[analysis]]\nname = \"R\"\nkind = \"reflection\"\n\
         method = \"mansard-funke\"\ngauges = [\"g_0\", \"g_1\", \"g_3\"]\nfrequency = 1.5\n\
         window = [0.2, 1.0]\n[output]",
    );
    let scene = d.join("scene.toml");
    std::fs::write(&scene, text).unwrap();
    let (a, b) = (d.join("a"), d.join("b"));
    runner(&[
        s(&scene),
        "--out",
        s(&a),
        "--end-time",
        "1.0",
        "--checkpoint-interval",
        "0.5",
    ]);
    runner(&[
        s(&scene),
        "--out",
        s(&b),
        "--end-time",
        "0.5",
        "--checkpoint-interval",
        "0.5",
    ]);
    let mid = d.join("mid.houle");
    std::fs::copy(b.join("checkpoint.houle"), &mid).unwrap();
    assert!(!Checkpoint::read(&mid).unwrap().analyses.is_empty());
    runner(&[
        "--restart",
        s(&mid),
        "--out",
        s(&b),
        "--end-time",
        "1.0",
        "--checkpoint-interval",
        "0.5",
    ]);
    for f in ["probes.csv", "analysis.json", "checkpoint.houle"] {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(x == y, "{f} differs after the restart");
    }
    let json = std::fs::read_to_string(a.join("analysis.json")).unwrap();
    assert!(json.contains("reflection_coefficient"), "{json}");
    let _ = std::fs::remove_dir_all(&d);
}
