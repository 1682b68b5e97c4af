//! Active absorption at the paddle (issue 11, must show 3) at a coarse resolution
//! (depth/dx = 10): a 3 m channel closed by a vertical wall at the far end, no damping zone,
//! the seed's wave (1.224 Hz, paddle amplitude 0.005 m).
//!
//! The paddle's reflection coefficient is measured on the run itself, by Mansard & Funke on
//! three gauges in front of the paddle (0.4, 0.5 and 0.625 m: L/10 and L/4 apart): R_p =
//! |A_I(late) − A_I(early)| / |A_R(late)|, the change of the wave leaving the paddle once the
//! wave reflected by the wall has come back, over that returning wave. Early: four periods
//! from 3.3 s (the paddle's wave has passed the gauges, the wall's reflection is not back
//! before 7.4 s); late: four periods from 16 s (two round trips later). A rigid paddle
//! re-reflects the returning wave (R_p near 1); an absorbing one lets it out (R_p near 0).
//! Measured (docs/VALIDATION.md, "Wave channel", active absorption): 0.119 with
//! `absorption = true`, 1.156 without. Asserted: below 0.15 (what depth/dx = 10 reaches with
//! a margin; the issue's 10 % is shown at depth/dx = 20 in docs/VALIDATION.md) and above
//! 0.5; the paddle within its stroke (|X| ≤ 2a: a of its own, at most a of correction).

mod common;

use houle::Simulation;

const F: f64 = 1.224;
const A: f64 = 0.005;

fn closed_channel(absorb: bool) -> String {
    let period = 1.0 / F;
    let (e0, l0) = (3.3, 16.0);
    format!(
        r#"dim = 2
end_time = {end}
[fluid]
gravity = [0.0, -9.81]
reference_depth = 0.2
[numerics]
dx = 0.02
viscosity = {{ artificial = 0.01 }}
density_diffusion = {{ delta = 0.1, form = "fourtakas" }}
ghost_pressure = "hydrostatic"
[tank]
min = [-0.03, 0.0]
max = [3.0, 0.4]
walls = ["left", "right", "bottom"]
[[fluid_box]]
min = [0.0, 0.0]
max = [3.0, 0.2]
[wavemaker]
motion = "regular"
amplitude = {A}
frequency = {F}
absorption = {absorb}
[[probe]]
name = "g"
kind = "elevation"
x = {{ start = 0.4, spacing = 0.025, count = 10 }}
[[analysis]]
name = "early"
kind = "reflection"
method = "mansard-funke"
gauges = ["g_0", "g_4", "g_9"]
frequency = {F}
window = [{e0}, {e1}]
[[analysis]]
name = "late"
kind = "reflection"
method = "mansard-funke"
gauges = ["g_0", "g_4", "g_9"]
frequency = {F}
window = [{l0}, {l1}]
"#,
        end = l0 + 4.0 * period,
        e1 = e0 + 4.0 * period,
        l1 = l0 + 4.0 * period,
    )
}

/// Runs the channel; returns R_p and the paddle's largest excursion.
fn paddle_reflection(absorb: bool) -> (f64, f64) {
    let mut sim = Simulation::from_toml_str(&closed_channel(absorb)).unwrap();
    let end = sim.scene().end_time;
    let mut reach = 0.0f64;
    while sim.time() < end {
        sim.step_limited(end - sim.time()).unwrap();
        reach = reach.max(sim.wavemaker_motion().unwrap().0.abs());
    }
    let early = sim.reflection("early").unwrap().separation;
    let late = sim.reflection("late").unwrap().separation;
    let rp = (late.incident - early.incident).norm() / late.reflected.norm();
    eprintln!(
        "absorption = {absorb}: R_p = {rp:.4}, H_I early {:.5} late {:.5}, H_R late {:.5}, \
         paddle within ±{reach:.5} m",
        early.incident_height(),
        late.incident_height(),
        late.reflected_height()
    );
    (rp, reach)
}

#[test]
fn an_absorbing_paddle_lets_the_reflected_wave_out() {
    let (rp, reach) = paddle_reflection(true);
    assert!(rp < 0.15, "R_p = {rp}");
    assert!(reach <= 2.0 * A * (1.0 + 1e-12), "{reach}");
    // the correction moved it beyond its own stroke
    assert!(reach > 1.2 * A, "{reach}");
}

/// The rigid paddle's contrast (R_p 1.156). Out of CI since 2026-12-23 (about 65 s on 2
/// cores), to keep the suite within its time; run by
/// `cargo test --release --test wave_absorption -- --ignored`.
#[test]
#[ignore = "long (about 65 s on 2 cores): cargo test --release --test wave_absorption -- --ignored"]
fn a_rigid_paddle_re_reflects_it() {
    let (rp, reach) = paddle_reflection(false);
    assert!(rp > 0.5, "R_p = {rp}");
    assert!(reach <= A * (1.0 + 1e-12), "{reach}");
}

/// The absorber needs the paddle's one frequency and room for its gauges.
#[test]
fn absorption_is_refused_where_it_cannot_work() {
    let regular = closed_channel(true);
    let irregular = regular.replace(
        &format!("amplitude = {A}\nfrequency = {F}"),
        "significant_height = 0.02\nspectrum = \"jonswap\"\npeak_period = 0.8\nduration = 20.0",
    );
    let irregular = irregular.replace("motion = \"regular\"", "motion = \"irregular\"");
    let e = common::refusal(&irregular);
    assert!(
        e.contains("wavemaker.absorption = true") && e.contains("irregular"),
        "{e}"
    );
    // a 3 Hz wave (L = 0.173 m) in a 0.2 m channel: the gauges (one depth beyond the
    // paddle's reach, then L/4) do not fit
    let short = regular[..regular.find("[[probe]]").unwrap()]
        .replace("max = [3.0, 0.4]", "max = [0.2, 0.4]")
        .replace("max = [3.0, 0.2]", "max = [0.2, 0.2]")
        .replace(&format!("frequency = {F}"), "frequency = 3.0");
    let e = common::refusal(&short);
    assert!(
        e.contains("wavemaker.absorption = true") && e.contains("gauge"),
        "{e}"
    );
    // room behind the paddle for twice its stroke
    let e = common::refusal(&regular.replace("min = [-0.03, 0.0]", "min = [-0.008, 0.0]"));
    assert!(e.contains("tank.min[0]"), "{e}");
    // a plate between the paddle and the absorber's gauges: warned about
    let plate = regular.replace(
        "[[probe]]",
        "[[plate]]\nname = \"p\"\nmin = [0.3, 0.1]\nmax = [0.5, 0.12]\n\n[[probe]]",
    );
    let sim = Simulation::from_toml_str(&plate).unwrap();
    assert!(
        sim.warnings()
            .iter()
            .any(|w| w.contains("wavemaker.absorption: plate \"p\"")),
        "{:?}",
        sim.warnings()
    );
}
