//! Viscous flow (issue 13): laminar viscosity (Morris, Fox & Zhu 1997) with no-slip and
//! moving walls and periodic axes, against the exact channel flows; the Taylor–Green vortex
//! with particle shifting; momentum in a periodic box; bad input naming the key and the
//! value.
//!
//! Reference: Morris et al. (1997), J. Comput. Phys. 136, 214–226, section 4: a channel of
//! width L = 1e-3 m, ν = 1e-6 m²/s, ρ = 1000 kg/m³; Couette with the upper plate at
//! U0 = 2.5e-5 m/s; Poiseuille driven by F = 2e-4 m/s² (u_max = F L²/(8ν) = 2.5e-5 m/s).
//! Both with 40 particles across (the issue's minimum), periodic along the plates.
//! Tolerances (issue 13): the velocity over every particle within 5 % (L2, relative to the
//! steady profile's L2 norm) during the transient and within 2 % at steady state; the
//! velocity extrapolated to each wall within 1 % of U0 (u_max) of the wall's velocity.

mod common;

use houle::Simulation;
use houle::analysis::viscous_flows::{couette, poiseuille};

const L: f64 = 1e-3;
const NU: f64 = 1e-6;
const N: usize = 40;

/// A channel between no-slip plates at y = 0 and y = L, periodic along x (16 dx long).
fn channel(kernel: &str, h_over_dx: f64, extra_fluid: &str, extra_tank: &str) -> String {
    let dx = L / N as f64;
    let lx = 16.0 * dx;
    format!(
        r#"dim = 2
end_time = 1.0
[fluid]
gravity = [0.0, 0.0]
sound_speed = 2.5e-4
{extra_fluid}
[numerics]
dx = {dx}
kernel = "{kernel}"
h_over_dx = {h_over_dx}
integrator = "rk2"
viscosity = {{ laminar = {NU} }}
[tank]
min = [0.0, 0.0]
max = [{lx}, {L}]
walls = ["bottom", "top"]
wall_condition = "no_slip"
periodic = ["x"]
{extra_tank}
[[fluid_box]]
min = [0.0, 0.0]
max = [{lx}, {L}]
"#
    )
}

/// L2 error of u over every particle against `exact(y)`, relative to the L2 norm of
/// `scale(y)`; the largest |v|; and the velocity extrapolated to each wall from the
/// layer means of the first two particle rows (1.5 u_1 − 0.5 u_2).
fn measure(sim: &Simulation, exact: impl Fn(f64) -> f64, scale: impl Fn(f64) -> f64) -> Measure {
    let x = sim.positions();
    let v = sim.velocities();
    let dx = L / N as f64;
    let (mut e2, mut s2, mut vmax) = (0.0, 0.0, 0.0f64);
    let mut rows = vec![(0.0, 0usize); N];
    for (p, u) in x.chunks(2).zip(v.chunks(2)) {
        let y = p[1];
        e2 += (u[0] - exact(y)).powi(2);
        s2 += scale(y).powi(2);
        vmax = vmax.max(u[1].abs());
        let r = ((y / dx) as usize).min(N - 1);
        rows[r].0 += u[0];
        rows[r].1 += 1;
    }
    let mean = |r: usize| rows[r].0 / rows[r].1 as f64;
    Measure {
        l2: (e2 / s2).sqrt(),
        vmax,
        bottom: 1.5 * mean(0) - 0.5 * mean(1),
        top: 1.5 * mean(N - 1) - 0.5 * mean(N - 2),
    }
}

#[derive(Debug)]
struct Measure {
    l2: f64,
    vmax: f64,
    bottom: f64,
    top: f64,
}

