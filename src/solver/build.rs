//! Building a solver: the scene checked and sized, the lattice of particles, and the
//! assembly of the parameters, the slabs, the grid and the walls around given particles
//! (shared by a new simulation and a restart from a checkpoint).

use super::decomposition::{imbalance, retain_by};
use super::{ParallelStats, Solver, State, Stats};
use crate::boundary::{GHOST_BITS, Walls};
use crate::error::{HouleError, Result};
use crate::kernel::{GradTable, Kernel};
use crate::neighbors::{Grid, Vect};
use crate::parallel::{Comm, Halo, Serial, Slabs, balanced_bounds};
use crate::scene::{IntegratorKind, Scene};
use crate::terms::{
    self, ForceFn, Neighborhood, PairParams, monaghan1992_viscosity, morris1997_laminar,
};
use std::cell::{Cell, RefCell};

fn lattice_counts(extent: f64, dx: f64) -> usize {
    crate::limits::lattice_count(extent, dx) as usize
}

impl<const D: usize> Solver<D> {
    /// Builds the particles and the step pipeline for `scene` (validated again here).
    pub fn new(scene: Scene) -> Result<Self> {
        Self::with_comm(scene, Box::new(Serial))
    }

    /// As `new`, decomposed over the ranks of `comm` (collective). Every rank builds the
    /// same lattice, splits it into slabs of equal particle counts and keeps its own.
    pub fn with_comm(scene: Scene, comm: Box<dyn Comm + Send>) -> Result<Self> {
        Self::check_scene(&scene, comm.as_ref())?;
        let (s, ids) = Self::lattice(&scene)?;
        Self::assemble(scene, comm, s, ids, None)
    }

    /// Validates `scene` for this solver and sizes it (collective: every rank fails if one
    /// does); nothing the scene sizes is allocated before this.
    pub(super) fn check_scene(scene: &Scene, comm: &dyn Comm) -> Result<()> {
        scene.validate()?;
        if scene.dim != D {
            return Err(HouleError::Scene(format!(
                "dim = {}: this solver is {D}D",
                scene.dim
            )));
        }
        let footprint = crate::limits::check_memory(scene);
        if comm.max(if footprint.is_err() { 1.0 } else { 0.0 }) > 0.0 {
            return Err(footprint.err().unwrap_or_else(|| {
                HouleError::Scene("the scene does not fit in another rank's memory".into())
            }));
        }
        Ok(())
    }

    /// Every particle of the scene's fluid boxes, on a lattice of spacing dx, with the
    /// hydrostatic density counted from each box's top; ids in lattice order.
    pub(super) fn lattice(scene: &Scene) -> Result<(State<D>, Vec<u64>)> {
        let dx = scene.numerics.dx;
        let rho0 = scene.fluid.rest_density;
        let eos = scene.eos();
        let gravity = Vect::<D>::from_fn(|k, _| scene.fluid.gravity[k]);
        let gnorm = gravity.norm();
        let up = -gravity / gnorm;
        let total: usize = scene
            .fluid_box
            .iter()
            .map(|fb| {
                (0..D)
                    .map(|k| lattice_counts(fb.max[k] - fb.min[k], dx))
                    .product::<usize>()
            })
            .sum();
        let mut s = State::<D> {
            x: crate::limits::try_vec(total, "the particle positions")?,
            v: crate::limits::try_vec(total, "the particle velocities")?,
            rho: crate::limits::try_vec(total, "the particle densities")?,
        };
        let mut ids = crate::limits::try_vec(total, "the particle ids")?;
        // a lattice point closer than dx/2 to a plate (inside it, or on a face not on the
        // lattice's lines) is not filled: a fluid box may span the plates
        let boxes = crate::boundary::Plates::<D>::from_scene(scene, 0.0).boxes;
        let gap = 0.5 * dx * (1.0 - 1e-9);
        let inside_plate = |p: &Vect<D>| {
            boxes
                .iter()
                .any(|b| (0..D).all(|k| p[k] > b.min[k] - gap && p[k] < b.max[k] + gap))
        };
        for fb in &scene.fluid_box {
            let mut counts = [0usize; D];
            for (k, c) in counts.iter_mut().enumerate() {
                *c = lattice_counts(fb.max[k] - fb.min[k], dx);
            }
            let total: usize = counts.iter().product();
            let vel = Vect::<D>::from_fn(|k, _| fb.velocity.as_ref().map_or(0.0, |v| v[k]));
            // highest point of the box along -g
            let mut top = f64::NEG_INFINITY;
            for corner in 0..(1usize << D) {
                let c = Vect::<D>::from_fn(|k, _| {
                    if corner & (1 << k) != 0 {
                        fb.max[k]
                    } else {
                        fb.min[k]
                    }
                });
                top = top.max(up.dot(&c));
            }
            for lin in 0..total {
                let mut rem = lin;
                let mut p = Vect::<D>::zeros();
                for k in 0..D {
                    let ik = rem % counts[k];
                    rem /= counts[k];
                    p[k] = fb.min[k] + (ik as f64 + 0.5) * dx;
                }
                if inside_plate(&p) {
                    continue;
                }
                let rho = if scene.fluid.hydrostatic_init && gnorm > 0.0 {
                    eos.density(eos.p_b + rho0 * gnorm * (top - up.dot(&p)))
                } else {
                    rho0
                };
                ids.push((ids.len() as u64) << GHOST_BITS);
                s.x.push(p);
                s.v.push(vel);
                s.rho.push(rho);
            }
        }
        Ok((s, ids))
    }

