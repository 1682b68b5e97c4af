//! Stability at the extremes of the parameter space (issue 15). Each case states what the
//! solver must do: stay stable with a bounded error (the bound is given, with what was
//! measured), or stop with a clear error (a status, a message, the last good state kept) —
//! never a panic, a NaN in an output, or a particle outside the tank. The long variant (a
//! still tank for 100 s) is scripts/extremes_long.sh (docs/VALIDATION.md, "Extremes").

mod common;

use houle::{HouleError, Simulation};

const G: f64 = 9.81;

/// scenes/hydrostatic.toml (still water 0.5 m deep in a 0.5 m tank, dx = 0.02, 625
/// particles) with each `(from, to)` replaced.
fn hydrostatic(changes: &[(&str, &str)]) -> String {
    let mut text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/hydrostatic.toml"
    ))
    .unwrap();
    for (from, to) in changes {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    text
}

/// The seed's dam break (scenes/dam_break.toml) at dx = 0.024 (1250 particles), probes every
/// 0.05 s, with each `(from, to)` replaced.
fn dam_break(changes: &[(&str, &str)]) -> String {
    let mut text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/dam_break.toml"
    ))
    .unwrap()
    .replace("dx = 0.012", "dx = 0.024")
    .replace("probe_interval = 0.001", "probe_interval = 0.05");
    for (from, to) in changes {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    text
}

/// Every output of the simulation is finite and no particle beyond a wall (a splash may
/// leave through an open face, as from an open tank).
fn sound(sim: &Simulation, what: &str) {
    let s = sim.scene();
    let d = s.dim;
    let wall = |k: usize, max: bool| {
        s.tank
            .walls
            .iter()
            .any(|w| w.axis_side(d) == Some((k, max)))
    };
    let x = sim.positions();
    for (i, p) in x.chunks(d).enumerate() {
        for k in 0..d {
            assert!(
                p[k].is_finite()
                    && (p[k] >= s.tank.min[k] || !wall(k, false))
                    && (p[k] <= s.tank.max[k] || !wall(k, true)),
                "{what}: particle {i} at {p:?} beyond a wall"
            );
        }
    }
    for v in sim
        .velocities()
        .iter()
        .chain(&sim.densities())
        .chain(&sim.pressures())
        .chain(&sim.probe_values())
    {
        assert!(v.is_finite(), "{what}: a non-finite output");
    }
}

/// Positions sorted by particle id (the arrays are in cell order).
fn by_id(sim: &Simulation) -> Vec<Vec<f64>> {
    let d = sim.dim();
    let mut v: Vec<(u64, Vec<f64>)> = sim
        .ids()
        .into_iter()
        .zip(sim.positions().chunks(d).map(|c| c.to_vec()))
        .collect();
    v.sort_by_key(|p| p.0);
    v.into_iter().map(|p| p.1).collect()
}

/// The largest particle speed (2D).
fn max_speed(sim: &Simulation) -> f64 {
    sim.velocities()
        .chunks(2)
        .map(|v| v[0].hypot(v[1]))
        .fold(0.0, f64::max)
}

/// The largest distance, along any axis, between the particles of `a` and those of `b`
/// mapped by `map` (both by id).
fn max_gap(a: &Simulation, b: &Simulation, map: impl Fn(&[f64]) -> [f64; 2]) -> f64 {
    by_id(a)
        .iter()
        .zip(&by_id(b))
        .map(|(p, q)| {
            let q = map(q);
            (q[0] - p[0]).abs().max((q[1] - p[1]).abs())
        })
        .fold(0.0, f64::max)
}

fn probe(sim: &Simulation, name: &str) -> f64 {
    sim.probe_values()[sim.probe_index(name).unwrap()]
}

