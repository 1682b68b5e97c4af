//! The simulation: particles, the assembled step pipeline and time.

use crate::boundary::{GHOST_BITS, Walls};
use crate::error::{HouleError, Result};
use crate::kernel::Kernel;
use crate::neighbors::Vect;
use crate::parallel::{Comm, Halo, Slabs};
use crate::scene::{IntegratorKind, Scene};
use crate::terms::{ForceFn, Neighborhood, PairParams};
use rayon::prelude::*;
use std::cell::{Cell, RefCell};

mod analyses;
mod build;
mod checkpoint;
mod decomposition;
mod health;
mod host_fields;
mod integrate;
mod plates;
mod probes;
mod wave_channel;

pub use analyses::Reflection;

/// Smallest piece of a per-particle loop given to one rayon task (the loops are cheap per
/// particle; smaller pieces cost more in scheduling than they save).
const MIN_LEN: usize = 1024;

/// Struct-of-arrays particle state.
#[derive(Debug, Clone, Default)]
pub struct State<const D: usize> {
    pub x: Vec<Vect<D>>,
    pub v: Vec<Vect<D>>,
    pub rho: Vec<f64>,
}

impl<const D: usize> State<D> {
    fn len(&self) -> usize {
        self.x.len()
    }

    /// Runs `f(i, x_i, u_i, rho_i)` on every particle, in parallel.
    fn update(&mut self, f: impl Fn(usize, &mut Vect<D>, &mut Vect<D>, &mut f64) + Sync + Send) {
        (
            self.x.par_iter_mut(),
            self.v.par_iter_mut(),
            self.rho.par_iter_mut(),
        )
            .into_par_iter()
            .with_min_len(MIN_LEN)
            .enumerate()
            .for_each(|(i, (x, v, r))| f(i, x, v, r));
    }
}

/// Work counters.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    pub steps: u64,
    /// Force evaluations (pair-loop passes).
    pub evaluations: u64,
    /// Neighbours j inside the support of particle i, summed over particles and evaluations.
    pub pair_interactions: u64,
    /// Ghost particles at the last evaluation.
    pub ghosts: u64,
    /// Particles reflected back inside a slip wall or out of a plate at the end of a step
    /// (see `Walls::reflect`, `Plates::push_out`).
    pub wall_reflections: u64,
}

/// Work and time of the slab decomposition on this rank (all zero in a serial run).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ParallelStats {
    /// Halo refreshes (one per force evaluation, plus one per probe sample).
    pub halo_refreshes: u64,
    /// Halo particles received at the last refresh.
    pub halo_particles: u64,
    /// Bytes this rank sent to others (halos and migrations).
    pub bytes_sent: u64,
    /// Particles this rank handed to another rank (migration across slab boundaries).
    pub migrated: u64,
    /// Wall time in halo refreshes and migrations, waiting for the other ranks included (s).
    pub exchange_seconds: f64,
    /// Slab rebalances done.
    pub rebalances: u64,
    /// Wall time in rebalances, their migration included (s).
    pub rebalance_seconds: f64,
    /// max/mean of the particles per rank right after the last rebalance (or creation).
    pub imbalance: f64,
}

/// A 2D or 3D solver built from a scene.
pub struct Solver<const D: usize> {
    scene: Scene,
    kernel: Kernel,
    pp: PairParams<D>,
    walls: Walls<D>,
    comm: Box<dyn Comm + Send>,
    /// Halo of the last refresh, and whether it belongs to the current state `s`.
    halo: RefCell<Halo<D>>,
    halo_of_s: Cell<bool>,
    slabs: Slabs,
    /// Slabs imposed by the host (houle_set_slab): no rebalancing.
    host_slabs: bool,
    pstats: Cell<ParallelStats>,
    /// Neighbour data of the last evaluation; probes rebuild it for the current state
    /// (interior mutability, so that reading probes takes `&self` and no second copy).
    nb: RefCell<Neighborhood<D>>,
    force: ForceFn<D>,
    s: State<D>,
    w: State<D>,
    accum: State<D>,
    ids: Vec<u64>,
    /// The clock, a double-double: the exact sum of the steps is time + time_low (to
    /// 2⁻¹⁰⁶ of it), so that it does not drift over millions of steps (`clock_add`).
    time: f64,
    time_low: f64,
    last_dt: f64,
    stats: Stats,
    verlet_prev_valid: bool,
    failed: Option<HouleError>,
    dt_visc: f64,
    /// Valid but doubtful values of the scene (limits::warnings, guardrails::warnings),
    /// found at creation, and the guardrails measured while stepping.
    warnings: Vec<String>,
    /// Whether the density-variation guardrail (health.rs) has yet to fire.
    density_guard_armed: bool,
    /// The probes' columns (Scene::probe_columns).
    columns: Vec<crate::scene::ProbeColumn>,
    /// The piston wavemaker and the absorbing zone, when the scene has them.
    wavemaker: Option<crate::wavemaker::Wavemaker>,
    damping: Option<crate::damping::Damping>,
    /// The samples of the in-run analyses.
    recorders: Vec<analyses::Recorder>,
}

