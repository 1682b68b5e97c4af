//! No-slip plates (issue 14): the faces' fixed ghost nodes give the laminar viscosity the
//! velocity 2 U − u (`boundary::plates`), each face on its own, so a plate thinner than
//! the kernel support is no-slip on both faces independently.
//!
//! Reference: Stokes' first problem (Stokes 1851; e.g. Schlichting & Gersten, Boundary-Layer
//! Theory, 8th ed., section 5.3.1): a plate started impulsively at U along itself in fluid at
//! rest drags it as u = U erfc(d / (2 √(ν t))) at a distance d from the face, with the wall
//! shear μ U / √(π ν t). Tolerance (the issue's): 5 % of U on the profile, 5 % on the shear.

use houle::{Scene, Simulation};

#[path = "common/still_tank.rs"]
mod still_tank;

const NU: f64 = 1e-6;
const U: f64 = 2.5e-5;
/// The plate's thickness (m).
const T: f64 = 1e-4;

/// tests/data/stokes_plate.toml with `per_t` particles across the plate's thickness (4 in
/// the file), optionally with the water below the plate started at U (`below_moving`).
fn stokes(per_t: usize, below_moving: bool) -> String {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/stokes_plate.toml"
    ))
    .unwrap();
    let mut text = text.replace("dx = 2.5e-5", &format!("dx = {}", T / per_t as f64));
    if below_moving {
        let from = "[[fluid_box]]\nmin = [0.0, 0.0]\nmax = [3.25e-3, 1.9e-3]\n";
        assert!(text.contains(from));
        text = text.replace(
            from,
            &format!(
                "[[fluid_box]]\nmin = [0.0, 0.0]\nmax = [3.25e-3, 9.5e-4]\nvelocity = [{U}, 0.0]\n\
                 [[fluid_box]]\nmin = [0.0, 9.5e-4]\nmax = [3.25e-3, 1.9e-3]\n"
            ),
        );
    }
    text
}

/// What `stokes` gives at time t: the largest error of the row-mean velocity over the
/// middle of the plate (|x − centre| < 10 T/4), both sides, relative to U (against U below
/// the plate when the water there moves with it); the wall shear from the vorticity probes
/// on each face (μ |ω|), relative to μ U / √(π ν t).
#[derive(Debug)]
struct Stokes {
    profile: f64,
    shear_top: f64,
    shear_bottom: f64,
    /// the viscous force's x on the whole plate over 2 B μ U / √(π ν t)
    drag: f64,
    /// the largest |v| (m/s)
    v_max: f64,
}

fn measure(sim: &Simulation, per_t: usize, below_moving: bool) -> Stokes {
    let t = sim.time();
    let dx = T / per_t as f64;
    let q = T / 4.0;
    let (xc, top, bottom) = (65.0 * q, 40.0 * q, 36.0 * q);
    let x = sim.positions();
    let v = sim.velocities();
    let rows = (76 * per_t) / 4;
    let mut sum = vec![(0.0, 0usize); rows];
    let mut v_max = 0.0f64;
    for (p, u) in x.chunks(2).zip(v.chunks(2)) {
        v_max = v_max.max(u[1].abs());
        if (p[0] - xc).abs() < 10.0 * q {
            let r = ((p[1] / dx) as usize).min(rows - 1);
            sum[r].0 += u[0];
            sum[r].1 += 1;
        }
    }
    let s = 2.0 * (NU * t).sqrt();
    let mut profile = 0.0f64;
    for (r, &(su, n)) in sum.iter().enumerate() {
        if n == 0 {
            continue;
        }
        let y = (r as f64 + 0.5) * dx;
        let d = if y > top { y - top } else { bottom - y };
        let exact = if y < bottom && below_moving {
            U
        } else {
            U * erfc(d / s)
        };
        profile = profile.max((su / n as f64 - exact).abs() / U);
    }
    let tau = U / (std::f64::consts::PI * NU * t).sqrt(); // per μ
    let col = |n: &str| sim.probe_values()[sim.probe_index(n).unwrap()];
    let [(pressure, pm), (viscous, vm)] = sim.plate_force_parts("plate").unwrap();
    // the force probe: the total, then the viscous part
    let f = ["F_x", "F_y", "F_moment", "F_viscous_x", "F_viscous_y"].map(col);
    let total = [pressure[0] + viscous[0], pressure[1] + viscous[1], pm + vm];
    assert_eq!(f, [total[0], total[1], total[2], viscous[0], viscous[1]]);
    let mu = 1000.0 * NU;
    Stokes {
        profile,
        shear_top: col("w_top").abs() / tau,
        shear_bottom: col("w_bottom").abs() / tau,
        drag: -viscous[0] / (2.0 * 120.0 * q * mu * tau),
        v_max,
    }
}