/// Each integrator at and past its measured CFL limit (guardrails::cfl_limit, from
/// scripts/cfl_limits.sh) on the dam break to 0.3 s (the surge in flight). At the limit: the
/// run reaches 0.3 s, the front within 0.5 % of the integrator's own run at CFL 0.05
/// (measured: within 0.03 %). Past it: Verlet at CFL 0.5 stops with HOULE_ERR_UNSTABLE naming
/// the step and the particle, the state kept at the last good step, further steps refused;
/// past 1 the scene is refused.
#[test]
fn each_integrator_at_and_past_its_cfl_limit() {
    for (integ, limit) in [
        ("rk2", 0.4),
        ("rk4", 1.0),
        ("symplectic", 0.4),
        ("verlet", 0.2),
    ] {
        let front = |cfl: f64| {
            let text = dam_break(&[
                ("integrator = \"rk2\"", &format!("integrator = \"{integ}\"")),
                ("cfl = 0.2", &format!("cfl = {cfl}")),
            ]);
            let mut sim = Simulation::from_toml_str(&text).unwrap();
            sim.advance(0.3).unwrap();
            sound(&sim, integ);
            probe(&sim, "front")
        };
        let (reference, at) = (front(0.05), front(limit));
        let rel = (at - reference).abs() / reference;
        println!("{integ}: front at 0.3 s {at:.5} m at CFL {limit}, {rel:.2e} from CFL 0.05");
        assert!(
            rel < 5e-3,
            "{integ} at CFL {limit}: front {at} vs {reference}"
        );
    }
    let text = dam_break(&[
        ("integrator = \"rk2\"", "integrator = \"verlet\""),
        ("cfl = 0.2", "cfl = 0.5"),
    ]);
    let mut sim = Simulation::from_toml_str(&text).unwrap();
    let e = sim.advance(0.3).unwrap_err();
    assert!(matches!(e, HouleError::Unstable(_)), "{e}");
    let m = e.to_string();
    assert!(m.contains("particle") && m.contains("state kept"), "{m}");
    assert!(sim.time() < 0.3 && sim.has_failed());
    sound(&sim, "verlet past its limit");
    assert!(sim.step().is_err());
    let e = common::refusal(&dam_break(&[("cfl = 0.2", "cfl = 1.5")]));
    assert!(e.contains("numerics.cfl"), "{e}");
}

/// c0 from sound_speed_factor 3 (far below the usual 10) and 40 (far above): the still tank
/// stays still for 1 s. Bounds: the bottom pressure within 6 % (factor 3; measured +4.45 %:
/// c0 = 9.4 m/s compresses the bottom by 5.7 %) and 2 % (factor 40; measured +0.27 %) of ρ g H = 4905 Pa, max |u| below
/// 2 % of sqrt(g H) (measured 0.92 % and 1.8e-4 %). Factor 3 warns (the density guardrail: 80 % of
/// the particles beyond 1 %); factor 40 does not.
#[test]
fn sound_speed_factor_3_and_40_keep_still_water_still() {
    for (factor, bound, warns) in [("3.0", 0.06, true), ("40.0", 0.02, false)] {
        let text = hydrostatic(&[(
            "sound_speed_factor = 10.0",
            &format!("sound_speed_factor = {factor}"),
        )]);
        let mut sim = Simulation::from_toml_str(&text).unwrap();
        sim.advance(1.0).unwrap();
        sound(&sim, factor);
        let p = probe(&sim, "p_bottom");
        let umax = max_speed(&sim);
        let scale = (G * 0.5f64).sqrt();
        println!(
            "factor {factor}: p_bottom {p:.1} Pa ({:+.3} %), max |u| {umax:.3e} m/s ({:.3e} sqrt(gH)), warnings {:?}",
            100.0 * (p / 4905.0 - 1.0),
            umax / scale,
            sim.warnings()
        );
        assert!((p / 4905.0 - 1.0).abs() < bound, "factor {factor}: {p}");
        assert!(umax < 0.02 * scale, "factor {factor}: {umax}");
        assert_eq!(
            sim.warnings()
                .iter()
                .any(|w| w.contains("too small for the flow")),
            warns,
            "factor {factor}: {:?}",
            sim.warnings()
        );
    }
}

/// h/dx at the ends of its accepted range [0.5, 4], the still tank for 0.5 s; both warn
/// (outside the Gaussian's tested [1.1, 2.5]). At 4 it stays still: the bottom pressure
/// within 3 % of ρ g H (measured +1.75 %), max |u| below 1 % of sqrt(g H) (measured 0.29 %).
/// At 0.5 (support 1.5 dx: 8 neighbours) it stays sound but is wrong — the bottom pressure
/// 3.7 times ρ g H, max |u| 0.62 m/s —, which is what the guardrail warns of: asserted are
/// only soundness and the warning.
#[test]
fn h_over_dx_at_the_ends_of_its_range() {
    for hdx in ["0.5", "4.0"] {
        let text = hydrostatic(&[("h_over_dx = 1.33", &format!("h_over_dx = {hdx}"))]);
        let mut sim = Simulation::from_toml_str(&text).unwrap();
        assert!(
            sim.warnings()
                .iter()
                .any(|w| w.contains("numerics.h_over_dx")),
            "{hdx}: {:?}",
            sim.warnings()
        );
        sim.advance(0.5).unwrap();
        sound(&sim, hdx);
        let p = probe(&sim, "p_bottom");
        let umax = max_speed(&sim);
        println!("h/dx {hdx}: p_bottom {p:.1} Pa, max |u| {umax:.3e} m/s");
        if hdx == "4.0" {
            assert!((p / 4905.0 - 1.0).abs() < 0.03, "{p}");
            assert!(umax < 0.01 * (G * 0.5f64).sqrt(), "{umax}");
        }
    }
}