#[test]
fn couette_flow_follows_the_series_and_sticks_to_the_walls() {
    let u0 = 2.5e-5;
    let text = channel(
        "gaussian",
        1.33,
        "",
        &format!("wall_velocity = {{ top = [{u0}, 0.0] }}"),
    );
    let mut sim = Simulation::from_toml_str(&text).unwrap();
    for (t, tol) in [
        (0.02, 0.05),
        (0.05, 0.05),
        (0.1, 0.05),
        (0.2, 0.05),
        (1.0, 0.02),
    ] {
        sim.advance(t).unwrap();
        let t = sim.time();
        let m = measure(&sim, |y| couette(y, t, u0, L, NU), |y| u0 * y / L);
        println!("Couette t = {t:.3} s: {m:?}");
        assert!(m.l2 < tol, "t = {t}: L2 {} above {tol}", m.l2);
        assert!(m.vmax < 1e-3 * u0, "t = {t}: |v| up to {}", m.vmax);
        assert!(
            m.bottom.abs() < 0.01 * u0,
            "t = {t}: slip at the bottom {}",
            m.bottom
        );
        assert!(
            (m.top - u0).abs() < 0.01 * u0,
            "t = {t}: slip at the top {}",
            m.top
        );
    }
}

#[test]
fn poiseuille_flow_follows_the_series_and_sticks_to_the_walls() {
    let f = 2e-4;
    let umax = f * L * L / (8.0 * NU);
    let text = channel("gaussian", 1.33, &format!("body_force = [{f}, 0.0]"), "");
    let mut sim = Simulation::from_toml_str(&text).unwrap();
    let steady = |y: f64| f / (2.0 * NU) * y * (L - y);
    for (t, tol) in [
        (0.02, 0.05),
        (0.05, 0.05),
        (0.1, 0.05),
        (0.2, 0.05),
        (1.0, 0.02),
    ] {
        sim.advance(t).unwrap();
        let t = sim.time();
        let m = measure(&sim, |y| poiseuille(y, t, f, L, NU), steady);
        println!("Poiseuille t = {t:.3} s: {m:?}");
        assert!(m.l2 < tol, "t = {t}: L2 {} above {tol}", m.l2);
        assert!(m.vmax < 1e-3 * umax, "t = {t}: |v| up to {}", m.vmax);
        assert!(
            m.bottom.abs() < 0.01 * umax,
            "t = {t}: slip at the bottom {}",
            m.bottom
        );
        assert!(
            m.top.abs() < 0.01 * umax,
            "t = {t}: slip at the top {}",
            m.top
        );
    }
}

/// A doubly periodic box with no walls and no gravity, started from a shear field by the
/// host: the total momentum stays what it was to round-off (the pair forces are equal and
/// opposite; an image's position is its source's shifted by the period, which rounds at
/// the last bit of the coordinate).
#[test]
fn momentum_is_conserved_in_a_periodic_box() {
    let text = r#"dim = 2
end_time = 1.0
[fluid]
gravity = [0.0, 0.0]
sound_speed = 10.0
[numerics]
dx = 0.02
viscosity = { laminar = 1.0e-3, artificial = 0.02 }
density_diffusion = { delta = 0.1 }
[tank]
min = [0.0, 0.0]
max = [1.0, 1.0]
periodic = ["x", "y"]
[[fluid_box]]
min = [0.0, 0.0]
max = [1.0, 1.0]
"#;
    let mut sim = Simulation::from_toml_str(text).unwrap();
    let x = sim.positions();
    let two_pi = 2.0 * std::f64::consts::PI;
    let uv: Vec<f64> = x
        .chunks(2)
        .flat_map(|p| {
            [
                (two_pi * p[1]).sin() + 0.3 * (two_pi * p[0]).cos(),
                0.5 * (two_pi * p[0]).sin() + 0.2,
            ]
        })
        .collect();
    sim.set_velocities(&uv).unwrap();
    let momentum = |sim: &Simulation| {
        let v = sim.velocities();
        let mut p = [0.0f64; 2];
        let mut abs = 0.0;
        for u in v.chunks(2) {
            p[0] += u[0];
            p[1] += u[1];
            abs += u[0].abs() + u[1].abs();
        }
        (p, abs)
    };
    let (p0, abs0) = momentum(&sim);
    for _ in 0..200 {
        sim.step().unwrap();
    }
    let (p1, _) = momentum(&sim);
    let drift = ((p1[0] - p0[0]).abs() + (p1[1] - p0[1]).abs()) / abs0;
    println!("momentum {p0:?} -> {p1:?}: drift {drift:e} of sum |u| over 200 steps");
    assert!(drift < 1e-12, "momentum drift {drift:e}");
    // the particles stay in the box
    assert!(sim.positions().iter().all(|c| (0.0..1.0).contains(c)));
}

