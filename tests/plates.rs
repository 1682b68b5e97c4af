//! Plates in the flow (`[[plate]]`, issue 12, in progress): their keys and refusals, the
//! lattice cut around them, and the force probe on the hydrostatic state.
//!
//! The still tank with a plate is held to the hydrostatic test's bounds (every particle
//! slower than 2 % of sqrt(g H), the pressure on both faces within 2 % of hydrostatic)
//! over 2 s. Not yet over the hydrostatic test's 5 s: the plate's ends stir the tank to
//! 0.04 m/s by then (docs/VALIDATION.md "Plates"). The seed's plate channel, coarse, holds the
//! band of |R| and |T| it reaches at depth/dx = 10. A vertical plate keeps the far side of a
//! dam break dry.
//! A stream along a plate in a periodic channel keeps out of it and crosses the seam.

use houle::scene::Scene;
use houle::simulation::Simulation;

#[path = "common/still_tank.rs"]
mod still_tank;

fn still_tank() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/plate_still_tank.toml"
    ))
    .unwrap()
}

fn refused(text: &str) -> String {
    match Scene::from_toml_str(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_plates_are_refused_naming_the_key_and_value() {
    let base = still_tank();
    let with = |from: &str, to: &str| {
        assert!(base.contains(from), "{from}");
        base.replacen(from, to, 1)
    };
    let cases = [
        // outside the tank
        (
            with("max = [0.55, 0.15]", "max = [0.85, 0.15]"),
            "outside the tank",
        ),
        // above the water's reach (fluid top 0.2 + its height 0.2)
        (
            with(
                "min = [0.3, 0.14]\nmax = [0.55, 0.15]",
                "min = [0.3, 0.41]\nmax = [0.55, 0.42]",
            )
            .replace("max = [0.8, 0.3]", "max = [0.8, 0.6]"),
            "above the water's reach",
        ),
        // thinner than dx = 0.01
        (
            with("max = [0.55, 0.15]", "max = [0.55, 0.145]"),
            "smaller than numerics.dx",
        ),
        // an unknown wall kind, and no-slip without the laminar viscosity
        (
            with("name = \"plate\"", "name = \"plate\"\nwall = \"sticky\""),
            "plate[0].wall = \"sticky\"",
        ),
        (
            with("name = \"plate\"", "name = \"plate\"\nwall = \"no_slip\""),
            "needs the laminar viscosity",
        ),
        // a bad name, used twice
        (
            with("name = \"plate\"", "name = \"a plate\""),
            "plate[0].name",
        ),
        // a force probe on no plate
        (
            with("plate = \"plate\"", "plate = \"lid\""),
            "probe[0].plate = \"lid\"",
        ),
        (
            with("kind = \"force\"\nplate = \"plate\"", "kind = \"force\""),
            "needs plate",
        ),
        (
            with(
                "kind = \"pressure\"\nposition = [0.425, 0.15001]",
                "kind = \"pressure\"\nplate = \"plate\"\nposition = [0.425, 0.15001]",
            ),
            "only kind = \"force\" takes a plate",
        ),
        // 3D
        (base.replace("dim = 2", "dim = 3"), "dim"),
    ];
    for (text, needle) in cases {
        let e = refused(&text);
        assert!(e.contains(needle), "{needle:?} not in {e:?}");
    }
    // a plate within one kernel support (3 h = 0.0399 m) of a periodic face
    let stream = stream_scene(1.0);
    let near = stream.replace("min = [0.38, 0.14]", "min = [0.03, 0.14]");
    assert!(near != stream);
    let e = refused(&near);
    assert!(
        e.contains("plate[0] (plate)") && e.contains("periodic axis \"x\""),
        "{e}"
    );
    // overlapping plates
    let two =
        format!("{base}\n[[plate]]\nname = \"second\"\nmin = [0.5, 0.145]\nmax = [0.6, 0.16]\n");
    let e = refused(&two);
    assert!(e.contains("overlaps plate[0] (plate)"), "{e}");
    // touching is not overlapping
    let touching =
        format!("{base}\n[[plate]]\nname = \"second\"\nmin = [0.55, 0.14]\nmax = [0.6, 0.15]\n");
    Scene::from_toml_str(&touching).unwrap();
}

#[test]
fn a_fluid_box_across_a_plate_is_not_filled_inside_it() {
    // the fluid box spans the plate: the lattice points closer than dx/2 to it are left
    // out (the plate's 25 x 1 points), and none is inside
    let scene = Scene::from_toml_str(&still_tank()).unwrap();
    let sim = Simulation::new(scene).unwrap();
    let x = sim.positions();
    assert_eq!(x.len() / 2, 80 * 20 - 25);
    for p in x.chunks(2) {
        assert!(
            !(p[0] > 0.3 && p[0] < 0.55 && p[1] > 0.14 && p[1] < 0.15),
            "{p:?}"
        );
    }
}

#[test]
fn the_force_on_a_plate_in_hydrostatic_water_is_its_buoyancy() {
    // tolerance 1 %: the exact vertical force on a plate of thickness t and length B in
    // still water is rho g t B (the faces' pressures rho g z integrated); at the
    // hydrostatic start the probe reads the faces' pressures from the particles and the
    // plate nodes, whose pressures are hydrostatic
    let scene = Scene::from_toml_str(&still_tank()).unwrap();
    let sim = Simulation::new(scene).unwrap();
    let (f, m) = sim.plate_force("plate").unwrap();
    let exact = 1000.0 * 9.81 * 0.01 * 0.25;
    let err = f[1] / exact - 1.0;
    println!("F_y {} vs {exact}: {:+.3} %", f[1], 100.0 * err);
    assert!(err.abs() < 0.01, "F_y {} vs {exact}", f[1]);
    // symmetric plate: no horizontal force, no moment (to rounding of the face sums)
    assert!(
        f[0].abs() < 1e-9 * exact && m.abs() < 1e-9 * exact,
        "{f:?} {m}"
    );
    assert_eq!(f[2], 0.0);
    // the probe columns give the same
    let names = sim.probe_names();
    let v = sim.probe_values();
    let col = |n: &str| v[names.iter().position(|c| c == n).unwrap()];
    assert_eq!(col("F_y"), f[1]);
    assert_eq!(col("F_x"), f[0]);
    assert_eq!(col("F_moment"), m);
    assert!(sim.plate_force("lid").is_none());
}

/// tests/data/plate_still_tank.toml for 2 s (reference: hydrostatics; the bounds of
/// tests/hydrostatic.rs, whose pressure bound is 2 % of ρ g H): every particle slower
/// than 2 % of sqrt(g H), and the pressure just above and just below the plate within
/// 2 % of ρ g H of ρ g times its depth. Measured: 1.8 % and 1.1 % (the largest pressure
/// error is the start's acoustic ringing below the plate at t = 0.05 s, 21 Pa; 9 Pa at
/// the same point without the plate). The cut of every segment through a plate that
/// this design replaced reached 0.25 m/s (18 %).
#[test]
fn a_still_tank_with_a_plate_stays_still_for_2_s() {
    let scene = Scene::from_toml_str(&still_tank()).unwrap();
    let mut sim = Simulation::new(scene).unwrap();
    still_tank::assert_still_for_2_s(&mut sim, |_| {});
}

/// A plate one dx thick in water at rest at a uniform pressure, nothing else
/// (scenes/plate_box.toml: periodic along x and y, no gravity, no free surface), with the
/// pressure level raised to fluid.background_pressure = 6000 Pa: an exact equilibrium, and a
/// sound plate condition keeps it. Measured over 0.5 s: the largest |p − p_b| within 2 dx
/// of the plate is below 1 Pa and the largest speed below 1e-6 m/s. Before the crossing
/// faded out at the plate's silhouette (`Plates::crossing`) the pairs sliding past the
/// plate's ends took impulses proportional to the pressure, and this test measured 855 Pa
/// and 0.34 m/s (docs/VALIDATION.md, "Plates: the line of sight leaving a plate's end").
/// Bounds: 10 Pa, 1e-4 m/s.
#[test]
fn a_thin_plate_in_water_at_rest_under_a_high_uniform_pressure_stays_at_rest() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/plate_box.toml"
    ))
    .unwrap()
    .replace(
        "background_pressure = 600.0",
        "background_pressure = 6000.0",
    )
    .replace("end_time = 1.5", "end_time = 0.5");
    let mut sim = Simulation::new(Scene::from_toml_str(&text).unwrap()).unwrap();
    let (mut worst_p, mut worst_v) = (0.0f64, 0.0f64);
    for k in 1..=5 {
        sim.advance(0.1 * k as f64).unwrap();
        let (x, v, p) = (sim.positions(), sim.velocities(), sim.pressures());
        for i in 0..p.len() {
            let (px, py) = (x[2 * i], x[2 * i + 1]);
            if px > 0.36 && px < 0.65 && py > 0.17 && py < 0.22 {
                worst_p = worst_p.max((p[i] - 6000.0).abs());
            }
            worst_v = worst_v.max(v[2 * i].hypot(v[2 * i + 1]));
        }
    }
    println!("over 0.5 s: |p - p_b| near the plate {worst_p:.3e} Pa, speed {worst_v:.3e} m/s");
    assert!(worst_p < 10.0, "|p - p_b| = {worst_p} Pa near the plate");
    assert!(worst_v < 1e-4, "a particle moved at {worst_v} m/s");
}