/// One particle: nothing to interact with, so it falls freely; RK2 integrates a constant
/// acceleration exactly: y = y0 − g t²/2 to round-off (bound 1e-12 m; measured 4.6e-15 m
/// after 0.5 s).
#[test]
fn a_single_particle_falls_freely() {
    let text = hydrostatic(&[
        ("max = [0.5, 0.8]", "max = [0.5, 3.0]"),
        (
            "[[fluid_box]]\nmin = [0.0, 0.0]\nmax = [0.5, 0.5]",
            "[[fluid_box]]\nmin = [0.24, 2.0]\nmax = [0.26, 2.02]",
        ),
    ]);
    let mut sim = Simulation::from_toml_str(&text).unwrap();
    assert_eq!(sim.particle_count(), 1);
    let y0 = sim.positions()[1];
    sim.advance(0.5).unwrap();
    let y = sim.positions()[1];
    let exact = y0 - 0.5 * G * 0.25;
    println!("single particle: y {y}, exact {exact}, {:.3e} m", y - exact);
    assert!((y - exact).abs() < 1e-12);
    sound(&sim, "one particle");
}

/// One column of particles (a fluid box one dx wide) standing in the open tank collapses
/// sideways and stays sound for 0.5 s.
#[test]
fn a_single_column_collapses_soundly() {
    let text = hydrostatic(&[(
        "[[fluid_box]]\nmin = [0.0, 0.0]\nmax = [0.5, 0.5]",
        "[[fluid_box]]\nmin = [0.24, 0.0]\nmax = [0.26, 0.5]",
    )]);
    let mut sim = Simulation::from_toml_str(&text).unwrap();
    assert_eq!(sim.particle_count(), 25);
    sim.advance(0.5).unwrap();
    sound(&sim, "one column");
}

/// Two fluid boxes that overlap put two particles at each common lattice point (25 here):
/// warned; the pairs at distance 0 give no NaN (∇W(0) = 0) and the tank stays sound for
/// 0.1 s. A scene without fluid is refused, naming fluid_box.
#[test]
fn overlapping_fluid_boxes_and_no_fluid() {
    let text = hydrostatic(&[(
        "[[fluid_box]]\nmin = [0.0, 0.0]\nmax = [0.5, 0.5]",
        "[[fluid_box]]\nmin = [0.0, 0.0]\nmax = [0.5, 0.5]\n\n[[fluid_box]]\nmin = [0.2, 0.2]\nmax = [0.3, 0.3]",
    )]);
    let mut sim = Simulation::from_toml_str(&text).unwrap();
    assert_eq!(sim.particle_count(), 625 + 25);
    assert!(
        sim.warnings()
            .iter()
            .any(|w| w.contains("fluid_box[1] overlaps fluid_box[0]")),
        "{:?}",
        sim.warnings()
    );
    sim.advance(0.1).unwrap();
    sound(&sim, "overlap");
    let text = hydrostatic(&[("[[fluid_box]]\nmin = [0.0, 0.0]\nmax = [0.5, 0.5]\n", "")]);
    let e = common::refusal(&text);
    assert!(e.contains("fluid_box"), "{e}");
}

