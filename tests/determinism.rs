//! Same scene, same result, whatever the thread count: the pair loop gathers each
//! particle's sum over its neighbours in canonical (cell, id) order.

use houle::Simulation;

fn scene(integrator: &str, extra: &str, visc: &str, diff: &str) -> String {
    let base = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/dam_break.toml"
    ))
    .unwrap();
    let out = base.replace("dx = 0.012", "dx = 0.024").replace(
        "integrator = \"rk2\"",
        &format!("integrator = \"{integrator}\"\n{extra}"),
    );
    let out = regex_replace(&out, "viscosity = ", &format!("viscosity = {visc}"));
    regex_replace(
        &out,
        "density_diffusion = ",
        &format!("density_diffusion = {diff}"),
    )
}

/// Replaces the whole line starting with `key`.
fn regex_replace(text: &str, key: &str, line: &str) -> String {
    text.lines()
        .map(|l| {
            if l.starts_with(key) {
                line.to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// ids, positions, velocities, densities, probe values
type Snapshot = (Vec<u64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

fn run(threads: usize, text: &str, t_end: f64) -> Snapshot {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sim = Simulation::from_toml_str(text).unwrap();
        sim.advance(t_end).unwrap();
        (
            sim.ids(),
            sim.positions(),
            sim.velocities(),
            sim.densities(),
            sim.probe_values(),
        )
    })
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn bitwise_identical_for_1_2_and_3_threads() {
    for (integrator, extra, visc, diff) in [
        ("rk2", "", "\"none\"", "\"none\""),
        ("verlet", "", "{ artificial = 0.02 }", "\"none\""),
        ("symplectic", "", "{ artificial = 0.02 }", "{ delta = 0.1 }"),
        ("rk4", "", "\"none\"", "{ delta = 0.1 }"),
    ] {
        let text = scene(integrator, extra, visc, diff);
        let a = run(1, &text, 0.15);
        for threads in [2, 3] {
            let b = run(threads, &text, 0.15);
            assert_eq!(
                a.0, b.0,
                "{integrator}: particle order differs with {threads} threads"
            );
            assert_eq!(
                bits(&a.1),
                bits(&b.1),
                "{integrator}: positions differ with {threads} threads"
            );
            assert_eq!(
                bits(&a.2),
                bits(&b.2),
                "{integrator}: velocities differ with {threads} threads"
            );
            assert_eq!(
                bits(&a.3),
                bits(&b.3),
                "{integrator}: densities differ with {threads} threads"
            );
            assert_eq!(
                bits(&a.4),
                bits(&b.4),
                "{integrator}: probes differ with {threads} threads"
            );
        }
        // the fluid moved: the test compares a real flow, not a state at rest
        let front = a.4[2]; // probes: p1, p1_012, front, eta
        assert!(front > 1.25, "{integrator}: front {front}");
    }
}