/// erfc by its continued fraction (Abramowitz & Stegun 7.1.26 is too coarse for a 5 %
/// test far out): the series for x < 2, the Laplace continued fraction beyond.
fn erfc(x: f64) -> f64 {
    if x < 2.0 {
        // erf x = 2/√π Σ (−1)^n x^(2n+1) / (n! (2n+1))
        let (mut term, mut sum) = (x, x);
        for n in 1..60 {
            term *= -x * x / n as f64;
            sum += term / (2 * n + 1) as f64;
        }
        1.0 - 2.0 / std::f64::consts::PI.sqrt() * sum
    } else {
        let mut f = 0.0;
        for k in (1..60).rev() {
            f = (k as f64 / 2.0) / (x + f);
        }
        (-x * x).exp() / std::f64::consts::PI.sqrt() / (x + f)
    }
}

#[test]
fn erfc_is_right() {
    // Abramowitz & Stegun, table 7.1
    for (x, e) in [
        (0.5, 0.479_500_122),
        (1.0, 0.157_299_207),
        (2.0, 0.004_677_735),
        (3.0, 2.209_05e-5),
    ] {
        assert!(
            (erfc(x) - e).abs() < 1e-8 * (1.0 + 1e3 * e),
            "erfc({x}) = {}",
            erfc(x)
        );
    }
}

/// Stokes' first problem at 4 and 8 particles across the plate (dx a quarter and an
/// eighth of its thickness): at t = 0.005, 0.01 and 0.02 s (the diffusion length
/// 2 √(ν t) 5.7, 8 and 11.3 dx at 4) the profile over both faces within 5 % of U, each
/// face's wall shear and the plate's viscous drag, 2 B μ U / √(π ν t) (the ends' share
/// left in), within 5 %, no vertical flow. Measured: the profile within 1.1 % (4) and
/// 0.43 % (8), the shear within 0.83 % and 0.37 %, the drag within 0.68 % and 1.3 %.
#[test]
fn stokes_first_problem_on_both_faces_of_a_thin_plate() {
    for per_t in [4, 8] {
        let mut sim = Simulation::from_toml_str(&stokes(per_t, false)).unwrap();
        for t in [0.005, 0.01, 0.02] {
            sim.advance(t).unwrap();
            let m = measure(&sim, per_t, false);
            println!("{per_t} across, t = {t}: {m:?}");
            assert!(
                m.profile < 0.05,
                "{per_t} across, t = {t}: profile off by {:.2} % of U",
                100.0 * m.profile
            );
            for (face, r) in [
                ("top", m.shear_top),
                ("bottom", m.shear_bottom),
                ("drag", m.drag),
            ] {
                assert!(
                    (r - 1.0).abs() < 0.05,
                    "{per_t} across, t = {t}: {face} shear {r:.4} of Stokes'"
                );
            }
            assert!(
                m.v_max < 1e-3 * U,
                "{per_t} across, t = {t}: |v| {}",
                m.v_max
            );
        }
    }
}

/// The faces are no-slip independently although the plate (4 dx) is thinner than the
/// kernel's support (4 h = 5.3 dx): with the water below the plate moving with it, it stays
/// at U (nothing shears it) while the water above follows Stokes' solution. Measured at
/// 0.02 s: the profile within 0.43 % of U on both sides, the lower face's shear 1e-14 of
/// Stokes'. Bounds: 5 % of U, 2 %.
#[test]
fn the_two_faces_of_a_thin_plate_are_no_slip_independently() {
    let mut sim = Simulation::from_toml_str(&stokes(4, true)).unwrap();
    sim.advance(0.02).unwrap();
    let m = measure(&sim, 4, true);
    println!("{m:?}");
    assert!(
        m.profile < 0.05,
        "profile off by {:.2} % of U",
        100.0 * m.profile
    );
    assert!(
        (m.shear_top - 1.0).abs() < 0.05,
        "top shear {:.4} of Stokes'",
        m.shear_top
    );
    assert!(
        m.shear_bottom < 0.02,
        "the lower face sheared at {:.4} of Stokes'",
        m.shear_bottom
    );
}

