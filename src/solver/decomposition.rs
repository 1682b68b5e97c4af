//! The slab decomposition seen from a solver: slabs imposed by the host, the halo refresh,
//! the migration of particles to their owners and the rebalancing (docs/ARCHITECTURE.md,
//! "MPI: slabs, whole-cell halos, results independent of the decomposition").

use super::{ParallelStats, Solver, State};
use crate::error::{HouleError, Result};
use crate::neighbors::Vect;
use crate::parallel::{Slabs, balanced_bounds};
use std::time::Instant;

impl<const D: usize> Solver<D> {
    /// This rank and the number of ranks.
    pub fn rank(&self) -> (usize, usize) {
        (self.comm.rank(), self.comm.size())
    }

    /// Work and time of the decomposition on this rank.
    pub fn parallel_stats(&self) -> ParallelStats {
        self.pstats.get()
    }

    /// This rank's slab (x_lo, x_hi) along axis 0. The first slab starts at the tank's
    /// minimum and the last ends at its maximum unless the host set other bounds; particles
    /// beyond the outer bounds belong to the outer slabs.
    pub fn slab(&self) -> (f64, f64) {
        self.slabs.slab(self.comm.rank())
    }

    /// All slab bounds (ranks + 1 values).
    pub fn slab_bounds(&self) -> &[f64] {
        &self.slabs.bounds
    }

