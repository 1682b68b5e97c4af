//! The still tank with a plate (tests/data/plate_still_tank.toml and its variants) held
//! for 2 s to the bounds of tests/hydrostatic.rs (`#[path = "common/still_tank.rs"] mod
//! still_tank;` in a test file): every particle slower than 2 % of √(g H) and the
//! pressure just above and just below the plate (the probes `p_top` 0.05 m and `p_bot`
//! 0.06 m deep) within 2 % of ρ g H of ρ g times its depth.

use houle::Simulation;

/// The depth of the tank's water (m) and the gravity (m/s²).
const DEPTH: f64 = 0.2;
const G: f64 = 9.81;

/// Advances `sim` to 2 s, reading it every 0.05 s (and calling `each` after every
/// reading), prints the worst speed over √(g H) and the worst face pressure error over
/// ρ g H, and asserts that both stay below 2 %.
pub fn assert_still_for_2_s(sim: &mut Simulation, mut each: impl FnMut(&Simulation)) {
    let v_ref = (G * DEPTH).sqrt();
    let rho_g = sim.scene().fluid.rest_density * G;
    let probes =
        [("p_top", 0.05), ("p_bot", 0.06)].map(|(n, d)| (sim.probe_index(n).unwrap(), rho_g * d));
    let (mut worst_v, mut worst_p) = (0.0f64, 0.0f64);
    for k in 1..=40 {
        sim.advance(0.05 * k as f64).unwrap();
        let v = sim.velocities();
        let vmax = v.chunks(2).map(|c| c[0].hypot(c[1])).fold(0.0, f64::max);
        worst_v = worst_v.max(vmax / v_ref);
        let values = sim.probe_values();
        for (i, p_ref) in probes {
            worst_p = worst_p.max((values[i] - p_ref).abs() / (rho_g * DEPTH));
        }
        each(sim);
    }
    println!(
        "worst over 2 s: speed {:.2} % of sqrt(gH), face pressure {:.2} % of rho g H",
        100.0 * worst_v,
        100.0 * worst_p
    );
    assert!(
        worst_v < 0.02,
        "a particle moved at {:.2} % of sqrt(g H)",
        100.0 * worst_v
    );
    assert!(
        worst_p < 0.02,
        "a face pressure off by {:.2} %",
        100.0 * worst_p
    );
}
