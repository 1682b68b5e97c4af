//! What a run cost, as DIR/work.toml records it (docs/SCENE.md, "Outputs"): the runner
//! (`houle run`) and the study's host (examples/study_host) write the same file, from which
//! scripts/study.sh reads cost as time or as work.

use crate::Simulation;

/// The work and wall time of a run (on an MPI simulation the runner sums the counts over
/// the ranks).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Work {
    /// simulated time reached (s)
    pub time: f64,
    pub particles: u64,
    pub steps: u64,
    /// force evaluations (stages)
    pub evaluations: u64,
    pub pair_interactions: u64,
    pub wall_reflections: u64,
    pub threads: usize,
    pub ranks: usize,
    pub wall_seconds: f64,
}

impl Work {
    /// This rank's counts of `sim` so far, with the wall time of this invocation.
    pub fn of(sim: &Simulation, wall_seconds: f64) -> Work {
        let st = sim.stats();
        Work {
            time: sim.time(),
            particles: sim.particle_count() as u64,
            steps: st.steps,
            evaluations: st.evaluations,
            pair_interactions: st.pair_interactions,
            wall_reflections: st.wall_reflections,
            threads: rayon::current_num_threads(),
            ranks: sim.rank().1,
            wall_seconds,
        }
    }

    /// Neighbours inside the support per particle and force evaluation.
    pub fn mean_neighbours(&self) -> f64 {
        self.pair_interactions as f64 / (self.particles as f64 * self.evaluations as f64).max(1.0)
    }

    /// The text of DIR/work.toml; `by` names the program in its first line.
    pub fn to_toml(&self, by: &str) -> String {
        format!(
            "# {by}: the work and wall time of this run (docs/SCENE.md, \"Outputs\")\n\
             time = {}\nparticles = {}\nsteps = {}\nevaluations = {}\npair_interactions = {}\n\
             mean_neighbours = {:.3}\nwall_reflections = {}\nthreads = {}\nranks = {}\n\
             wall_seconds = {:.3}\n",
            self.time,
            self.particles,
            self.steps,
            self.evaluations,
            self.pair_interactions,
            self.mean_neighbours(),
            self.wall_reflections,
            self.threads,
            self.ranks,
            self.wall_seconds,
        )
    }
}
