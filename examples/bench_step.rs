//! The Rust side of the C-boundary benchmark: steps a scene a fixed number of times through
//! `Simulation::step` and prints the wall time, like examples_c/bench_step.c does through
//! `houle_step` (see docs/BENCHMARKS_C.md).
//!
//! cargo run --release --example bench_step -- scenes/dam_break.toml [STEPS]

use houle::Simulation;
use std::process::ExitCode;
use std::time::Instant;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.is_empty() || args.len() > 2 {
        eprintln!("usage: bench_step SCENE.toml [STEPS]");
        return ExitCode::from(2);
    }
    let steps: u64 = match args.get(1).map(|s| s.parse::<u64>()) {
        None => 2000,
        Some(Ok(n)) if n > 0 => n,
        Some(_) => {
            eprintln!("bench_step: STEPS = {}: not a positive integer", args[1]);
            return ExitCode::from(2);
        }
    };
    if let Some(n) = std::env::var("HOULE_NUM_THREADS")
        .ok()
        .and_then(|v| v.trim().parse::<usize>().ok())
        .filter(|n| *n > 0)
    {
        // the same pool sizing as the C layer's
        let _ = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global();
    }
    let mut sim = match Simulation::from_file(&args[0]) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("bench_step: {e}");
            return ExitCode::FAILURE;
        }
    };
    let t0 = Instant::now();
    for k in 0..steps {
        if let Err(e) = sim.step() {
            eprintln!("bench_step: step {k}: {e}");
            return ExitCode::FAILURE;
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    println!(
        "rust: {} particles, {steps} steps to t = {:.6} s: {wall:.3} s wall, {:.1} us/step",
        sim.particle_count(),
        sim.time(),
        1e6 * wall / steps as f64
    );
    ExitCode::SUCCESS
}
