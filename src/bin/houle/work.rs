//! What a run cost: the summary line on stderr and DIR/work.toml, the same numbers for a
//! script (scripts/study.sh reads cost as time or as work from it).

use crate::host;
use houle::Simulation;
use houle::work::Work;
use std::path::Path;

/// The work of a run, summed over ranks.
fn work_of(sim: &Simulation, host: Option<&host::Host>, el: f64) -> Work {
    let sum = |v: u64| host.map_or(v, |h| h.sum(v));
    let w = Work::of(sim, el);
    Work {
        particles: sum(w.particles),
        pair_interactions: sum(w.pair_interactions),
        wall_reflections: sum(w.wall_reflections),
        ..w
    }
}

/// DIR/work.toml (rank 0): particles, steps, force evaluations, pair interactions, the mean
/// neighbour count, threads, ranks and wall seconds of this invocation (after a restart the
/// counts include the checkpointed run's, the wall time does not). Collective under MPI.
pub fn write(
    sim: &Simulation,
    host: Option<&host::Host>,
    el: f64,
    dir: &Path,
) -> Result<(), String> {
    let w = work_of(sim, host, el);
    if sim.rank().0 != 0 {
        return Ok(());
    }
    let path = dir.join("work.toml");
    std::fs::write(&path, w.to_toml("houle run"))
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// The last line on stderr (rank 0): particles, steps, wall time and throughput.
pub fn summary(sim: &Simulation, host: Option<&host::Host>, el: f64, dir: &Path) {
    let w = work_of(sim, host, el);
    let (rank, ranks) = sim.rank();
    if rank == 0 {
        eprintln!(
            "houle: {} particles{}, t = {:.4} s, {} steps, {} wall reflections, {el:.1} s wall, {:.2e} pair interactions/s; wrote {}",
            w.particles,
            if ranks > 1 {
                format!(" on {ranks} ranks")
            } else {
                String::new()
            },
            sim.time(),
            w.steps,
            w.wall_reflections,
            w.pair_interactions as f64 / el.max(1e-9),
            dir.join("probes.csv").display()
        );
    }
}
