//! Fields set by the host between steps: the particles' velocities (a host starts Houle
//! from its own flow) and positions (a host places the particles itself: its own
//! geometry, or a start exactly on a wall, a corner or a cell boundary).

use super::Solver;
use crate::boundary::GHOST_BITS;
use crate::error::{HouleError, Result};
use crate::neighbors::Vect;

impl<const D: usize> Solver<D> {
    /// Sets this rank's particles' velocities from the host: `uv` holds D values per
    /// particle, in the order of `ids` (collective: if one rank's values are refused, every
    /// rank's are, and nothing changes anywhere). With Verlet the next step is a corrective
    /// Euler step (the previous step's state no longer belongs to this one).
    pub fn set_velocities(&mut self, uv: &[f64]) -> Result<()> {
        let local = self.per_particle("uv", uv).and_then(|()| {
            match uv.iter().position(|u| !u.is_finite()) {
                Some(i) => Err(format!(
                    "uv[{i}] = {} (particle {}, component {}): must be a finite number",
                    uv[i],
                    self.ids[i / D] >> GHOST_BITS,
                    i % D
                )),
                None => Ok(()),
            }
        });
        self.agree(local, "velocities")?;
        for (v, u) in self.s.v.iter_mut().zip(uv.chunks_exact(D)) {
            *v = Vect::<D>::from_column_slice(u);
        }
        self.verlet_prev_valid = false;
        self.halo_of_s.set(false);
        Ok(())
    }

    /// Whether `values` holds D values per particle of this rank.
    fn per_particle(&self, name: &str, values: &[f64]) -> std::result::Result<(), String> {
        let n = self.s.len();
        if values.len() == D * n {
            return Ok(());
        }
        Err(format!(
            "{name} has {} values; this rank has {n} particles in {D}D: it needs {}",
            values.len(),
            D * n
        ))
    }

    /// The ranks' verdicts on host values, agreed (collective): if one rank refused its
    /// values, every rank refuses, with its own message or one naming another rank.
    fn agree(&self, local: std::result::Result<(), String>, what: &str) -> Result<()> {
        if self.comm.max(if local.is_err() { 1.0 } else { 0.0 }) > 0.0 {
            return Err(HouleError::InvalidArgument(local.err().unwrap_or_else(
                || format!("another rank's {what} were refused; nothing changed"),
            )));
        }
        Ok(())
    }

    /// Sets this rank's particles' positions from the host: `x` holds D values per particle,
    /// in the order of `ids` (collective: if one rank's values are refused, every rank's
    /// are, and nothing changes anywhere). A position must be finite, inside the tank (on a
    /// wall, an open face or a corner is inside; along a periodic axis [min, max)), ahead of
    /// the piston and not inside a plate. Each particle keeps its velocity and density (a
    /// host that moves particles far, or permutes them, sets the velocities to match; the
    /// density stays the particle's). A particle within dx/4 of a wall or a plate warns
    /// (the guardrail `wall_warning`; with `numerics.strict` the positions are refused).
    /// Under MPI a particle placed in another rank's slab moves to it: read `ids` again
    /// after the call. With Verlet the next step is a corrective Euler step.
    pub fn set_positions(&mut self, x: &[f64]) -> Result<()> {
        let local = self.per_particle("x", x).and_then(|()| {
            x.chunks_exact(D)
                .enumerate()
                .find_map(|(i, c)| {
                    self.misplaced(&Vect::<D>::from_column_slice(c))
                        .map(|why| (i, why))
                })
                .map_or(Ok(()), |(i, why)| {
                    Err(format!(
                        "x[{}..{}] = {:?} (particle {}): {why}",
                        D * i,
                        D * i + D,
                        &x[D * i..D * i + D],
                        self.ids[i] >> GHOST_BITS
                    ))
                })
        });
        self.agree(local, "positions")?;
        if let Some(msg) = self.wall_warning(x) {
            if self.scene.numerics.strict {
                return Err(HouleError::InvalidArgument(format!(
                    "numerics.strict = true: {msg}; nothing changed"
                )));
            }
            self.warnings.push(msg);
        }
        for (p, c) in self.s.x.iter_mut().zip(x.chunks_exact(D)) {
            *p = Vect::<D>::from_column_slice(c);
        }
        self.verlet_prev_valid = false;
        self.halo_of_s.set(false);
        if self.comm.size() > 1 {
            self.migrate();
        }
        Ok(())
    }