    /// The kernel, the pair loop's parameters and its variant (only the terms the scene
    /// uses), and the viscous time-step limit.
    fn pair_terms(scene: &Scene) -> (Kernel, PairParams<D>, ForceFn<D>, f64) {
        let num = &scene.numerics;
        let dx = num.dx;
        let h = num.h_over_dx * dx;
        let kernel = Kernel::new(num.kernel, h, D);
        let support = kernel.support();
        let c0 = scene.sound_speed();
        let rho0 = scene.fluid.rest_density;
        let eos = scene.eos();
        let body = scene.body_acceleration();
        let gravity = Vect::<D>::from_fn(|k, _| body[k]);
        let mass = rho0 * dx.powi(D as i32);
        let alpha = num.viscosity.alpha();
        let nu = num.viscosity.nu();
        let delta = num.density_diffusion.delta();
        let dt_visc = if alpha > 0.0 {
            0.125 * h * h / monaghan1992_viscosity::effective_nu(alpha, h, c0, D)
        } else {
            f64::INFINITY
        };
        let dt_visc = if nu > 0.0 {
            dt_visc.min(morris1997_laminar::dt_limit(nu, h))
        } else {
            dt_visc
        };
        let pp = PairParams {
            table: GradTable::new(&kernel),
            s2: support * support,
            h,
            c0,
            mass,
            alpha,
            nu,
            delta,
            hydrostatic: Vect::<D>::from_column_slice(&scene.hydrostatic_density_gradient()),
            shifting: num.shifting.map_or(0.0, |s| s.coefficient),
            plates: !scene.plate.is_empty(),
            eos,
            gravity,
        };
        let force = terms::select::<D>(&pp);
        (kernel, pp, force, dt_visc)
    }