/// The seed's plate channel (scenes/plate_channel.toml at 1.224 Hz) shortened and coarsened
/// for CI by tools/plate_scene.py (`1.224 0.02 0.005 1 --lead 1.0 --length 3.0`): the plate
/// 1.0 m from the piston (the round trips that fill the plate-paddle reflection in take
/// 2.6 s, not 4.9), the channel 3 m, depth/dx = 10 (the plate 2 dx = 0.02 m thick, its top
/// still 0.05 m below the surface), 15 gauges every L/24 on each side, the analyses over six
/// periods after one round trip (7.35-12.25 s).
/// Reference: linear theory (`houle plate-theory`), |R| = 0.741, |T| = 0.672; this
/// resolution is far from it, and the test holds it to the band it reaches (a regression
/// test, not a validation): measured |R| = 0.386 (envelope), 0.378 (Mansard & Funke),
/// |T| = 0.461 since the crossing fades out at a plate's silhouette (before: 0.417, 0.367,
/// 0.394; docs/VALIDATION.md, "Plates: the line of sight leaving a plate's end"). Bands: each of the three within
/// 0.05 of its value, R² + T² < 1. And over the run: no particle lost, none inside the
/// plate, every value finite. Out of CI since 2026-12-23 (about 3 min on 2 cores), to keep
/// the suite within its time; run by `cargo test --release --test plates -- --ignored`.
#[test]
#[ignore = "long (about 3 min on 2 cores): cargo test --release --test plates -- --ignored"]
fn the_seed_plate_reflects_in_the_band_of_its_coarse_resolution() {
    let root = env!("CARGO_MANIFEST_DIR");
    let made = std::process::Command::new("python3")
        .args([
            &format!("{root}/tools/plate_scene.py"),
            &format!("{root}/scenes/plate_channel.toml"),
            "1.224",
            "0.02",
            "0.005",
            "1",
            "--lead",
            "1.0",
            "--length",
            "3.0",
        ])
        .output()
        .expect("python3 runs tools/plate_scene.py");
    assert!(
        made.status.success(),
        "{}",
        String::from_utf8_lossy(&made.stderr)
    );
    assert_eq!(
        String::from_utf8_lossy(&made.stderr).trim(),
        "window 7.3529 12.2549"
    );
    let mut text = String::from_utf8(made.stdout).unwrap();
    let edits = [
        ("\nend_time = 12.305\n", "\nend_time = 12.4\n"),
        ("\nmin = [1.00000, 0.14]\n", "\nmin = [1.00000, 0.13]\n"),
        (
            "probe_interval = 0.01",
            "probe_interval = 0.01\nvtk_interval = 2.0",
        ),
    ];
    for (from, to) in edits {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    let dir = std::env::temp_dir().join(format!("houle_plate_channel_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("plate_channel.toml");
    std::fs::write(&scene, &text).unwrap();
    let out = dir.join("out");
    // the runner, as a user runs the scene
    let st = std::process::Command::new(env!("CARGO_BIN_EXE_houle"))
        .args([
            "run",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .status()
        .unwrap();
    assert!(st.success());
    // every snapshot (0, 2, ..., 12 s): the same particles, finite, none inside the plate
    let (lo, hi) = ([1.0, 0.13], [1.25, 0.15]);
    let mut counts = Vec::new();
    for k in 0..=6 {
        let snap = houle::vtk::read_vtp(&out.join(format!("particles_{k:06}.vtp"))).unwrap();
        let n = snap.points.len() / 3;
        let mut inside = 0;
        for p in snap.points.chunks(3) {
            inside += (0..2).all(|a| p[a] > lo[a] && p[a] < hi[a]) as usize;
        }
        assert_eq!(
            inside, 0,
            "snapshot {k}: {inside} particles inside the plate"
        );
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        assert!(
            finite(&snap.points) && snap.arrays.iter().all(|a| finite(&a.2)),
            "snapshot {k} has a non-finite value"
        );
        counts.push(n);
    }
    assert!(counts.iter().all(|&n| n == counts[0]), "{counts:?}");
    let json = std::fs::read_to_string(out.join("analysis.json")).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    // "name": {... "reflection_coefficient": x, "incident_height": y ...}
    let field = |name: &str, key: &str| -> f64 {
        let at = json
            .find(&format!("\"{name}\": {{"))
            .unwrap_or_else(|| panic!("{json}"));
        let rest = &json[at..];
        let rest = &rest[rest
            .find(&format!("\"{key}\": "))
            .unwrap_or_else(|| panic!("{json}"))
            + key.len()
            + 4..];
        rest[..rest.find([',', '}']).unwrap()]
            .trim()
            .parse()
            .unwrap()
    };
    let kr = field("R", "reflection_coefficient");
    let kr_mf = field("R_mf", "reflection_coefficient");
    let kt = field("T", "incident_height") / field("R", "incident_height");
    println!("|R| envelope {kr:.3}, Mansard-Funke {kr_mf:.3}, |T| {kt:.3}");
    assert!((kr - 0.386).abs() < 0.05, "|R| = {kr}");
    assert!(
        (kr_mf - 0.378).abs() < 0.05,
        "|R| (Mansard-Funke) = {kr_mf}"
    );
    assert!((kt - 0.461).abs() < 0.05, "|T| = {kt}");
    assert!(kr * kr + kt * kt < 1.0);
}

/// A vertical plate one dx thick standing on the bed across the tank, water on its left
/// only, thrown at it by a dam break (a column 0.2 m wide and 0.12 m high, 0.1 m from the
/// plate, its front running up the plate): for 2 s no particle ever reaches the plate's
/// face (x >= 0.30 m), so none is inside it or beyond it, none is lost, every value stays
/// finite (the issue's "a tank with water on one side of a vertical plate only keeps the
/// other side dry", corners included: the foot on the bed and the top the run-up climbs
/// towards). Measured: the run-up reaches y = 0.40 m (the plate stands to 0.5 m; with a
/// 0.15 m column and a plate to 0.35 m the jet went over the top at 0.32 s, as it should),
/// the largest F_x 365 N/m.
#[test]
fn a_vertical_plate_keeps_its_far_side_dry() {
    let text = r#"
dim = 2
end_time = 2.0
[fluid]
gravity = [0.0, -9.81]
reference_depth = 0.12
[numerics]
dx = 0.01
kernel = "wendland"
h_over_dx = 1.5
ghost_pressure = "hydrostatic"
viscosity = { artificial = 0.01 }
density_diffusion = { delta = 0.1, form = "fourtakas" }
[tank]
min = [0.0, 0.0]
max = [0.6, 0.6]
walls = ["left", "right", "bottom"]
[[fluid_box]]
min = [0.0, 0.0]
max = [0.2, 0.12]
[[plate]]
name = "wall"
min = [0.3, 0.0]
max = [0.31, 0.5]
[[probe]]
name = "F"
kind = "force"
plate = "wall"
"#;
    let scene = Scene::from_toml_str(text).unwrap();
    let mut sim = Simulation::new(scene).unwrap();
    let n = sim.positions().len() / 2;
    let (mut x_max, mut y_max, mut f_max) = (0.0f64, 0.0f64, 0.0f64);
    for k in 1..=100 {
        sim.advance(0.02 * k as f64).unwrap();
        let p = sim.positions();
        assert_eq!(
            p.len() / 2,
            n,
            "a particle was lost by {} s",
            0.02 * k as f64
        );
        assert!(p.iter().all(|v| v.is_finite()));
        for c in p.chunks(2) {
            x_max = x_max.max(c[0]);
            y_max = y_max.max(c[1]);
        }
        let (f, _) = sim.plate_force("wall").unwrap();
        assert!(f.iter().all(|v| v.is_finite()));
        f_max = f_max.max(f[0]);
    }
    println!(
        "rightmost particle x = {x_max:.4} m, highest y = {y_max:.4} m, largest F_x {f_max:.1} N/m"
    );
    assert!(
        x_max < 0.3,
        "a particle reached x = {x_max} (the plate is 0.30-0.31 m)"
    );
    // the water did reach the plate and push it
    assert!(x_max > 0.28 && f_max > 0.0, "x_max {x_max}, F_x {f_max}");
}

/// scenes/plate_stream.toml (a periodic channel, the water started at 0.1 m/s along the
/// seed's plate) ending at `end` s, without snapshots.
fn stream_scene(end: f64) -> String {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/plate_stream.toml"
    ))
    .unwrap();
    text.replace("end_time = 8.0", &format!("end_time = {end}"))
        .replace("vtk_interval = 0.5\n", "")
}

#[test]
fn a_stream_along_a_plate_in_a_periodic_channel_keeps_out_of_it() {
    // The stream crosses the periodic seam (0.1 m/s over 1 s) and passes the plate; no
    // particle is lost, none ends inside the plate, every value stays finite. What the
    // plate does to the stream is measured in docs/VALIDATION.md ("Plates: a steady stream
    // along the plate"), not held here.
    let scene = Scene::from_toml_str(&stream_scene(1.0)).unwrap();
    let mut sim = Simulation::new(scene).unwrap();
    let n = sim.positions().len() / 2;
    let inside = |x: &[f64]| x[0] > 0.38 && x[0] < 0.63 && x[1] > 0.14 && x[1] < 0.15;
    for k in 1..=10 {
        sim.advance(0.1 * k as f64).unwrap();
        let p = sim.positions();
        assert_eq!(
            p.len() / 2,
            n,
            "a particle was lost by {} s",
            0.1 * k as f64
        );
        assert!(p.iter().all(|v| v.is_finite()));
        assert!(
            p.chunks(2).all(|x| x[0] >= 0.0 && x[0] < 1.0),
            "outside the period"
        );
        let bad = p.chunks(2).filter(|x| inside(x)).count();
        assert_eq!(
            bad,
            0,
            "{bad} particles inside the plate at {} s",
            0.1 * k as f64
        );
    }
    let (f, _) = sim.plate_force("plate").unwrap();
    assert!(f.iter().all(|v| v.is_finite()));
    let v = sim.velocities();
    assert!(v.iter().all(|v| v.is_finite()));
    let mean_u = v.chunks(2).map(|u| u[0]).sum::<f64>() / n as f64;
    println!("mean u after 1 s: {mean_u:.4} m/s (started at 0.1)");
    // the stream still flows (nothing stops it but the plate)
    assert!(mean_u > 0.05, "mean u {mean_u}");
}

/// The host-positions guardrail sees plates too (docs/SCENE.md, "Limits"): the still
/// tank's lattice leaves its first layer dx/2 from each plate face and warns of nothing; a
/// particle moved onto the plate's top face, or onto its corner, is within dx/4 of the
/// plate, and `set_positions` warns naming it (with `numerics.strict`: refused, nothing
/// changed). Inside the plate, a position is refused as before.
#[test]
fn a_particle_set_on_a_plate_face_warns_naming_the_plate() {
    let place = |text: &str, to: [f64; 2]| {
        let mut sim = Simulation::from_toml_str(text).unwrap();
        let mut x = sim.positions().to_vec();
        let i = (0..x.len() / 2)
            .min_by(|&a, &b| {
                let d = |i: usize| (x[2 * i] - to[0]).powi(2) + (x[2 * i + 1] - to[1]).powi(2);
                d(a).total_cmp(&d(b))
            })
            .unwrap();
        x[2 * i..2 * i + 2].copy_from_slice(&to);
        let r = sim.set_positions(&x);
        (sim, r)
    };
    let text = still_tank();
    let mut sim = Simulation::from_toml_str(&text).unwrap();
    let same = sim.positions().to_vec();
    sim.set_positions(&same).unwrap();
    assert!(sim.warnings().is_empty(), "{:?}", sim.warnings());
    for to in [[0.425, 0.15], [0.3, 0.15], [0.55, 0.1402]] {
        let (sim, r) = place(&text, to);
        r.unwrap();
        assert!(
            sim.warnings()
                .iter()
                .any(|w| w.contains("1 particle(s) within dx/4") && w.contains("plate \"plate\"")),
            "at {to:?}: {:?}",
            sim.warnings()
        );
        let (sim, r) = place(
            &text.replacen("[numerics]\n", "[numerics]\nstrict = true\n", 1),
            to,
        );
        let e = r.unwrap_err().to_string();
        assert!(e.contains("strict") && e.contains("plate \"plate\""), "{e}");
        assert_eq!(sim.positions(), same.as_slice(), "refused: nothing changed");
    }
    let (_, r) = place(&text, [0.425, 0.145]);
    assert!(
        r.unwrap_err()
            .to_string()
            .contains("inside plate \"plate\"")
    );
}
