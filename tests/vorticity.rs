//! The vorticity ω = ∇ × u (src/vorticity.rs, the finite particle method of Liu & Liu 2006)
//! of velocity fields set by the host, against their exact curl: per particle
//! (`Simulation::vorticity`), at a point (the `vorticity` probe), in 2D and 3D.
//!
//! - A linear field is recovered to round-off (tolerance 1e-9 of the exact value) at every
//!   particle whose support it fills: a rigid rotation in a tank with a free surface (the
//!   particles more than a support from the walls, the surface's included, where the plain
//!   SPH gradient loses up to half its value), and the Couette profile between no-slip walls
//!   at every particle, the walls' own rows included (their ghosts carry the no-slip
//!   velocity 2 U_wall − u, which continues the linear profile).
//! - The Taylor–Green field u = sin 2πx cos 2πy, v = −cos 2πx sin 2πy on the doubly periodic
//!   unit box (tests/data/study/taylor_green.toml), ω = 4π sin 2πx sin 2πy: the largest
//!   error within 1 % of 4π at 64² particles, and second order (the error falls by 3.5 or
//!   more from 32² to 64²).

use houle::Simulation;

const PI: f64 = std::f64::consts::PI;

/// A tank with walls left, right and bottom and a free surface: `n` × `n` particles of
/// dx = 0.01 (3D: `n`³, walls on both y sides too), with `probe` lines added.
fn tank(dim: usize, n: usize, probe: &str) -> Simulation {
    let side = n as f64 * 0.01;
    let (min, max, fmax, walls) = if dim == 2 {
        (
            "[0.0, 0.0]".to_string(),
            format!("[{side}, {}]", 2.0 * side),
            format!("[{side}, {side}]"),
            r#"["left", "right", "bottom"]"#,
        )
    } else {
        (
            "[0.0, 0.0, 0.0]".to_string(),
            format!("[{side}, {side}, {}]", 2.0 * side),
            format!("[{side}, {side}, {side}]"),
            r#"["left", "right", "front", "back", "bottom"]"#,
        )
    };
    let g = if dim == 2 {
        "[0.0, -9.81]"
    } else {
        "[0.0, 0.0, -9.81]"
    };
    let text = format!(
        r#"dim = {dim}
end_time = 1.0
[fluid]
gravity = {g}
reference_depth = {side}
[numerics]
dx = 0.01
[tank]
min = {min}
max = {max}
walls = {walls}
[[fluid_box]]
min = {min}
max = {fmax}
{probe}
"#
    );
    Simulation::from_toml_str(&text).unwrap()
}

/// Sets u = Ω e_z × (x − c) (a rigid rotation about the vertical axis through c in 3D,
/// about the z axis in 2D).
fn rotate(sim: &mut Simulation, omega: f64, c: [f64; 2]) {
    let d = sim.dim();
    let x = sim.positions();
    let mut v = vec![0.0; x.len()];
    for (p, u) in x.chunks(d).zip(v.chunks_mut(d)) {
        u[0] = -omega * (p[1] - c[1]);
        u[1] = omega * (p[0] - c[0]);
    }
    sim.set_velocities(&v).unwrap();
}

#[test]
fn a_rigid_rotation_has_twice_its_rate_up_to_the_free_surface() {
    let omega = 0.7;
    let mut sim = tank(
        2,
        30,
        "[[probe]]\nname = \"w\"\nkind = \"vorticity\"\nposition = [0.151, 0.2]",
    );
    rotate(&mut sim, omega, [0.15, 0.1]);
    let support = 3.0 * 1.33 * 0.01;
    let x = sim.positions();
    let w = sim.vorticity();
    assert_eq!(w.len(), sim.particle_count());
    let ytop = x.chunks(2).map(|p| p[1]).fold(f64::MIN, f64::max);
    let (mut checked, mut surface, mut worst) = (0, 0, 0.0f64);
    for (p, &w) in x.chunks(2).zip(&w) {
        if p[0] < support || p[0] > 0.3 - support || p[1] < support {
            continue;
        }
        checked += 1;
        surface += (p[1] > ytop - 0.5 * 0.01) as usize;
        worst = worst.max((w - 2.0 * omega).abs());
    }
    println!("{checked} particles ({surface} on the surface): largest |ω − 2Ω| = {worst:.3e}");
    assert!(surface >= 20 && checked > 400);
    assert!(worst < 1e-9 * 2.0 * omega, "largest error {worst}");
    // the probe at a point between particles, in the support of the surface
    let probe = sim.probe_values()[0];
    assert!((probe - 2.0 * omega).abs() < 1e-9, "probe {probe}");
}