/// tests/data/plate_still_tank.toml with a no-slip plate (and the laminar viscosity it
/// needs, ν = 1e-6 m²/s, next to the scene's α = 0.01) for 2 s, held to the slip plate's
/// bounds of tests/plates.rs (the hydrostatic test's): every particle slower than 2 % of
/// √(g H), the pressure just above and below the plate within 2 % of ρ g H of
/// hydrostatics. Measured: 1.52 % and 1.06 % (the slip plate: 1.8 % and 1.1 %); the
/// viscous force on the plate stays below 1e-6 of its buoyancy (7.3e-7).
#[test]
fn a_still_tank_with_a_no_slip_plate_stays_still() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/plate_still_tank.toml"
    ))
    .unwrap()
    .replace(
        "viscosity = { artificial = 0.01 }",
        "viscosity = { artificial = 0.01, laminar = 1e-6 }",
    )
    .replace(
        "name = \"plate\"\n",
        "name = \"plate\"\nwall = \"no_slip\"\n",
    );
    let mut sim = Simulation::from_toml_str(&text).unwrap();
    let buoyancy = 1000.0 * 9.81 * 0.01 * 0.25;
    let mut worst_f = 0.0f64;
    still_tank::assert_still_for_2_s(&mut sim, |sim| {
        let [_, (viscous, _)] = sim.plate_force_parts("plate").unwrap();
        worst_f = worst_f.max(viscous[0].hypot(viscous[1]) / buoyancy);
    });
    println!("worst over 2 s: a viscous force of {worst_f:.2e} of the buoyancy");
    assert!(
        worst_f < 1e-3,
        "a viscous force of {worst_f:.2e} of the buoyancy in still water"
    );
}

/// A slip plate's force is its pressure force, bit for bit, and its viscous part zero.
#[test]
fn a_slip_plate_has_no_viscous_force() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/plate_still_tank.toml"
    ))
    .unwrap();
    let mut sim = Simulation::from_toml_str(&text).unwrap();
    sim.advance(0.1).unwrap();
    let (f, m) = sim.plate_force("plate").unwrap();
    let [(p, pm), (v, vm)] = sim.plate_force_parts("plate").unwrap();
    assert_eq!((f, m), (p, pm));
    assert_eq!((v, vm), ([0.0; 3], 0.0));
    assert!(sim.plate_force_parts("lid").is_none());
}

#[test]
fn bad_no_slip_plates_are_refused_naming_the_key_and_value() {
    let base = stokes(4, false);
    let with = |from: &str, to: &str| {
        assert!(base.contains(from), "{from}");
        base.replacen(from, to, 1)
    };
    for (text, want) in [
        (
            with("wall = \"no_slip\"", "wall = \"sticky\""),
            "plate[0].wall = \"sticky\" (plate): must be \"slip\" or \"no_slip\"",
        ),
        (
            with(
                "viscosity = { laminar = 1e-6 }",
                "viscosity = { artificial = 0.01 }",
            ),
            "plate[0].wall = \"no_slip\" (plate): needs the laminar viscosity",
        ),
        (
            with("velocity = [2.5e-5, 0.0]", "velocity = [nan, 0.0]"),
            "plate[0].velocity[0] = NaN",
        ),
        (
            with("velocity = [2.5e-5, 0.0]", "velocity = [2.5e-5]"),
            "plate[0].velocity = [2.5e-5]: must have 2 components",
        ),
        (
            with("velocity = [2.5e-5, 0.0]", "velocity = [0.0, 1e-5]"),
            "plate[0].velocity = [0.0, 1e-5] (plate): a plate moves along itself only",
        ),
        (
            with("wall = \"no_slip\"", "wall = \"slip\""),
            "plate[0].velocity = [2.5e-5, 0.0] (plate): a slip plate's motion along itself drives nothing",
        ),
    ] {
        let e = match Scene::from_toml_str(&text) {
            Ok(_) => panic!("accepted:\n{text}"),
            Err(e) => e.to_string(),
        };
        assert!(e.contains(want), "{e}\n does not contain\n{want}");
    }
}