    /// Why a particle may not stand at `x` (None: it may).
    fn misplaced(&self, x: &Vect<D>) -> Option<String> {
        if let Some(k) = (0..D).find(|&k| !x[k].is_finite()) {
            return Some(format!("component {k} is not a finite number"));
        }
        let (lo, hi) = (&self.scene.tank.min, &self.scene.tank.max);
        for k in 0..D {
            let periodic = self.scene.tank.periodic.iter().any(|a| a.index() == k);
            if x[k] < lo[k] || x[k] > hi[k] || (periodic && x[k] == hi[k]) {
                let end = if periodic { ")" } else { "]" };
                return Some(format!(
                    "outside the tank along axis {k} ([{}, {}{end})",
                    lo[k], hi[k]
                ));
            }
        }
        if let Some(p) = self.walls.piston {
            let at = self.walls.walls[p].pos;
            if x[0] < at {
                return Some(format!("behind the piston (at x = {at})"));
            }
        }
        if let Some(b) = self.walls.plates.boxes.iter().position(|b| b.contains(x)) {
            return Some(format!(
                "inside plate {:?}",
                self.scene.plate.get(b).map_or("", |p| p.name.as_str())
            ));
        }
        None
    }

    /// The guardrail on host positions (collective): particles closer than dx/4 to a
    /// mirror wall (or the piston) or to a plate (a face, an edge or a corner). A mirror
    /// wall expects its first layer dx/2 from it, its ghosts dx/2 behind; a particle much
    /// closer overlaps its own ghost and the start sends pressure waves through the water
    /// (docs/VALIDATION.md, "Extremes").
    fn wall_warning(&self, x: &[f64]) -> Option<String> {
        let near = 0.25 * self.scene.numerics.dx;
        let walls = &self.walls.walls;
        let plates = &self.walls.plates.boxes;
        // the distance to each wall, then to each plate (its faces, edges and corners)
        let distances = |c: &[f64]| {
            let v = Vect::<D>::from_column_slice(c);
            walls
                .iter()
                .map(|w| (c[w.axis] - w.pos).abs())
                .chain(plates.iter().map(move |b| b.distance2(&v).sqrt()))
                .collect::<Vec<f64>>()
        };
        let (mut count, mut nearest, mut which) = (0u64, f64::INFINITY, 0usize);
        for c in x.chunks_exact(D) {
            let d = distances(c);
            for (w, &dw) in d.iter().enumerate() {
                if dw < nearest {
                    (nearest, which) = (dw, w);
                }
            }
            count += u64::from(d.iter().any(|&dw| dw < near));
        }
        let mut n = [count];
        self.comm.sum_u64(&mut n);
        if n[0] == 0 {
            return None;
        }
        let nearest_all = -self.comm.max(-nearest);
        let side = |w: usize| {
            if w >= walls.len() {
                let name = self.scene.plate.get(w - walls.len());
                return format!("plate {:?}", name.map_or("", |p| p.name.as_str()));
            }
            let wall = &walls[w];
            let names = ["x", "y", "z"];
            let end = if wall.max_side { "max" } else { "min" };
            if self.walls.piston == Some(w) {
                "the piston".to_string()
            } else {
                format!("the {end} {} wall", names[wall.axis])
            }
        };
        // the same wall named on every rank: the largest index among the nearest ones
        let which = self.comm.max(if nearest == nearest_all {
            which as f64
        } else {
            -1.0
        }) as usize;
        let at = format!(", {}", side(which));
        Some(format!(
            "set_positions: {} particle(s) within dx/4 = {near} m of a wall or a plate (the nearest {nearest_all:e} m{at}): a mirror wall or plate face expects its first layer dx/2 from it; closer, a particle overlaps its own ghost and the start sends pressure waves through the water (a still tank started with its first layer on the bed settles with the bed pressure 51 % low: docs/VALIDATION.md, \"Extremes\")",
            n[0]
        ))
    }
}