#[test]
fn bad_viscous_input_names_the_key_and_the_value() {
    let base = channel(
        "gaussian",
        1.33,
        "",
        "wall_velocity = { top = [2.5e-5, 0.0] }",
    );
    let cases: &[(&str, &str, &str)] = &[
        (
            "viscosity = { laminar = 0.000001 }",
            "viscosity = { laminar = -1.0e-6 }",
            "numerics.viscosity.laminar = -0.000001: must be >= 0",
        ),
        (
            "viscosity = { laminar = 0.000001 }",
            "viscosity = { laminar = nan }",
            "numerics.viscosity.laminar",
        ),
        (
            "viscosity = { laminar = 0.000001 }",
            "viscosity = { laminar = 1e-6, artificial = -0.1 }",
            "numerics.viscosity.artificial = -0.1",
        ),
        (
            "viscosity = { laminar = 0.000001 }",
            "viscosity = { turbulent = 1.0 }",
            "turbulent",
        ),
        (
            "viscosity = { laminar = 0.000001 }",
            "viscosity = \"laminar\"",
            "viscosity = \"laminar\"",
        ),
        (
            "walls = [\"bottom\", \"top\"]",
            "walls = [\"bottom\", \"top\", \"left\"]",
            "tank.periodic[0] = \"x\": the face \"left\" is also listed in tank.walls",
        ),
        (
            "wall_velocity = { top = [2.5e-5, 0.0] }",
            "wall_velocity = { top = [0.0, 1.0] }",
            "tank.wall_velocity.top = [0.0, 1.0]: a wall moves along itself only",
        ),
        (
            "wall_velocity = { top = [2.5e-5, 0.0] }",
            "wall_velocity = { left = [0.0, 1.0] }",
            "tank.wall_velocity.left: the face is not a wall",
        ),
        (
            "wall_condition = \"no_slip\"",
            "wall_condition = { top = \"no_slip\" }",
            "",
        ),
        (
            "wall_condition = \"no_slip\"",
            "wall_condition = \"sticky\"",
            "sticky",
        ),
        (
            "wall_condition = \"no_slip\"",
            "wall_condition = { right = \"no_slip\" }",
            "tank.wall_condition.right: the face is not a wall",
        ),
        (
            "periodic = [\"x\"]",
            "periodic = [\"x\", \"x\"]",
            "tank.periodic[1] = \"x\": listed twice",
        ),
        (
            "periodic = [\"x\"]",
            "periodic = [\"z\"]",
            "tank.periodic[0] = \"z\": no such axis in 2D",
        ),
        (
            "sound_speed = 2.5e-4",
            "sound_speed = 2.5e-4\nbody_force = [nan, 0.0]",
            "fluid.body_force",
        ),
        (
            "sound_speed = 2.5e-4",
            "sound_speed = 2.5e-4\nbody_force = [1.0]",
            "fluid.body_force = [1.0]: must have 2 components",
        ),
        (
            "sound_speed = 2.5e-4",
            "reference_depth = 0.2",
            "fluid.gravity = [0.0, 0.0]: zero gravity cannot set the speed of sound",
        ),
        (
            "sound_speed = 2.5e-4",
            "sound_speed = -1.0",
            "fluid.sound_speed = -1",
        ),
        ("sound_speed = 2.5e-4", "", "fluid.sound_speed"),
    ];
    for (from, to, want) in cases {
        assert!(base.contains(from), "{from}");
        let text = base.replace(from, to);
        if want.is_empty() {
            // per face: the moving top no-slip, the bottom left out (slip): accepted
            Simulation::from_toml_str(&text).unwrap();
            continue;
        }
        let e = common::refusal(&text);
        assert!(e.contains(want), "{to}:\n  got  {e}\n  want {want}");
    }
    // a periodic axis shorter than two kernel supports
    let dx = L / N as f64;
    let short = base.replace(
        &format!("max = [{}, {L}]", 16.0 * dx),
        &format!("max = [{}, {L}]", 4.0 * dx),
    );
    assert!(short != base);
    let e = common::refusal(&short);
    assert!(e.contains("is shorter than two kernel supports"), "{e}");
    // a moving face that is slip
    let e = common::refusal(&base.replace(
        "wall_condition = \"no_slip\"",
        "wall_condition = { bottom = \"no_slip\" }",
    ));
    assert!(
        e.contains("tank.wall_velocity.top = [2.5e-5, 0.0]: the face is slip"),
        "{e}"
    );
}

