//! A solver's checkpoint: every particle gathered on rank 0 in id order (collective), and
//! a solver rebuilt from one on any number of ranks.

use super::{Solver, State, Stats};
use crate::boundary::GHOST_BITS;
use crate::checkpoint::Checkpoint;
use crate::error::{HouleError, Result};
use crate::neighbors::Vect;
use crate::parallel::Comm;
use crate::scene::Scene;
use std::path::Path;

impl<const D: usize> Solver<D> {
    /// The checkpoint of this simulation (collective): Some on rank 0, None elsewhere.
    /// Work counters are summed over the ranks.
    pub fn checkpoint(&self) -> Result<Option<Checkpoint>> {
        if let Some(e) = &self.failed {
            return Err(HouleError::Unstable(format!(
                "a failed simulation is not saved ({e})"
            )));
        }
        let carry = self.verlet_prev_valid;
        let words = 2 * D + 2 + if carry { 2 * D + 1 } else { 0 };
        let n = self.s.len();
        let mut all = Vec::with_capacity(n * words);
        for i in 0..n {
            all.push(self.ids[i]);
            for st in [&self.s].into_iter().chain(carry.then_some(&self.w)) {
                all.extend(st.x[i].iter().map(|c| c.to_bits()));
                all.extend(st.v[i].iter().map(|c| c.to_bits()));
                all.push(st.rho[i].to_bits());
            }
        }
        let st = self.stats;
        let mut summed = [st.pair_interactions, st.ghosts, st.wall_reflections];
        self.comm.sum_u64(&mut summed);
        let (me, p) = (self.comm.rank(), self.comm.size());
        if p > 1 {
            // every rank's particles to rank 0
            if me != 0 {
                self.comm.exchange(&[(0, all)], &[]);
                return Ok(None);
            }
            let from: Vec<usize> = (1..p).collect();
            for msg in self.comm.exchange(&[], &from) {
                all.extend(msg);
            }
        }
        let mut records: Vec<&[u64]> = all.chunks_exact(words).collect();
        records.sort_unstable_by_key(|r| r[0]);
        let total = records.len();
        let floats = |off: usize, len: usize| -> Vec<f64> {
            records
                .iter()
                .flat_map(|r| r[off..off + len].iter().map(|w| f64::from_bits(*w)))
                .collect()
        };
        let state = |o: usize| (floats(o, D), floats(o + D, D), floats(o + 2 * D, 1));
        let (x, v, rho) = state(1);
        debug_assert_eq!(rho.len(), total);
        Ok(Some(Checkpoint {
            dim: D,
            scene: self.scene.to_toml(),
            time: self.time,
            clock_low: self.time_low,
            last_dt: self.last_dt,
            counters: [st.steps, st.evaluations, summed[0], summed[1], summed[2]],
            ids: records.iter().map(|r| r[0]).collect(),
            x,
            v,
            rho,
            prev: carry.then(|| state(2 + 2 * D)),
            wavemaker: self.wavemaker.as_ref().and_then(|w| w.state()),
            analyses: self.recorders.iter().flat_map(|r| r.to_words()).collect(),
        }))
    }

    /// Writes the checkpoint to `path` (collective: rank 0 writes, every rank gets its
    /// outcome); atomic, see `Checkpoint::write`.
    pub fn save(&self, path: &Path) -> Result<()> {
        let local = self.checkpoint()?.map_or(Ok(()), |c| c.write(path));
        if self.comm.max(if local.is_err() { 1.0 } else { 0.0 }) > 0.0 {
            return Err(local.err().unwrap_or_else(|| {
                HouleError::Io(format!(
                    "rank 0 could not write checkpoint {}",
                    path.display()
                ))
            }));
        }
        Ok(())
    }

    /// A solver that continues `c` exactly, decomposed over the ranks of `comm`
    /// (collective; every rank passes the same checkpoint).
    pub fn from_checkpoint(c: &Checkpoint, comm: Box<dyn Comm + Send>) -> Result<Self> {
        let bad = |why: String| HouleError::Io(format!("checkpoint: {why}"));
        let scene = Scene::from_toml_str(&c.scene)
            .map_err(|e| bad(format!("its scene is invalid: {e}")))?;
        if c.dim != D || scene.dim != D {
            return Err(bad(format!(
                "dim = {} in the header and {} in its scene: this solver is {D}D",
                c.dim, scene.dim
            )));
        }
        Self::check_scene(&scene, comm.as_ref())?;
        let n = c.ids.len();
        let expected = crate::limits::Footprint::of(&scene).particles;
        let ids_ok = c
            .ids
            .iter()
            .enumerate()
            .all(|(k, &id)| id == (k as u64) << GHOST_BITS);
        if n as f64 != expected || !ids_ok {
            return Err(bad(format!(
                "{n} particles with ids that are not 0..{n}, or not the {expected} of its scene"
            )));
        }
        let state = |x: &[f64], v: &[f64], rho: &[f64]| State::<D> {
            x: x.chunks_exact(D)
                .map(Vect::<D>::from_column_slice)
                .collect(),
            v: v.chunks_exact(D)
                .map(Vect::<D>::from_column_slice)
                .collect(),
            rho: rho.to_vec(),
        };
        let s = state(&c.x, &c.v, &c.rho);
        let prev = c.prev.as_ref().map(|(x, v, rho)| state(x, v, rho));
        let mut solver = Self::assemble(scene, comm, s, c.ids.clone(), prev)?;
        let root = solver.comm.rank() == 0;
        let share = |v: u64| if root { v } else { 0 };
        solver.time = c.time;
        solver.time_low = c.clock_low;
        if let (Some(w), Some(state)) = (solver.wavemaker.as_mut(), c.wavemaker.as_ref()) {
            w.restore_state(state)
                .map_err(|e| bad(format!("its wavemaker: {e}")))?;
        }
        let mut at = 0;
        for r in solver.recorders.iter_mut() {
            at += r
                .restore(&c.analyses[at..])
                .map_err(|e| bad(format!("its analyses: {e}")))?;
        }
        if at != c.analyses.len() {
            return Err(bad(format!(
                "{} words of analyses' samples, its scene's analyses take {at}",
                c.analyses.len()
            )));
        }
        solver.place_piston(c.time);
        solver.last_dt = c.last_dt;
        solver.stats = Stats {
            steps: c.counters[0],
            evaluations: c.counters[1],
            pair_interactions: share(c.counters[2]),
            ghosts: share(c.counters[3]),
            wall_reflections: share(c.counters[4]),
        };
        Ok(solver)
    }
}