/// The same tank 1e4 m from the origin: after 200 steps every particle within 1e-11 m of the
/// centred tank's (coordinates near 1e4 round to 1e4 · 2^-52 = 1.8e-12 m; measured
/// 8.7e-13 m), the clock within 1e-12 relative (measured 7.2e-14: dt follows max |u|).
#[test]
fn far_from_the_origin() {
    let steps = 200;
    let mut base = Simulation::from_toml_str(&hydrostatic(&[])).unwrap();
    for _ in 0..steps {
        base.step().unwrap();
    }
    let far = hydrostatic(&[
        (
            "min = [0.0, 0.0]\nmax = [0.5, 0.8]",
            "min = [10000.0, 0.0]\nmax = [10000.5, 0.8]",
        ),
        (
            "min = [0.0, 0.0]\nmax = [0.5, 0.5]",
            "min = [10000.0, 0.0]\nmax = [10000.5, 0.5]",
        ),
        ("position = [0.25, 0.0]", "position = [10000.25, 0.0]"),
        ("x = 0.25", "x = 10000.25"),
    ]);
    let mut sim = Simulation::from_toml_str(&far).unwrap();
    for _ in 0..steps {
        sim.step().unwrap();
    }
    sound(&sim, "far");
    let dmax = max_gap(&base, &sim, |q| [q[0] - 1e4, q[1]]);
    println!("far: max position difference {dmax:.3e} m");
    assert!(dmax < 1e-11, "{dmax}");
    assert!((sim.time() / base.time() - 1.0).abs() < 1e-12);
}

/// The still tank's 25 × 25 lattice moved by the host (`set_positions`) dx/2 down, each
/// particle keeping its hydrostatic density: its first row on the bed (y = 0), where each
/// particle coincides with its own mirror ghost. It warns (the guardrail on host positions:
/// 25 particles within dx/4 of a wall), and with `numerics.strict` the same positions are
/// refused and nothing changes. What it must do: stay sound for 0.5 s with bounded speeds,
/// every speed below 6 % of √(g H) (measured 4.71 %; 0.10 % from the fluid box). What it
/// does to the pressure, and why it warns: the layer on the bed overlaps its ghosts (each
/// of its pairs with the row above is counted twice, once mirrored), its density falls as
/// the water above it settles, and the layer stays stuck on the wall at a third of its
/// hydrostatic pressure, the row above at 60 %, the third row 20 % above it, carrying the
/// column: the bed probe reads −89 % of ρ g H at worst (0.2 s) and settles at −51 % (1 to
/// 3 s, measured by a longer run). Asserted: the pressure stays positive.
#[test]
fn particles_started_on_the_bed() {
    let dx = 0.02;
    let h = 0.5;
    // each particle moved dx/2 down: it keeps its own (hydrostatic) density
    let lower = |sim: &Simulation| -> Vec<f64> {
        let x = sim.positions();
        let x: Vec<f64> = x.chunks(2).flat_map(|c| [c[0], c[1] - 0.5 * dx]).collect();
        x
    };
    let strict = hydrostatic(&[("ghost_pressure", "strict = true\nghost_pressure")]);
    let mut sim = Simulation::from_toml_str(&strict).unwrap();
    let before = sim.positions();
    let e = sim.set_positions(&lower(&sim)).unwrap_err();
    assert!(
        matches!(&e, HouleError::InvalidArgument(m) if m.contains("strict") && m.contains("25 particle(s) within dx/4")),
        "{e}"
    );
    assert_eq!(sim.positions(), before);
    let mut sim = Simulation::from_toml_str(&hydrostatic(&[])).unwrap();
    let x = lower(&sim);
    assert!(x.chunks(2).filter(|c| c[1] == 0.0).count() == 25);
    sim.set_positions(&x).unwrap();
    assert!(
        sim.warnings()
            .iter()
            .any(|w| w.contains("25 particle(s) within dx/4") && w.contains("the min y wall")),
        "{:?}",
        sim.warnings()
    );
    let (mut umax, mut p_err) = (0.0f64, 0.0f64);
    while sim.time() < 0.5 {
        sim.step_limited(0.5 - sim.time()).unwrap();
        umax = umax.max(max_speed(&sim));
        let e = probe(&sim, "p_bottom") / (1000.0 * G * h) - 1.0;
        p_err = if e.abs() > p_err.abs() { e } else { p_err };
    }
    sound(&sim, "on the bed");
    let u_rel = umax / (G * h).sqrt();
    println!(
        "on the bed: max |u| {:.2} % of sqrt(g H), bottom pressure {:+.2} %",
        100.0 * u_rel,
        100.0 * p_err
    );
    assert!(u_rel < 0.06, "{u_rel}");
    assert!(p_err > -1.0, "{p_err}");
}