#[test]
fn a_rigid_rotation_in_3d_has_twice_its_rate_about_its_axis() {
    let omega = -0.3;
    let mut sim = tank(
        3,
        14,
        "[[probe]]\nname = \"w\"\nkind = \"vorticity\"\nposition = [0.071, 0.068, 0.13]",
    );
    assert_eq!(sim.probe_names(), ["w_x", "w_y", "w_z"]);
    rotate(&mut sim, omega, [0.07, 0.07]);
    let support = 3.0 * 1.33 * 0.01;
    let x = sim.positions();
    let w = sim.vorticity();
    assert_eq!(w.len(), 3 * sim.particle_count());
    let mut checked = 0;
    for (p, w) in x.chunks(3).zip(w.chunks(3)) {
        let inner = |k: usize| p[k] > support && p[k] < 0.14 - support;
        if !(inner(0) && inner(1) && p[2] > support) {
            continue;
        }
        checked += 1;
        let err = [w[0], w[1], w[2] - 2.0 * omega].map(f64::abs);
        assert!(err.iter().all(|e| *e < 1e-9), "at {p:?}: ω = {w:?}");
    }
    assert!(checked > 100, "{checked}");
    let probe = sim.probe_values();
    assert!(probe[0].abs() < 1e-9 && probe[1].abs() < 1e-9, "{probe:?}");
    assert!((probe[2] - 2.0 * omega).abs() < 1e-9, "{probe:?}");
}

#[test]
fn the_couette_profile_has_its_shear_up_to_the_no_slip_walls() {
    let (h, u0) = (1e-3, 2.5e-5);
    let dx = h / 20.0;
    let text = format!(
        r#"dim = 2
end_time = 1.0
[fluid]
gravity = [0.0, 0.0]
sound_speed = 2.5e-4
[numerics]
dx = {dx}
viscosity = {{ laminar = 1e-6 }}
[tank]
min = [0.0, 0.0]
max = [{lx}, {h}]
walls = ["bottom", "top"]
wall_condition = "no_slip"
wall_velocity = {{ top = [{u0}, 0.0] }}
periodic = ["x"]
[[fluid_box]]
min = [0.0, 0.0]
max = [{lx}, {h}]
[[probe]]
name = "w"
kind = "vorticity"
position = [{px}, {py}]
"#,
        lx = 16.0 * dx,
        px = 3.3 * dx,
        py = 0.2 * dx,
    );
    let mut sim = Simulation::from_toml_str(&text).unwrap();
    let x = sim.positions();
    let v: Vec<f64> = x.chunks(2).flat_map(|p| [u0 * p[1] / h, 0.0]).collect();
    sim.set_velocities(&v).unwrap();
    let exact = -u0 / h;
    let w = sim.vorticity();
    let worst = w.iter().map(|w| (w - exact).abs()).fold(0.0, f64::max);
    println!(
        "Couette: ω = {exact}, largest error {worst:.3e} over {} particles",
        w.len()
    );
    assert!(worst < 1e-9 * exact.abs(), "largest error {worst}");
    let probe = sim.probe_values()[0];
    assert!((probe - exact).abs() < 1e-9 * exact.abs(), "probe {probe}");
}

/// The largest |ω − 4π sin 2πx sin 2πy| over the particles of the Taylor–Green box of
/// `n`² particles, relative to 4π.
fn taylor_green_error(n: usize) -> f64 {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/study/taylor_green.toml"
    ))
    .unwrap();
    let text = text.replace("dx = 0.015625", &format!("dx = {}", 1.0 / n as f64));
    let mut sim = Simulation::from_toml_str(&text).unwrap();
    assert_eq!(sim.particle_count(), n * n);
    let x = sim.positions();
    let k = 2.0 * PI;
    let v: Vec<f64> = x
        .chunks(2)
        .flat_map(|p| {
            let (s, c) = ((k * p[0]).sin_cos(), (k * p[1]).sin_cos());
            [s.0 * c.1, -s.1 * c.0]
        })
        .collect();
    sim.set_velocities(&v).unwrap();
    let w = sim.vorticity();
    x.chunks(2)
        .zip(&w)
        .map(|(p, w)| (w - 2.0 * k * (k * p[0]).sin() * (k * p[1]).sin()).abs() / (2.0 * k))
        .fold(0.0, f64::max)
}

#[test]
fn the_taylor_green_vorticity_converges_at_second_order() {
    let (e32, e64) = (taylor_green_error(32), taylor_green_error(64));
    println!(
        "Taylor–Green ω: largest error / 4π = {e32:.3e} (32²), {e64:.3e} (64²), ratio {:.2}",
        e32 / e64
    );
    assert!(e64 < 0.01, "{e64}");
    assert!(e32 / e64 > 3.5, "{e32} / {e64}");
}
