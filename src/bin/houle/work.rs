//! What a run cost: the summary line on stderr and DIR/work.toml, the same numbers for a
//! script (scripts/study.sh reads cost as time or as work from it).

use crate::host;
use houle::Simulation;
use std::path::Path;

/// The work of a run, summed over ranks.
struct Work {
    particles: u64,
    steps: u64,
    evaluations: u64,
    pairs: u64,
    reflections: u64,
}

impl Work {
    fn of(sim: &Simulation, host: Option<&host::Host>) -> Work {
        let st = sim.stats();
        let sum = |v: u64| host.map_or(v, |h| h.sum(v));
        Work {
            particles: sum(sim.particle_count() as u64),
            steps: st.steps,
            evaluations: st.evaluations,
            pairs: sum(st.pair_interactions),
            reflections: sum(st.wall_reflections),
        }
    }

    /// Neighbours inside the support per particle and force evaluation.
    fn mean_neighbours(&self) -> f64 {
        self.pairs as f64 / (self.particles as f64 * self.evaluations as f64).max(1.0)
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
    let w = Work::of(sim, host);
    let (rank, ranks) = sim.rank();
    if rank != 0 {
        return Ok(());
    }
    let text = format!(
        "# houle run: the work and wall time of this run (docs/SCENE.md, \"Outputs\")\n\
         time = {}\nparticles = {}\nsteps = {}\nevaluations = {}\npair_interactions = {}\n\
         mean_neighbours = {:.3}\nwall_reflections = {}\nthreads = {}\nranks = {ranks}\n\
         wall_seconds = {el:.3}\n",
        sim.time(),
        w.particles,
        w.steps,
        w.evaluations,
        w.pairs,
        w.mean_neighbours(),
        w.reflections,
        rayon::current_num_threads(),
    );
    let path = dir.join("work.toml");
    std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// The last line on stderr (rank 0): particles, steps, wall time and throughput.
pub fn summary(sim: &Simulation, host: Option<&host::Host>, el: f64, dir: &Path) {
    let w = Work::of(sim, host);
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
            w.reflections,
            w.pairs as f64 / el.max(1e-9),
            dir.join("probes.csv").display()
        );
    }
}