    /// Imposes this rank's slab [x_lo, x_hi) (collective). The slabs, in rank order, must
    /// tile the tank along axis 0: rank r's x_hi is rank r + 1's x_lo, x_lo < x_hi, the first
    /// x_lo is at or below the tank's minimum and the last x_hi at or above its maximum.
    /// Every rank checks the same gathered bounds, so every rank gets the same answer.
    /// Afterwards the slabs stay as imposed (no rebalancing) and the particles move to their
    /// new owners at once.
    pub fn set_slab(&mut self, x_lo: f64, x_hi: f64) -> Result<()> {
        let all = self.comm.all_gather_f64(&[x_lo, x_hi]);
        let p = self.comm.size();
        let (tmin, tmax) = (self.scene.tank.min[0], self.scene.tank.max[0]);
        let list = || {
            (0..p)
                .map(|r| format!("rank {r}: [{}, {})", all[2 * r], all[2 * r + 1]))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let fail = |why: String| {
            Err(HouleError::InvalidArgument(format!(
                "slabs do not tile the tank [{tmin}, {tmax}] along x in rank order: {why} ({})",
                list()
            )))
        };
        for r in 0..p {
            let (lo, hi) = (all[2 * r], all[2 * r + 1]);
            if lo.is_nan() || hi.is_nan() {
                return fail(format!("rank {r} gave NaN"));
            }
            if lo >= hi {
                return fail(format!("rank {r} has x_lo = {lo} >= x_hi = {hi}"));
            }
            if r > 0 && lo != all[2 * r - 1] {
                return fail(format!(
                    "rank {r} starts at {lo} but rank {} ends at {}",
                    r - 1,
                    all[2 * r - 1]
                ));
            }
        }
        if all[0] > tmin {
            return fail(format!(
                "the first slab starts at {} > the tank's minimum {tmin}",
                all[0]
            ));
        }
        if all[2 * p - 1] < tmax {
            return fail(format!(
                "the last slab ends at {} < the tank's maximum {tmax}",
                all[2 * p - 1]
            ));
        }
        let mut bounds = vec![all[0]];
        bounds.extend((0..p).map(|r| all[2 * r + 1]));
        self.slabs = Slabs { bounds };
        self.host_slabs = true;
        if p > 1 {
            self.halo_of_s.set(false);
            self.migrate();
            let counts = self.comm.all_gather_u64(&[self.s.len() as u64]);
            let mut ps = self.pstats.get();
            ps.imbalance = imbalance(&counts);
            self.pstats.set(ps);
        }
        Ok(())
    }

    /// Fills the halo with every particle of the other ranks that this rank's particles can
    /// see, as whole cells (collective). Rank r's core columns are the cell columns (along
    /// axis 0) of its slab and of its particles; it receives every particle in the columns
    /// next to or inside its core, and every particle whose mirror ghost falls there, so
    /// that the 3^D cells around each of its particles hold exactly what they hold in a
    /// serial run (the condition for sums bitwise equal to serial ones).
    pub(super) fn refresh_halo(&self, st: &State<D>) {
        let t0 = Instant::now();
        let me = self.comm.rank();
        let p = self.comm.size();
        let nb = self.nb.borrow();
        let grid = &nb.grid;
        let col = |v: f64| grid.axis_cell(0, v) as i64;
        let walls = &self.walls;
        let lo = if me == 0 {
            f64::NEG_INFINITY
        } else {
            self.slabs.bounds[me]
        };
        let hi = if me + 1 == p {
            f64::INFINITY
        } else {
            self.slabs.bounds[me + 1]
        };
        let (mut k_lo, mut k_hi) = (col(lo), col(hi));
        let (mut e_lo, mut e_hi) = (i64::MAX, i64::MIN);
        for x in &st.x {
            let c = col(x[0]);
            k_lo = k_lo.min(c);
            k_hi = k_hi.max(c);
            e_lo = e_lo.min(c);
            e_hi = e_hi.max(c);
            let mut extend = |g: f64| {
                let c = col(g);
                e_lo = e_lo.min(c);
                e_hi = e_hi.max(c);
            };
            walls.mirrored_x(x, &mut extend);
            walls.periodic.images_x(x, &mut extend);
        }
        let ext = self
            .comm
            .all_gather_u64(&[k_lo as u64, k_hi as u64, e_lo as u64, e_hi as u64]);
        let ext = |q: usize, k: usize| ext[4 * q + k] as i64;
        // columns rank q needs: its core and one column on each side
        let need = |q: usize| (ext(q, 0) - 1, ext(q, 1) + 1);
        let overlaps = |(a, b): (i64, i64), (c, d): (i64, i64)| a <= d && c <= b;
        let mine = (e_lo, e_hi);
        let words = 2 * D + 2;
        let others = || (0..p).filter(move |&q| q != me);
        let from: Vec<usize> = others()
            .filter(|&q| overlaps((ext(q, 2), ext(q, 3)), need(me)))
            .collect();
        let mut sends: Vec<(usize, Vec<u64>)> = others()
            .filter(|&q| overlaps(mine, need(q)))
            .map(|q| (q, Vec::new()))
            .collect();
        if !sends.is_empty() {
            // one pass: each particle's column and its mirror ghosts' and periodic images'
            // columns (at most one per wall normal to x, or two images across a periodic x),
            // tested against every receiver
            for i in 0..st.x.len() {
                let x = &st.x[i];
                let mut cols = [col(x[0]); 3];
                let mut nc = 1;
                let mut add = |g: f64| {
                    if nc < cols.len() {
                        cols[nc] = col(g);
                        nc += 1;
                    }
                };
                walls.mirrored_x(x, &mut add);
                walls.periodic.images_x(x, &mut add);
                for (q, buf) in sends.iter_mut() {
                    let (a, b) = need(*q);
                    if cols[..nc].iter().any(|&c| c >= a && c <= b) {
                        buf.push(self.ids[i]);
                        buf.extend(x.iter().map(|c| c.to_bits()));
                        buf.extend(st.v[i].iter().map(|c| c.to_bits()));
                        buf.push(st.rho[i].to_bits());
                    }
                }
            }
        }
        let received = self.comm.exchange(&sends, &from);
        let mut halo = self.halo.borrow_mut();
        halo.clear();
        for msg in &received {
            for w in msg.chunks_exact(words) {
                halo.id.push(w[0]);
                halo.x
                    .push(Vect::<D>::from_fn(|k, _| f64::from_bits(w[1 + k])));
                halo.v
                    .push(Vect::<D>::from_fn(|k, _| f64::from_bits(w[1 + D + k])));
                halo.rho.push(f64::from_bits(w[1 + 2 * D]));
            }
        }
        let mut ps = self.pstats.get();
        ps.halo_refreshes += 1;
        ps.halo_particles = halo.len() as u64;
        ps.bytes_sent += 8 * sends.iter().map(|(_, b)| b.len() as u64).sum::<u64>();
        ps.exchange_seconds += t0.elapsed().as_secs_f64();
        self.pstats.set(ps);
    }

    /// Hands every particle that left this rank's slab to its new owner (collective). With
    /// the Verlet integrator the previous step's state travels too.
    pub(super) fn migrate(&mut self) {
        let t0 = Instant::now();
        let me = self.comm.rank();
        let p = self.comm.size();
        let n = self.s.len();
        let owners: Vec<usize> = self.s.x.iter().map(|x| self.slabs.owner(x[0])).collect();
        let carry_w = self.verlet_prev_valid;
        let words = 2 * D + 2 + if carry_w { 2 * D + 1 } else { 0 };
        let mut counts = vec![0u64; p];
        for &o in &owners {
            if o != me {
                counts[o] += words as u64;
            }
        }
        let incoming = self.comm.all_to_all_u64(&counts);
        let mut bufs: Vec<Vec<u64>> = counts
            .iter()
            .map(|&c| Vec::with_capacity(c as usize))
            .collect();
        let mut leaving = 0u64;
        for i in (0..n).filter(|&i| owners[i] != me) {
            let b = &mut bufs[owners[i]];
            b.push(self.ids[i]);
            b.extend(self.s.x[i].iter().map(|c| c.to_bits()));
            b.extend(self.s.v[i].iter().map(|c| c.to_bits()));
            b.push(self.s.rho[i].to_bits());
            if carry_w {
                b.extend(self.w.x[i].iter().map(|c| c.to_bits()));
                b.extend(self.w.v[i].iter().map(|c| c.to_bits()));
                b.push(self.w.rho[i].to_bits());
            }
            leaving += 1;
        }
        let sends: Vec<(usize, Vec<u64>)> = bufs
            .into_iter()
            .enumerate()
            .filter(|(_, b)| !b.is_empty())
            .collect();
        let from: Vec<usize> = (0..p).filter(|&q| incoming[q] > 0).collect();
        let received = self.comm.exchange(&sends, &from);
        let keep: Vec<bool> = owners.iter().map(|&o| o == me).collect();
        if leaving > 0 {
            retain_by(&mut self.s.x, &keep);
            retain_by(&mut self.s.v, &keep);
            retain_by(&mut self.s.rho, &keep);
            retain_by(&mut self.ids, &keep);
            if carry_w {
                retain_by(&mut self.w.x, &keep);
                retain_by(&mut self.w.v, &keep);
                retain_by(&mut self.w.rho, &keep);
            }
        }
        let vec_at = |w: &[u64], o: usize| Vect::<D>::from_fn(|k, _| f64::from_bits(w[o + k]));
        for msg in &received {
            for w in msg.chunks_exact(words) {
                self.ids.push(w[0]);
                self.s.x.push(vec_at(w, 1));
                self.s.v.push(vec_at(w, 1 + D));
                self.s.rho.push(f64::from_bits(w[1 + 2 * D]));
                if carry_w {
                    let o = 2 + 2 * D;
                    self.w.x.push(vec_at(w, o));
                    self.w.v.push(vec_at(w, o + D));
                    self.w.rho.push(f64::from_bits(w[o + 2 * D]));
                }
            }
        }
        let n = self.s.len();
        if !carry_w {
            self.w.x.resize(n, Vect::<D>::zeros());
            self.w.v.resize(n, Vect::<D>::zeros());
            self.w.rho.resize(n, 0.0);
        }
        let mut ps = self.pstats.get();
        ps.migrated += leaving;
        ps.bytes_sent += 8 * sends.iter().map(|(_, b)| b.len() as u64).sum::<u64>();
        ps.exchange_seconds += t0.elapsed().as_secs_f64();
        self.pstats.set(ps);
    }

    /// Moves the slab bounds so that every rank holds the same number of particles, to the
    /// nearest particle (bisection on x with one reduction of counts per iteration), then
    /// migrates (collective).
    pub(super) fn rebalance(&mut self) {
        let t0 = Instant::now();
        let p = self.comm.size();
        let mut xs: Vec<f64> = self.s.x.iter().map(|x| x[0]).collect();
        xs.sort_unstable_by(f64::total_cmp);
        let mut total = [xs.len() as u64];
        self.comm.sum_u64(&mut total);
        if total[0] == 0 {
            // no particles anywhere (the same answer on every rank): nothing to balance
            return;
        }
        let mut ext = [
            -xs.first().copied().unwrap_or(f64::INFINITY),
            xs.last().copied().unwrap_or(f64::NEG_INFINITY),
        ];
        self.comm.max_f64(&mut ext);
        let comm = &self.comm;
        let inner = balanced_bounds(p, total[0], -ext[0], ext[1], |m| {
            let mut c: Vec<u64> = m
                .iter()
                .map(|&b| xs.partition_point(|&x| x < b) as u64)
                .collect();
            comm.sum_u64(&mut c);
            c
        });
        self.slabs.bounds[1..p].copy_from_slice(&inner);
        let before = self.pstats.get().exchange_seconds;
        self.migrate();
        let counts = self.comm.all_gather_u64(&[self.s.len() as u64]);
        let mut ps = self.pstats.get();
        ps.exchange_seconds = before;
        ps.rebalances += 1;
        ps.imbalance = imbalance(&counts);
        ps.rebalance_seconds += t0.elapsed().as_secs_f64();
        self.pstats.set(ps);
    }
}

/// Keeps the elements whose `keep` flag is set, in order.
pub(super) fn retain_by<T: Copy>(v: &mut Vec<T>, keep: &[bool]) {
    let mut k = 0;
    for i in 0..v.len() {
        if keep[i] {
            v[k] = v[i];
            k += 1;
        }
    }
    v.truncate(k);
}

/// max/mean of the particle counts per rank (1 when there are none).
pub(super) fn imbalance(counts: &[u64]) -> f64 {
    let total: u64 = counts.iter().sum();
    if total == 0 {
        return 1.0;
    }
    let max = counts.iter().copied().max().unwrap_or(0) as f64;
    max * counts.len() as f64 / total as f64
}