/// The lattice placed with its first and last columns on the side walls as well (the tank
/// 0.46 m wide, 24 × 25 particles at (i dx, j dx), each keeping its hydrostatic density):
/// two particles in the corners, a layer on each of three walls, 72 particles warned of.
/// What it must do: stay sound with bounded speeds, or stop with a clear error (the step
/// and the particle named, the state kept at the last good step, further steps refused).
/// Measured: it stays sound to 0.5 s, but the side walls' layers overlapping their ghosts
/// stir the tank: every speed below 27.8 % of √(g H) (bound 35 %; the bed alone: 4.7 %),
/// the bed probe at worst −95.3 % of ρ g H (the bed layer's, above). (A host that gave the
/// same positions to the particles in another order, each particle's density then not
/// its depth's, stopped with the Wendland kernel at t = 0.27 s, a particle by the corner at
/// −50 % density, with such an error.)
#[test]
fn particles_started_on_the_walls_and_in_the_corners() {
    let (dx, n) = (0.02, 24usize);
    let text = hydrostatic(&[
        (
            "min = [0.0, 0.0]\nmax = [0.5, 0.8]",
            "min = [0.0, 0.0]\nmax = [0.46, 0.8]",
        ),
        // 23 columns, and one more box one column wide: 24 × 25 particles to place
        (
            "min = [0.0, 0.0]\nmax = [0.5, 0.5]",
            "min = [0.0, 0.0]\nmax = [0.46, 0.5]\n\n[[fluid_box]]\nmin = [0.0, 0.0]\nmax = [0.02, 0.5]",
        ),
        ("position = [0.25, 0.0]", "position = [0.23, 0.0]"),
        ("x = 0.25", "x = 0.23"),
    ]);
    let mut sim = Simulation::from_toml_str(&text).unwrap();
    assert_eq!(sim.particle_count(), n * 25);
    // each particle moved dx/2 left and down, keeping its own (hydrostatic) density; the
    // second box's column (the larger ids at x = 0.01) becomes the last, at x = 0.46
    let ids = sim.ids();
    let first_extra = ids.iter().copied().max().unwrap() + 1 - 25;
    let x: Vec<f64> = sim
        .positions()
        .chunks(2)
        .zip(&ids)
        .flat_map(|(c, &id)| {
            let i = if id >= first_extra {
                n - 1
            } else {
                (c[0] / dx).floor() as usize
            };
            [i as f64 * dx, c[1] - 0.5 * dx]
        })
        .collect();
    assert_eq!(x.chunks(2).filter(|c| c[0] == 0.46).count(), 25);
    assert_eq!(
        x.chunks(2).filter(|c| c[0] == 0.0 && c[1] == 0.0).count(),
        1
    );
    sim.set_positions(&x).unwrap();
    assert!(
        sim.warnings()
            .iter()
            .any(|w| w.contains("72 particle(s) within dx/4")),
        "{:?}",
        sim.warnings()
    );
    let (mut umax, mut p_err) = (0.0f64, 0.0f64);
    let failure = loop {
        let t = sim.time();
        match sim.step_limited(0.5 - t) {
            Ok(_) => {
                umax = umax.max(max_speed(&sim));
                let e = probe(&sim, "p_bottom") / (1000.0 * G * 0.5) - 1.0;
                p_err = if e.abs() > p_err.abs() { e } else { p_err };
                if sim.time() >= 0.5 {
                    break None;
                }
            }
            Err(e) => {
                assert_eq!(sim.time(), t, "the state stays at the last good step");
                break Some(e);
            }
        }
    };
    sound(&sim, "on the walls and in the corners");
    if let Some(e) = failure {
        println!(
            "on the walls and in the corners: stops at t = {:.4} s: {e}",
            sim.time()
        );
        assert!(
            matches!(&e, HouleError::Unstable(m) if m.contains("particle") && m.contains("state kept")),
            "{e}"
        );
        assert!(sim.step().is_err(), "further steps are refused");
    } else {
        println!(
            "on the walls and in the corners: reaches 0.5 s, max |u| {:.2} % of sqrt(g H), bed probe at worst {:+.2} %",
            100.0 * umax / (G * 0.5f64).sqrt(),
            100.0 * p_err
        );
    }
    assert!(umax / (G * 0.5f64).sqrt() < 0.35, "{umax}");
}