    /// The solver over the particles `s` (ids `ids`, every particle of the simulation on
    /// every rank): each rank keeps those of its slab (collective).
    pub(super) fn assemble(
        scene: Scene,
        comm: Box<dyn Comm + Send>,
        mut s: State<D>,
        mut ids: Vec<u64>,
        mut prev: Option<State<D>>,
    ) -> Result<Self> {
        let mut warnings = crate::limits::warnings(&scene, scene.end_time);
        let wavemaker = crate::wavemaker::Wavemaker::from_scene(&scene)?;
        let damping = crate::damping::Damping::from_scene(&scene, wavemaker.as_ref())?;
        let recorders = super::analyses::Recorder::of_scene(&scene)?;
        if let Some(w) = &wavemaker {
            warnings.extend(w.warnings(&scene, scene.end_time));
        }
        warnings.extend(crate::guardrails::warnings(&scene));
        if scene.numerics.strict && !warnings.is_empty() {
            return Err(HouleError::Scene(format!(
                "numerics.strict = true: {}",
                warnings.join("; ")
            )));
        }
        let (kernel, pp, force, dt_visc) = Self::pair_terms(&scene);
        let support = kernel.support();
        let (viscous, delta, laminar) = (pp.alpha > 0.0, pp.delta, pp.nu > 0.0);

        let n = s.len();
        if n as u64 >= (1u64 << (64 - GHOST_BITS)) {
            return Err(HouleError::Scene(format!("{n} particles: too many")));
        }
        // slabs of equal particle counts (every rank computes the same bounds)
        let ranks = comm.size();
        let mut bounds = vec![scene.tank.min[0]];
        if ranks > 1 {
            let mut xs: Vec<f64> = s.x.iter().map(|p| p[0]).collect();
            xs.sort_unstable_by(f64::total_cmp);
            let (lo, hi) = match (xs.first(), xs.last()) {
                (Some(&a), Some(&b)) => (a, b),
                _ => (scene.tank.min[0], scene.tank.max[0]),
            };
            bounds.extend(balanced_bounds(ranks, n as u64, lo, hi, |m| {
                m.iter()
                    .map(|&b| xs.partition_point(|&x| x < b) as u64)
                    .collect()
            }));
        }
        bounds.push(scene.tank.max[0]);
        let slabs = Slabs { bounds };
        let mut pstats = ParallelStats {
            imbalance: 1.0,
            ..Default::default()
        };
        if ranks > 1 {
            let me = comm.rank();
            let keep: Vec<bool> = s.x.iter().map(|p| slabs.owner(p[0]) == me).collect();
            retain_by(&mut s.x, &keep);
            retain_by(&mut s.v, &keep);
            retain_by(&mut s.rho, &keep);
            retain_by(&mut ids, &keep);
            if let Some(p) = prev.as_mut() {
                retain_by(&mut p.x, &keep);
                retain_by(&mut p.v, &keep);
                retain_by(&mut p.rho, &keep);
            }
            let counts = comm.all_gather_u64(&[s.x.len() as u64]);
            pstats.imbalance = imbalance(&counts);
        }
        let mut lo = [0.0; D];
        let mut hi = [0.0; D];
        for k in 0..D {
            lo[k] = scene.tank.min[k] - support;
            hi[k] = scene.tank.max[k] + support;
        }
        // a periodic axis's images reach further (boundary::Periodic)
        for a in &scene.tank.periodic {
            let reach = crate::boundary::Periodic::<D>::reach(&scene);
            lo[a.index()] = scene.tank.min[a.index()] - reach;
            hi[a.index()] = scene.tank.max[a.index()] + reach;
        }
        let grid = Grid::<D>::try_new(lo, hi, support).map_err(HouleError::Scene)?;
        let walls = Walls::from_scene(&scene, support);
        let mut solver = Solver {
            kernel,
            pp,
            walls,
            comm,
            halo: RefCell::new(Halo::default()),
            halo_of_s: Cell::new(false),
            slabs,
            host_slabs: false,
            pstats: Cell::new(pstats),
            nb: RefCell::new(Neighborhood::new(grid, viscous || delta > 0.0, laminar)),
            force,
            verlet_prev_valid: prev.is_some(),
            w: prev.unwrap_or_else(|| s.clone()),
            accum: State::default(),
            s,
            ids,
            time: 0.0,
            time_low: 0.0,
            last_dt: 0.0,
            stats: Stats::default(),
            failed: None,
            dt_visc,
            warnings,
            density_guard_armed: true,
            columns: scene.probe_columns(),
            scene,
            wavemaker,
            damping,
            recorders,
        };
        solver.place_piston(0.0);
        if solver.scene.numerics.integrator == IntegratorKind::Rk4 {
            solver.accum = solver.s.clone();
        }
        solver.reorder();
        Ok(solver)
    }
}