impl<const D: usize> Solver<D> {
    pub fn scene(&self) -> &Scene {
        &self.scene
    }
    pub fn kernel(&self) -> &Kernel {
        &self.kernel
    }
    /// Current physical time (s).
    pub fn time(&self) -> f64 {
        self.time
    }
    /// The last time step taken (s).
    pub fn last_dt(&self) -> f64 {
        self.last_dt
    }
    /// Speed of sound c0 (m/s).
    pub fn sound_speed(&self) -> f64 {
        self.pp.c0
    }
    /// Particle mass (kg per m^(3-D) in 2D).
    pub fn particle_mass(&self) -> f64 {
        self.pp.mass
    }
    pub fn stats(&self) -> Stats {
        self.stats
    }
    /// Number of fluid particles owned here.
    pub fn particle_count(&self) -> usize {
        self.s.len()
    }
    pub fn positions(&self) -> &[Vect<D>] {
        &self.s.x
    }
    pub fn velocities(&self) -> &[Vect<D>] {
        &self.s.v
    }
    pub fn densities(&self) -> &[f64] {
        &self.s.rho
    }
    /// Global ids (index << GHOST_BITS) in storage order.
    pub fn ids(&self) -> &[u64] {
        &self.ids
    }
    /// Pressure of each particle (Tait).
    pub fn pressures(&self) -> Vec<f64> {
        self.s
            .rho
            .iter()
            .map(|&r| self.pp.eos.pressure(r))
            .collect()
    }
    /// Warnings about valid but doubtful scene values (docs/SCENE.md, "Limits").
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }
    /// The instability that stopped the simulation, if any.
    pub fn failure(&self) -> Option<&HouleError> {
        self.failed.as_ref()
    }

    /// Sorts the particle arrays by (cell, id) for memory locality. The pair loop's output
    /// buffer serves as scratch (it is recomputed by the next evaluation), so the transient
    /// memory is 8 bytes per particle (the permutation and the cell keys).
    fn reorder(&mut self) {
        let perm: Vec<u32> = {
            let nb = self.nb.borrow();
            let grid = &nb.grid;
            let cells: Vec<u32> = self
                .s
                .x
                .par_iter()
                .map(|x| grid.cell_of(x) as u32)
                .collect();
            let ids = &self.ids;
            let mut perm: Vec<u32> = (0..self.s.len() as u32).collect();
            perm.par_sort_unstable_by_key(|&i| (cells[i as usize], ids[i as usize]));
            perm
        };
        fn permute<T: Copy + Send + Sync>(v: &mut [T], scratch: &mut [T], perm: &[u32]) {
            let scratch = &mut scratch[..v.len()];
            scratch
                .par_iter_mut()
                .zip(perm.par_iter())
                .for_each(|(o, &p)| *o = v[p as usize]);
            v.copy_from_slice(scratch);
        }
        let n = self.s.len();
        // the pair loop's output buffer serves as scratch (the next evaluation rewrites it)
        let mut nb = self.nb.borrow_mut();
        let scratch = nb.scratch(D * n);
        assert!(std::mem::size_of::<Vect<D>>() == D * 8 && std::mem::align_of::<Vect<D>>() == 8);
        // SAFETY: Vect<D> is D contiguous f64 (checked just above); the slice holds D * n.
        let sv: &mut [Vect<D>] =
            unsafe { std::slice::from_raw_parts_mut(scratch.as_mut_ptr() as *mut Vect<D>, n) };
        permute(&mut self.s.x, sv, &perm);
        permute(&mut self.s.v, sv, &perm);
        if self.verlet_prev_valid {
            permute(&mut self.w.x, sv, &perm);
            permute(&mut self.w.v, sv, &perm);
        }
        let sr = &mut scratch[..n];
        permute(&mut self.s.rho, sr, &perm);
        if self.verlet_prev_valid {
            permute(&mut self.w.rho, sr, &perm);
        }
        // SAFETY: u64 and f64 have the same size and alignment; the slice holds D * n >= n.
        let si: &mut [u64] =
            unsafe { std::slice::from_raw_parts_mut(scratch.as_mut_ptr() as *mut u64, n) };
        permute(&mut self.ids, si, &perm);
    }

    /// Particle shifting (terms::lind2012_shifting) of the work state, from the
    /// concentration gradient of the last evaluation; `u_dt` = max |u| · dt.
    fn shift(&mut self, u_dt: f64) {
        let nb = self.nb.borrow();
        let d = nb.derivs();
        let (a, h) = (self.pp.shifting, self.pp.h);
        self.w.update(|i, x, _, _| {
            *x += crate::terms::lind2012_shifting::displacement(
                &d.concentration_gradient(i),
                a,
                h,
                u_dt,
            );
        });
    }

    /// Puts the piston (if any) where it stands at time t.
    fn place_piston(&mut self, t: f64) {
        if let Some(wm) = &self.wavemaker {
            let (x, u) = wm.motion_at(t);
            self.walls.set_piston(wm.rest + x, u);
        }
    }

    /// One force evaluation at the current state (`work == false`) or the work state, at
    /// time t (where the piston stands).
    fn eval(&mut self, work: bool, t: f64) {
        self.place_piston(t);
        let st = if work { &self.w } else { &self.s };
        if self.comm.size() > 1 {
            if work || !self.halo_of_s.get() {
                self.refresh_halo(st);
            }
            self.halo_of_s.set(!work);
        }
        let mut nb = self.nb.borrow_mut();
        self.build_neighborhood(st, &mut nb);
        let pairs = (self.force)(&self.pp, &mut nb, &st.rho);
        self.stats.evaluations += 1;
        self.stats.pair_interactions += pairs;
        self.stats.ghosts = nb.ghost_count() as u64;
    }

    /// Adaptive dt from the current velocities and the accelerations just evaluated, what
    /// set it, and max |u| (over every rank).
    fn choose_dt(&self) -> (f64, DtLimit, f64) {
        let vmax2 = self
            .s
            .v
            .par_iter()
            .with_min_len(MIN_LEN)
            .map(|v| v.norm_squared())
            .reduce(|| 0.0, f64::max);
        let amax2 = {
            let nb = self.nb.borrow();
            let d = nb.derivs();
            (0..d.len())
                .into_par_iter()
                .with_min_len(MIN_LEN)
                .map(|i| d.acc(i).norm_squared())
                .reduce(|| 0.0, f64::max)
        };
        let mut m = [vmax2.sqrt(), amax2.sqrt()];
        self.comm.max_f64(&mut m);
        let [vmax, amax] = m;
        let h = self.pp.h;
        let dt_cfl = self.scene.numerics.cfl * h / (self.pp.c0 + vmax);
        let dt_force = if amax > 0.0 {
            0.25 * (h / amax).sqrt()
        } else {
            f64::INFINITY
        };
        let dt = dt_cfl.min(dt_force).min(self.dt_visc);
        let limit = if dt == dt_cfl {
            DtLimit::Acoustic(vmax)
        } else if dt == dt_force {
            DtLimit::Force(amax)
        } else {
            DtLimit::Viscous
        };
        (dt, limit, vmax)
    }

    /// The error of a step whose dt collapsed (below limits::DT_COLLAPSE · h / c0) or
    /// cannot move the clock; it names what set dt and, when a particle did, the particle.
    fn clock_error(&self, dt: f64, dt_max: f64, t_new: f64, limit: DtLimit) -> HouleError {
        let step = self.stats.steps + 1;
        let floor = crate::limits::DT_COLLAPSE * self.pp.h / self.pp.c0;
        if dt < floor {
            let nb = self.nb.borrow();
            let d = nb.derivs();
            // the particle that set the limit, when this rank holds it
            let which = |value: &dyn Fn(usize) -> f64, target: f64| {
                (0..self.s.len()).find(|&i| value(i) == target).map_or_else(
                    || " (a particle of another rank)".to_string(),
                    |i| {
                        format!(
                            ", particle {} at {:?}",
                            self.ids[i] >> GHOST_BITS,
                            self.s.x[i].as_slice()
                        )
                    },
                )
            };
            let why = match limit {
                DtLimit::Acoustic(v) => format!(
                    "set by the acoustic limit numerics.cfl · h / (c0 + max |u|) with max |u| = \
                     {v:.4e} m/s{}",
                    which(&|i| self.s.v[i].norm(), v)
                ),
                DtLimit::Force(a) => format!(
                    "set by the force limit 0.25 sqrt(h / max |a|) with max |a| = {a:.4e} m/s²{}",
                    which(&|i| d.acc(i).norm(), a)
                ),
                DtLimit::Viscous => "set by the viscous limit".to_string(),
            };
            return HouleError::Unstable(format!(
                "step {step} at t = {:.6} s: the time step collapsed to dt = {dt:.4e} s (below \
                 {:e} · h / c0 = {floor:.4e} s), {why}; state kept at t = {:.6} s",
                self.time,
                crate::limits::DT_COLLAPSE,
                self.time
            ));
        }
        if dt_max < dt {
            return HouleError::InvalidArgument(format!(
                "dt_max = {dt_max:e} s does not move the clock at t = {} s (t + dt_max == t)",
                self.time
            ));
        }
        HouleError::Unstable(format!(
            "step {step}: dt = {dt:e} s does not move the clock at t = {} s (t + dt = {t_new}); \
             state kept",
            self.time
        ))
    }

    /// One adaptive step.
    pub fn step(&mut self) -> Result<f64> {
        self.step_limited(f64::INFINITY)
    }

    /// One adaptive step of at most `dt_max`; returns the dt taken.
    pub fn step_limited(&mut self, dt_max: f64) -> Result<f64> {
        if self.comm.any_thread() {
            // On a worker of the current rayon pool, each parallel loop of the step is a
            // local fork-join (about 3 us on 2 threads) instead of a job injected from
            // outside the pool and waited for (about 11 us): 16 such loops per RK2 step.
            // Called from inside a pool, this runs in place.
            rayon::scope(|_| self.step_here(dt_max))
        } else {
            self.step_here(dt_max)
        }
    }

    fn step_here(&mut self, dt_max: f64) -> Result<f64> {
        if let Some(
            HouleError::Unstable(m)
            | HouleError::InvalidArgument(m)
            | HouleError::Scene(m)
            | HouleError::Io(m)
            | HouleError::Parallel(m),
        ) = &self.failed
        {
            return Err(HouleError::Unstable(format!(
                "the simulation failed earlier and cannot go on ({m})"
            )));
        }
        if dt_max.is_nan() || dt_max <= 0.0 {
            return Err(HouleError::InvalidArgument(format!(
                "dt_max = {dt_max}: must be > 0"
            )));
        }
        let ri = self.scene.numerics.reorder_interval as u64;
        if ri > 0 && self.stats.steps > 0 && self.stats.steps.is_multiple_of(ri) {
            self.reorder();
        }
        if let Some(wm) = &self.wavemaker
            && wm.is_host()
            && wm.host.is_none()
        {
            return Err(HouleError::InvalidArgument(format!(
                "wavemaker.motion = \"host\": set the paddle (houle_set_wavemaker) before each \
                 step; none set for the step from t = {} s (state unchanged)",
                self.time
            )));
        }
        self.eval(false, self.time);
        let (own, limit, vmax) = self.choose_dt();
        let dt = own.min(dt_max);
        let (t_new, low_new) = clock_add(self.time, self.time_low, dt);
        // a bounded clock: every step moves it, by a dt that has not collapsed
        if own < crate::limits::DT_COLLAPSE * self.pp.h / self.pp.c0 || t_new <= self.time {
            let e = self.clock_error(own, dt_max, t_new, limit);
            if matches!(e, HouleError::Unstable(_)) {
                self.failed = Some(e.clone());
            }
            return Err(e);
        }
        match self.scene.numerics.integrator {
            IntegratorKind::Rk2 => self.rk2(dt),
            IntegratorKind::Rk4 => self.rk4(dt),
            IntegratorKind::Symplectic => self.symplectic(dt),
            IntegratorKind::Verlet => self.verlet(dt),
        }
        self.place_piston(t_new);
        if self.pp.shifting > 0.0 {
            self.shift(vmax * dt);
        }
        if let Some(z) = self.damping {
            self.w.update(|_, x, v, _| {
                let f = z.factor(x[0], dt);
                if f != 1.0 {
                    *v *= f;
                }
            });
        }
        if !self.walls.walls.is_empty() {
            let walls = &self.walls;
            let n = (self.w.x.par_iter_mut(), self.w.v.par_iter_mut())
                .into_par_iter()
                .map(|(x, v)| walls.reflect(x, v) as u64)
                .sum::<u64>();
            self.stats.wall_reflections += n;
        }
        if !self.walls.plates.is_empty() {
            let plates = &self.walls.plates;
            let n = (
                self.w.x.par_iter_mut(),
                self.w.v.par_iter_mut(),
                self.s.x.par_iter(),
            )
                .into_par_iter()
                .map(|(x, v, x_old)| plates.push_out(x, v, x_old) as u64)
                .sum::<u64>();
            self.stats.wall_reflections += n;
        }
        if !self.walls.periodic.is_empty() {
            let periodic = &self.walls.periodic;
            self.w.x.par_iter_mut().for_each(|x| {
                periodic.wrap(x);
            });
        }
        if let Err(e) = self.check(t_new) {
            self.place_piston(self.time);
            self.failed = Some(e.clone());
            return Err(e);
        }
        std::mem::swap(&mut self.s, &mut self.w);
        (self.time, self.time_low) = (t_new, low_new);
        if let Some(wm) = self.wavemaker.as_mut() {
            wm.step_done(t_new);
        }
        self.last_dt = dt;
        self.stats.steps += 1;
        if self.comm.size() > 1 {
            self.halo_of_s.set(false);
            self.migrate();
            let every = self.scene.parallel.rebalance_interval as u64;
            if every > 0 && !self.host_slabs && self.stats.steps.is_multiple_of(every) {
                self.rebalance();
            }
        }
        self.absorb(dt);
        if !self.recorders.is_empty() {
            self.record_analyses();
        }
        Ok(dt)
    }

    /// Steps until `t_end`, landing on it exactly.
    pub fn advance(&mut self, t_end: f64) -> Result<()> {
        if !t_end.is_finite() {
            return Err(HouleError::InvalidArgument(format!(
                "t_end = {t_end}: must be finite"
            )));
        }
        if t_end < self.time {
            return Err(HouleError::InvalidArgument(format!(
                "t_end = {t_end} s is before the current time {} s",
                self.time
            )));
        }
        while self.time < t_end {
            let remaining = t_end - self.time;
            // landing on t_end defines the clock there: its compensation is spent
            if remaining <= 1e-12 * t_end.abs().max(1.0) {
                (self.time, self.time_low) = (t_end, 0.0);
                break;
            }
            self.step_limited(remaining)?;
            if remaining == self.last_dt {
                (self.time, self.time_low) = (t_end, 0.0);
            }
        }
        Ok(())
    }
}

/// hi + low + dt as a double-double (hi, low) with hi the nearest f64 to the sum: Knuth's
/// two-sum of hi and dt, the old compensation added to its error, then renormalised. A
/// plain `t += dt` loses up to half an ulp of t each step (10⁶ steps of 1e-4 s drift by
/// about 1e-9 s, tests/extremes.rs); this clock stays the correctly rounded sum.
fn clock_add(hi: f64, low: f64, dt: f64) -> (f64, f64) {
    let s = hi + dt;
    let b = s - hi;
    let e = (hi - (s - b)) + (dt - b) + low;
    let t = s + e;
    (t, e - (t - s))
}

/// What set a step's dt (with the reduced max |u| or max |a|).
#[derive(Debug, Clone, Copy)]
enum DtLimit {
    Acoustic(f64),
    Force(f64),
    Viscous,
}