/// Particles on cell boundaries: the still tank with the Wendland kernel at h/dx = 1.75
/// (support, and cell, 3.5 dx = 0.07 m; the cells start at the tank's corner, less two
/// cells): the lattice's columns and rows at 3.5 dx + 7 m dx (x = 0.07, 0.21, 0.35, 0.49 m) lie
/// on cell boundaries, up to the rounding of (x − origin) / cell (MEASURED_ON of the
/// particles land within 1e-12 cells of an integer). Their mirror images, x -> 0.5 − x,
/// lie a third of a cell from one. The tank is mirror-symmetric, so after 0.5 s every
/// particle must stand within round-off of its twin's mirror image (a pair lost or
/// counted twice on a boundary would break the symmetry by the pair's force; bound
/// 1e-12 m, measured 2.4e-15 m).
#[test]
fn particles_on_cell_boundaries_keep_the_mirror_symmetry() {
    let (dx, width) = (0.02, 0.5);
    let text = hydrostatic(&[(
        "kernel = \"gaussian\"\nh_over_dx = 1.33",
        "kernel = \"wendland\"\nh_over_dx = 1.75",
    )]);
    let mut sim = Simulation::from_toml_str(&text).unwrap();
    let cell = 2.0 * 1.75 * dx;
    let origin = -2.0 * cell;
    let on = sim
        .positions()
        .iter()
        .filter(|&&c| {
            let f = (c - origin) / cell;
            (f - f.round()).abs() < 1e-12
        })
        .count();
    let pos = by_id(&sim);
    let ids = {
        let mut v = sim.ids();
        v.sort();
        v
    };
    // the twin of each particle: the one at its mirror image
    let twin: Vec<usize> = pos
        .iter()
        .map(|p| {
            pos.iter()
                .position(|q| (q[0] - (width - p[0])).abs() < 1e-9 && (q[1] - p[1]).abs() < 1e-9)
                .unwrap()
        })
        .collect();
    let mut sym = 0.0f64;
    while sim.time() < 0.5 {
        sim.step_limited(0.5 - sim.time()).unwrap();
    }
    sound(&sim, "on cell boundaries");
    let now = by_id(&sim);
    assert_eq!(sim.ids().len(), ids.len());
    for (i, &j) in twin.iter().enumerate() {
        sym = sym
            .max((now[i][0] - (width - now[j][0])).abs())
            .max((now[i][1] - now[j][1]).abs());
    }
    println!(
        "on cell boundaries: {on} of {} coordinates on a boundary, asymmetry {sym:.3e} m",
        2 * pos.len()
    );
    assert!(on >= 2 * 3 * 25, "{on}");
    assert!(sym < 1e-12, "asymmetry {sym}");
}

/// The still tank at dx = 1e-5 m: every length divided by 2000. Under Froude scaling (g
/// fixed, c0 = 10 sqrt(2 g H), times by sqrt(2000)) it is the same scene: after the same 200
/// steps the positions times 2000 equal the full-size tank's within 1e-12 m (measured
/// 1.4e-15 m), and the clock is sqrt(2000) times shorter within 1e-14.
#[test]
fn a_tiny_tank_is_the_same_scene() {
    let steps = 200;
    let mut base = Simulation::from_toml_str(&hydrostatic(&[])).unwrap();
    let tiny = hydrostatic(&[
        ("reference_depth = 0.5", "reference_depth = 0.00025"),
        ("[numerics]\ndx = 0.02", "[numerics]\ndx = 0.00001"),
        (
            "min = [0.0, 0.0]\nmax = [0.5, 0.8]",
            "min = [0.0, 0.0]\nmax = [0.00025, 0.0004]",
        ),
        (
            "min = [0.0, 0.0]\nmax = [0.5, 0.5]",
            "min = [0.0, 0.0]\nmax = [0.00025, 0.00025]",
        ),
        ("position = [0.25, 0.0]", "position = [0.000125, 0.0]"),
        ("x = 0.25", "x = 0.000125"),
        ("probe_interval = 0.01", "probe_interval = 0.0002"),
    ]);
    let mut sim = Simulation::from_toml_str(&tiny).unwrap();
    assert_eq!(sim.particle_count(), base.particle_count());
    assert!(sim.warnings().is_empty(), "{:?}", sim.warnings());
    for _ in 0..steps {
        base.step().unwrap();
        sim.step().unwrap();
    }
    sound(&sim, "tiny");
    let dmax = max_gap(&base, &sim, |q| [q[0] * 2000.0, q[1] * 2000.0]);
    let ratio = base.time() / sim.time();
    println!("tiny: time ratio {ratio}, max scaled position difference {dmax:.3e} m");
    assert!(dmax < 1e-12, "{dmax}");
    assert!((ratio / 2000f64.sqrt() - 1.0).abs() < 1e-14, "{ratio}");
}