/// Host velocities with a NaN or of the wrong length: refused, nothing changed.
#[test]
fn bad_host_velocities_change_nothing() {
    let mut sim = Simulation::from_toml_str(&channel("gaussian", 1.33, "", "")).unwrap();
    let n = sim.particle_count();
    let before = sim.velocities();
    let e = sim.set_velocities(&vec![0.0; 2 * n - 1]).unwrap_err();
    assert!(
        e.to_string().contains(&format!("uv has {}", 2 * n - 1)),
        "{e}"
    );
    let mut bad = vec![0.0; 2 * n];
    bad[7] = f64::NAN;
    let e = sim.set_velocities(&bad).unwrap_err();
    assert!(e.to_string().contains("uv[7] = NaN"), "{e}");
    assert_eq!(sim.velocities(), before);
}

/// The Taylor–Green vortex at Re = 100 (u = U sin 2πx cos 2πy, v = −U cos 2πx sin 2πy in
/// the doubly periodic unit box), started by the host, on 50² particles with particle
/// shifting (A = 20, the setting of docs/VALIDATION.md): at t = 2 the largest speed
/// within 2 % of the exact U e^{−8π² t/Re} = 0.2062 U (the issue's bound, stated there at
/// 100²; measured −0.4 % at 50², +1.5 % at 100²) and the L1 velocity error below 3 %
/// (measured 1.4 %). Without shifting the particles fall into disorder and the same run
/// loses 30 % (docs/VALIDATION.md): the test also checks that.
#[test]
fn taylor_green_decays_at_the_exact_rate_with_shifting() {
    use houle::analysis::viscous_flows::{taylor_green_error, taylor_green_field};
    let run = |shift: Option<f64>| {
        let shifting = shift.map_or(String::new(), |a| {
            format!("shifting = {{ coefficient = {a} }}")
        });
        let text = format!(
            r#"dim = 2
end_time = 2.0
[fluid]
gravity = [0.0, 0.0]
sound_speed = 10.0
[numerics]
dx = 0.02
viscosity = {{ laminar = 0.01 }}
density_diffusion = {{ delta = 0.1 }}
{shifting}
[tank]
min = [0.0, 0.0]
max = [1.0, 1.0]
periodic = ["x", "y"]
[[fluid_box]]
min = [0.0, 0.0]
max = [1.0, 1.0]
"#
        );
        let mut sim = Simulation::from_toml_str(&text).unwrap();
        assert!(sim.warnings().is_empty(), "{:?}", sim.warnings());
        let uv = taylor_green_field(&sim.positions(), 0.0, 1.0, 100.0);
        sim.set_velocities(&uv).unwrap();
        sim.advance(2.0).unwrap();
        let (umax, l1) = taylor_green_error(&sim.positions(), &sim.velocities(), 2.0, 1.0, 100.0);
        let exact = (-16.0 * std::f64::consts::PI.powi(2) / 100.0).exp();
        (umax / exact - 1.0, l1)
    };
    let (e, l1) = run(Some(20.0));
    println!("with shifting: u_max {:+.2} %, L1 {l1:.4}", 100.0 * e);
    assert!(e.abs() < 0.02, "u_max off by {e}");
    assert!(l1 < 0.03, "L1 {l1}");
    let (e0, l10) = run(None);
    println!("without: u_max {:+.2} %, L1 {l10:.4}", 100.0 * e0);
    assert!(
        e0 < -0.2,
        "without shifting the decay is {e0}: has the disorder gone?"
    );
}

