//! scenes/dam_break.toml against the wall pressure of Buchner (2002) / Zhou, De Kat &
//! Buchner (1999), sensor P1 on the right wall 0.16 m above the bottom (data in
//! tests/data/buchner_2002_P1.csv, digitised by the TrixiParticles.jl validation suite).
//! Tolerance from the issue: the pressure rise happens at t sqrt(g/H) within 0.2 of the
//! experiment. The rise is the first time p / (rho g H) reaches 0.1.

use houle::Simulation;

fn rise(series: &[(f64, f64)], after: f64) -> Option<f64> {
    series
        .windows(2)
        .find(|w| w[0].0 >= after && w[1].1 >= 0.1)
        .map(|w| {
            let (t0, p0) = w[0];
            let (t1, p1) = w[1];
            if p0 >= 0.1 {
                t0
            } else {
                t0 + (0.1 - p0) / (p1 - p0) * (t1 - t0)
            }
        })
}

#[test]
fn wall_pressure_rise_matches_buchner() {
    let data = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/buchner_2002_P1.csv"
    ))
    .unwrap();
    let exp: Vec<(f64, f64)> = data
        .lines()
        .skip(1)
        .map(|l| {
            let mut it = l.split(',').map(|v| v.trim().parse::<f64>().unwrap());
            (it.next().unwrap(), it.next().unwrap())
        })
        .collect();
    // the record starts with sensor noise of +-0.02 before the impact
    let t_exp = rise(&exp, 2.0).unwrap();

    let mut sim = Simulation::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/dam_break.toml"
    ))
    .unwrap();
    let (g, h, rho0) = (9.81f64, 0.6f64, 1000.0f64);
    let scale = (g / h).sqrt();
    let ip = sim.probe_index("p1").unwrap();
    let mut sim_series = Vec::new();
    let dt = 0.001;
    let t_end = 2.9 / scale;
    let mut k = 0;
    while (k as f64) * dt <= t_end {
        sim.advance(k as f64 * dt).unwrap();
        sim_series.push((sim.time() * scale, sim.probe_values()[ip] / (rho0 * g * h)));
        k += 1;
    }
    let t_sim = rise(&sim_series, 0.0).expect("no pressure rise at the wall");
    println!("pressure rise at t sqrt(g/H) = {t_sim:.3} (simulation) vs {t_exp:.3} (experiment)");
    assert!(
        (t_sim - t_exp).abs() <= 0.2,
        "rise at {t_sim:.3} vs experiment {t_exp:.3}"
    );
}