/// Zero gravity (c0 given): still water stays exactly still (max |u| = 0) for 0.5 s.
/// Gravity along x, the water started hydrostatic along y in a closed tank: it surges
/// against the right wall and stays sound for 0.5 s (the density guardrail warns at the
/// impact: 1.1 % of the particles beyond 1 %).
#[test]
fn zero_gravity_and_gravity_along_x() {
    let zero = hydrostatic(&[
        (
            "gravity = [0.0, -9.81]",
            "gravity = [0.0, 0.0]\nsound_speed = 22.1",
        ),
        ("reference_depth = 0.5\n", ""),
    ]);
    let mut sim = Simulation::from_toml_str(&zero).unwrap();
    sim.advance(0.5).unwrap();
    sound(&sim, "zero gravity");
    let umax = sim.velocities().iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert_eq!(umax, 0.0, "still water without gravity moved");
    let along_x = hydrostatic(&[
        ("gravity = [0.0, -9.81]", "gravity = [9.81, 0.0]"),
        (
            "walls = [\"left\", \"right\", \"bottom\"]",
            "walls = [\"left\", \"right\", \"bottom\", \"top\"]",
        ),
    ]);
    let mut sim = Simulation::from_toml_str(&along_x).unwrap();
    sim.advance(0.5).unwrap();
    sound(&sim, "gravity along x");
}

/// The dam break in tanks 2, 3.2196 (the seed's) and 6 m long: the surge at 0.3 s (before it
/// reaches the nearest wall, at 2 m) does not depend on where the far wall is — bit for bit
/// (measured: the same positions, the same front).
#[test]
fn the_dam_break_does_not_depend_on_the_tanks_length() {
    let mut runs = Vec::new();
    for len in ["2.0", "3.2196", "6.0"] {
        let text = dam_break(&[("max = [3.2196, 1.8]", &format!("max = [{len}, 1.8]"))])
            .replace("position = [3.2196,", &format!("position = [{len},"));
        let mut sim = Simulation::from_toml_str(&text).unwrap();
        sim.advance(0.3).unwrap();
        sound(&sim, len);
        runs.push((len, probe(&sim, "front"), by_id(&sim)));
    }
    for r in &runs[1..] {
        assert_eq!(r.1, runs[0].1, "length {}", r.0);
        assert!(r.2 == runs[0].2, "length {}: the particles differ", r.0);
    }
}

/// An end time that is no multiple of anything lands exactly, and so does a last step of
/// 1e-13 s.
#[test]
fn an_odd_end_time_lands_exactly() {
    let mut sim = Simulation::from_toml_str(&hydrostatic(&[])).unwrap();
    let t_end = 0.123_456_789_012_345_6;
    sim.advance(t_end).unwrap();
    assert_eq!(sim.time(), t_end);
    sim.advance(t_end + 1e-13).unwrap();
    assert_eq!(sim.time(), t_end + 1e-13);
    sound(&sim, "odd end time");
}

/// A body force of 1e30 m/s²: the force limit 0.25 sqrt(h / |a|) would take the step to
/// 4e-17 s, below 1e-9 h / c0: the step fails naming the limit and a particle, nothing moved.
#[test]
fn a_collapsing_time_step_is_an_error_naming_the_particle() {
    let text = hydrostatic(&[(
        "gravity = [0.0, -9.81]",
        "gravity = [0.0, -9.81]\nbody_force = [1e30, 0.0]",
    )]);
    let mut sim = Simulation::from_toml_str(&text).unwrap();
    let x0 = sim.positions();
    let e = sim.step().unwrap_err();
    assert!(matches!(e, HouleError::Unstable(_)));
    let m = e.to_string();
    assert!(
        m.contains("collapsed") && m.contains("force limit") && m.contains("particle"),
        "{m}"
    );
    assert_eq!(sim.positions(), x0);
    assert_eq!(sim.time(), 0.0);
}

/// The smallest distance between two fluid particles (2D, all pairs).
fn min_pair_distance(sim: &Simulation) -> f64 {
    let x = sim.positions();
    let p: Vec<&[f64]> = x.chunks(2).collect();
    let mut best = f64::INFINITY;
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            best = best.min((p[i][0] - p[j][0]).hypot(p[i][1] - p[j][1]));
        }
    }
    best
}