#[test]
fn shifting_is_checked_and_warned_near_a_free_surface() {
    let base = channel("gaussian", 1.33, "", "");
    let with = |s: &str| {
        base.replace(
            "integrator = \"rk2\"",
            &format!("integrator = \"rk2\"\n{s}"),
        )
    };
    let e = common::refusal(&with("shifting = { coefficient = -1.0 }"));
    assert!(e.contains("numerics.shifting.coefficient = -1"), "{e}");
    let e = common::refusal(&with("shifting = { a = 1.0 }"));
    assert!(e.contains("unknown field `a`"), "{e}");
    // closed channel: no warning; with the top wall removed, the open top is named
    let sim = Simulation::from_toml_str(&with("shifting = { coefficient = 2.0 }")).unwrap();
    assert!(sim.warnings().iter().all(|w| !w.contains("shifting")));
    let open = with("shifting = { coefficient = 2.0 }")
        .replace("walls = [\"bottom\", \"top\"]", "walls = [\"bottom\"]");
    let sim = Simulation::from_toml_str(&open).unwrap();
    assert!(
        sim.warnings()
            .iter()
            .any(|w| w.contains("numerics.shifting: the tank's faces [\"top\"] are open")),
        "{:?}",
        sim.warnings()
    );
}

/// The lid-driven cavity at Re = 100 (unit square, no-slip walls, lid at U = 1 m/s,
/// ν = 0.01 m²/s, c0 = 10 U, shifting A = 20) on 40² particles: the centreline profiles
/// averaged over 8 ≤ t ≤ 12 s (nine samples; single samples wander by ±1 % as particles
/// pass the probes), their extrema within 3 % of Ghia, Ghia & Shin (1982) (measured −0.56 %,
/// −1.38 %, +0.62 %; the issue's
/// tolerance, stated there at 100²) and their positions within 0.02.
#[test]
fn lid_driven_cavity_matches_ghia_at_re_100() {
    use houle::analysis::viscous_flows::{GHIA_RE100, extremum};
    let m = 65;
    let pos = |k: usize| (k as f64 + 0.5) / m as f64;
    let mut probes = String::new();
    for k in 0..m {
        probes += &format!(
            "[[probe]]\nname = \"c{k}\"\nkind = \"velocity\"\nposition = [0.5, {}]\n\
             [[probe]]\nname = \"r{k}\"\nkind = \"velocity\"\nposition = [{}, 0.5]\n",
            pos(k),
            pos(k)
        );
    }
    let text = format!(
        r#"dim = 2
end_time = 12.0
[fluid]
gravity = [0.0, 0.0]
sound_speed = 10.0
[numerics]
dx = 0.025
viscosity = {{ laminar = 0.01 }}
density_diffusion = {{ delta = 0.1 }}
shifting = {{ coefficient = 20.0 }}
[tank]
min = [0.0, 0.0]
max = [1.0, 1.0]
walls = ["left", "right", "bottom", "top"]
wall_condition = "no_slip"
wall_velocity = {{ top = [1.0, 0.0] }}
[[fluid_box]]
min = [0.0, 0.0]
max = [1.0, 1.0]
{probes}"#
    );
    let mut sim = Simulation::from_toml_str(&text).unwrap();
    assert!(sim.warnings().is_empty(), "{:?}", sim.warnings());
    let (mut u, mut v) = (vec![0.0; m], vec![0.0; m]);
    for k in 0..9 {
        sim.advance(8.0 + 0.5 * k as f64).unwrap();
        let p = sim.probe_values();
        for j in 0..m {
            u[j] += p[4 * j] / 9.0;
            v[j] += p[4 * j + 3] / 9.0;
        }
    }
    let s: Vec<f64> = (0..m).map(pos).collect();
    let got = [
        extremum(&s, &u, true),
        extremum(&s, &v, false),
        extremum(&s, &v, true),
    ];
    for (name, (g, r)) in ["u_min", "v_max", "v_min"]
        .iter()
        .zip(got.iter().zip(GHIA_RE100))
    {
        println!(
            "{name}: {:.5} at {:.4} (Ghia {:.5} at {:.4}, {:+.2} %)",
            g.1,
            g.0,
            r.1,
            r.0,
            100.0 * (g.1 / r.1 - 1.0)
        );
        assert!(
            (g.1 / r.1 - 1.0).abs() < 0.03,
            "{name} = {} vs {}",
            g.1,
            r.1
        );
        assert!((g.0 - r.0).abs() < 0.02, "{name} at {} vs {}", g.0, r.0);
    }
}