/// A violent impact with strong tension (tests/data/extremes/impact.toml): a block falling
/// at 4 m/s onto the bed, 0.3 s. It must stay sound, and the case is what it claims: the
/// bed's pressure peaks above ρ c0 u (measured: 210 kPa, 2.65 ρ c0 u), the water inside goes
/// into tension below −ρ c0 u / 4 (measured: −33 kPa, −0.42 ρ c0 u, at 0.1 m), the density
/// guardrail warns (4.5 % of the particles beyond 1 % at t = 0.010 s). What the tension
/// does (docs/VALIDATION.md, "Extremes"): it pulls particles onto each other — the closest
/// pair comes within 1e-3 dx (measured: 2e-4 dx at t = 0.126 s), the tensile instability
/// of SPH with a Tait law that has no cavitation — and thin sheets leave the impact at up
/// to 3.3 times its speed (bound 4); nothing becomes non-finite or crosses a wall.
#[test]
fn a_violent_impact_with_tension_stays_sound() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/extremes/impact.toml"
    ))
    .unwrap();
    let mut sim = Simulation::from_toml_str(&text).unwrap();
    let (u, dx) = (4.0, 0.01);
    let rho_c_u = 1000.0 * 10.0 * (2.0 * G * 0.2f64).sqrt() * u;
    let (mut p_max, mut p_min, mut gap, mut speed) = (0.0f64, 0.0f64, f64::INFINITY, 0.0f64);
    let mut gap_at = 0.0;
    for k in 1..=600 {
        sim.advance(k as f64 * 0.0005).unwrap();
        sound(&sim, "impact");
        p_max = p_max.max(probe(&sim, "p_bottom"));
        p_min = p_min.min(probe(&sim, "p_mid")).min(probe(&sim, "p_bottom"));
        speed = speed.max(max_speed(&sim));
        let g = min_pair_distance(&sim);
        if g < gap {
            (gap, gap_at) = (g, sim.time());
        }
    }
    println!(
        "p_max {:.2} ρc0u, p_min {:.2} ρc0u, closest pair {:.2e} dx at t = {gap_at:.4}, \
         fastest {:.2} u",
        p_max / rho_c_u,
        p_min / rho_c_u,
        gap / dx,
        speed / u
    );
    assert!(p_max > rho_c_u, "{p_max}");
    assert!(p_min < -0.25 * rho_c_u, "{p_min}");
    assert!(
        gap < 1e-3 * dx,
        "the tension no longer pairs particles: {gap}"
    );
    assert!(speed < 4.0 * u, "{speed}");
    assert!(
        sim.warnings()
            .iter()
            .any(|w| w.contains("|ρ/ρ0 − 1| above 1 %")),
        "{:?}",
        sim.warnings()
    );
}

/// 10⁶ steps without drift of the clock: one particle at rest in a closed box without
/// gravity steps at a constant dt (5.32e-5 s, not a binary fraction) to t = 53.2 s. The
/// clock must be the correctly rounded exact sum of the steps' dt (summed exactly in
/// 2⁻¹⁰⁰ s units), within an ulp of t (measured: 0 ulp); the plain sum `t += dt` of the
/// same steps, the clock before 2026-12-20, drifts by 1.4e-9 s (117,785 ulp).
#[test]
fn a_million_steps_keep_an_exact_clock() {
    let text = r#"dim = 2
end_time = 1000.0
[fluid]
gravity = [0.0, 0.0]
sound_speed = 10.0
[numerics]
dx = 0.001
cfl = 0.4
[tank]
min = [0.0, 0.0]
max = [0.1, 0.1]
walls = ["left", "right", "bottom", "top"]
[[fluid_box]]
min = [0.05, 0.05]
max = [0.051, 0.051]
"#;
    let mut sim = Simulation::from_toml_str(text).unwrap();
    let scale = 2f64.powi(100);
    let (mut exact, mut plain) = (0i128, 0.0f64);
    for _ in 0..1_000_000 {
        let dt = sim.step().unwrap();
        let units = dt * scale;
        assert_eq!(units.fract(), 0.0, "dt {dt} is not a multiple of 2^-100");
        exact += units as i128;
        plain += dt;
    }
    let exact = exact as f64 / scale; // i128 → f64 rounds to nearest; the division is exact
    let ulp = f64::EPSILON * exact;
    println!(
        "t = {exact} s: the clock is {:.1} ulp from the exact sum, the plain sum {:.1} ulp ({:e} s)",
        (sim.time() - exact) / ulp,
        (plain - exact) / ulp,
        plain - exact
    );
    assert!(
        (sim.time() - exact).abs() <= ulp,
        "{} vs {exact}",
        sim.time()
    );
    sound(&sim, "a million steps");
}
